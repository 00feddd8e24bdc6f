#include <stride/codegen/function.hpp>

#include <stdexcept>

#include <stride/codegen/compiled_function.hpp>
#include <stride/codegen/tape.hpp>

namespace stride::codegen {

Function::Function(std::string name, std::shared_ptr<Graph> graph, std::vector<Input> inputs,
                   std::vector<Output> outputs)
    : name_(std::move(name)),
      graph_(std::move(graph)),
      inputs_(std::move(inputs)),
      outputs_(std::move(outputs)) {
  for (const Output& out : outputs_) {
    if (static_cast<int>(out.nonzeros.size()) != out.sparsity.nnz())
      throw std::logic_error("codegen::Function " + name_ + ": output " + out.name + " has " +
                             std::to_string(out.nonzeros.size()) + " nodes for " +
                             std::to_string(out.sparsity.nnz()) + " nonzeros");
    for (NodeId id : out.nonzeros) {
      if (id < 0 || static_cast<std::size_t>(id) >= graph_->size())
        throw std::logic_error("codegen::Function " + name_ + ": output " + out.name +
                               " refers to a node outside its graph");
      const Node& n = graph_->node(id);
      if (n.op == Op::Input && (n.a >= n_in() || n.b >= inputs_[static_cast<std::size_t>(n.a)].size))
        throw std::logic_error("codegen::Function " + name_ + ": output " + out.name +
                               " depends on an input the function does not declare");
    }
  }
}

std::size_t Function::operation_count() const {
  std::vector<char> needed(graph_->size(), 0);
  for (const Output& out : outputs_)
    for (NodeId id : out.nonzeros) needed[static_cast<std::size_t>(id)] = 1;
  std::size_t count = 0;
  for (std::size_t i = needed.size(); i-- > 0;) {
    if (!needed[i]) continue;
    const Node& n = graph_->node(static_cast<NodeId>(i));
    if (n.op == Op::Constant || n.op == Op::Input) continue;
    ++count;
    for (NodeId operand : {n.a, n.b, n.c})
      if (operand >= 0) needed[static_cast<std::size_t>(operand)] = 1;
  }
  return count;
}

std::vector<std::vector<double>> Function::operator()(
    const std::vector<std::vector<double>>& args) const {
  const Tape tape(*this);
  auto eval = [&tape](const double* const* arg, double* const* res, double* w) {
    tape.eval(arg, res, w);
  };
  return evaluate_dense("codegen::Function " + name_, tape.input_sizes(), tape.output_sparsity(),
                        tape.work_size(), eval, args);
}

Tracer::Tracer() : graph_(std::make_shared<Graph>()), scope_(*graph_) {}

std::vector<Sym> Tracer::input(std::string name, int size) {
  const int index = static_cast<int>(inputs_.size());
  inputs_.push_back({std::move(name), size});
  std::vector<Sym> v;
  v.reserve(static_cast<std::size_t>(size));
  for (int j = 0; j < size; ++j) v.push_back(Sym::node(graph_->input(index, j)));
  return v;
}

Function Tracer::function(std::string name,
                          std::vector<std::pair<std::string, std::vector<Sym>>> dense_outputs) {
  std::vector<Function::Output> outputs;
  for (auto& [out_name, values] : dense_outputs) {
    Function::Output out{out_name, Sparsity::dense(static_cast<int>(values.size()), 1), {}};
    for (std::size_t k = 0; k < values.size(); ++k) {
      if (values[k].is_unassigned() || values[k].is_guard())
        throw std::logic_error("codegen::Tracer " + name + ": output " + out_name + "[" +
                               std::to_string(k) + "] was never assigned");
      out.nonzeros.push_back(values[k].id());
    }
    outputs.push_back(std::move(out));
  }
  return Function(std::move(name), graph_, inputs_, std::move(outputs));
}

}  // namespace stride::codegen

#pragma once
// A Function is a named map from several dense vector inputs to several sparse outputs,
// defined by nodes of an expression graph. It is what every evaluator (interpreter, generated
// C, JIT) runs, and what the derivative constructions of derivatives.hpp transform.
#include <memory>
#include <string>
#include <vector>

#include <stride/codegen/graph.hpp>
#include <stride/codegen/sparsity.hpp>
#include <stride/codegen/sym.hpp>

namespace stride::codegen {

class Function {
 public:
  struct Input {
    std::string name;
    int size = 0;
  };
  struct Output {
    std::string name;
    Sparsity sparsity;
    std::vector<NodeId> nonzeros;  // one graph node per structural nonzero, compressed order
  };

  Function(std::string name, std::shared_ptr<Graph> graph, std::vector<Input> inputs,
           std::vector<Output> outputs);

  const std::string& name() const { return name_; }
  int n_in() const { return static_cast<int>(inputs_.size()); }
  int n_out() const { return static_cast<int>(outputs_.size()); }
  const Input& input(int i) const { return inputs_.at(static_cast<std::size_t>(i)); }
  const Output& output(int i) const { return outputs_.at(static_cast<std::size_t>(i)); }
  const std::vector<Input>& inputs() const { return inputs_; }
  const std::vector<Output>& outputs() const { return outputs_; }
  Graph& graph() const { return *graph_; }
  const std::shared_ptr<Graph>& shared_graph() const { return graph_; }

  /// Number of operation nodes (not inputs, not constants) the outputs depend on.
  std::size_t operation_count() const;
  /// Evaluates through the interpreter; arguments and results are dense inputs and output
  /// nonzeros. Convenient, allocating: for tests and tools, not for loops.
  std::vector<std::vector<double>> operator()(const std::vector<std::vector<double>>& args) const;

 private:
  std::string name_;
  std::shared_ptr<Graph> graph_;
  std::vector<Input> inputs_;
  std::vector<Output> outputs_;
};

/// Records a function: create inputs, compute outputs with Sym arithmetic, then finish.
///   Tracer t;  auto x = t.input("x", 2);  Function f = t.function("f", {{"y", {x[0] * x[1]}}});
class Tracer {
 public:
  Tracer();
  std::vector<Sym> input(std::string name, int size);
  Function function(std::string name,
                    std::vector<std::pair<std::string, std::vector<Sym>>> dense_outputs);

 private:
  std::shared_ptr<Graph> graph_;
  TraceScope scope_;
  std::vector<Function::Input> inputs_;
};

}  // namespace stride::codegen

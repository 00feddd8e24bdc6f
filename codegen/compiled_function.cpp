#include <stride/codegen/compiled_function.hpp>

#include <functional>
#include <stdexcept>
#include <string>

namespace stride::codegen {

CompiledFunction::CompiledFunction(const stride_function_symbols& s, std::shared_ptr<void> library)
    : name_(s.name ? s.name : "?"), eval_(s.eval), work_size_(s.work_size()), library_(std::move(library)) {
  if (!eval_) throw std::invalid_argument("codegen::CompiledFunction " + name_ + ": no entry point");
  for (int i = 0; i < s.n_in(); ++i) {
    const int* sp = s.sparsity_in(i);
    if (!sp) throw std::invalid_argument("codegen::CompiledFunction " + name_ + ": no sparsity of input " + std::to_string(i));
    input_sizes_.push_back(sp[0] * sp[1]);
  }
  for (int j = 0; j < s.n_out(); ++j) {
    const int* sp = s.sparsity_out(j);
    if (!sp) throw std::invalid_argument("codegen::CompiledFunction " + name_ + ": no sparsity of output " + std::to_string(j));
    output_sparsity_.push_back(Sparsity::from_compressed(sp));
  }
}

std::vector<std::vector<double>> CompiledFunction::operator()(
    const std::vector<std::vector<double>>& args) const {
  return evaluate_dense(name_, input_sizes_, output_sparsity_, work_size_, eval_, args);
}

std::vector<CompiledFunction> compiled_functions(const stride_function_symbols* table, int count) {
  if (count < 0 || (count > 0 && !table)) throw std::invalid_argument("compiled_functions: no table of " + std::to_string(count) + " functions");
  std::vector<CompiledFunction> functions;
  functions.reserve(static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i) functions.emplace_back(table[i]);
  return functions;
}

void CompiledFunction::check_no_overlap(const double* const* arg, double* const* res) const {
  const std::less<const double*> before;  // a total order on pointers into different arrays
  for (std::size_t j = 0; j < output_sparsity_.size(); ++j) {
    const double* out = res[j];
    if (!out || output_sparsity_[j].nnz() == 0) continue;
    const double* out_end = out + output_sparsity_[j].nnz();
    for (std::size_t i = 0; i < input_sizes_.size(); ++i) {
      const double* in = arg[i];
      if (input_sizes_[i] > 0 && before(in, out_end) && before(out, in + input_sizes_[i]))
        throw std::logic_error(name_ + ": res[" + std::to_string(j) + "] overlaps arg[" + std::to_string(i) +
                               "]; generated code needs outputs apart from inputs");
    }
  }
}

}  // namespace stride::codegen

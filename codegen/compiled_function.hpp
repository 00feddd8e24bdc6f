#pragma once
// Generated C behind its function pointers: a build-time generated function (from a
// registry table) or a JIT-compiled one (from a loaded shared object). Same calling
// convention and sparsity description as the interpreter (Tape).
#include <memory>
#include <string>
#include <vector>

#include <stride/codegen/c_abi.h>
#include <stride/codegen/sparsity.hpp>

namespace stride::codegen {

class CompiledFunction {
 public:
  /// `library` keeps a loaded shared object alive as long as the function (null when linked).
  explicit CompiledFunction(const stride_function_symbols& symbols,
                            std::shared_ptr<void> library = nullptr);

  /// res[j] must not overlap any arg[i] (c_abi.h): generated code stores an output as soon as
  /// it is computed. Builds without NDEBUG check it and throw std::logic_error.
  void eval(const double* const* arg, double* const* res, double* w) const {
#ifndef NDEBUG
    check_no_overlap(arg, res);
#endif
    eval_(arg, res, w);
  }
  const std::string& name() const { return name_; }
  int work_size() const { return work_size_; }
  int n_in() const { return static_cast<int>(input_sizes_.size()); }
  int n_out() const { return static_cast<int>(output_sparsity_.size()); }
  const std::vector<int>& input_sizes() const { return input_sizes_; }
  const std::vector<Sparsity>& output_sparsity() const { return output_sparsity_; }

  /// Convenience evaluation on dense inputs, returning output nonzeros (allocates).
  std::vector<std::vector<double>> operator()(const std::vector<std::vector<double>>& args) const;

 private:
  void check_no_overlap(const double* const* arg, double* const* res) const;

  std::string name_;
  stride_eval_fn eval_;
  int work_size_;
  std::vector<int> input_sizes_;
  std::vector<Sparsity> output_sparsity_;
  std::shared_ptr<void> library_;
};

/// Every function of a generated table (CEmitOptions::table_symbol, e.g. the
/// stride_<model>_functions[] that stride_add_model_codegen compiles into a target).
std::vector<CompiledFunction> compiled_functions(const stride_function_symbols* table, int count);

/// Shared by every evaluator's convenience call: checks the arguments, allocates outputs and
/// work, and calls `eval(arg, res, w)`.
template <class Eval>
std::vector<std::vector<double>> evaluate_dense(const std::string& name,
                                                const std::vector<int>& input_sizes,
                                                const std::vector<Sparsity>& outputs,
                                                int work_size, const Eval& eval,
                                                const std::vector<std::vector<double>>& args);

}  // namespace stride::codegen

#include <stride/codegen/evaluate_dense.inl>

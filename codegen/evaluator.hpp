#pragma once
// One handle for a function however it is evaluated: interpreted (Tape) or compiled
// (build-time generated or JIT). Same calling convention and sparsity either way.
#include <variant>

#include <stride/codegen/compiled_function.hpp>
#include <stride/codegen/function.hpp>
#include <stride/codegen/jit.hpp>
#include <stride/codegen/tape.hpp>

namespace stride::codegen {

enum class Backend {
  Interpreter,  // no compiler needed
  Jit,          // emit C, compile, load (cached)
};

class Evaluator {
 public:
  explicit Evaluator(Tape tape) : impl_(std::move(tape)) {}
  explicit Evaluator(CompiledFunction compiled) : impl_(std::move(compiled)) {}

  /// The functions, evaluated by `backend` (one JIT library for all of them).
  static std::vector<Evaluator> make(const std::vector<Function>& functions, Backend backend,
                                     const JitOptions& jit = {});

  void eval(const double* const* arg, double* const* res, double* w) const {
    std::visit([&](const auto& e) { e.eval(arg, res, w); }, impl_);
  }
  int work_size() const {
    return std::visit([](const auto& e) { return e.work_size(); }, impl_);
  }
  const std::vector<Sparsity>& output_sparsity() const {
    return std::visit([](const auto& e) -> const std::vector<Sparsity>& { return e.output_sparsity(); }, impl_);
  }
  const std::vector<int>& input_sizes() const {
    return std::visit([](const auto& e) -> const std::vector<int>& { return e.input_sizes(); }, impl_);
  }

 private:
  std::variant<Tape, CompiledFunction> impl_;
};

inline std::vector<Evaluator> Evaluator::make(const std::vector<Function>& functions, Backend backend,
                                              const JitOptions& jit) {
  std::vector<Evaluator> out;
  if (backend == Backend::Jit) {
    for (CompiledFunction& f : jit_compile(functions, jit).functions) out.emplace_back(std::move(f));
  } else {
    for (const Function& f : functions) out.emplace_back(Tape(f));
  }
  return out;
}

}  // namespace stride::codegen

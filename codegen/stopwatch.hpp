#pragma once
// Solve timings without compile time: a wall-clock stopwatch that leaves out what the JIT spent
// compiling on this thread meanwhile (a function compiled on first use, e.g. the ERK's exact
// Hessian inside Ipopt's first iteration). The compile time is reported apart (compile_ms).
#include <chrono>

#include "codegen/jit.hpp"

namespace stride::codegen {

class Stopwatch {
 public:
  Stopwatch() : start_(Clock::now()), compile_start_ms_(jit_compile_ms()) {}

  /// Wall time since construction, less the JIT compile time in it [µs].
  double elapsed_us() const {
    return std::chrono::duration<double, std::micro>(Clock::now() - start_).count() - 1e3 * compile_ms();
  }
  double elapsed_ms() const { return 1e-3 * elapsed_us(); }
  /// JIT compile time on this thread since construction [ms].
  double compile_ms() const { return jit_compile_ms() - compile_start_ms_; }

 private:
  using Clock = std::chrono::steady_clock;
  Clock::time_point start_;
  double compile_start_ms_;
};

}  // namespace stride::codegen

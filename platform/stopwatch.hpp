#pragma once
// Solve timings without compile time. Building a function on first use — tracing it,
// differentiating it, emitting C and JIT-compiling it (e.g. the ERK's exact Hessian inside
// Ipopt's first iteration) — runs inside a CompileScope, which adds its wall time to the
// thread's compile total; a Stopwatch leaves that total's growth out of what it measures and
// reports it apart (the compile_ms of solver results and summaries).
#include <chrono>

namespace stride::platform {

/// The compile time of the calling thread so far [ms]: the wall time of its outermost
/// CompileScopes.
double compile_ms();

/// The CPU time the calling thread has used so far [µs] (CLOCK_THREAD_CPUTIME_ID): what a
/// sample's computation costs, whatever else the machine runs meanwhile.
double thread_cpu_us();

/// Marks compile work on this thread for its lifetime; nested scopes count once.
class CompileScope {
 public:
  CompileScope();
  ~CompileScope();
  CompileScope(const CompileScope&) = delete;
  CompileScope& operator=(const CompileScope&) = delete;

 private:
  std::chrono::steady_clock::time_point start_;
  bool outermost_;
};

class Stopwatch {
 public:
  Stopwatch() : start_(Clock::now()), compile_start_ms_(platform::compile_ms()) {}

  /// Wall time since construction, less the compile time in it [µs].
  double elapsed_us() const {
    return std::chrono::duration<double, std::micro>(Clock::now() - start_).count() - 1e3 * compile_ms();
  }
  double elapsed_ms() const { return 1e-3 * elapsed_us(); }
  /// Compile time on this thread since construction [ms].
  double compile_ms() const { return platform::compile_ms() - compile_start_ms_; }

 private:
  using Clock = std::chrono::steady_clock;
  Clock::time_point start_;
  double compile_start_ms_;
};

}  // namespace stride::platform

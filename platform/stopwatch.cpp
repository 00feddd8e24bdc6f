#include <stride/platform/stopwatch.hpp>

#include <time.h>

namespace stride::platform {

namespace {
thread_local double compile_ms_of_thread = 0.0;
thread_local int open_scopes = 0;
}  // namespace

double compile_ms() { return compile_ms_of_thread; }

double thread_cpu_us() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return 1e6 * static_cast<double>(t.tv_sec) + 1e-3 * static_cast<double>(t.tv_nsec);
}

CompileScope::CompileScope() : start_(std::chrono::steady_clock::now()), outermost_(open_scopes++ == 0) {}

CompileScope::~CompileScope() {
  --open_scopes;
  if (outermost_)
    compile_ms_of_thread += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start_).count();
}

}  // namespace stride::platform

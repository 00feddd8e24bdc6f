#pragma once
// Heap allocations of the calling thread, for a cell's "allocations inside the loop" (STYLE.md:
// none in a solver's per-sample loop). The stride tool counts them (apps/allocation_counter.cpp
// wraps malloc, calloc, realloc and the aligned allocations; operator new and Eigen allocate
// through malloc); a program that does not define the counter, or a sanitizer build, reports
// none counted.
#include <optional>

namespace stride::bench {

/// Allocations the calling thread has made so far, or nullopt if this program does not count.
std::optional<long> thread_allocations();

}  // namespace stride::bench

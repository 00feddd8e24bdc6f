#include <stride/bench/allocation_count.hpp>

// Defined by a program that counts (the stride tool: apps/allocation_counter.cpp); weak, so that
// other programs link without it and count nothing.
extern "C" long stride_thread_allocation_count() __attribute__((weak));

namespace stride::bench {

std::optional<long> thread_allocations() {
  if (stride_thread_allocation_count == nullptr) return std::nullopt;
  return stride_thread_allocation_count();
}

}  // namespace stride::bench

#pragma once
// Times a cell's samples: thread CPU time and heap allocations between begin() and end(), and
// the phases a solver reports of the same sample. Storage is reserved up front, so that
// recording allocates nothing inside the measured loop.
#include <cmath>
#include <string>
#include <vector>

#include <stride/bench/allocation_count.hpp>
#include <stride/bench/cell.hpp>
#include <stride/platform/stopwatch.hpp>

namespace stride::bench {

class Sampler {
 public:
  explicit Sampler(int expected_samples) {
    time_us_.reserve(static_cast<std::size_t>(expected_samples));
    preparation_us_.reserve(static_cast<std::size_t>(expected_samples));
    feedback_us_.reserve(static_cast<std::size_t>(expected_samples));
  }

  void begin() {
    allocations_at_begin_ = thread_allocations();
    compile_at_begin_ = platform::compile_ms();
    cpu_at_begin_ = platform::thread_cpu_us();
  }
  /// Ends the sample; `per` divides its time and allocations (a batch of `per` evaluations). A
  /// sample in which something was JIT-compiled is dropped (its compile time kept apart): false.
  bool end(int per = 1) {
    const double cpu = platform::thread_cpu_us() - cpu_at_begin_;
    const std::optional<long> allocations = thread_allocations();
    if (const double compile = platform::compile_ms() - compile_at_begin_; compile > 0) {
      compile_ms_ += compile;
      ++dropped_;
      return false;
    }
    time_us_.push_back(cpu / per);
    if (allocations && allocations_at_begin_) allocations_ += static_cast<double>(*allocations - *allocations_at_begin_) / per;
    else counted_ = false;
    return true;
  }
  /// The last kept sample's preparation and feedback phases, as its solver timed them [µs].
  void phases(double preparation_us, double feedback_us) {
    preparation_us_.push_back(preparation_us);
    feedback_us_.push_back(feedback_us);
  }

  /// Samples recorded (those with a compile not counted).
  int samples() const { return static_cast<int>(time_us_.size()); }

  /// Fills the cell's times, allocations per sample and compile time (added to its setup's).
  void finish(Cell& cell) const {
    cell.time_us = summarize(time_us_);
    cell.preparation_us = summarize(preparation_us_);
    cell.feedback_us = summarize(feedback_us_);
    if (counted_ && !time_us_.empty()) cell.allocations = allocations_ / static_cast<double>(time_us_.size());
    cell.compile_ms += compile_ms_;
    if (dropped_ > 0)
      cell.message += (cell.message.empty() ? "" : "; ") + std::to_string(dropped_) +
                      " samples with a JIT compile left out of the times";
  }

 private:
  std::vector<double> time_us_, preparation_us_, feedback_us_;
  std::optional<long> allocations_at_begin_;
  double cpu_at_begin_ = 0.0, compile_at_begin_ = 0.0, compile_ms_ = 0.0, allocations_ = 0.0;
  bool counted_ = true;
  int dropped_ = 0;
};

/// Times `evaluate` in `batches` batches of `per_batch` calls (after one untimed call: first-use
/// work); the cell's times are per call. Then the cell is solved if every entry of `result` is
/// finite, else failed with "non-finite <what>".
template <class F>
void time_batches(Cell& cell, int batches, int per_batch, const std::vector<double>& result, const char* what,
                  F&& evaluate) {
  const platform::Stopwatch first;
  evaluate();
  cell.compile_ms += first.compile_ms();
  Sampler sampler(batches);
  for (int b = 0; b < batches; ++b) {
    sampler.begin();
    for (int i = 0; i < per_batch; ++i) evaluate();
    sampler.end(per_batch);
  }
  sampler.finish(cell);
  cell.repeats = batches;
  bool finite = true;
  for (const double v : result) finite = finite && std::isfinite(v);
  cell.status = finite ? "solved" : "failed";
  if (!finite) cell.message = std::string("non-finite ") + what;
}

}  // namespace stride::bench

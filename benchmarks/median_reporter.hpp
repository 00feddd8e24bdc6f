#pragma once
// Runs the registered benchmarks (5 repetitions unless --benchmark_repetitions is given) and
// collects the median time of each, so a benchmark binary can print ratios measured in the
// same process.
#include <benchmark/benchmark.h>

#include <map>
#include <string>
#include <vector>

namespace stride::bench {

class MedianCollector : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& run : runs) {
      const bool median = run.run_type == Run::RT_Aggregate && run.aggregate_name == "median";
      if (median || (run.run_type == Run::RT_Iteration && !medians_.count(run.run_name.str())))
        medians_[run.run_name.str()] = run.GetAdjustedRealTime();
    }
  }
  /// Median time of benchmark `name` in its unit, 0 if it did not run.
  double median(const std::string& name) const {
    const auto it = medians_.find(name);
    return it == medians_.end() ? 0.0 : it->second;
  }

 private:
  std::map<std::string, double> medians_;
};

/// benchmark::Initialize + RunSpecifiedBenchmarks with the collector; returns it.
inline void run_benchmarks(int argc, char** argv, MedianCollector& reporter) {
  std::vector<char*> args(argv, argv + argc);
  static std::string repetitions = "--benchmark_repetitions=5";
  bool has_repetitions = false;
  for (char* a : args) has_repetitions |= std::string(a).starts_with("--benchmark_repetitions");
  if (!has_repetitions) args.push_back(repetitions.data());
  int count = static_cast<int>(args.size());
  benchmark::Initialize(&count, args.data());
  benchmark::RunSpecifiedBenchmarks(&reporter);
}

}  // namespace stride::bench

#pragma once
// What a benchmark cell reports of its timed samples, and the slope of a scaling sweep.
#include <vector>

namespace stride::bench {

/// Order statistics of a cell's samples [µs]: the median (the mean of the middle two for an even
/// count), the 10th, 90th, 99th and 99.9th percentiles (the sorted sample at the rounded position
/// q·(n − 1)), the largest, and how many there were. All zero for no samples.
struct TimeSummary {
  double median = 0.0, p10 = 0.0, p90 = 0.0, max = 0.0;
  int count = 0;
  double p99 = 0.0, p99_9 = 0.0;  // the tail, for bounded time per sample
};

TimeSummary summarize(std::vector<double> samples);

/// The least-squares slope b of log y = a + b log x (a power law y ∝ x^b); NaN for fewer than two
/// points, differing sizes, a non-positive value, or all x equal.
double loglog_slope(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace stride::bench

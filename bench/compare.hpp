#pragma once
// Two runs cell by cell (`stride bench compare A B`), for regressions between two commits: per
// cell the ratio of B's median to A's, and a verdict that only calls a change what lies beyond
// both runs' own spread — B's p10–p90 range clear of A's, each run with at least
// kMinSamplesForVerdict timed samples in the cell. Across machines (other CPU models) only the
// ratios to the baseline compare: the verdict then compares those.
#include <string>
#include <vector>

#include <stride/bench/results.hpp>

namespace stride::bench {

/// Fewer samples give no spread to judge by: the verdict is "too few samples".
inline constexpr int kMinSamplesForVerdict = 5;

struct CellChange {
  std::string id;
  std::string verdict;  // slower, faster, within spread, too few samples, status changed, baseline changed
                        // (other machines), only in A, only in B, not timed
  double a_median = kNotMeasured, b_median = kNotMeasured;
  double ratio = kNotMeasured;                  // b_median / a_median (other machines: of the baseline ratios)
  double a_ratio = kNotMeasured, b_ratio = kNotMeasured;  // each to its own baseline
  std::string a_status, b_status;
};

/// A's cells in order, then those only in B.
std::vector<CellChange> compare_results(const Results& a, const Results& b);

/// The comparison as a Markdown table, with both runs' environments.
std::string comparison_markdown(const Results& a, const Results& b, const std::vector<CellChange>& changes);

}  // namespace stride::bench

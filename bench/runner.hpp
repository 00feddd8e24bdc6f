#pragma once
// Planning and running a selection of cells: the suites named, filtered by problem and solver
// (names or patterns with '*'), each baseline cell run even when the filters leave it out, so
// that every ratio is measured in the same run.
#include <functional>
#include <string>
#include <vector>

#include <stride/bench/cell.hpp>

namespace stride::bench {

struct Selection {
  std::vector<std::string> suites;    // names of suites(), or "all"
  std::vector<std::string> problems;  // empty: every problem
  std::vector<std::string> solvers;   // empty: every solver
};

/// '*' matches any run of characters; everything else itself.
bool matches_pattern(const std::string& pattern, const std::string& text);

/// The cells of the selection, in suite order, baselines added. Throws std::invalid_argument for
/// an unknown suite, a problem or solver pattern that matches no cell (naming those there are), or
/// filters that together leave no cell.
std::vector<CellPlan> plan_cells(const Selection& selection, const SuiteOptions& options);

/// Called before each cell is measured (done of total finished) and once at the end (done = total).
using CellProgress = std::function<void(int done, int total, const Cell& next)>;

/// Measures every cell in order; a cell that throws reports status "error" with the message.
/// Then each cell's ratio to its baseline (when both ran and were timed).
std::vector<Cell> run_cells(std::vector<CellPlan>& plans, const CellProgress& progress = {});

}  // namespace stride::bench

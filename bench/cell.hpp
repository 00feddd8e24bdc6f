#pragma once
// One cell of a benchmark suite: a problem × solver × integrator × variant, what was measured of
// it, and how a suite plans it (a Cell with its identity filled in and a function that measures
// it). Times are thread CPU time [µs] per timed sample; what a sample is (one solve, one
// closed-loop sample, one integrator stage, one evaluation) is the cell's `timed`.
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <stride/bench/statistics.hpp>

namespace stride::bench {

inline constexpr double kNotMeasured = std::numeric_limits<double>::quiet_NaN();

struct Cell {
  // What it is.
  std::string suite, problem, solver, integrator = "-", variant = "-";
  std::string timed = "solve";          // solve, sample, stage or evaluation
  std::map<std::string, double> size;   // n_variables, nx, N, ... as the cell knows them
  std::string sweep;                    // the size key of the scaling sweep it belongs to (nx, N), or empty
  std::string baseline;                 // id() of the cell its ratio is to (the same suite)

  // What was measured.
  std::string status = "not_run";       // solved, failed (the solver's status in message), skipped, error
  std::string message;
  int repeats = 0;                      // solves, closed-loop runs or batches timed
  double iterations = kNotMeasured;     // mean per timed sample (solver or QP iterations)
  double objective = kNotMeasured;
  double stationarity = kNotMeasured, primal_infeasibility = kNotMeasured, complementarity = kNotMeasured;
  TimeSummary time_us, preparation_us, feedback_us;  // the split of closed-loop samples, if any
  std::optional<double> allocations;    // heap allocations per timed sample; nullopt: not counted
  double setup_ms = 0.0;                // building the problem and its functions (untimed), compiles left out
  double compile_ms = 0.0;              // JIT compiles before and during timing (never in time_us)
  double ratio = kNotMeasured;          // time_us.median over the baseline's

  /// "suite/problem/solver/integrator/variant".
  std::string id() const { return suite + "/" + problem + "/" + solver + "/" + integrator + "/" + variant; }
};

/// How long a suite runs.
struct SuiteOptions {
  bool quick = false;  // the smoke-test sizes: fewer problems, repeats and samples
  int repeat = 0;      // timed repeats per cell; 0: the suite's default
  std::vector<std::string> qp_files;  // QP files (solvers/qp/qp_file.hpp) the qp suite solves as well
  /// The repeats for a cell whose default is `full` (`quick` under --quick), unless --repeat is set.
  int repeats(int full, int quick_count) const { return repeat > 0 ? repeat : this->quick ? quick_count : full; }
};

/// A planned cell: its identity (suite, names, sizes, baseline) and the measurement, which fills
/// the rest of `cell` and may throw (the cell then reports status "error" and the message).
struct CellPlan {
  Cell cell;
  std::function<void(Cell&)> measure;
};

struct Suite {
  std::string name, description;
  std::function<std::vector<CellPlan>(const SuiteOptions&)> plan;
};

/// qp, integrators, ocp, nmpc, walking, codegen (bench/*_suite.cpp), in that order.
const std::vector<Suite>& suites();

}  // namespace stride::bench

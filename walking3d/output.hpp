#pragma once
// The files of a 3D run (`stride run`, issue 6): DIR/trajectory.csv, one row per plant step, and
// DIR/summary.json (scenario, robot, force and timing statistics, solver status counts, how the
// run ended). The columns and keys are listed in scenarios/README.md ("3D scenarios").
#include <filesystem>

#include "walking3d/closed_loop.hpp"

namespace stride::walking3d {

struct RunStatistics {
  double max_grf_z = 0.0;          // [N]
  double min_contact_force = 0.0;  // [N], over all corners and rows
  double solve_us_median = 0.0, solve_us_p95 = 0.0, solve_us_max = 0.0;
  double com_rise = 0.0;           // c^z over the last footstep minus over the first [m] (mean)
};

RunStatistics statistics(const RunResult3d& result);

/// Writes DIR/trajectory.csv and DIR/summary.json (DIR created if missing). Throws
/// std::runtime_error if a file cannot be written.
void write_outputs(const std::filesystem::path& dir, const Scenario3d& scenario, const RunResult3d& result);

}  // namespace stride::walking3d

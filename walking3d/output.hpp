#pragma once
// The files of a 3D run (`stride run`, issue 6): DIR/trajectory.csv, one row per plant step, and
// DIR/summary.json (scenario, robot, force and timing statistics, solver status counts, how the
// run ended). The columns and keys are listed in scenarios/README.md ("3D scenarios").
#include <filesystem>

#include <stride/walking/csv_file.hpp>

#include <stride/walking3d/closed_loop.hpp>
#include <stride/walking3d/multibody_truth_3d.hpp>

namespace stride::walking3d {

struct RunStatistics {
  double max_grf_z = 0.0;          // [N]
  double min_contact_force = 0.0;  // [N], over all corners and rows
  double solve_us_median = 0.0, solve_us_p95 = 0.0, solve_us_max = 0.0;
  double solve_us_p99 = 0.0, solve_us_p99_9 = 0.0;  // the tail: bounded time per sample
  double com_rise = 0.0;           // c^z over the last footstep minus over the first [m] (mean)
};

RunStatistics statistics(const RunResult3d& result);

/// trajectory.csv, written as the run goes (RunOptions::on_row): opened with its header, then
/// write_row per row.
walking::CsvFile open_trajectory(const std::filesystem::path& file);
void write_row(walking::CsvFile& trajectory, const TrajectoryRow& row);

/// Writes DIR/summary.json (DIR must exist), with a `multibody` section if `truth` is given.
/// Throws std::runtime_error if it cannot be written.
void write_summary(const std::filesystem::path& dir, const Scenario3d& scenario, const RunResult3d& result,
                   const Truth3dSummary* truth = nullptr);

}  // namespace stride::walking3d

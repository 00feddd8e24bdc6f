#pragma once
// A grid of closed-loop walks (`stride sweep`, issue 16, §3.4): a base scenario file and, per
// grid axis, a scenario key and its values; every combination is one run. Each run is a row of
// results (its parameters, status and the metrics of closed_loop.hpp that §3.4 compares). The
// file format is documented in sweeps/README.md. Running the grid in parallel (threads, MPI
// ranks) is the tool's job (apps/sweep_command.hpp); a run depends only on its index.
#include <filesystem>
#include <string>
#include <vector>

#include <stride/walking/scenario.hpp>

namespace stride::walking {

struct SweepAxis {
  std::string key;                  // a scenario key, as ScenarioOverride spells it
  std::vector<std::string> values;  // YAML text of each value, as written in the sweep file
};

struct SweepSpec {
  std::string name;                // the file's stem unless `name:` is given
  std::filesystem::path source;    // the sweep file
  std::filesystem::path scenario;  // the base scenario (relative paths: to the sweep file)
  std::vector<SweepAxis> grid;     // the first axis varies slowest
  // Figure 3.5: the realised mean velocity against `velocity_x`, a line per value of
  // `velocity_series`, a panel per combination of the other axes.
  std::string velocity_x, velocity_series;
  // Figure 3.6: CoM, CoP and feet over time, a panel per value of `trajectories_series`, of the
  // runs whose other axes take the values of `trajectories_at`.
  std::string trajectories_series;
  std::vector<ScenarioOverride> trajectories_at;
  // Figure 3.4: the energy criteria (3.24)–(3.25) against the realised mean velocity, a marker
  // per value of `energy_series`.
  std::string energy_series, energy_baseline;  // energy.md: ratios to the baseline value's runs
  // `multibody: true`: every run is also judged by the multibody truth (multibody_truth.hpp):
  // the energy criteria, the true CoP's margin and the point mass's CoP error.
  bool multibody = false;

  int run_count() const;
  /// The overrides of run `index` (0 ≤ index < run_count()).
  std::vector<ScenarioOverride> run(int index) const;
};

/// Reads a sweep file; throws ScenarioError naming the file, line and key (also of a base
/// scenario that does not load, or a grid value it rejects: every run's scenario is loaded).
SweepSpec load_sweep(const std::filesystem::path& file);

/// One run's results. Timing (solve_us_*, wall_s) is the only part that depends on the machine.
struct SweepRow {
  int index = 0;
  std::vector<std::string> values;  // per axis
  std::string status = "ok";        // ok, fell, error
  std::string message;              // for error: what went wrong
  double mean_vx = 0.0, mean_vy = 0.0;  // realised two-step mean velocity of the last segment [m/s]
  double min_cop_margin = 0.0;          // [m]
  int unrealisable_samples = 0, unreachable_samples = 0;
  double worst_limit_violation = 0.0;  // [rad]
  int infeasible_samples = 0, steps = 0;
  bool falling_at_end = false;
  double fall_time = 0.0;  // NaN unless it fell
  // Mean over touchdowns of the landing foot's lead over the CoM along the walking direction
  // (figure 3.6: the polyhedral schemes place the feet farther ahead) [m].
  double mean_foot_lead = 0.0;
  double max_toe_angle = 0.0, max_com_height = 0.0;
  int samples = 0;
  // The multibody truth (NaN / 0 without `multibody: true`): (3.24) [N² m² s], (3.25) [J] (NaN
  // also if a leg cannot reach), the true CoP's smallest margin in single support [m], the
  // point-mass CoP's mean and largest error [m], samples whose wrench the feet cannot carry.
  double torque_squared = std::nan(""), joint_work = std::nan(""), true_cop_margin = std::nan("");
  double cop_error_mean = std::nan(""), cop_error_max = std::nan("");
  int unsupported_samples = 0;
  double solve_us_median = 0.0, solve_us_p95 = 0.0, solve_us_max = 0.0, wall_s = 0.0;
};

/// Runs one point of the grid; never throws for a failing run (status "error" with the
/// message). With a non-empty `trajectory_file` it writes that run's trajectory.csv there.
SweepRow run_sweep_point(const SweepSpec& spec, int index, const std::filesystem::path& trajectory_file = {});

/// DIR/results.csv and DIR/results.json (rows in index order); throws std::runtime_error naming
/// the path on failure.
void write_sweep_results(const std::filesystem::path& dir, const SweepSpec& spec, const std::vector<SweepRow>& rows);

/// The row as its CSV line (no newline) and the header; `with_timing` false leaves out the
/// machine-dependent columns (for comparing runs across machines and ranks).
std::string sweep_csv_header(const SweepSpec& spec, bool with_timing = true);
std::string sweep_csv_line(const SweepRow& row, bool with_timing = true);

/// A row from its CSV line (as sweep_csv_line writes it with timing), for ranks that send rows
/// as text; throws std::runtime_error if malformed.
SweepRow parse_sweep_csv_line(const std::string& line, int axes);

}  // namespace stride::walking

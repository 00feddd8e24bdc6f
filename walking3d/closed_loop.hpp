#pragma once
// A 3D scenario in closed loop (§4.3): per sample, the stage parameters of the horizon are set
// from the footstep schedule (support foot and surface height per stage, the previous plan's
// forces for the force-rate term (4.36)), the MPC controller (solvers/mpc_controller.hpp)
// returns the contact controls for the measured state, and the plant integrates the model with
// those controls held over the sample (RK4, plant_substeps steps, one recorded row each).
//
// The run ends early, with a status and a message, when
//   - the robot falls: its CoM farther than robot.max_leg_length from the support foot, or not
//     above the support surface ("fell");
//   - the solver fails as many samples in a row as the horizon has stages: the previous plan,
//     shifted, bridges N − 1 of them ("solver_failed");
//   - the plant's integration fails ("integration_failed").
#include <array>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include <stride/codegen/evaluator.hpp>
#include <stride/walking3d/scenario.hpp>

namespace stride::walking3d {

/// One row of trajectory.csv: the plant's state at time t and what acts on it until t + dt.
struct TrajectoryRow {
  double t = 0.0;  // sampled (single-support) time [s]
  int support = 0;  // footstep index
  Eigen::Vector3d com = Eigen::Vector3d::Zero(), velocity = Eigen::Vector3d::Zero(),
                  acceleration = Eigen::Vector3d::Zero();
  Eigen::Vector3d grf = Eigen::Vector3d::Zero();  // total contact force m (c̈ + g e_z) [N]
  Eigen::Vector2d cop = Eigen::Vector2d::Zero();  // Σ p_k f_k^z / Σ f_k^z
  Eigen::Vector3d foot = Eigen::Vector3d::Zero();  // support foot centre on its surface
  std::array<double, 4> corner_normal_forces{};    // f_k^z, corners as models/point_mass_3d.hpp
  double leg_length = 0.0;                          // ‖c − foot‖
  double min_contact_force = 0.0;                   // min_k f_k^z
  double solve_us = 0.0;  // the sample's controller time (repeated on its rows)
  int iterations = 0;     // the sample's SQP / Ipopt iterations
};

struct RunResult3d {
  std::vector<TrajectoryRow> rows;
  std::vector<double> solve_us;                // per sample (wall time, compiles left out)
  std::vector<double> solve_cpu_us;            // per sample, the controller's thread CPU time
  std::map<std::string, int> status_counts;    // solver status per sample
  int failed_samples = 0;                      // the previous plan was applied
  double first_failure_time = 0.0;             // [s], if failed_samples > 0
  std::string first_failure;                   // the solver's message then
  std::string end_status = "completed";        // completed, fell, solver_failed, integration_failed
  std::string message;                         // why the run ended early
  double end_time = 0.0;
  int samples = 0;                             // samples run
};

struct RunOptions {
  codegen::Backend backend = codegen::Backend::Jit;  // how the model's functions are evaluated
  std::function<void(const TrajectoryRow&)> on_row;  // sees each row as it is recorded
};

/// Runs the scenario (validated first: ScenarioError). Solver and plant failures do not throw:
/// they end the run with a status (RunResult3d::end_status).
RunResult3d simulate_3d(const Scenario3d& scenario, const RunOptions& options = {});

}  // namespace stride::walking3d

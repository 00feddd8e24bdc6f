#include <stride/apps/run_command.hpp>

#include <algorithm>
#include <cstdlib>
#include <iterator>
#include <filesystem>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <vector>

#include <stride/apps/plot_script.hpp>
#include <stride/apps/progress.hpp>
#include <stride/platform/output_folder.hpp>
#include <stride/platform/process.hpp>
#include <stride/platform/resources.hpp>
#include <stride/walking/closed_loop.hpp>
#include <stride/walking/multibody_truth.hpp>
#include <stride/walking/push_envelope.hpp>
#include <stride/walking/scenario.hpp>
#include <stride/walking/truth_output.hpp>
#include <stride/walking/walk_output.hpp>
#include <stride/walking3d/closed_loop.hpp>
#include <stride/walking3d/output.hpp>
#include <stride/walking3d/scenario.hpp>

namespace stride::apps {

namespace {

namespace fs = std::filesystem;

// The output folder, created and checked before the run (not after it).
fs::path output_folder(const RunCommand& command, const std::string& scenario_name) {
  const fs::path dir = command.out.empty() ? fs::path("results") / scenario_name : fs::path(command.out);
  platform::prepare_output_folder(dir);
  return dir;
}

int run_3d(const RunCommand& command) {
  walking3d::Scenario3d scenario;
  try {
    if (command.push_envelope)
      throw walking3d::ScenarioError(command.scenario +
                                     ": --push-envelope is for the chapter-2 walking scenarios; a 3D scenario "
                                     "(a `model:` key) has no pushes");
    scenario = walking3d::load_scenario3d(command.scenario);
    if (!command.solver.empty()) {
      const auto solver = solvers::parse_mpc_solver(command.solver);
      if (!solver) throw walking3d::ScenarioError("--solver: expected ipopt, sqp or rti, got '" + command.solver + "'");
      scenario.solver.solver = *solver;
    }
    if (command.sqp_iterations >= 0) {
      if (scenario.solver.solver == solvers::MpcSolver::Ipopt)
        throw walking3d::ScenarioError("--sqp-iterations: needs --solver sqp or rti (ipopt iterates to convergence)");
      if (scenario.solver.solver == solvers::MpcSolver::Rti && command.sqp_iterations == 0)
        throw walking3d::ScenarioError("--sqp-iterations: rti needs at least 1 iteration per sample");
      scenario.solver.iterations = command.sqp_iterations;
    }
    if (!command.model.empty()) {
      constexpr walking3d::ContactModel models[] = {
          walking3d::ContactModel::VerticalForces, walking3d::ContactModel::ForceEdges,
          walking3d::ContactModel::Accelerations, walking3d::ContactModel::MultiParticle};
      const auto known = std::find_if(std::begin(models), std::end(models),
                                      [&](walking3d::ContactModel m) { return walking3d::model_name(m) == command.model; });
      if (known == std::end(models))
        throw walking3d::ScenarioError("--model: expected point_mass_3d, contact_force_edges, point_mass_acceleration_3d "
                                       "or multi_particle, got '" + command.model + "'");
      scenario.model = *known;
    }
    if (!command.integrator.empty()) {
      if (command.integrator != "erk" && command.integrator != "cvodes")
        throw walking3d::ScenarioError("--integrator: expected erk or cvodes, got '" + command.integrator + "'");
      scenario.solver.integrator = command.integrator;
    }
    walking3d::validate(scenario);
  } catch (const walking3d::ScenarioError& e) {
    std::cerr << "stride run: " << e.what() << '\n';
    return 2;
  }
  const fs::path dir = output_folder(command, scenario.name);
  walking::CsvFile trajectory = walking3d::open_trajectory(dir / "trajectory.csv");
  const double duration = scenario.total_samples() * scenario.sample_time;
  walking3d::RunResult3d result;
  {
    Progress progress("stride run: " + scenario.name + " t =", duration, " s");
    walking3d::RunOptions options;
    options.on_row = [&](const walking3d::TrajectoryRow& row) {
      walking3d::write_row(trajectory, row);
      progress.update(row.t);
    };
    result = walking3d::simulate_3d(scenario, options);
  }
  trajectory.close();
  std::optional<walking3d::Truth3d> truth;
  if (command.multibody && result.rows.size() >= 2) {
    truth = walking3d::multibody_truth_3d(scenario, result);
    walking::write_truth_csv(dir / "multibody.csv", truth->truth);
  }
  walking3d::write_summary(dir, scenario, result, truth ? &truth->summary : nullptr);
  const walking3d::RunStatistics st = walking3d::statistics(result);
  std::cout << "stride run: " << scenario.name << " (" << solvers::to_string(scenario.solver.solver) << ", "
            << scenario.solver.integrator << "): " << result.samples << " samples, " << result.end_status
            << ", CoM rise " << st.com_rise * 1e3 << " mm, max vertical GRF " << st.max_grf_z
            << " N, min contact force " << st.min_contact_force << " N, failed samples " << result.failed_samples
            << ", solve median " << st.solve_us_median << " us (p95 " << st.solve_us_p95 << ")\n";
  if (truth) {
    const walking3d::Truth3dSummary& t = truth->summary;
    std::cout << "  multibody: force error mean " << t.force_error_mean << " N (max " << t.force_error_max
              << "), model CoP error mean " << t.cop_error_mean * 1e3 << " mm (max " << t.cop_error_max * 1e3
              << "), legs out of reach in " << t.truth.unreachable_samples << " of " << t.truth.samples
              << " samples, unsupported " << t.truth.unsupported_samples << ", true CoP margin "
              << t.truth.min_margin * 1e3 << " mm\n";
  }
  std::cout << "  wrote " << (dir / "trajectory.csv").string() << ", " << (dir / "summary.json").string()
            << (truth ? ", " + (dir / "multibody.csv").string() : std::string()) << '\n';
  if (result.failed_samples > 0)
    std::cerr << "stride run: " << scenario.name << ": warning: " << result.failed_samples << " of " << result.samples
              << " samples failed (the previous plan, shifted, was applied); first at t = " << result.first_failure_time
              << " s: " << result.first_failure << '\n';
  int status = 0;
  if (result.end_status != "completed") {
    std::cerr << "stride run: " << scenario.name << ": " << result.end_status << " at t = " << result.end_time
              << " s: " << result.message << '\n';
    status = 1;
  }
  if (command.plots && !plot_with_script("stride run", "plot_stairs.py", dir, {"com_height.png", "grf.png"})) return 1;
  return status;
}

int run_2d(const RunCommand& command) {
  if (!command.solver.empty() || !command.integrator.empty() || !command.model.empty() || command.sqp_iterations >= 0) {
    std::cerr << "stride run: " << command.scenario
              << ": --solver, --sqp-iterations, --integrator and --model are for 3D scenarios (a `model:` key); this "
                 "linear walking MPC solves its QPs exactly\n";
    return 2;
  }
  walking::Scenario scenario;
  try {
    scenario = walking::load_scenario(command.scenario);
  } catch (const walking::ScenarioError& e) {
    std::cerr << "stride run: " << e.what() << '\n';
    return 2;
  }
  for (const std::string& w : scenario.warnings) std::cerr << "stride run: warning: " << w << '\n';
  const fs::path dir = output_folder(command, scenario.name);

  walking::PushEnvelope envelope;
  if (command.push_envelope) {
    try {
      envelope = walking::find_push_envelope(scenario);
    } catch (const walking::ScenarioError& e) {
      std::cerr << "stride run: " << command.scenario << ": " << e.what() << '\n';
      return 2;
    }
    std::cout << "stride run: " << scenario.name << ": push envelope " << envelope.survived
              << " m/s survived, " << envelope.failed << " m/s failed (" << envelope.runs
              << " runs); running " << envelope.survived << " m/s\n";
    scenario.pushes[0].dvx = envelope.survived * envelope.direction.x();
    scenario.pushes[0].dvy = envelope.survived * envelope.direction.y();
  }
  walking::CsvFile trajectory = walking::open_trajectory(dir / "trajectory.csv");
  walking::WalkResult result;
  try {
    Progress progress("stride run: " + scenario.name + " t =", scenario.duration, " s");
    const double sample_time = scenario.horizon.sample_time;
    result = walking::simulate_walk(scenario, [&](const walking::WalkSample& s) {
      walking::write_row(trajectory, s);
      progress.update(s.t + sample_time);
    });
  } catch (const walking::ScenarioError& e) {
    std::cerr << "stride run: " << command.scenario << ": " << e.what() << '\n';
    return 2;
  }
  trajectory.close();
  std::optional<walking::MultibodyTruth> truth;
  if (command.multibody && result.samples.size() >= 2) {
    truth = walking::multibody_truth(result, scenario);
    walking::write_truth_csv(dir / "multibody.csv", *truth);
  }
  walking::write_walk_summary(dir, scenario, result, command.push_envelope ? &envelope : nullptr,
                              truth ? &truth->summary : nullptr);
  const walking::WalkMetrics& m = result.metrics;
  std::cout << "stride run: " << scenario.name << ": " << result.samples.size() << " samples, "
            << m.steps << " steps, min CoP margin " << m.min_cop_margin * 1e3
            << " mm, infeasible samples " << m.infeasible_samples << ", solve median "
            << m.solve_us_median << " us (p95 " << m.solve_us_p95 << ")\n";
  for (const walking::SegmentMetrics& s : m.segments)
    if (s.samples > 0)
      std::cout << "  reference from " << s.start << " s (" << s.reference.x() << ", "
                << s.reference.y() << ") m/s: two-step mean velocity (" << s.mean_velocity.x()
                << ", " << s.mean_velocity.y() << "), error " << s.error << " m/s\n";
  if (truth) {
    const walking::TruthSummary& t = truth->summary;
    std::cout << "  multibody: (3.24) " << t.torque_squared << " N²m²s, (3.25) " << t.joint_work
              << " J, point-mass CoP error mean " << t.cop_error_mean * 1e3 << " mm (max " << t.cop_error_max * 1e3
              << "), true CoP margin " << t.min_margin * 1e3 << " mm, unsupported samples " << t.unsupported_samples
              << '\n';
  }
  std::cout << "  wrote " << (dir / "trajectory.csv").string() << ", " << (dir / "summary.json").string()
            << (truth ? ", " + (dir / "multibody.csv").string() : std::string()) << '\n';
  int status = 0;
  if (m.fell) {
    std::cerr << "stride run: " << scenario.name << ": the robot fell at t = " << m.fall_time
              << " s (the CoM left its support by more than its height; the run stopped there)\n";
    status = 1;
  } else if (m.falling_at_end) {
    std::cerr << "stride run: " << scenario.name << ": the run ended while the robot was falling: its capture point is "
              << -1000.0 * m.final_capture_margin << " mm outside the support\n";
    status = 1;
  }
  if (command.plots && !plot_with_script("stride run", "plot_walk.py", dir, {"top_view.png", "velocity.png"})) return 1;
  return status;
}

}  // namespace

int run_walk(const RunCommand& command) {
  try {
    if (walking3d::is_3d_scenario(command.scenario)) return run_3d(command);
  } catch (const walking::ScenarioError& e) {
    std::cerr << "stride run: " << e.what() << '\n';
    return 2;
  }
  return run_2d(command);
}

}  // namespace stride::apps

#include "apps/run_command.hpp"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iostream>

#include "walking/closed_loop.hpp"
#include "walking/push_envelope.hpp"
#include "walking/scenario.hpp"
#include "walking/walk_output.hpp"
#include "walking3d/closed_loop.hpp"
#include "walking3d/output.hpp"
#include "walking3d/scenario.hpp"

namespace stride::apps {

namespace {

// /usr/bin/python3 sees Debian's matplotlib (the python3 on PATH may not); STRIDE_PYTHON overrides.
// Returns false, with a message on stderr, if the script failed.
bool plot(const std::string& script, const std::string& dir) {
  const char* python = std::getenv("STRIDE_PYTHON");
  const std::string command = std::string(python ? python : "/usr/bin/python3") + " '" +
                              STRIDE_SOURCE_DIR "/tools/" + script + "' '" + dir + "'";
  if (std::system(command.c_str()) == 0) return true;
  std::cerr << "stride run: plotting failed (tools/" << script
            << "; needs python3-matplotlib at /usr/bin/python3 or STRIDE_PYTHON)\n";
  return false;
}

int run_3d(const RunCommand& command) {
  walking3d::Scenario3d scenario;
  try {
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
  const std::string dir = command.out.empty() ? "results/" + scenario.name : command.out;
  const auto start = std::chrono::steady_clock::now();
  bool progress_shown = false;
  walking3d::RunOptions options;
  const double duration = scenario.total_samples() * scenario.sample_time;
  auto last_shown = start;
  options.progress = [&](double t) {  // at most twice a second, once the run took a second
    const auto now = std::chrono::steady_clock::now();
    if (now - start < std::chrono::seconds(1) || now - last_shown < std::chrono::milliseconds(500)) return;
    last_shown = now;
    std::cerr << "\rstride run: " << scenario.name << " t = " << t << " / " << duration << " s" << std::flush;
    progress_shown = true;
  };
  const walking3d::RunResult3d result = walking3d::simulate_3d(scenario, options);
  if (progress_shown) std::cerr << '\n';
  walking3d::write_outputs(dir, scenario, result);
  const walking3d::RunStatistics st = walking3d::statistics(result);
  std::cout << "stride run: " << scenario.name << " (" << solvers::to_string(scenario.solver.solver) << ", "
            << scenario.solver.integrator << "): " << result.samples << " samples, " << result.end_status
            << ", CoM rise " << st.com_rise * 1e3 << " mm, max vertical GRF " << st.max_grf_z
            << " N, min contact force " << st.min_contact_force << " N, failed samples " << result.failed_samples
            << ", solve median " << st.solve_us_median << " us (p95 " << st.solve_us_p95 << ")\n";
  std::cout << "  wrote " << dir << "/trajectory.csv, " << dir << "/summary.json\n";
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
  if (command.plots) {
    if (!plot("plot_stairs.py", dir)) return 1;
    std::cout << "  wrote " << dir << "/com_height.png, " << dir << "/grf.png\n";
  }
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
  if (!command.solver.empty() || !command.integrator.empty() || command.sqp_iterations >= 0) {
    std::cerr << "stride run: " << command.scenario
              << ": --solver, --sqp-iterations and --integrator are for 3D scenarios (a `model:` key); this "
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
  const std::string dir = command.out.empty() ? "results/" + scenario.name : command.out;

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
  walking::WalkResult result;
  // A progress line once the run has taken more than a second.
  const auto start = std::chrono::steady_clock::now();
  bool progress_shown = false;
  try {
    result = walking::simulate_walk(scenario, [&](double t) {
      if (std::chrono::steady_clock::now() - start < std::chrono::seconds(1)) return;
      std::cerr << "\rstride run: " << scenario.name << " t = " << t << " / " << scenario.duration
                << " s" << std::flush;
      progress_shown = true;
    });
    if (progress_shown) std::cerr << '\n';
  } catch (const walking::ScenarioError& e) {
    std::cerr << "\nstride run: " << command.scenario << ": " << e.what() << '\n';
    return 2;
  }
  walking::write_walk_outputs(dir, scenario, result, command.push_envelope ? &envelope : nullptr);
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
  std::cout << "  wrote " << dir << "/trajectory.csv, " << dir << "/summary.json\n";
  int status = 0;
  if (m.fell) {
    std::cerr << "stride run: " << scenario.name << ": the robot fell at t = " << m.fall_time
              << " s (the CoM left its support by more than its height; the run stopped there)\n";
    status = 1;
  }
  if (command.plots) {
    if (!plot("plot_walk.py", dir)) return 1;
    std::cout << "  wrote " << dir << "/top_view.png, " << dir << "/velocity.png\n";
  }
  return status;
}

}  // namespace stride::apps

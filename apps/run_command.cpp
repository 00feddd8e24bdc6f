#include "apps/run_command.hpp"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iostream>

#include "walking/closed_loop.hpp"
#include "walking/push_envelope.hpp"
#include "walking/scenario.hpp"
#include "walking/walk_output.hpp"

namespace stride::apps {

namespace {

// /usr/bin/python3 sees Debian's matplotlib (the python3 on PATH may not); STRIDE_PYTHON overrides.
int plot(const std::string& dir) {
  const char* python = std::getenv("STRIDE_PYTHON");
  const std::string command = std::string(python ? python : "/usr/bin/python3") + " '" +
                              STRIDE_SOURCE_DIR "/tools/plot_walk.py' '" + dir + "'";
  return std::system(command.c_str());
}

}  // namespace

int run_walk(const RunCommand& command) {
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
    if (plot(dir) != 0) {
      std::cerr << "stride run: plotting failed (tools/plot_walk.py; needs python3-matplotlib at "
                   "/usr/bin/python3 or STRIDE_PYTHON)\n";
      return 1;
    }
    std::cout << "  wrote " << dir << "/top_view.png, " << dir << "/velocity.png\n";
  }
  return status;
}

}  // namespace stride::apps

// A walking scenario of the user's own (my_walk.yaml), run from C++ through stride's library
// (stride::walking) rather than `stride run`, and its results read back in code.
//   custom_scenario [SCENARIO.yaml] [OUT_DIR]
// Writes OUT_DIR/trajectory.csv and OUT_DIR/summary.json as `stride run` does, prints each
// reference segment's tracking, and exits 0 iff the robot walked the whole scenario with its
// CoP inside the soles and tracked every reference to 0.02 m/s (the two-step mean velocity (2.29)).
#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>

#include <stride/walking/closed_loop.hpp>
#include <stride/walking/scenario.hpp>
#include <stride/walking/walk_output.hpp>

int main(int argc, char** argv) {
  using namespace stride::walking;
  if (argc > 3) {
    std::fprintf(stderr, "usage: custom_scenario [SCENARIO.yaml] [OUT_DIR]\n");
    return 2;
  }
  const std::filesystem::path file = argc > 1 ? argv[1] : CUSTOM_SCENARIO_FILE;
  const std::filesystem::path out = argc > 2 ? argv[2] : "custom_scenario_results";
  Scenario scenario;
  try {
    scenario = load_scenario(file);  // throws ScenarioError naming the file, line and key
  } catch (const std::exception& e) {
    std::fprintf(stderr, "custom_scenario: %s\n", e.what());
    return 2;
  }
  for (const std::string& warning : scenario.warnings) std::fprintf(stderr, "warning: %s\n", warning.c_str());
  try {
    std::filesystem::create_directories(out);
    stride::walking::CsvFile trajectory = open_trajectory(out / "trajectory.csv");
    const WalkResult result = simulate_walk(scenario, [&](const WalkSample& sample) { write_row(trajectory, sample); });
    write_walk_summary(out, scenario, result);

    const WalkMetrics& m = result.metrics;
    std::printf("%s: %zu samples, %zu footsteps, smallest CoP margin %.4f m, solve median %.0f us\n",
                scenario.name.c_str(), result.samples.size(), result.footprints.size(), m.min_cop_margin,
                m.solve_us_median);
    bool tracked = true;
    for (const SegmentMetrics& s : m.segments) {
      std::printf("  %5.1f-%5.1f s  reference (%.2f, %.2f) m/s  mean velocity (%.3f, %.3f) m/s  error %.4f m/s\n", s.start,
                  s.end, s.reference.x(), s.reference.y(), s.mean_velocity.x(), s.mean_velocity.y(), s.error);
      if (s.samples > 0 && s.error > 0.02) tracked = false;
    }
    if (!m.survived()) {
      std::fprintf(stderr, "custom_scenario: the robot did not walk the whole scenario (fell: %s, infeasible samples: %d)\n",
                   m.fell ? "yes" : "no", m.infeasible_samples);
      return 1;
    }
    if (m.min_cop_margin < 0.0) {
      std::fprintf(stderr, "custom_scenario: the CoP left the sole (margin %.4f m)\n", m.min_cop_margin);
      return 1;
    }
    if (!tracked) {
      std::fprintf(stderr, "custom_scenario: a reference was tracked worse than 0.02 m/s\n");
      return 1;
    }
    std::printf("wrote %s and %s\n", (out / "trajectory.csv").c_str(), (out / "summary.json").c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "custom_scenario: %s\n", e.what());
    return 1;
  }
  return 0;
}

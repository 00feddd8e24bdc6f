// Scenario files (walking/scenario.hpp, scenarios/README.md): defaults, the shipped scenarios,
// the thesis' §2.3 values, every error path naming the file, line, column and key, warnings
// of references beyond the foot polygon, and reference_at at segment boundaries.
#include <gtest/gtest.h>

#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include <stride/walking/limits.hpp>
#include <stride/walking/scenario.hpp>
#include <stride/walking3d/scenario.hpp>

namespace stride::walking {
namespace {

namespace fs = std::filesystem;

/// This process's own folder for test files: ctest runs tests in parallel processes, which must
/// not write each other's files.
fs::path test_dir() {
  const fs::path dir =
      fs::path(testing::TempDir()) / ("stride_scenario_tests_" + std::to_string(getpid()));
  fs::create_directories(dir);
  return dir;
}

/// Writes `text` to a fresh file in the test's temporary directory and returns its path.
fs::path write_file(const std::string& name, const std::string& text) {
  const fs::path dir = test_dir();
  const fs::path file = dir / name;
  std::ofstream(file) << text;
  return file;
}

std::string error_of(const fs::path& file) {
  try {
    load_scenario(file);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  ADD_FAILURE() << file << " loaded without error";
  return "";
}

/// Loading `text` fails with a message "FILE:<position_and_key>" containing `what`.
void expect_error(const std::string& text, const std::string& position_and_key,
                  const std::string& what) {
  const fs::path file = write_file("bad.yaml", text);
  const std::string message = error_of(file);
  EXPECT_EQ(message.rfind(file.string() + ":" + position_and_key, 0), 0u)
      << "message: " << message << "\nexpected prefix: " << file.string() << ":"
      << position_and_key;
  EXPECT_NE(message.find(what), std::string::npos) << "message: " << message;
}

std::string validation_error(const Scenario& s) {
  try {
    validate(s);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  ADD_FAILURE() << "the scenario validated";
  return "";
}

const fs::path kScenarios = fs::path(STRIDE_SOURCE_DIR) / "scenarios";

TEST(ScenarioDefaults, AreTheThesisScenario) {
  const Scenario s;
  EXPECT_DOUBLE_EQ(s.robot.com_height, 0.814);
  EXPECT_DOUBLE_EQ(s.robot.cop_margin, 0.03);
  EXPECT_EQ(s.robot.foot_polygon.size(), 5u);
  EXPECT_DOUBLE_EQ(s.gait.single_support, 0.7);
  EXPECT_DOUBLE_EQ(s.gait.double_support, 0.1);
  EXPECT_TRUE(s.gait.first_step_right);
  EXPECT_DOUBLE_EQ(s.gait.start_delay, 0.8);
  EXPECT_DOUBLE_EQ(s.horizon.sample_time, 0.1);
  EXPECT_EQ(s.horizon.samples, 16);
  EXPECT_DOUBLE_EQ(s.weights.jerk, 1e-6);
  EXPECT_DOUBLE_EQ(s.weights.cop_centring, 1e-6);
  EXPECT_DOUBLE_EQ(s.weights.mean_velocity, 0.0);
  EXPECT_EQ(s.controller.cop_mode, CopMode::Free);
  ASSERT_EQ(s.references.size(), 1u);
  EXPECT_EQ(s.references[0].start, 0.0);
  EXPECT_NO_THROW(validate(s));
}

TEST(ScenarioDefaults, AnEmptyFileIsTheDefaultScenarioNamedAfterTheFile) {
  const fs::path file = write_file("just_defaults.yaml", "# nothing but a comment\n");
  const Scenario s = load_scenario(file);
  EXPECT_EQ(s.name, "just_defaults");
  EXPECT_EQ(s.source, file);
  EXPECT_DOUBLE_EQ(s.duration, 20.0);
  EXPECT_DOUBLE_EQ(s.robot.sole_length, 0.2172);
  const Robot default_robot;
  EXPECT_EQ(s.robot.foot_polygon, default_robot.foot_polygon);
  ASSERT_EQ(s.references.size(), 1u);
  EXPECT_EQ(s.references[0].vx, 0.0);
  EXPECT_TRUE(s.pushes.empty());
  // Said, not silent: the file is empty.
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_EQ(s.warnings[0], file.string() + ": the file is empty: running the default scenario");
}

TEST(ScenarioErrors, SizesBeyondTheLimitsAreRefusedNamingTheKey) {
  expect_error("duration: 1e9\n", "1:11: duration: ", "more than stride's limit of 1e+06 per run");
  expect_error("horizon: {sample_time: 1e-9}\nduration: 20\n", "2:11: duration: ", "2e+10 samples");
  expect_error("horizon: {samples: 100000}\n", "1:20: horizon.samples: ", "100000 is more than stride's limit of 500");
  expect_error("horizon: {samples: 2000}\n", "1:20: horizon.samples: ", "2000 is more than stride's limit of 500");
  // The limits themselves are allowed.
  const Scenario at_limit = load_scenario(write_file("limit.yaml", "duration: 100000\nhorizon: {samples: 500}\n"));
  EXPECT_EQ(at_limit.horizon.samples, kMaxHorizonSamples);
}

TEST(ScenarioDefaults, MissingKeysKeepTheirDefaults) {
  const Scenario s = load_scenario(write_file("partial.yaml",
                                              "robot: {com_height: 0.75}\n"
                                              "gait: {first_step: left}\n"
                                              "controller: {cop_mode: foot_centres}\n"
                                              "references:\n"
                                              "  - {start: 0, vy: 0.05}\n"
                                              "pushes:\n"));
  EXPECT_DOUBLE_EQ(s.robot.com_height, 0.75);
  EXPECT_DOUBLE_EQ(s.robot.gravity, 9.81);
  EXPECT_FALSE(s.gait.first_step_right);
  EXPECT_DOUBLE_EQ(s.gait.single_support, 0.7);
  EXPECT_EQ(s.controller.cop_mode, CopMode::FootCentres);
  EXPECT_TRUE(s.controller.warm_start);
  ASSERT_EQ(s.references.size(), 1u);
  EXPECT_EQ(s.references[0].vx, 0.0);
  EXPECT_EQ(s.references[0].vy, 0.05);
  EXPECT_EQ(s.references[0].wz, 0.0);
  EXPECT_TRUE(s.pushes.empty());
}

TEST(ScenarioFiles, EveryShippedScenarioLoads) {
  int count = 0;
  for (const auto& entry : fs::directory_iterator(kScenarios)) {
    if (entry.path().extension() != ".yaml") continue;
    if (walking3d::is_3d_scenario(entry.path())) continue;  // chapter 4: test_walking3d.cpp
    ++count;
    SCOPED_TRACE(entry.path().string());
    Scenario s;
    ASSERT_NO_THROW(s = load_scenario(entry.path()));
    EXPECT_EQ(s.name, entry.path().stem().string());
    EXPECT_NO_THROW(validate(s));
  }
  EXPECT_GE(count, 3);
}

TEST(ScenarioFiles, Herdt2010IsTheThesisScenario) {
  const Scenario s = load_scenario(kScenarios / "herdt2010.yaml");
  EXPECT_EQ(s.name, "herdt2010");
  EXPECT_DOUBLE_EQ(s.duration, 20.0);
  // HRP-2, §2.3.1: CoP 3 cm inside the sole, steps every 0.8 s, T = 0.1 s.
  const Robot hrp2;
  EXPECT_DOUBLE_EQ(s.robot.com_height, hrp2.com_height);
  EXPECT_DOUBLE_EQ(s.robot.sole_length, hrp2.sole_length);
  EXPECT_DOUBLE_EQ(s.robot.sole_width, hrp2.sole_width);
  EXPECT_DOUBLE_EQ(s.robot.cop_margin, 0.03);
  EXPECT_EQ(s.robot.foot_polygon, hrp2.foot_polygon);
  EXPECT_DOUBLE_EQ(s.gait.single_support + s.gait.double_support, 0.8);
  EXPECT_DOUBLE_EQ(s.horizon.sample_time, 0.1);
  EXPECT_EQ(s.horizon.samples, 16);
  // α = β = 1e-6 (2.27), (2.28); no mean-velocity term.
  EXPECT_DOUBLE_EQ(s.weights.velocity, 1.0);
  EXPECT_DOUBLE_EQ(s.weights.jerk, 1e-6);
  EXPECT_DOUBLE_EQ(s.weights.cop_centring, 1e-6);
  EXPECT_DOUBLE_EQ(s.weights.mean_velocity, 0.0);
  EXPECT_EQ(s.controller.cop_mode, CopMode::Free);

  // 0 at first, 0.3 m/s forward from the first step (0.8 s), 0.2 m/s to the right from 6 s,
  // 0.3 m/s forward from 12 s, 0 from 18 s.
  ASSERT_EQ(s.references.size(), 5u);
  const double starts[] = {0.0, 0.8, 6.0, 12.0, 18.0};
  const double vx[] = {0.0, 0.3, 0.0, 0.3, 0.0};
  const double vy[] = {0.0, 0.0, -0.2, 0.0, 0.0};
  for (int i = 0; i < 5; ++i) {
    EXPECT_DOUBLE_EQ(s.references[i].start, starts[i]) << i;
    EXPECT_DOUBLE_EQ(s.references[i].vx, vx[i]) << i;
    EXPECT_DOUBLE_EQ(s.references[i].vy, vy[i]) << i;
    EXPECT_DOUBLE_EQ(s.references[i].wz, 0.0) << i;
  }
  // The push to the left at the beginning of step 3.
  ASSERT_EQ(s.pushes.size(), 1u);
  EXPECT_DOUBLE_EQ(s.pushes[0].time, 2.4);
  EXPECT_DOUBLE_EQ(s.pushes[0].dvx, 0.0);
  EXPECT_DOUBLE_EQ(s.pushes[0].dvy, 0.2);
}

TEST(ScenarioFiles, Herdt2010WarnsThatTheLateralReferenceExceedsThePolygon) {
  const fs::path file = kScenarios / "herdt2010.yaml";
  const Scenario s = load_scenario(file);
  ASSERT_EQ(s.warnings.size(), 1u);
  const std::string& warning = s.warnings[0];
  EXPECT_EQ(warning.rfind(file.string() + ":", 0), 0u) << warning;
  EXPECT_NE(warning.find(": references[2].vy: 0.2 m/s exceeds the 0.125 m/s the foot polygon "
                         "allows; the robot will walk as fast as its feet allow"),
            std::string::npos)
      << warning;
}

TEST(ScenarioFiles, LateralMeanVelocityAndTurning) {
  const Scenario lateral = load_scenario(kScenarios / "lateral_mean_velocity.yaml");
  EXPECT_DOUBLE_EQ(lateral.duration, 14.0);
  EXPECT_EQ(lateral.horizon.samples, 32);
  EXPECT_DOUBLE_EQ(lateral.weights.mean_velocity, 1.0);
  EXPECT_DOUBLE_EQ(lateral.reference_at(5.0).vy, 0.1);
  EXPECT_DOUBLE_EQ(lateral.reference_at(13.0).vy, 0.0);
  EXPECT_TRUE(lateral.warnings.empty()) << lateral.warnings.front();  // 0.1 < 0.125 m/s

  const Scenario turning = load_scenario(kScenarios / "turning.yaml");
  EXPECT_DOUBLE_EQ(turning.duration, 14.0);
  EXPECT_DOUBLE_EQ(turning.reference_at(0.5).wz, 0.0);
  EXPECT_DOUBLE_EQ(turning.reference_at(0.8).vx, 0.2);
  EXPECT_DOUBLE_EQ(turning.reference_at(0.8).wz, 0.3);
  EXPECT_DOUBLE_EQ(turning.reference_at(12.0).wz, 0.0);
  EXPECT_TRUE(turning.warnings.empty()) << turning.warnings.front();
}

TEST(ScenarioWarnings, LateralCapForwardCapAndYawRate) {
  const fs::path file = write_file("fast.yaml",
                                   "references:\n"
                                   "  - {start: 0, vy: 0.1}\n"
                                   "  - {start: 1, vy: -0.125}\n"
                                   "  - {start: 2, vx: 0.4}\n"
                                   "  - {start: 3, vx: -0.3}\n"
                                   "  - {start: 4, wz: -0.5}\n");
  const Scenario s = load_scenario(file);
  ASSERT_EQ(s.warnings.size(), 2u);
  EXPECT_EQ(s.warnings[0], file.string() +
                               ":4:20: references[2].vx: 0.4 m/s exceeds the 0.35 m/s the foot "
                               "polygon allows; the robot will walk as fast as its feet allow");
  EXPECT_EQ(s.warnings[1].rfind(file.string() + ":6:20: references[4].wz: 0.5 rad/s exceeds", 0),
            0u)
      << s.warnings[1];
}

TEST(ScenarioWarnings, MeanVelocityNeedsFourStepsOfHorizon) {
  const Scenario s =
      load_scenario(write_file("short.yaml", "weights: {mean_velocity: 1}\nhorizon: {samples: 24}\n"));
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_NE(s.warnings[0].find("horizon.samples: the horizon (2.4 s) is shorter than the four "
                               "steps (3.2 s)"),
            std::string::npos)
      << s.warnings[0];
  // Two steps or fewer: an error where the file says so (before: found only by the MPC).
  expect_error("weights: {mean_velocity: 1}\n", "1:26: weights.mean_velocity: ",
               "needs a horizon longer than two steps (horizon.samples > 16");
}

TEST(ScenarioErrors, InputsThatWouldSilentlyChangeMeaning) {
  // Issue 14's reproducers: 010 read as 8, a second document ignored, a name escaping results/.
  expect_error("gait: {steps_before_stop: 010}\n", "1:27: gait.steps_before_stop: ", "010 has a leading zero");
  expect_error("horizon: {samples: 0x10}\n", "1:20: horizon.samples: ", "expected a whole number");
  expect_error("horizon: {samples: 1e3}\n", "1:20: horizon.samples: ", "expected a whole number");
  expect_error("horizon: {samples: 99999999999}\n", "1:20: horizon.samples: ", "out of the range");
  EXPECT_EQ(load_scenario(write_file("plus.yaml", "gait: {steps_before_stop: +3}\n")).gait.steps_before_stop, 3);
  expect_error("name: '../../escaped'\n", "1:7: name: ", "must be a plain name without '/'");
  expect_error("name: /an/absolute/name\n", "1:7: name: ", "must be a plain name without '/'");
  expect_error("name: ..\n", "1:7: name: ", "must be a plain name");
  expect_error("duration: 20.05\n", "1:11: duration: ", "is not a whole number of samples");
  expect_error("duration: 10\n---\nduration: -5\n", "3: ", "a second YAML document");
  expect_error("duration: 10\n---\n: : : [\n", "", "YAML syntax error");  // an invalid later one too
}

TEST(ScenarioReferences, AFirstSegmentAfterZeroGetsAnImplicitZeroSegment) {
  const fs::path file = write_file("late.yaml",
                                   "references:\n"
                                   "  - {start: 0.8, vx: 0.4}\n");
  const Scenario s = load_scenario(file);
  ASSERT_EQ(s.references.size(), 2u);
  EXPECT_EQ(s.references[0].start, 0.0);
  EXPECT_EQ(s.references[0].vx, 0.0);
  EXPECT_EQ(s.references[1].start, 0.8);
  // Messages still number the segments as the file does.
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_EQ(s.warnings[0].rfind(file.string() + ":2:22: references[0].vx: 0.4 m/s", 0), 0u)
      << s.warnings[0];
  expect_error("references:\n  - {start: 0.8}\n  - {start: 0.5}\n", "3:13: references[1].start: ",
               "does not come after the previous segment's start (0.8 s)");
}

TEST(ScenarioReferences, ReferenceAtPicksTheSegmentInForce) {
  Scenario s;
  s.references = {{0.0, 0.0, 0.0, 0.0}, {0.8, 0.3, 0.0, 0.0}, {6.0, 0.0, -0.2, 0.0}};
  EXPECT_EQ(s.reference_at(-1.0).start, 0.0);
  EXPECT_EQ(s.reference_at(0.0).start, 0.0);
  EXPECT_EQ(s.reference_at(0.79999).start, 0.0);
  EXPECT_EQ(s.reference_at(0.8).start, 0.8);  // a segment is in force from its start
  EXPECT_EQ(s.reference_at(5.99).vx, 0.3);
  EXPECT_EQ(s.reference_at(6.0).vy, -0.2);
  EXPECT_EQ(s.reference_at(100.0).vy, -0.2);  // the last one until the end
}

// ---- error paths: "FILE:LINE:COLUMN: KEY: what" ----

TEST(ScenarioErrors, UnknownKeysListTheExpectedOnes) {
  expect_error("duration: 10\nrobt: {com_height: 0.8}\n", "2:1: robt: ",
               "unknown key 'robt' (expected one of: name, duration, robot, gait, horizon, "
               "weights, controller, vertical, three_mass, reachability, references, pushes)");
  expect_error("robot:\n  com_height: 0.8\n  com_hieght: 0.8\n", "3:3: robot.com_hieght: ",
               "unknown key 'com_hieght' (expected one of: com_height, gravity,");
  expect_error("references:\n  - {start: 0, vz: 1}\n",
               "2:16: references[0].vz: ", "expected one of: start, vx, vy, wz");
  expect_error("pushes:\n  - {time: 1, dv: 1}\n",
               "2:15: pushes[0].dv: ", "expected one of: time, dvx, dvy");
}

TEST(ScenarioErrors, RepeatedKeys) {
  expect_error("duration: 10\nduration: 12\n", "2:1: duration: ", "given twice");
}

TEST(ScenarioErrors, WrongTypes) {
  expect_error("robot:\n  com_height: high\n",
               "2:15: robot.com_height: ", "expected a number, got 'high'");
  expect_error("weights: {jerk: \"1e-6\"}\n",
               "1:17: weights.jerk: ", "expected a number, got the string \"1e-6\"");
  expect_error("duration: [1, 2]\n", "1:11: duration: ", "expected a number, got a list");
  expect_error("duration:\n", "1:1: duration: ", "expected a number, got nothing");
  expect_error("references: {start: 0}\n", "1:13: references: ", "expected a list, got a map");
  expect_error("robot: [1, 2]\n", "1:8: robot: ", "expected a map, got a list");
  expect_error("references:\n  - 0.8\n", "2:5: references[0]: ", "expected a map, got '0.8'");
  expect_error("horizon: {samples: 1.5}\n",
               "1:20: horizon.samples: ", "expected a whole number, got '1.5'");
  expect_error("controller: {warm_start: sometimes}\n",
               "1:26: controller.warm_start: ", "expected true or false");
  expect_error("controller: {cop_mode: centred}\n",
               "1:24: controller.cop_mode: ", "expected free or foot_centres, got 'centred'");
  expect_error("gait: {first_step: middle}\n", "1:20: gait.first_step: ", "expected left or right");
  expect_error("robot:\n  foot_polygon: [[0, 0], [1, 0, 2], [0, 1]]\n",
               "2:26: robot.foot_polygon[1]: ", "expected a point [x, y], got 3 numbers");
  expect_error("robot:\n  foot_polygon: [[0, 0], [1, x], [0, 1]]\n",
               "2:30: robot.foot_polygon[1][1]: ", "expected a number, got 'x'");
  expect_error("- 1\n", "1:1: ", "expected a map of sections");
}

TEST(ScenarioErrors, NonFiniteNumbers) {
  expect_error("duration: .inf\n", "1:11: duration: ", "must be a finite number, not .inf");
  expect_error("references:\n  - {start: 0, vx: .nan}\n",
               "2:20: references[0].vx: ", "must be a finite number");
}

TEST(ScenarioErrors, DurationsAndHorizon) {
  expect_error("duration: 0\n", "1:11: duration: ", "must be positive, not 0");
  expect_error("gait:\n  double_support: -0.1\n",
               "2:19: gait.double_support: ", "must be positive, not -0.1");
  expect_error("horizon: {sample_time: 0}\n", "1:24: horizon.sample_time: ", "must be positive");
  expect_error("horizon: {samples: 0}\n", "1:20: horizon.samples: ", "must be at least 1, not 0");
  expect_error("gait: {steps_before_stop: -1}\n", "1:27: gait.steps_before_stop: ", "must be at least 0, not -1");
  expect_error("robot: {com_height: -0.8}\n", "1:21: robot.com_height: ", "must be positive");
}

TEST(ScenarioErrors, GaitPhasesAreWholeSamples) {
  expect_error("gait: {single_support: 0.75}\n", "1:24: gait.single_support: ",
               "0.75 s is not a whole number of samples of horizon.sample_time = 0.1 s");
  // The sample time is at fault here, but the phase is named; its section is located.
  expect_error("gait:\n  first_step: left\nhorizon: {sample_time: 0.3}\n",
               "2:3: gait.single_support: ", "not a whole number of samples");
  EXPECT_NO_THROW(load_scenario(write_file("fine_samples.yaml",
                                           "gait: {single_support: 0.75, double_support: 0.05}\n"
                                           "horizon: {sample_time: 0.05, samples: 32}\n")));
}

TEST(ScenarioErrors, CopMarginLeavesRoomInTheSole) {
  expect_error("robot:\n  sole_width: 0.138\n  cop_margin: 0.069\n",
               "3:15: robot.cop_margin: ", "must be less than half the sole (0.069 m) (2.57)");
  expect_error("robot: {cop_margin: -0.01}\n", "1:21: robot.cop_margin: ", "must not be negative");
}

TEST(ScenarioErrors, PendulumTimeConstantWithinTheSampling) {
  // √(h/g) within [T/100, 100 T]; the key named is the one farther from its default.
  expect_error("robot: {com_height: 1.0e12}\n", "1:21: robot.com_height: ",
               "sqrt(1e+12 / 9.81) = 319275 s must lie within [T/100, 100 T] for horizon.sample_time T = 0.1 s");
  expect_error("robot: {com_height: 0.8, gravity: 1.0e-6}\n", "1:35: robot.gravity: ", "must lie within");
  expect_error("robot: {com_height: 1.0e-6}\n", "1:21: robot.com_height: ", "= 0.000319275 s must lie within");
  EXPECT_NO_THROW(load_scenario(write_file("moon.yaml", "robot: {gravity: 1.62}\n")));
}

TEST(ScenarioErrors, CaptureMarginLeavesRoomInTheStandingRegion) {
  expect_error("controller: {capture_margin: 0.08}\n", "1:30: controller.capture_margin: ",
               "less than half the sole length minus robot.cop_margin (0.0786 m)");
  expect_error("controller: {capture_margin: -0.001}\n", "1:30: controller.capture_margin: ",
               "must not be negative");
  EXPECT_DOUBLE_EQ(load_scenario(write_file("capture.yaml", "controller: {capture_margin: 0}\n"))
                       .controller.capture_margin,
                   0.0);
}

TEST(ScenarioErrors, FootPolygonConvexCounterClockwise) {
  expect_error("robot:\n  foot_polygon: [[0, -0.2], [0.2, -0.3]]\n",
               "2:17: robot.foot_polygon: ", "needs at least 3 vertices, has 2");
  // The default polygon listed clockwise.
  expect_error(
      "robot:\n  foot_polygon: [[0.28, -0.2], [0.2, -0.3], [0.0, -0.4], [-0.2, -0.3], "
      "[-0.28, -0.2]]\n",
      "2:18: robot.foot_polygon[0]: ", "turns clockwise");
  // A notch: (0, -0.3) makes the polygon non-convex.
  expect_error(
      "robot:\n  foot_polygon:\n    - [-0.28, -0.2]\n    - [0, -0.4]\n    - [0.28, -0.2]\n"
      "    - [0, -0.3]\n",
      "6:7: robot.foot_polygon[3]: ", "turns clockwise");
  expect_error("robot:\n  foot_polygon: [[0, -0.2], [0, -0.3], [0, -0.4], [0.2, -0.3]]\n",
               "2:29: robot.foot_polygon[1]: ", "lies on the line through its neighbours");
  // A pentagram turns left at every vertex but winds twice.
  expect_error(
      "robot:\n  foot_polygon: [[1, 0], [-0.809, 0.588], [0.309, -0.951], [0.309, 0.951], "
      "[-0.809, -0.588]]\n",
      "2:17: robot.foot_polygon: ", "winds 2 times");
}

TEST(ScenarioErrors, ReferencesSortedAndComplete) {
  expect_error("references:\n  - {start: 0}\n  - {start: 6}\n  - {start: 2, vx: 0.1}\n",
               "4:13: references[2].start: ", "does not come after the previous segment's start");
  expect_error("references:\n  - {start: 0}\n  - {start: 6}\n  - {start: 6}\n",
               "4:13: references[2].start: ", "(6 s)");
  expect_error("references:\n  - {start: -1}\n",
               "2:13: references[0].start: ", "the first segment must start at 0 s, not -1");
  expect_error("references:\n  - {vx: 0.3}\n", "2:5: references[0]: ", "missing key 'start'");
  expect_error("references: []\n", "1:13: references: ", "needs at least one segment");
  expect_error("duration: 10\nreferences:\n  - {start: 0}\n  - {start: 11}\n",
               "4:13: references[1].start: ", "is after the end of the scenario (duration 10 s)");
}

TEST(ScenarioErrors, PushesInsideTheScenarioAndInOrder) {
  expect_error("duration: 10\npushes:\n  - {time: 10.5, dvy: 0.2}\n",
               "3:12: pushes[0].time: ", "10.5 s is outside the scenario [0, 10] s");
  expect_error("pushes:\n  - {time: -0.1}\n", "2:12: pushes[0].time: ", "outside the scenario");
  expect_error("pushes:\n  - {time: 3}\n  - {time: 2}\n",
               "3:12: pushes[1].time: ", "comes before the previous push (3 s)");
  expect_error("pushes:\n  - {dvy: 0.2}\n", "2:5: pushes[0]: ", "missing key 'time'");
  EXPECT_NO_THROW(load_scenario(write_file("push_at_end.yaml", "pushes: [{time: 20}]\n")));
}

TEST(ScenarioErrors, YamlSyntaxErrorsHaveAPosition) {
  expect_error("duration: 10\nreferences: [{start: 0}\n",
               "3:1: YAML syntax error: ", "end of sequence flow not found");
  expect_error("robot:\n  com_height: 0.8\n   gravity: 9.8\n",
               "3:11: YAML syntax error: ", "illegal map value");
}

TEST(ScenarioErrors, MissingOrUnreadableFile) {
  const fs::path missing = fs::path(testing::TempDir()) / "no_such_scenario.yaml";
  EXPECT_EQ(error_of(missing), missing.string() + ": cannot read the scenario file: no such file");
  EXPECT_NE(error_of(test_dir()).find("is a directory"), std::string::npos);
}

// ---- validate() on scenarios built in code: the key first ----

/// The validation error of a default scenario after `change`.
template <class Change>
std::string validation_error_after(Change change) {
  Scenario s;
  change(s);
  return validation_error(s);
}

TEST(ScenarioValidate, NamesTheKeyWithoutAPosition) {
  EXPECT_EQ(validation_error_after([](Scenario& s) { s.robot.com_height = 0; }),
            "robot.com_height: must be positive, not 0");
  EXPECT_EQ(validation_error_after([](Scenario& s) {
              s.horizon.sample_time = 0.15;
            }).rfind("gait.single_support: 0.7 s is not a whole number", 0),
            0u);
  // In code, the first segment must start at 0.
  EXPECT_EQ(validation_error_after([](Scenario& s) {
              s.references = {{0.5, 0.1, 0.0, 0.0}};
            }),
            "references[0].start: the first segment must start at 0 s, not 0.5");
  EXPECT_EQ(validation_error_after([](Scenario& s) {
              s.references = {{0.0, 0, 0, 0}, {2.0, 0, 0, 0}, {1.0, 0, 0, 0}};
            }).rfind("references[2].start: 1 s does not come after", 0),
            0u);
  EXPECT_EQ(validation_error_after([](Scenario& s) {
              s.pushes = {{25.0, 0.0, 0.1}};
            }),
            "pushes[0].time: 25 s is outside the scenario [0, 20] s");
  EXPECT_EQ(validation_error_after([](Scenario& s) {
              s.robot.foot_polygon = {{0, 0}, {1, 0}};
            }),
            "robot.foot_polygon: needs at least 3 vertices, has 2");
  EXPECT_EQ(validation_error_after(
                [](Scenario& s) { s.weights.jerk = std::numeric_limits<double>::quiet_NaN(); }),
            "weights.jerk: must be a finite number, not nan");
  EXPECT_EQ(validation_error_after([](Scenario& s) { s.controller.max_qp_iterations = 0; }),
            "controller.max_qp_iterations: must be at least 1, not 0");
  EXPECT_EQ(validation_error_after([](Scenario& s) {
              s.robot.cop_margin = 0.1;
            }).rfind("robot.cop_margin: 0.1 m leaves no room for the CoP", 0),
            0u);
}

}  // namespace
}  // namespace stride::walking

// Derivative-free tuning of a walking scenario (issue 18, walking/tuning.hpp): on herdt2010 with
// a horizon of four steps, a small budget of BOBYQA over the instantaneous and the two-step mean
// velocity weights lowers the lateral mean-velocity error below the scenario's own; the best
// values reproduce their score when walked again; values the loader refuses score kFailedScore
// with the loader's message; bad parameters and options are named.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <string>

#include <stride/walking/tuning.hpp>

namespace stride::walking {
namespace {

const std::filesystem::path kHerdt = std::filesystem::path(STRIDE_SOURCE_DIR) / "scenarios" / "herdt2010.yaml";
const std::vector<ScenarioOverride> kFourSteps = {{"horizon.samples", "32"}};

TEST(Tuning, ASmallBudgetLowersHerdt2010sLateralVelocityError) {
  const std::vector<TuningParameter> parameters = {{"weights.velocity", 0.01, 1.0, true},
                                                   {"weights.mean_velocity", 0.01, 10.0, true}};
  TuningOptions options;
  options.budget = 16;
  int seen = 0;
  const TuningResult r = tune(kHerdt, kFourSteps, parameters, TuningMetric::LateralVelocityError, options,
                              [&](int i, const TuningEvaluation&) { EXPECT_EQ(i, seen++); });
  ASSERT_EQ(static_cast<int>(r.evaluations.size()), seen);
  ASSERT_LE(seen, options.budget);
  const double baseline = r.evaluations[0].score, best = r.evaluations[static_cast<std::size_t>(r.best)].score;
  std::cout << "[ info     ] herdt2010, lateral mean-velocity error: " << baseline << " m/s as given (γ = 0), best "
            << best << " m/s at weights.velocity = " << r.evaluations[static_cast<std::size_t>(r.best)].values[0]
            << ", weights.mean_velocity = " << r.evaluations[static_cast<std::size_t>(r.best)].values[1] << " ("
            << r.evaluations.size() << " walks, " << r.stop << ")\n";
  ASSERT_LT(baseline, kFailedScore) << r.evaluations[0].failure;
  EXPECT_LT(best, 0.9 * baseline);
  const TuningEvaluation& e = r.evaluations[static_cast<std::size_t>(r.best)];
  for (std::size_t i = 0; i < parameters.size(); ++i) {
    EXPECT_GE(e.values[i], parameters[i].low * (1 - 1e-12));
    EXPECT_LE(e.values[i], parameters[i].high * (1 + 1e-12));
  }
  // Walking the best values again gives the same score: the evaluations are deterministic.
  const Scenario again = load_scenario(kHerdt, tuning_overrides(kFourSteps, parameters, e.values));
  EXPECT_EQ(walk_score(simulate_walk(again), TuningMetric::LateralVelocityError), best);
  // And the YAML written back reads as that scenario.
  const std::string yaml = scenario_yaml(kHerdt, tuning_overrides(kFourSteps, parameters, e.values));
  EXPECT_NE(yaml.find("mean_velocity"), std::string::npos);
}

TEST(Tuning, RefusedValuesScoreAsFailedWithTheLoadersMessage) {
  TuningOptions options;
  options.algorithm = "sbplx";
  options.budget = 6;
  const TuningResult r = tune(kHerdt, {}, {{"weights.velocity", -1.0, -0.5, false}}, TuningMetric::VelocityError, options);
  ASSERT_GE(r.evaluations.size(), 2u);
  EXPECT_EQ(r.best, 0);  // only the scenario as given walks
  for (std::size_t i = 1; i < r.evaluations.size(); ++i) {
    EXPECT_EQ(r.evaluations[i].score, kFailedScore);
    EXPECT_NE(r.evaluations[i].failure.find("weights.velocity"), std::string::npos) << r.evaluations[i].failure;
  }
}

TEST(Tuning, AFailedWalkIsNeverTheBestAndAnUnknownKeyIsAnError) {
  // solve_time is in µs: a failed walk's 1000 must not beat it. Half of the box is refused.
  TuningOptions options;
  options.algorithm = "sbplx";
  options.budget = 8;
  const TuningResult r = tune(kHerdt, {}, {{"weights.velocity", -1.0, 1.0, false}}, TuningMetric::SolveTime, options);
  EXPECT_TRUE(r.evaluations[static_cast<std::size_t>(r.best)].failure.empty());
  int failed = 0;
  for (const TuningEvaluation& e : r.evaluations) failed += !e.failure.empty();
  EXPECT_GT(failed, 0) << "the refused half must be visited for this test to mean anything";
  try {
    tune(kHerdt, {}, {{"weights.velocty", 0.1, 1.0, false}}, TuningMetric::VelocityError, options);
    ADD_FAILURE() << "a misspelled key must be an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--param weights.velocty"), std::string::npos) << e.what();
  }
  // An exception from the progress callback comes out of tune(), not through NLopt's C frames.
  EXPECT_THROW(tune(kHerdt, {}, {{"weights.velocity", 0.5, 1.0, false}}, TuningMetric::VelocityError, options,
                    [](int i, const TuningEvaluation&) {
                      if (i == 2) throw std::runtime_error("stop here");
                    }),
               std::runtime_error);
}

TEST(Tuning, BadParametersAndOptionsAreNamed) {
  const auto message = [](const std::vector<TuningParameter>& p, TuningOptions o) {
    try {
      tune(kHerdt, {}, p, TuningMetric::VelocityError, o);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const TuningParameter w{"weights.jerk", 1e-8, 1e-4, true};
  EXPECT_NE(message({}, {}).find("at least one --param"), std::string::npos);
  EXPECT_NE(message({{"weights.jerk", 1.0, 1.0, false}, w}, {}).find("needs finite LO < HI"), std::string::npos);
  EXPECT_NE(message({{"weights.jerk", 0.0, 1.0, true}, w}, {}).find("a log range needs LO > 0"), std::string::npos);
  EXPECT_NE(message({w}, {}).find("bobyqa needs at least two parameters"), std::string::npos);
  EXPECT_NE(message({w}, {"newton", 10}).find("--algorithm 'newton'"), std::string::npos);
  EXPECT_NE(message({w}, {"sbplx", 1}).find("--budget 1"), std::string::npos);
  EXPECT_THROW(parse_tuning_metric("speed"), std::invalid_argument);
  EXPECT_EQ(parse_tuning_metric("cop_margin"), TuningMetric::CopMargin);
}

}  // namespace
}  // namespace stride::walking

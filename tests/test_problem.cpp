// ocp::Problem: defaults from the model, dimension checks in the setters, value checks in
// validate(), and error messages that name the model, the field, the stage and the index.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include <stride/models/cart_pole.hpp>
#include <stride/models/hanging_chain.hpp>
#include <stride/models/jerk_point_mass.hpp>
#include <stride/models/point_mass_3d.hpp>
#include <stride/ocp/problem.hpp>

// Every member of the class template compiles for every shipped model.
template class stride::ocp::Problem<stride::models::JerkPointMass>;
template class stride::ocp::Problem<stride::models::PointMass3d>;
template class stride::ocp::Problem<stride::models::CartPole>;
template class stride::ocp::Problem<stride::models::HangingChain<3>>;

namespace stride::ocp {
namespace {

using models::CartPole;
using models::HangingChain;
using models::JerkPointMass;
using models::PointMass3d;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

::testing::AssertionResult Contains(const std::string& text, const std::string& part) {
  if (text.find(part) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "\"" << text << "\"\n  does not contain \"" << part << "\"";
}

// The message of the ProblemError that `f` throws; a failure if it throws nothing.
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const ProblemError& e) {
    const std::invalid_argument& base = e;  // ProblemError is an invalid_argument
    return base.what();
  }
  ADD_FAILURE() << "expected an ocp::ProblemError";
  return "";
}

Eigen::VectorXd vec(std::initializer_list<double> values) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(values.size()));
  Eigen::Index i = 0;
  for (double x : values) v(i++) = x;
  return v;
}

// `statement` throws a ProblemError whose message contains `part`.
#define EXPECT_PROBLEM_ERROR(statement, part) \
  EXPECT_TRUE(Contains(error_of([&] { statement; }), part))

// ---------------------------------------------------------------------------------------------
// Construction and defaults

TEST(Problem, DefaultsComeFromTheModel) {
  const Problem<CartPole> problem(CartPole{}, 20, 0.05);
  EXPECT_EQ(problem.horizon(), 20);
  EXPECT_EQ(problem.durations(), Eigen::VectorXd::Constant(20, 0.05));
  EXPECT_EQ(problem.parameters().rows(), 0);
  EXPECT_EQ(problem.parameters().cols(), 21);
  EXPECT_EQ(problem.initial_state(), Eigen::VectorXd::Zero(4));
  ASSERT_EQ(problem.stage_weights().rows(), 5);
  ASSERT_EQ(problem.stage_weights().cols(), 20);
  for (int k = 0; k < 20; ++k)
    EXPECT_EQ(problem.stage_weights(k), vec({2e3, 2e3, 2e-2, 2e-2, 2e-2}));
  EXPECT_EQ(problem.terminal_weights(), vec({2e3, 2e3, 2e-2, 2e-2}));
  EXPECT_EQ(problem.x_lower().cols(), 21);
  EXPECT_EQ(problem.u_lower().cols(), 20);
  EXPECT_EQ(problem.h_lower().rows(), 0);
  EXPECT_EQ(problem.h_lower().cols(), 20);
  EXPECT_TRUE((problem.u_lower().array() == -80.0).all());
  EXPECT_TRUE((problem.u_upper().array() == 80.0).all());
  EXPECT_TRUE((problem.x_lower().array() == -kInfinity).all());
  EXPECT_NO_THROW(problem.validate());
}

TEST(Problem, BoundsOfEveryStageComeFromTheModel) {
  const Problem<HangingChain<3>> chain(HangingChain<3>{}, 15, 0.25);
  ASSERT_EQ(chain.x_lower().rows(), 18);
  for (int k = 0; k <= 15; ++k)
    for (int i = 0; i < 18; ++i)
      EXPECT_EQ(chain.x_lower()(i, k), i % 6 == 1 ? -0.01 : -kInfinity) << k << ", " << i;
  EXPECT_TRUE((chain.u_upper().array() == 10.0).all());

  const Problem<JerkPointMass> walk(JerkPointMass{}, 16, 0.1);
  ASSERT_EQ(walk.h_upper().rows(), 2);
  for (int k = 0; k < 16; ++k) {
    EXPECT_DOUBLE_EQ(walk.h_upper()(0, k), 0.0786);
    EXPECT_DOUBLE_EQ(walk.h_lower()(1, k), -0.039);
  }
}

TEST(Problem, ModelIsACopyWithItsConstants) {
  PointMass3d model;
  model.mass = 60.0;
  const Problem<PointMass3d> problem(model, 10, 0.08);
  model.mass = 1.0;
  EXPECT_EQ(problem.model().mass, 60.0);
  EXPECT_DOUBLE_EQ(problem.u_upper()(0, 0), 2 * 60.0 * 9.81);
}

TEST(Problem, ValidProblemsOfEveryModelPass) {
  EXPECT_NO_THROW(Problem<JerkPointMass>(JerkPointMass{}, 16, 0.1).validate());
  EXPECT_NO_THROW(Problem<PointMass3d>(PointMass3d{}, 10, 0.08).validate());
  EXPECT_NO_THROW(Problem<CartPole>(CartPole{}, 1, 0.05).validate());
  EXPECT_NO_THROW(Problem<HangingChain<3>>(HangingChain<3>{}, 15, 0.25).validate());
}

TEST(Problem, HorizonMustBePositive) {
  const std::string message = error_of([] { Problem<CartPole>(CartPole{}, 0, 0.05); });
  EXPECT_TRUE(Contains(message, "ocp::Problem(cart_pole)"));
  EXPECT_TRUE(Contains(message, "horizon N = 0"));
}

// ---------------------------------------------------------------------------------------------
// Setters: values kept, dimensions checked

TEST(Problem, SettersKeepTheirValues) {
  Problem<JerkPointMass> problem(JerkPointMass{}, 4, 0.1);
  problem.set_durations(vec({0.1, 0.2, 0.3, 0.4}));
  EXPECT_EQ(problem.duration(2), 0.3);
  problem.set_uniform_durations(0.05);
  EXPECT_EQ(problem.durations(), Eigen::VectorXd::Constant(4, 0.05));

  problem.fill_parameters(vec({0.3, 0, 0, 0.1}));
  problem.set_parameters(2, vec({0.2, 0.1, 0.4, -0.1}));
  EXPECT_EQ(problem.parameters(1), vec({0.3, 0, 0, 0.1}));
  EXPECT_EQ(problem.parameters(2), vec({0.2, 0.1, 0.4, -0.1}));
  EXPECT_EQ(problem.parameters(4), vec({0.3, 0, 0, 0.1}));  // terminal column
  const Eigen::MatrixXd all = Eigen::MatrixXd::Random(4, 5);
  problem.set_parameters(all);
  EXPECT_EQ(problem.parameters(), all);

  problem.set_initial_state(vec({1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(problem.initial_state(), vec({1, 2, 3, 4, 5, 6}));
  problem.set_stage_weights(3, vec({1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(problem.stage_weights(3), vec({1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(problem.stage_weights(2)(2), 1e-6);
  problem.set_terminal_weights(vec({7, 8}));
  EXPECT_EQ(problem.terminal_weights(), vec({7, 8}));

  problem.set_state_bounds(4, Eigen::VectorXd::Constant(6, -1), Eigen::VectorXd::Constant(6, 1));
  EXPECT_EQ(problem.x_upper()(5, 4), 1.0);
  EXPECT_EQ(problem.x_upper()(5, 3), kInfinity);
  problem.set_control_bounds(0, vec({-2, -3}), vec({2, 3}));
  EXPECT_EQ(problem.u_lower()(1, 0), -3.0);
  problem.set_constraint_bounds(3, vec({-0.01, -0.02}), vec({0.01, 0.02}));
  EXPECT_EQ(problem.h_upper()(1, 3), 0.02);
  EXPECT_NO_THROW(problem.validate());
}

TEST(Problem, ParameterSizeErrorNamesModelFieldStageAndSizes) {
  Problem<CartPole> problem(CartPole{}, 5, 0.05);
  const std::string message = error_of([&] { problem.set_parameters(3, vec({1, 2})); });
  EXPECT_EQ(message,
            "ocp::Problem(cart_pole): parameters of stage 3 has 2 entries, the model needs np = 0");
}

TEST(Problem, SizeErrors) {
  Problem<JerkPointMass> problem(JerkPointMass{}, 5, 0.1);
  EXPECT_PROBLEM_ERROR(problem.set_initial_state(vec({1, 2, 3})),
                       "x0 has 3 entries, the model needs nx = 6");
  EXPECT_PROBLEM_ERROR(problem.set_durations(vec({0.1, 0.1})),
                       "durations has 2 entries, the horizon needs N = 5");
  EXPECT_PROBLEM_ERROR(problem.fill_parameters(vec({1})),
                       "parameters has 1 entries, the model needs np = 4");
  EXPECT_PROBLEM_ERROR(problem.set_parameters(Eigen::MatrixXd::Zero(3, 6)),
                       "parameters has 3 rows, the model needs np = 4");
  EXPECT_PROBLEM_ERROR(problem.set_parameters(Eigen::MatrixXd::Zero(4, 5)),
                       "parameters has 5 columns, the horizon needs N + 1 = 6");
  EXPECT_PROBLEM_ERROR(problem.set_stage_weights(1, vec({1, 1})),
                       "stage weights of stage 1 has 2 entries, the model needs nr = 6");
  EXPECT_PROBLEM_ERROR(problem.set_terminal_weights(vec({1, 1, 1})),
                       "terminal weights has 3 entries, the model needs nr_terminal = 2");
  EXPECT_PROBLEM_ERROR(
      problem.set_state_bounds(2, Eigen::VectorXd::Zero(6), Eigen::VectorXd::Zero(5)),
      "x bounds (upper) of stage 2 has 5 entries, the model needs nx = 6");
  EXPECT_PROBLEM_ERROR(problem.set_control_bounds(1, vec({0}), vec({0, 0})),
                       "u bounds (lower) of stage 1 has 1 entries, the model needs nu = 2");
  EXPECT_PROBLEM_ERROR(problem.set_constraint_bounds(0, vec({0}), vec({0})),
                       "h bounds (lower) of stage 0 has 1 entries, the model needs nh = 2");
  // A failed setter changes nothing.
  EXPECT_EQ(problem.x_lower()(0, 2), -kInfinity);
}

TEST(Problem, StageOutOfRange) {
  Problem<JerkPointMass> problem(JerkPointMass{}, 5, 0.1);
  const Eigen::VectorXd p = Eigen::VectorXd::Zero(4);
  EXPECT_NO_THROW(problem.set_parameters(5, p));  // stage N: the terminal parameters
  EXPECT_PROBLEM_ERROR(problem.set_parameters(6, p), "parameters: stage 6 is out of range 0..5");
  EXPECT_PROBLEM_ERROR(problem.set_parameters(-1, p), "parameters: stage -1 is out of range 0..5");
  EXPECT_PROBLEM_ERROR(problem.set_stage_weights(5, Eigen::VectorXd::Ones(6)),
                       "stage weights: stage 5 is out of range 0..4");
  EXPECT_PROBLEM_ERROR(problem.set_control_bounds(5, vec({0, 0}), vec({0, 0})),
                       "u bounds (lower): stage 5 is out of range 0..4");
  EXPECT_NO_THROW(problem.set_state_bounds(5, Eigen::VectorXd::Zero(6), Eigen::VectorXd::Zero(6)));
}

// ---------------------------------------------------------------------------------------------
// validate(): one test per kind of bad value

TEST(ProblemValidate, Durations) {
  Problem<CartPole> problem(CartPole{}, 4, 0.05);
  Eigen::VectorXd d = Eigen::VectorXd::Constant(4, 0.05);
  for (double bad : {0.0, -0.1, kNaN, kInfinity}) {
    d(2) = bad;
    problem.set_durations(d);
    const std::string message = error_of([&] { problem.validate(); });
    EXPECT_TRUE(Contains(message, "ocp::Problem(cart_pole): durations[2] is "));
    EXPECT_TRUE(Contains(message, "finite and > 0"));
  }
  problem.set_uniform_durations(-1.0);
  EXPECT_PROBLEM_ERROR(problem.validate(), "durations[0] is -1");
  d(2) = 0.2;  // non-uniform durations are fine
  problem.set_durations(d);
  EXPECT_NO_THROW(problem.validate());
}

TEST(ProblemValidate, InitialState) {
  Problem<CartPole> problem(CartPole{}, 4, 0.05);
  problem.set_initial_state(vec({0, 0, kNaN, 0}));
  EXPECT_PROBLEM_ERROR(problem.validate(), "x0[2] is NaN");
  problem.set_initial_state(vec({0, -kInfinity, 0, 0}));
  EXPECT_PROBLEM_ERROR(problem.validate(), "x0[1] is -inf");
}

TEST(ProblemValidate, Parameters) {
  Problem<PointMass3d> problem(PointMass3d{}, 6, 0.1);
  Eigen::VectorXd p = Eigen::VectorXd::Zero(PointMass3d::np);
  p(4) = kInfinity;
  problem.set_parameters(3, p);
  EXPECT_PROBLEM_ERROR(problem.validate(),
                       "ocp::Problem(point_mass_3d): parameters[4] of stage 3 is inf");
  p(4) = 0.0;
  problem.set_parameters(3, p);
  p(0) = kNaN;
  problem.set_parameters(6, p);  // the terminal column is checked too
  EXPECT_PROBLEM_ERROR(problem.validate(), "parameters[0] of stage 6 is NaN");
}

TEST(ProblemValidate, Weights) {
  Problem<PointMass3d> problem(PointMass3d{}, 6, 0.1);
  Eigen::VectorXd w = Eigen::VectorXd::Ones(PointMass3d::nr);
  w(1) = -1e-8;
  problem.set_stage_weights(2, w);
  std::string message = error_of([&] { problem.validate(); });
  EXPECT_TRUE(Contains(message, "stage weights[1] of stage 2 is -1e-08"));
  EXPECT_TRUE(Contains(message, ">= 0"));
  w(1) = kNaN;
  problem.set_stage_weights(2, w);
  EXPECT_PROBLEM_ERROR(problem.validate(), "stage weights[1] of stage 2 is NaN");
  w(1) = 0.0;  // a zero weight switches a residual off: fine
  problem.set_stage_weights(2, w);
  EXPECT_NO_THROW(problem.validate());
  problem.set_terminal_weights(vec({1, kInfinity, 1, 1, 1, 1}));
  EXPECT_PROBLEM_ERROR(problem.validate(), "terminal weights[1] is inf");
}

TEST(ProblemValidate, StateBounds) {
  Problem<HangingChain<3>> problem(HangingChain<3>{}, 15, 0.25);
  Eigen::VectorXd lower = Eigen::VectorXd::Constant(18, -kInfinity);
  Eigen::VectorXd upper = Eigen::VectorXd::Constant(18, kInfinity);
  problem.set_state_bounds(0, lower, upper);  // the wall relaxed at stage 0: ±inf is fine
  EXPECT_NO_THROW(problem.validate());
  lower(1) = 2.0;
  upper(1) = 1.0;
  problem.set_state_bounds(4, lower, upper);
  EXPECT_PROBLEM_ERROR(problem.validate(),
                       "ocp::Problem(hanging_chain_3): x bounds[1] of stage 4: lower bound 2 > "
                       "upper bound 1");
  lower(1) = kNaN;
  problem.set_state_bounds(4, lower, upper);
  EXPECT_PROBLEM_ERROR(problem.validate(), "x bounds[1] of stage 4: lower bound is NaN");
  lower(1) = kInfinity;
  upper(1) = kInfinity;
  problem.set_state_bounds(4, lower, upper);
  EXPECT_PROBLEM_ERROR(problem.validate(), "x bounds[1] of stage 4: lower bound is inf");
  lower(1) = 1.0;
  upper(1) = 1.0;  // equal bounds fix a variable: fine
  problem.set_state_bounds(4, lower, upper);
  EXPECT_NO_THROW(problem.validate());
}

TEST(ProblemValidate, ControlAndConstraintBounds) {
  Problem<JerkPointMass> problem(JerkPointMass{}, 8, 0.1);
  problem.set_control_bounds(7, vec({0, -1}), vec({kNaN, 1}));
  EXPECT_PROBLEM_ERROR(problem.validate(), "u bounds[0] of stage 7: upper bound is NaN");
  problem.set_control_bounds(7, vec({0, -1}), vec({0, -kInfinity}));
  EXPECT_PROBLEM_ERROR(problem.validate(), "u bounds[1] of stage 7: upper bound is -inf");
  problem.set_control_bounds(7, vec({-kInfinity, -1}), vec({kInfinity, 1}));
  EXPECT_NO_THROW(problem.validate());

  problem.set_constraint_bounds(5, vec({-0.05, 0.01}), vec({0.05, -0.01}));
  EXPECT_PROBLEM_ERROR(problem.validate(),
                       "ocp::Problem(jerk_point_mass): h bounds[1] of stage 5: lower bound 0.01 "
                       "> upper bound -0.01");
}

}  // namespace
}  // namespace stride::ocp

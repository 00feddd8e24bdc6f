// SQP (solvers/sqp/sqp_solver.hpp) and the real-time iteration (real_time_iteration.hpp) on the
// standard problems: convergence to a KKT point, Gauss-Newton and exact Hessian agreeing,
// constraints respected; RTI closed loop on the chain; bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <stride/integrators/erk.hpp>
#include <stride/integrators/exact_lti.hpp>
#include <stride/models/cart_pole.hpp>
#include <stride/models/jerk_point_mass.hpp>
#include <stride/catalogue/standard_problems.hpp>
#include <stride/solvers/sqp/real_time_iteration.hpp>
#include <stride/solvers/sqp/sqp_solver.hpp>
#include "test_support.hpp"

namespace stride::solvers {
namespace {

using Eigen::VectorXd;
using stride::testing::message_of;

catalogue::StandardProblem problem(std::string_view name) {
  catalogue::StandardProblemOptions o;
  o.backend = codegen::Backend::Interpreter;
  return catalogue::make_standard_problem(name, o);
}

VectorXd controls(const transcription::MultipleShooting& nlp, const VectorXd& w) {
  VectorXd u(nlp.horizon() * nlp.dims().nu);
  for (int k = 0; k < nlp.horizon(); ++k) u.segment(k * nlp.dims().nu, nlp.dims().nu) = w.segment(nlp.u_offset(k), nlp.dims().nu);
  return u;
}

TEST(Sqp, CartPoleConvergesWithinTheForceBounds) {
  catalogue::StandardProblem p = problem("cart_pole");
  SqpSolver gn(*p.nlp);
  const NlpResult a = gn.solve();
  ASSERT_EQ(a.status, SolveStatus::Solved) << a.message;
  EXPECT_LE(a.kkt_inf, 1e-8 * (1.0 + 2e4));  // the scaled tolerance; ‖∇f‖∞ ~ 1e4 here
  EXPECT_LE(controls(*p.nlp, a.w).cwiseAbs().maxCoeff(), 80.0 + 1e-9);
  EXPECT_GE(controls(*p.nlp, a.w).cwiseAbs().maxCoeff(), 80.0 - 1e-6);  // the swing-up saturates
  // The trajectory is a simulation of its controls (defects closed).
  VectorXd g(p.nlp->n_constraints());
  p.nlp->constraints(a.w.data(), g.data());
  EXPECT_LE(g.cwiseAbs().maxCoeff(), 1e-8);
}

// Exact-Hessian SQP converges quadratically where the condensed Hessian is positive definite
// at the solution (the chain), and reaches the Gauss-Newton optimum.
TEST(Sqp, ChainGaussNewtonAndExactHessianAgreeAndKeepTheWall) {
  catalogue::StandardProblem p = problem("hanging_chain_3");
  SqpSolver sqp(*p.nlp);
  const NlpResult r = sqp.solve();
  ASSERT_EQ(r.status, SolveStatus::Solved) << r.message;
  for (int k = 1; k < p.nlp->horizon(); ++k)
    for (int i = 0; i < 3; ++i) EXPECT_GE(r.w(p.nlp->x_offset(k) + 6 * i + 1), -0.01 - 1e-9) << "stage " << k << " point " << i;
  SqpOptions exact;
  exact.step.hessian = ocp::HessianKind::Exact;
  exact.verbose = std::getenv("STRIDE_TEST_VERBOSE") != nullptr;
  SqpSolver ex(*p.nlp, exact);
  const NlpResult b = ex.solve();
  ASSERT_EQ(b.status, SolveStatus::Solved) << b.message;
  EXPECT_LE(b.iterations, 6);
  EXPECT_NEAR(r.objective, b.objective, 1e-6 * std::abs(r.objective));
  EXPECT_LT((controls(*p.nlp, r.w) - controls(*p.nlp, b.w)).cwiseAbs().maxCoeff(), 1e-5);
}

// Closed loop: RTI on the chain from x_init, the plant integrating the same ODE more finely,
// approaches x_ref and never pushes a point through the wall.
TEST(RealTimeIteration, ChainClosedLoopApproachesTheReferenceBehindTheWall) {
  catalogue::StandardProblem p = problem("hanging_chain_3");
  RealTimeIteration rti(*p.nlp);
  VectorXd x = p.nlp->initial_state(), next(x.size());
  const VectorXd parameters = p.nlp->problem().parameters.col(0);
  const double initial_distance = (x - p.x_ref).norm();
  double min_wall = 1.0;
  double late_distance = 0.0;  // the largest distance over the last 40 samples (20..30 s)
  for (int sample = 0; sample < 120; ++sample) {
    rti.prepare();
    const VectorXd u = rti.feedback(x);
    ASSERT_EQ(rti.last_sample().status, SolveStatus::Solved) << "sample " << sample << ": " << rti.last_sample().message;
    ASSERT_LE(u.cwiseAbs().maxCoeff(), 10.0 + 1e-9);
    p.plant->integrate(sample, p.sample_time, x.data(), u.data(), parameters.data(), next.data());
    x = next;
    for (int i = 0; i < 3; ++i) min_wall = std::min(min_wall, x(6 * i + 1));
    if (sample >= 80) late_distance = std::max(late_distance, (x - p.x_ref).norm());
  }
  // Measured: 2.33 → at most 0.07 after 20 s (the undamped chain is only damped by the control).
  EXPECT_LT(late_distance, 0.05 * initial_distance) << "from " << initial_distance << " to " << late_distance;
  EXPECT_GE(min_wall, -0.01 - 1e-3);  // the OCP's wall, up to the plant-model mismatch
  EXPECT_LT(min_wall, -0.0099);       // and the wall was reached: the constraint was active
}

// plan() is the trajectory u_0 came from: its first control is the one feedback() returned
// (trajectory() lacks the last QP step until the next prepare()), and taking it early changes
// nothing of the following samples.
TEST(RealTimeIteration, PlanHoldsTheAppliedControl) {
  catalogue::StandardProblem p = problem("hanging_chain_1");
  catalogue::StandardProblem q = problem("hanging_chain_1");
  RealTimeIteration with_plan(*p.nlp), without(*q.nlp);
  VectorXd x = p.nlp->initial_state(), next(x.size());
  const VectorXd parameters = p.nlp->problem().parameters.col(0);
  const int nu = p.nlp->dims().nu, u0 = p.nlp->u_offset(0);
  double lag = 0.0;
  for (int sample = 0; sample < 10; ++sample) {
    with_plan.prepare();
    without.prepare();
    const VectorXd u = with_plan.feedback(x);
    const VectorXd v = without.feedback(x);
    lag = std::max(lag, (u - without.trajectory().segment(u0, nu)).cwiseAbs().maxCoeff());
    EXPECT_LT((with_plan.plan().segment(u0, nu) - u).cwiseAbs().maxCoeff(), 1e-12) << "sample " << sample;
    EXPECT_EQ(u, v) << "sample " << sample;
    p.plant->integrate(sample, p.sample_time, x.data(), u.data(), parameters.data(), next.data());
    x = next;
  }
  EXPECT_GT(lag, 1e-3);  // trajectory() does lag behind: the test would see a stale plan
}

TEST(RealTimeIteration, NanInitialStateIsRejectedBeforeAnySolve) {
  catalogue::StandardProblem p = problem("hanging_chain_1");
  RealTimeIteration rti(*p.nlp);
  rti.prepare();
  VectorXd x = p.nlp->initial_state();
  x(4) = std::nan("");
  const std::string message = message_of([&] { rti.feedback(x); });
  EXPECT_NE(message.find("x0[4] is NaN"), std::string::npos) << message;
}

// A state the wall cannot be kept from: one actuated point 0.3 m behind the wall, moving away
// at 2 m/s, |u| <= 10 m/s^2 — after 0.25 s it is still 0.49 m behind. Hard constraints: the
// sample's QP is infeasible and says so; soft constraints: a control anyway, pushing back as
// hard as allowed, with the violation reported.
TEST(RealTimeIteration, SoftConstraintsKeepAnInfeasibleSampleAlive) {
  catalogue::StandardProblem p = problem("hanging_chain_1");
  VectorXd x = p.nlp->initial_state();
  x(1) = -0.3;
  x(4) = -2.0;
  RealTimeIteration hard(*p.nlp);
  hard.prepare();
  hard.feedback(x);
  EXPECT_EQ(hard.last_sample().status, SolveStatus::Infeasible);
  EXPECT_NE(hard.last_sample().message.find("infeasible"), std::string::npos) << hard.last_sample().message;

  RtiOptions o;
  o.step.soft_constraint_penalty = 1e3;
  RealTimeIteration soft(*p.nlp, o);
  soft.prepare();
  const VectorXd u = soft.feedback(x);
  ASSERT_EQ(soft.last_sample().status, SolveStatus::Solved) << soft.last_sample().message;
  EXPECT_TRUE(soft.last_sample().softened);
  EXPECT_GT(soft.last_sample().max_violation, 0.4);
  EXPECT_NEAR(u(1), 10.0, 1e-9);  // full push towards the wall
}

TEST(Sqp, InfeasibleProblemGetsAClearStatus) {
  catalogue::StandardProblem p = problem("cart_pole");
  // The cart must stay within 1 cm but the pole must be upright at the end with |F| <= 1 N:
  // contradictory with x_N's angle fixed by bounds.
  ocp::ProblemData data = p.nlp->problem();
  data.u_lower.setConstant(-1.0);
  data.u_upper.setConstant(1.0);
  data.x_lower(1, data.horizon) = data.x_upper(1, data.horizon) = 0.0;
  transcription::MultipleShooting nlp(data, std::make_shared<ocp::OcpFunctions>(ocp::OcpFunctions::of(models::CartPole{}, codegen::Backend::Interpreter)),
                            std::shared_ptr<integrators::Integrator>(integrators::make_erk(models::CartPole{}, {integrators::ButcherTable::rk4(), 1, codegen::Backend::Interpreter})));
  SqpSolver sqp(nlp);
  const NlpResult r = sqp.solve();
  EXPECT_EQ(r.status, SolveStatus::Infeasible) << to_string(r.status) << ": " << r.message;
  EXPECT_NE(r.message.find("infeasible"), std::string::npos) << r.message;
}

// The linear special case: the jerk-controlled point mass of chapter 2 (LTI, exact
// discretisation, least-squares cost linear in x and u, CoP constraints linear): one SQP
// iteration is the exact solution, and from then on the condensed matrices are reused.
TEST(Sqp, LinearQuadraticProblemIsSolvedInOneIterationWithReusedMatrices) {
  const models::JerkPointMass model;
  ocp::Problem<models::JerkPointMass> problem(model, 16, 0.1);
  problem.fill_parameters((VectorXd(4) << 0.3, 0.0, 0.0, 0.0).finished());  // v_ref, foot at the origin
  problem.set_initial_state((VectorXd(6) << 0.0, 0.1, 0.0, 0.01, 0.0, 0.0).finished());
  auto nlp = transcription::make_multiple_shooting(problem, std::shared_ptr<integrators::Integrator>(integrators::make_exact_lti(model)),
                                         codegen::Backend::Interpreter);
  std::mt19937 rng(4);
  VectorXd guess(nlp->n_variables());
  for (int i = 0; i < guess.size(); ++i) guess(i) = std::uniform_real_distribution<double>(-0.1, 0.1)(rng);
  nlp->set_initial_guess(guess);
  SqpOptions o;
  o.tolerance = 1e-10;
  SqpSolver sqp(*nlp, o);
  const NlpResult r = sqp.solve();
  ASSERT_EQ(r.status, SolveStatus::Solved) << r.message;
  EXPECT_EQ(r.iterations, 1);  // the KKT conditions hold after the first step
  EXPECT_TRUE(sqp.step().condenser().reused_matrices());  // the second linearisation reused them
  int active = 0;  // the CoP box binds: the QP had active rows
  for (double y : r.lambda) active += y != 0.0;
  EXPECT_GT(active, 0);

  // RTI: one feedback from the same guess gives the same trajectory.
  RtiOptions no_shift;
  no_shift.shift = false;
  RealTimeIteration rti(*nlp, no_shift);
  rti.initialize(guess);
  rti.prepare();
  rti.feedback(nlp->initial_state());
  rti.prepare();  // applies the step (no shift: the same sample again)
  EXPECT_LT((rti.trajectory() - r.w).cwiseAbs().maxCoeff(), 1e-9);
}

}  // namespace
}  // namespace stride::solvers

// The two NLP solvers on the same OCPs: Ipopt (interior point, exact Hessian) and SQP to
// convergence (Gauss-Newton, condensed dense QPs) reach the same optimum — objective to 1e-6
// relative, controls to 1e-5 — on the cart-pole swing-up and the hanging chain.
#include <gtest/gtest.h>

#include <stride/catalogue/standard_problems.hpp>
#include <stride/solvers/ipopt/ipopt_solver.hpp>
#include <stride/solvers/sqp/sqp_solver.hpp>

namespace stride::solvers {
namespace {

using Eigen::VectorXd;

VectorXd controls(const transcription::MultipleShooting& nlp, const VectorXd& w) {
  VectorXd u(nlp.horizon() * nlp.dims().nu);
  for (int k = 0; k < nlp.horizon(); ++k) u.segment(k * nlp.dims().nu, nlp.dims().nu) = w.segment(nlp.u_offset(k), nlp.dims().nu);
  return u;
}

class SqpVsIpopt : public ::testing::TestWithParam<const char*> {};

TEST_P(SqpVsIpopt, SameOptimum) {
  catalogue::StandardProblemOptions o;
  o.backend = codegen::Backend::Interpreter;
  catalogue::StandardProblem p = catalogue::make_standard_problem(GetParam(), o);
  IpoptOptions io;
  io.set("tol", 1e-11);
  IpoptSolver ipopt(io);
  const NlpResult a = ipopt.solve(*p.nlp);
  ASSERT_EQ(a.status, SolveStatus::Solved) << a.message;
  SqpOptions so;
  so.tolerance = 1e-11;
  SqpSolver sqp(*p.nlp, so);
  const NlpResult b = sqp.solve();
  ASSERT_EQ(b.status, SolveStatus::Solved) << b.message;
  EXPECT_NEAR(a.objective, b.objective, 1e-6 * std::abs(a.objective));
  const VectorXd ua = controls(*p.nlp, a.w), ub = controls(*p.nlp, b.w);
  EXPECT_LT((ua - ub).cwiseAbs().maxCoeff(), 1e-5) << "Ipopt " << a.iterations << " iterations, SQP " << b.iterations;
  // Same active constraints: the multipliers of the defects agree as well (to the solvers' tolerances).
  EXPECT_LT((a.lambda - b.lambda).cwiseAbs().maxCoeff(), 1e-4 * (1.0 + a.lambda.cwiseAbs().maxCoeff()));
}

INSTANTIATE_TEST_SUITE_P(StandardProblems, SqpVsIpopt, ::testing::Values("cart_pole", "hanging_chain_2"),
                         [](const auto& info) { return std::string(info.param); });

}  // namespace
}  // namespace stride::solvers

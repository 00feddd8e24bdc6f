// The NLopt backend (issue 18): SLSQP on the same ocp::Nlp as Ipopt reaches Ipopt's optimum —
// objective to 1e-6 relative — on the cart-pole swing-up and the hanging chain NMF 3, with
// multipliers estimated at its solution that satisfy the KKT conditions; statuses, options and
// failing evaluations are reported like Ipopt's.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <stride/catalogue/standard_problems.hpp>
#include <stride/solvers/ipopt/ipopt_solver.hpp>
#include <stride/solvers/nlopt/nlopt_solver.hpp>

namespace stride::solvers {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// min (w0 − 1)² + (w1 − 2)²  s.t.  w0 + w1 = 2 (equality), w0 − w1 ≤ 0.5 (range [−∞, 0.5]),
// 0 ≤ w1 ≤ 1.2: the equality and the bound on w1 are active at (0.8, 1.2).
class SmallNlp : public ocp::Nlp {
 public:
  bool throw_at_negative = false;
  std::string name() const override { return "the small test NLP"; }
  int n_variables() const override { return 2; }
  int n_constraints() const override { return 2; }
  void variable_bounds(double* lower, double* upper) const override {
    lower[0] = -kInf, upper[0] = kInf, lower[1] = 0.0, upper[1] = 1.2;
  }
  void constraint_bounds(double* lower, double* upper) const override {
    lower[0] = upper[0] = 2.0;
    lower[1] = -kInf, upper[1] = 0.5;
  }
  void initial_guess(double* w) const override { w[0] = 3.0, w[1] = 0.5; }
  double objective(const double* w) override {
    if (throw_at_negative) throw std::runtime_error("the model cannot evaluate here");
    return (w[0] - 1) * (w[0] - 1) + (w[1] - 2) * (w[1] - 2);
  }
  void objective_gradient(const double* w, double* g) override { g[0] = 2 * (w[0] - 1), g[1] = 2 * (w[1] - 2); }
  void constraints(const double* w, double* g) override { g[0] = w[0] + w[1], g[1] = w[0] - w[1]; }
  const ocp::Triplets& jacobian_pattern() const override { return pattern_; }
  void jacobian_values(const double*, double* v) override { v[0] = 1, v[1] = 1, v[2] = 1, v[3] = -1; }
  bool has_hessian() const override { return false; }
  const ocp::Triplets& hessian_pattern() const override { return empty_; }
  void hessian_values(const double*, double, const double*, double*) override {}

 private:
  ocp::Triplets pattern_{{0, 0, 1, 1}, {0, 1, 0, 1}}, empty_;
};

TEST(Nlopt, SlsqpSolvesASmallNlpWithMultipliersThatMeetKkt) {
  SmallNlp nlp;
  const NlpResult r = NloptSolver().solve(nlp);
  ASSERT_EQ(r.status, SolveStatus::Solved) << r.message;
  EXPECT_NEAR(r.w(0), 0.8, 1e-8);
  EXPECT_NEAR(r.w(1), 1.2, 1e-8);
  EXPECT_NEAR(r.objective, 0.04 + 0.64, 1e-8);
  // ∇f + λ0 (1, 1) + z_upper e1 = 0: λ0 = 0.4, z_upper = 1.2; the range row is inactive.
  EXPECT_NEAR(r.lambda(0), 0.4, 1e-7);
  EXPECT_NEAR(r.lambda(1), 0.0, 1e-12);
  EXPECT_NEAR(r.z_upper(1), 1.2, 1e-7);
  EXPECT_LT(r.kkt_inf, 1e-7);
  EXPECT_EQ(r.solver_status.empty(), false);
  EXPECT_GT(r.iterations, 0);
  // Ipopt finds the same point and multipliers.
  const NlpResult i = IpoptSolver().solve(nlp);
  ASSERT_EQ(i.status, SolveStatus::Solved) << i.message;
  EXPECT_NEAR(i.lambda(0), r.lambda(0), 1e-6);
  EXPECT_NEAR(i.z_upper(1), r.z_upper(1), 1e-6);
}

TEST(Nlopt, StatusesOptionsAndFailuresAreReported) {
  SmallNlp nlp;
  NloptOptions limited;
  limited.max_evaluations = 1;
  EXPECT_EQ(NloptSolver(limited).solve(nlp).status, SolveStatus::IterationLimit);

  nlp.throw_at_negative = true;
  const NlpResult failed = NloptSolver().solve(nlp);
  EXPECT_EQ(failed.status, SolveStatus::EvaluationError);
  EXPECT_NE(failed.message.find("the model cannot evaluate here"), std::string::npos) << failed.message;
  EXPECT_NE(failed.message.find("the small test NLP"), std::string::npos) << failed.message;

  nlp.throw_at_negative = false;
  NloptOptions mma;
  mma.algorithm = "mma";
  const NlpResult no_equalities = NloptSolver(mma).solve(nlp);
  EXPECT_EQ(no_equalities.status, SolveStatus::InvalidInput);
  EXPECT_NE(no_equalities.message.find("mma takes inequalities only"), std::string::npos) << no_equalities.message;

  NloptOptions o;
  EXPECT_THROW(o.set("ftol", 1e-3), std::invalid_argument);
  try {
    o.set("ftol", "1e-3");
    ADD_FAILURE() << "an unknown option must throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("unknown NLopt option 'ftol'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(o.set("algorithm", "bfgs"), std::invalid_argument);
  EXPECT_THROW(o.set("xtol_rel", -1.0), std::invalid_argument);
  EXPECT_THROW(o.set("max_evaluations", "ten"), std::invalid_argument);
  o.set("algorithm", "ccsaq").set("max_evaluations", "50");
  EXPECT_EQ(o.algorithm, "ccsaq");
  EXPECT_EQ(o.max_evaluations, 50);
}

class NloptVsIpopt : public ::testing::TestWithParam<const char*> {};

TEST_P(NloptVsIpopt, SameObjective) {
  catalogue::StandardProblemOptions o;
  o.backend = codegen::Backend::Interpreter;
  catalogue::StandardProblem p = catalogue::make_standard_problem(GetParam(), o);
  IpoptOptions io;
  io.set("tol", 1e-11);
  const NlpResult a = IpoptSolver(io).solve(*p.nlp);
  ASSERT_EQ(a.status, SolveStatus::Solved) << a.message;
  const NlpResult b = NloptSolver().solve(*p.nlp);
  ASSERT_TRUE(succeeded(b.status)) << b.message;
  std::cout << "[ info     ] " << GetParam() << ": Ipopt " << a.objective << " in " << a.iterations
            << " iterations, NLopt SLSQP " << b.objective << " in " << b.iterations << " evaluations ("
            << b.solver_status << "), KKT " << b.kkt_inf << ", " << b.time_ms << " ms against " << a.time_ms << " ms\n";
  EXPECT_NEAR(b.objective, a.objective, 1e-6 * std::abs(a.objective));
  EXPECT_LT(b.primal_infeasibility, 1e-7);
}

INSTANTIATE_TEST_SUITE_P(StandardProblems, NloptVsIpopt, ::testing::Values("cart_pole", "hanging_chain_3"),
                         [](const auto& info) { return std::string(info.param); });

}  // namespace
}  // namespace stride::solvers

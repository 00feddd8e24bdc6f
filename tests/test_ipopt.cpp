// The full-Ipopt backend (solvers/ipopt/): HS071 with the exact Hessian and with limited memory,
// the KKT conditions of the returned multipliers, statuses (infeasible, iteration limit, invalid
// options and input, evaluations that throw), warm starts, and random dense QPs solved both by
// the dense QP solver and by Ipopt through QpNlp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <iostream>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "random_qp.hpp"
#include <stride/solvers/ipopt/ipopt_solver.hpp>
#include <stride/solvers/ipopt/qp_nlp.hpp>
#include <stride/solvers/qp/dense_qp.hpp>

namespace stride::solvers {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Hock & Schittkowski problem 71, the example of Ipopt's documentation:
//   min x1 x4 (x1 + x2 + x3) + x3  s.t.  x1 x2 x3 x4 ≥ 25,  Σ xi² = 40 (+ delta),  1 ≤ x ≤ 5,
// from (1, 5, 5, 1).
class Hs071 final : public ocp::Nlp {
 public:
  explicit Hs071(bool exact_hessian = true, double delta = 0.0)
      : exact_hessian_(exact_hessian), delta_(delta) {
    jacobian_.rows = {0, 0, 0, 0, 1, 1, 1, 1};
    jacobian_.cols = {0, 1, 2, 3, 0, 1, 2, 3};
    for (int j = 0; j < 4; ++j) {
      for (int i = j; i < 4; ++i) {
        hessian_.rows.push_back(i);
        hessian_.cols.push_back(j);
      }
    }
  }
  std::string name() const override { return "hs071"; }
  int n_variables() const override { return 4; }
  int n_constraints() const override { return 2; }
  void variable_bounds(double* lower, double* upper) const override {
    for (int i = 0; i < 4; ++i) lower[i] = 1.0, upper[i] = 5.0;
  }
  void constraint_bounds(double* lower, double* upper) const override {
    lower[0] = 25.0, upper[0] = kInf;
    lower[1] = upper[1] = 40.0 + delta_;
  }
  void initial_guess(double* w) const override {
    const double start[] = {1.0, 5.0, 5.0, 1.0};
    std::copy_n(start, 4, w);
  }
  double objective(const double* x) override { return x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2]; }
  void objective_gradient(const double* x, double* g) override {
    g[0] = x[3] * (2 * x[0] + x[1] + x[2]);
    g[1] = x[0] * x[3];
    g[2] = x[0] * x[3] + 1;
    g[3] = x[0] * (x[0] + x[1] + x[2]);
  }
  void constraints(const double* x, double* g) override {
    g[0] = x[0] * x[1] * x[2] * x[3];
    g[1] = x[0] * x[0] + x[1] * x[1] + x[2] * x[2] + x[3] * x[3];
  }
  const ocp::Triplets& jacobian_pattern() const override { return jacobian_; }
  void jacobian_values(const double* x, double* v) override {
    v[0] = x[1] * x[2] * x[3], v[1] = x[0] * x[2] * x[3], v[2] = x[0] * x[1] * x[3],
    v[3] = x[0] * x[1] * x[2];
    for (int i = 0; i < 4; ++i) v[4 + i] = 2 * x[i];
  }
  bool has_hessian() const override { return exact_hessian_; }
  const ocp::Triplets& hessian_pattern() const override { return hessian_; }
  void hessian_values(const double* x, double s, const double* l, double* v) override {
    ++hessian_evaluations;
    // Column by column over the lower triangle: (0,0) (1,0) (2,0) (3,0) (1,1) … (3,3).
    v[0] = s * 2 * x[3] + l[1] * 2;
    v[1] = s * x[3] + l[0] * x[2] * x[3];
    v[2] = s * x[3] + l[0] * x[1] * x[3];
    v[3] = s * (2 * x[0] + x[1] + x[2]) + l[0] * x[1] * x[2];
    v[4] = l[1] * 2;
    v[5] = l[0] * x[0] * x[3];
    v[6] = s * x[0] + l[0] * x[0] * x[2];
    v[7] = l[1] * 2;
    v[8] = s * x[0] + l[0] * x[0] * x[1];
    v[9] = l[1] * 2;
  }
  int hessian_evaluations = 0;

 private:
  bool exact_hessian_;
  double delta_;
  ocp::Triplets jacobian_, hessian_;
};

// A small Nlp from lambdas, for the status tests: n free variables, m constraints, an exact
// Hessian if `hessian` is set.
struct LambdaNlp final : ocp::Nlp {
  int n = 1, m = 0;
  std::vector<double> start = {0.0};
  std::vector<double> g_lower, g_upper;
  std::function<double(const double*)> f;
  std::function<void(const double*, double*)> gradient;
  std::function<void(const double*, double*)> g = [](const double*, double*) {};
  std::function<void(const double*, double*)> jacobian = [](const double*, double*) {};
  std::function<void(const double*, double, const double*, double*)> hessian;
  ocp::Triplets jacobian_triplets, hessian_triplets;

  std::string name() const override { return "lambda nlp"; }
  int n_variables() const override { return n; }
  int n_constraints() const override { return m; }
  void variable_bounds(double* lower, double* upper) const override {
    std::fill_n(lower, n, -kInf);
    std::fill_n(upper, n, kInf);
  }
  void constraint_bounds(double* lower, double* upper) const override {
    std::copy(g_lower.begin(), g_lower.end(), lower);
    std::copy(g_upper.begin(), g_upper.end(), upper);
  }
  void initial_guess(double* w) const override { std::copy(start.begin(), start.end(), w); }
  double objective(const double* w) override { return f(w); }
  void objective_gradient(const double* w, double* out) override { gradient(w, out); }
  void constraints(const double* w, double* out) override { g(w, out); }
  const ocp::Triplets& jacobian_pattern() const override { return jacobian_triplets; }
  void jacobian_values(const double* w, double* out) override { jacobian(w, out); }
  bool has_hessian() const override { return static_cast<bool>(hessian); }
  const ocp::Triplets& hessian_pattern() const override { return hessian_triplets; }
  void hessian_values(const double* w, double sigma, const double* lambda, double* out) override {
    hessian(w, sigma, lambda, out);
  }
};

// ‖∇f + ∂gᵀλ − z_lower + z_upper‖∞ at the result, from the Nlp's own derivatives.
double stationarity(ocp::Nlp& nlp, const NlpResult& r) {
  const int n = nlp.n_variables();
  Eigen::VectorXd residual(n);
  nlp.objective_gradient(r.w.data(), residual.data());
  const ocp::Triplets& pattern = nlp.jacobian_pattern();
  Eigen::VectorXd values(pattern.size());
  nlp.jacobian_values(r.w.data(), values.data());
  for (int e = 0; e < pattern.size(); ++e)
    residual(pattern.cols[e]) += values(e) * r.lambda(pattern.rows[e]);
  return (residual - r.z_lower + r.z_upper).lpNorm<Eigen::Infinity>();
}

void expect_hs071_solution(Hs071& nlp, const NlpResult& r) {
  ASSERT_EQ(r.status, SolveStatus::Solved) << r.message;
  EXPECT_EQ(r.solver_status, "Solve_Succeeded");
  EXPECT_TRUE(r.message.empty()) << r.message;
  EXPECT_NEAR(r.objective, 17.0140171404, 1e-8);
  const double x_star[] = {1.0, 4.742999644, 3.821149979, 1.379408293};
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(r.w(i), x_star[i], 1e-6) << "x" << i + 1;
  // KKT with the sign convention of nlp_result.hpp.
  EXPECT_LE(stationarity(nlp, r), 1e-7);
  EXPECT_TRUE((r.z_lower.array() >= 0).all() && (r.z_upper.array() >= 0).all());
  EXPECT_LT(r.lambda(0), 0.0);              // x1 x2 x3 x4 ≥ 25 active at its lower side
  EXPECT_GT(r.z_lower(0), 0.1);             // x1 = 1 active at its lower bound
  EXPECT_NEAR(r.z_upper(0), 0.0, 1e-7);     // and far from the upper one
  EXPECT_LE(r.primal_infeasibility, 1e-6);  // absolute, on Σ xi² = 40
  EXPECT_LE(r.dual_infeasibility, 1e-7);
  EXPECT_LE(r.kkt_inf, 1e-7);
  EXPECT_GT(r.iterations, 0);
  EXPECT_GT(r.time_ms, 0.0);
}

TEST(Ipopt, Hs071ExactHessian) {
  Hs071 nlp(true);
  IpoptSolver solver;
  const NlpResult r = solver.solve(nlp);
  expect_hs071_solution(nlp, r);
  EXPECT_GT(nlp.hessian_evaluations, 0);
}

TEST(Ipopt, Hs071LimitedMemory) {
  Hs071 nlp(false);  // has_hessian() false: limited-memory chosen automatically
  IpoptSolver solver;
  const NlpResult r = solver.solve(nlp);
  expect_hs071_solution(nlp, r);
  EXPECT_EQ(nlp.hessian_evaluations, 0);

  // A user's hessian_approximation wins over the exact Hessian of the Nlp.
  Hs071 exact(true);
  IpoptSolver limited(IpoptOptions().set("hessian_approximation", "limited-memory"));
  expect_hs071_solution(exact, limited.solve(exact));
  EXPECT_EQ(exact.hessian_evaluations, 0);
}

TEST(Ipopt, ExactHessianRequestedFromAnNlpWithout) {
  Hs071 nlp(false);
  IpoptSolver solver(IpoptOptions().set("hessian_approximation", "exact"));
  const NlpResult r = solver.solve(nlp);
  EXPECT_EQ(r.status, SolveStatus::InvalidInput);
  EXPECT_NE(r.message.find("hessian_approximation"), std::string::npos) << r.message;
}

TEST(Ipopt, SolverReusedAcrossSolvesDoesNotKeepOptions) {
  Hs071 nlp(true);
  IpoptSolver solver(IpoptOptions().set("max_iter", 2));
  EXPECT_EQ(solver.solve(nlp).status, SolveStatus::IterationLimit);
  solver.set_options(IpoptOptions());
  expect_hs071_solution(nlp, solver.solve(nlp));
  Hs071 limited(false);  // the automatic limited-memory setting does not stick either
  expect_hs071_solution(limited, solver.solve(limited));
  const int before = nlp.hessian_evaluations;
  expect_hs071_solution(nlp, solver.solve(nlp));
  EXPECT_GT(nlp.hessian_evaluations, before);
}

TEST(Ipopt, IterationLimit) {
  Hs071 nlp;
  IpoptSolver solver(IpoptOptions().set("max_iter", 2));
  const NlpResult r = solver.solve(nlp);
  EXPECT_EQ(r.status, SolveStatus::IterationLimit);
  EXPECT_EQ(r.solver_status, "Maximum_Iterations_Exceeded");
  EXPECT_EQ(r.iterations, 2);
  EXPECT_NE(r.message.find("max_iter"), std::string::npos) << r.message;
  EXPECT_EQ(r.w.size(), 4);  // the last iterate
  EXPECT_TRUE(std::isfinite(r.kkt_inf));
}

// Every Ipopt return status maps to its SolveStatus and name (IpReturnCodes_inc.h's values).
TEST(Ipopt, ReturnStatusMapping) {
  struct Case {
    int code;
    SolveStatus status;
    const char* name;
  };
  const Case cases[] = {{0, SolveStatus::Solved, "Solve_Succeeded"},
                        {1, SolveStatus::SolvedAcceptable, "Solved_To_Acceptable_Level"},
                        {2, SolveStatus::Infeasible, "Infeasible_Problem_Detected"},
                        {3, SolveStatus::NumericalFailure, "Search_Direction_Becomes_Too_Small"},
                        {4, SolveStatus::NumericalFailure, "Diverging_Iterates"},
                        {5, SolveStatus::UserStop, "User_Requested_Stop"},
                        {6, SolveStatus::Solved, "Feasible_Point_Found"},
                        {-1, SolveStatus::IterationLimit, "Maximum_Iterations_Exceeded"},
                        {-2, SolveStatus::NumericalFailure, "Restoration_Failed"},
                        {-3, SolveStatus::NumericalFailure, "Error_In_Step_Computation"},
                        {-4, SolveStatus::TimeLimit, "Maximum_CpuTime_Exceeded"},
                        {-10, SolveStatus::InvalidInput, "Not_Enough_Degrees_Of_Freedom"},
                        {-11, SolveStatus::InvalidInput, "Invalid_Problem_Definition"},
                        {-12, SolveStatus::InvalidInput, "Invalid_Option"},
                        {-13, SolveStatus::EvaluationError, "Invalid_Number_Detected"},
                        {-100, SolveStatus::NumericalFailure, "Unrecoverable_Exception"},
                        {-101, SolveStatus::EvaluationError, "NonIpopt_Exception_Thrown"},
                        {-102, SolveStatus::NumericalFailure, "Insufficient_Memory"},
                        {-199, SolveStatus::NumericalFailure, "Internal_Error"},
                        {42, SolveStatus::NumericalFailure, "unknown"}};
  for (const Case& c : cases) {
    std::string name;
    EXPECT_EQ(ipopt_status(c.code, &name), c.status) << c.code;
    EXPECT_EQ(name, c.name) << c.code;
  }
}

// The time limit's status is checked through the mapping (ReturnStatusMapping), not by a solve
// racing a clock.
TEST(Ipopt, AcceptableLevel) {
  Hs071 nlp;
  // An unreachable tol, but acceptable_tol met once is enough.
  const NlpResult acceptable =
      IpoptSolver(
          IpoptOptions().set("tol", 1e-20).set("acceptable_tol", 1e-2).set("acceptable_iter", 1))
          .solve(nlp);
  EXPECT_EQ(acceptable.status, SolveStatus::SolvedAcceptable) << acceptable.solver_status;
  EXPECT_EQ(acceptable.solver_status, "Solved_To_Acceptable_Level");
  EXPECT_TRUE(succeeded(acceptable.status));
  EXPECT_FALSE(acceptable.message.empty());
  EXPECT_NEAR(acceptable.objective, 17.0140171404, 1e-1);
}

TEST(Ipopt, FixedVariableGetsMultipliersFromStationarity) {
  // min (x0 − 3)² + x1²  s.t.  x0 + x1 ≤ 5,  x0 fixed at 0: z_upper(x0) = 6, the pull of the
  // objective. Ipopt 3.11 removes fixed variables and reports zero multipliers for them.
  qp::QpProblem p;
  p.H = 2 * Eigen::MatrixXd::Identity(2, 2);
  p.g = Eigen::Vector2d(-6, 0);
  p.lb = Eigen::Vector2d(0, -kInf);
  p.ub = Eigen::Vector2d(0, kInf);
  p.A = Eigen::RowVector2d(1, 1);
  p.lbA = Eigen::VectorXd::Constant(1, -kInf);
  p.ubA = Eigen::VectorXd::Constant(1, 5.0);
  QpNlp nlp(p);
  for (const char* treatment : {"make_parameter", "relax_bounds"}) {
    const NlpResult r =
        IpoptSolver(IpoptOptions().set("fixed_variable_treatment", treatment)).solve(nlp);
    ASSERT_EQ(r.status, SolveStatus::Solved) << r.message;
    EXPECT_NEAR(r.w(0), 0.0, 1e-12) << treatment;
    EXPECT_NEAR(r.z_upper(0), 6.0, 1e-6) << treatment;
    EXPECT_EQ(r.z_lower(0), 0.0) << treatment;
    EXPECT_LE(stationarity(nlp, r), 1e-7) << treatment;
  }
}

TEST(Ipopt, InvalidOptions) {
  Hs071 nlp;
  const auto solve_with = [&](const IpoptOptions& options) {
    return IpoptSolver(options).solve(nlp);
  };
  const auto expect_invalid = [&](const IpoptOptions& options, const std::string& name) {
    const NlpResult r = solve_with(options);
    EXPECT_EQ(r.status, SolveStatus::InvalidInput) << name;
    EXPECT_NE(r.message.find(name), std::string::npos) << r.message;
    EXPECT_EQ(r.w.size(), 4);
    EXPECT_EQ(r.lambda.size(), 2);
  };
  expect_invalid(IpoptOptions().set("no_such_option", 1), "no_such_option");
  expect_invalid(IpoptOptions().set("max_iter", 2.5), "max_iter");      // real for an integer
  expect_invalid(IpoptOptions().set("tol", "small"), "tol");            // string for a real
  expect_invalid(IpoptOptions().set("mu_strategy", 3), "mu_strategy");  // number for a string
  // Not a valid setting, out of range:
  expect_invalid(IpoptOptions().set("mu_strategy", "sometimes"), "mu_strategy");
  expect_invalid(IpoptOptions().set("tol", -1.0), "tol");
  expect_invalid(IpoptOptions().set("max_iter", -3), "max_iter");
  expect_invalid(IpoptOptions().set("warm_start_init_point", "yes"), "warm_start_init_point");
  // An int for a real option is converted.
  EXPECT_EQ(solve_with(IpoptOptions().set("acceptable_tol", 1)).status, SolveStatus::Solved);
  // HSL is not installed: Ipopt fails when it loads the linear solver; its reason is kept.
  const NlpResult ma27 = solve_with(IpoptOptions().set("linear_solver", "ma27"));
  EXPECT_EQ(ma27.status, SolveStatus::InvalidInput);
  EXPECT_EQ(ma27.solver_status, "Invalid_Option");
  EXPECT_NE(ma27.message.find("MA27"), std::string::npos) << ma27.message;
}

TEST(Ipopt, OptionsSetAgainReplaceInPlace) {
  IpoptOptions options;
  options.set("tol", 1e-6).set("max_iter", 5).set("tol", 1e-9);
  ASSERT_NE(options.find("tol"), nullptr);
  EXPECT_EQ(std::get<double>(*options.find("tol")), 1e-9);
  EXPECT_EQ(options.entries.size(), 4u);  // print_level, sb, tol, max_iter
  EXPECT_TRUE(options.erase("max_iter"));
  EXPECT_FALSE(options.erase("max_iter"));
  EXPECT_EQ(options.find("max_iter"), nullptr);
}

TEST(Ipopt, NonFiniteInitialGuessAndBadData) {
  Hs071 hs;
  LambdaNlp nlp;
  nlp.n = 3;
  nlp.start = {0.0, kNaN, 1.0};
  nlp.f = [](const double* w) { return w[0] * w[0] + w[1] * w[1] + w[2] * w[2]; };
  nlp.gradient = [](const double* w, double* g) {
    for (int i = 0; i < 3; ++i) g[i] = 2 * w[i];
  };
  IpoptSolver solver;
  NlpResult r = solver.solve(nlp);
  EXPECT_EQ(r.status, SolveStatus::InvalidInput);
  EXPECT_EQ(r.solver_status, "");  // Ipopt was not called
  EXPECT_NE(r.message.find("initial guess w[1]"), std::string::npos) << r.message;

  nlp.start = {0.0, 1.0, 2.0};
  nlp.jacobian_triplets.rows = {0};  // m = 0: no row 0
  nlp.jacobian_triplets.cols = {0};
  r = solver.solve(nlp);
  EXPECT_EQ(r.status, SolveStatus::InvalidInput);
  EXPECT_NE(r.message.find("jacobian_pattern"), std::string::npos) << r.message;

  // A warm start of the wrong size, or with NaN.
  NlpWarmStart warm{Eigen::VectorXd::Ones(4), Eigen::VectorXd::Zero(3), Eigen::VectorXd::Zero(4),
                    Eigen::VectorXd::Zero(4)};
  r = solver.solve(hs, &warm);
  EXPECT_EQ(r.status, SolveStatus::InvalidInput);
  EXPECT_NE(r.message.find("lambda"), std::string::npos) << r.message;
  warm.lambda = Eigen::VectorXd::Zero(2);
  warm.z_upper(2) = kNaN;
  r = solver.solve(hs, &warm);
  EXPECT_EQ(r.status, SolveStatus::InvalidInput);
  EXPECT_NE(r.message.find("z_upper[2]"), std::string::npos) << r.message;
}

TEST(Ipopt, InfeasibleNlp) {
  // x² + y² ≤ 1 and x + y ≥ 3 have no common point.
  LambdaNlp nlp;
  nlp.n = 2, nlp.m = 2;
  nlp.start = {0.5, 0.5};
  nlp.g_lower = {-kInf, 3.0};
  nlp.g_upper = {1.0, kInf};
  nlp.f = [](const double* w) { return (w[0] - 1) * (w[0] - 1) + w[1] * w[1]; };
  nlp.gradient = [](const double* w, double* g) { g[0] = 2 * (w[0] - 1), g[1] = 2 * w[1]; };
  nlp.g = [](const double* w, double* g) { g[0] = w[0] * w[0] + w[1] * w[1], g[1] = w[0] + w[1]; };
  nlp.jacobian_triplets.rows = {0, 0, 1, 1};
  nlp.jacobian_triplets.cols = {0, 1, 0, 1};
  nlp.jacobian = [](const double* w, double* v) {
    v[0] = 2 * w[0], v[1] = 2 * w[1], v[2] = 1, v[3] = 1;
  };
  // With the exact Hessian the restoration phase ends in ~20 iterations, not ~60.
  nlp.hessian_triplets.rows = {0, 1};
  nlp.hessian_triplets.cols = {0, 1};
  nlp.hessian = [](const double*, double s, const double* l, double* v) {
    v[0] = v[1] = 2 * s + 2 * l[0];
  };
  const NlpResult r = IpoptSolver().solve(nlp);
  EXPECT_EQ(r.status, SolveStatus::Infeasible) << r.message;
  EXPECT_EQ(r.solver_status, "Infeasible_Problem_Detected");
  EXPECT_GT(r.primal_infeasibility, 0.1);
  EXPECT_FALSE(r.message.empty());
}

// min log cosh(w − 1): Newton from w = −1 overshoots to w ≈ 12.6, where every evaluation
// throws; Ipopt cuts the step back and converges to w = 1.
LambdaNlp throwing_nlp(int& throws, double limit) {
  LambdaNlp nlp;
  nlp.start = {-1.0};
  const auto check = [&throws, limit](const double* w) {
    if (w[0] > limit) {
      ++throws;
      throw std::runtime_error("model blew up at w0 = " + std::to_string(w[0]));
    }
  };
  nlp.f = [check](const double* w) {
    check(w);
    return std::log(std::cosh(w[0] - 1));
  };
  nlp.gradient = [check](const double* w, double* g) {
    check(w);
    g[0] = std::tanh(w[0] - 1);
  };
  return nlp;
}

TEST(Ipopt, EvaluationThrowingAtSomePointsIsRecovered) {
  int throws = 0;
  LambdaNlp nlp = throwing_nlp(throws, 2.0);
  const NlpResult r = IpoptSolver().solve(nlp);
  EXPECT_EQ(r.status, SolveStatus::Solved) << r.message;
  EXPECT_NEAR(r.w(0), 1.0, 1e-6);
  EXPECT_GT(throws, 0);  // the trial points beyond 2 were tried
}

TEST(Ipopt, EvaluationAlwaysThrowing) {
  int throws = 0;
  LambdaNlp nlp = throwing_nlp(throws, -10.0);
  const NlpResult r = IpoptSolver().solve(nlp);
  EXPECT_FALSE(succeeded(r.status));
  EXPECT_EQ(r.status, SolveStatus::EvaluationError) << r.solver_status << ": " << r.message;
  EXPECT_NE(r.message.find("model blew up at w0 = -1"), std::string::npos) << r.message;
  EXPECT_GT(throws, 0);
}

// A parametric NLP whose solution moves smoothly with p and has active bounds and constraints:
//   min Σ (x_i − p_i)² + ¼ Σ x_i⁴  s.t.  Σ x_i = 1,  x_i x_{i+1} ≤ 0.3,  −0.5 ≤ x ≤ 0.8.
class ParametricNlp final : public ocp::Nlp {
 public:
  static constexpr int kN = 12;
  explicit ParametricNlp(double shift) : p_(kN) {
    for (int i = 0; i < kN; ++i) p_(i) = std::sin(1.3 * i) + shift;
    for (int k = 0; k < kN; ++k) {
      jacobian_.rows.push_back(0);
      jacobian_.cols.push_back(k);
    }
    for (int k = 0; k + 1 < kN; ++k) {
      for (int j : {k, k + 1}) {
        jacobian_.rows.push_back(1 + k);
        jacobian_.cols.push_back(j);
      }
    }
    for (int i = 0; i < kN; ++i) {
      hessian_.rows.push_back(i);
      hessian_.cols.push_back(i);
      if (i + 1 < kN) {
        hessian_.rows.push_back(i + 1);
        hessian_.cols.push_back(i);
      }
    }
  }
  std::string name() const override { return "parametric"; }
  int n_variables() const override { return kN; }
  int n_constraints() const override { return kN; }
  void variable_bounds(double* lower, double* upper) const override {
    std::fill_n(lower, kN, -0.5);
    std::fill_n(upper, kN, 0.8);
  }
  void constraint_bounds(double* lower, double* upper) const override {
    lower[0] = upper[0] = 1.0;
    std::fill_n(lower + 1, kN - 1, -kInf);
    std::fill_n(upper + 1, kN - 1, 0.3);
  }
  void initial_guess(double* w) const override { std::fill_n(w, kN, 0.0); }
  double objective(const double* x) override {
    double f = 0.0;
    for (int i = 0; i < kN; ++i) f += (x[i] - p_(i)) * (x[i] - p_(i)) + 0.25 * std::pow(x[i], 4);
    return f;
  }
  void objective_gradient(const double* x, double* g) override {
    for (int i = 0; i < kN; ++i) g[i] = 2 * (x[i] - p_(i)) + std::pow(x[i], 3);
  }
  void constraints(const double* x, double* g) override {
    g[0] = 0.0;
    for (int i = 0; i < kN; ++i) g[0] += x[i];
    for (int k = 0; k + 1 < kN; ++k) g[1 + k] = x[k] * x[k + 1];
  }
  const ocp::Triplets& jacobian_pattern() const override { return jacobian_; }
  void jacobian_values(const double* x, double* v) override {
    std::fill_n(v, kN, 1.0);
    for (int k = 0; k + 1 < kN; ++k) v[kN + 2 * k] = x[k + 1], v[kN + 2 * k + 1] = x[k];
  }
  bool has_hessian() const override { return true; }
  const ocp::Triplets& hessian_pattern() const override { return hessian_; }
  void hessian_values(const double* x, double s, const double* l, double* v) override {
    int e = 0;
    for (int i = 0; i < kN; ++i) {
      v[e++] = s * (2 + 3 * x[i] * x[i]);
      if (i + 1 < kN) v[e++] = l[1 + i];
    }
  }

 private:
  Eigen::VectorXd p_;
  ocp::Triplets jacobian_, hessian_;
};

TEST(Ipopt, WarmStartFromAPerturbedSolutionTakesFewerIterations) {
  ParametricNlp perturbed(0.02), nlp(0.0);
  IpoptSolver solver;
  const NlpResult previous = solver.solve(perturbed);
  ASSERT_EQ(previous.status, SolveStatus::Solved) << previous.message;
  const NlpResult cold = solver.solve(nlp);
  ASSERT_EQ(cold.status, SolveStatus::Solved) << cold.message;

  // Ipopt's advice for warm starts: start with a small barrier parameter and push the point and
  // the multipliers only slightly into the interior.
  IpoptSolver warm_solver(IpoptOptions()
                              .set("mu_init", 1e-6)
                              .set("warm_start_bound_push", 1e-6)
                              .set("warm_start_slack_bound_push", 1e-6)
                              .set("warm_start_mult_bound_push", 1e-6));
  const NlpWarmStart warm{previous.w, previous.lambda, previous.z_lower, previous.z_upper};
  const NlpResult r = warm_solver.solve(nlp, &warm);
  ASSERT_EQ(r.status, SolveStatus::Solved) << r.message;
  EXPECT_NEAR((r.w - cold.w).lpNorm<Eigen::Infinity>(), 0.0, 1e-6);
  EXPECT_NEAR(r.objective, cold.objective, 1e-8 * (1 + std::abs(cold.objective)));
  EXPECT_LT(r.iterations, cold.iterations)
      << "warm " << r.iterations << ", cold " << cold.iterations;
  std::cout << "[ info ] parametric NLP: cold " << cold.iterations << " iterations, warm "
            << r.iterations << "\n";
}

// ------------------------------------------------------------------------------------------
// Dense QPs: the dense QP solver and Ipopt via QpNlp on the same problems.

// Under AddressSanitizer every MUMPS factorisation and solve maps fresh memory for MUMPS 5.5's
// fixed-size work buffers (2–5 MB, above ASan's 128 KB limit for pooled chunks), which costs
// tens of ms per Ipopt iteration. The sanitizer build checks memory safety on fewer QPs; the
// numbers are checked by the normal build.
#if defined(__SANITIZE_ADDRESS__)
constexpr int kRandomQps = 12, kMinCompared = 10, kInfeasibleQps = 3;
#else
constexpr int kRandomQps = 220, kMinCompared = 200, kInfeasibleQps = 20;
#endif

IpoptOptions qp_options() {
  return IpoptOptions()
      .set("tol", 1e-10)
      .set("bound_relax_factor",
           0.0)  // Ipopt relaxes bounds by 1e-8 by default: the objective moves by ~1e-8·|y|
      .set("hessian_constant", "yes")
      .set("jac_c_constant", "yes")
      .set("jac_d_constant", "yes")
      .set("mumps_mem_percent",
           5);  // MUMPS' default 1000 % extra workspace costs time on tiny systems
}

struct QpComparison {
  int solved = 0;
  int too_few_degrees_of_freedom = 0;
  double worst_x = 0.0, worst_objective = 0.0;
};

void compare_on(const qp::QpProblem& p, IpoptSolver& ipopt, QpComparison& c,
                const std::string& what) {
  qp::DenseQpSolver dense(p.n(), p.m());
  const qp::QpResult& reference = dense.solve(p);
  ASSERT_EQ(reference.status, qp::QpStatus::Solved) << what << ": " << reference.message;
  QpNlp nlp(p);
  const NlpResult r = ipopt.solve(nlp);
  // Ipopt refuses more equality rows than free variables, even when they are consistent (the
  // dense solver drops the redundant ones).
  if (r.solver_status == "Not_Enough_Degrees_Of_Freedom") {
    EXPECT_EQ(r.status, SolveStatus::InvalidInput) << what;
    EXPECT_GT((p.lbA.array() == p.ubA.array()).count(), (p.lb.array() != p.ub.array()).count())
        << what;
    ++c.too_few_degrees_of_freedom;
    return;
  }
  ASSERT_EQ(r.status, SolveStatus::Solved) << what << ": " << r.message;
  const double x_error =
      (r.w - reference.x).lpNorm<Eigen::Infinity>() / (1 + reference.x.lpNorm<Eigen::Infinity>());
  const double objective_error =
      std::abs(r.objective - reference.objective) / (1 + std::abs(reference.objective));
  EXPECT_LE(x_error, 1e-6) << what;
  EXPECT_LE(objective_error, 1e-8)
      << what << ": Ipopt " << r.objective << ", dense " << reference.objective;
  // Where the active constraints are degenerate (more than n active, tight sides through one
  // point), the multipliers are not unique and Ipopt's grow large: residuals relative to them.
  const double scale =
      1 + std::max({r.w.lpNorm<Eigen::Infinity>(), r.lambda.lpNorm<Eigen::Infinity>(),
                    r.z_lower.lpNorm<Eigen::Infinity>(), r.z_upper.lpNorm<Eigen::Infinity>()});
  EXPECT_LE(r.kkt_inf, 1e-6 * scale) << what;
  // Ipopt's multipliers in the dense solver's convention satisfy the QP's KKT conditions.
  Eigen::VectorXd y_bounds, y_constraints;
  to_qp_multipliers(r, y_bounds, y_constraints);
  EXPECT_LE(qp::kkt_residuals(p, r.w, y_bounds, y_constraints).stationarity, 1e-6 * scale) << what;
  c.worst_x = std::max(c.worst_x, x_error);
  c.worst_objective = std::max(c.worst_objective, objective_error);
  ++c.solved;
}

TEST(IpoptQp, QpNlpEvaluations) {
  std::mt19937 rng(3);
  const qp::QpProblem p = testing::random_qp(rng, 3, 2);
  QpNlp nlp(p);
  EXPECT_EQ(nlp.n_variables(), 3);
  EXPECT_EQ(nlp.n_constraints(), 2);
  EXPECT_EQ(nlp.jacobian_pattern().size(), 6);
  EXPECT_EQ(nlp.hessian_pattern().size(), 6);
  const Eigen::Vector3d x(0.3, -1.2, 2.0);
  EXPECT_NEAR(nlp.objective(x.data()), 0.5 * x.dot(p.H * x) + p.g.dot(x), 1e-12);
  Eigen::Vector3d gradient;
  nlp.objective_gradient(x.data(), gradient.data());
  EXPECT_LE((gradient - (p.H * x + p.g)).norm(), 1e-12);
  Eigen::VectorXd jacobian(6), hessian(6);
  nlp.jacobian_values(x.data(), jacobian.data());
  Eigen::MatrixXd A(2, 3), H = Eigen::MatrixXd::Zero(3, 3);
  for (int e = 0; e < 6; ++e)
    A(nlp.jacobian_pattern().rows[e], nlp.jacobian_pattern().cols[e]) = jacobian(e);
  EXPECT_EQ(A, p.A);
  nlp.hessian_values(x.data(), 2.0, nullptr, hessian.data());
  for (int e = 0; e < 6; ++e) {
    const int i = nlp.hessian_pattern().rows[e], j = nlp.hessian_pattern().cols[e];
    EXPECT_GE(i, j);
    EXPECT_EQ(hessian(e), 2.0 * p.H(i, j));
  }
  qp::QpProblem bad = p;
  bad.ub.resize(2);
  EXPECT_THROW(QpNlp{bad}, std::invalid_argument);
}

TEST(IpoptQp, RandomQpsAgreeWithTheDenseSolver) {
  std::mt19937 rng(2024);
  IpoptSolver ipopt(qp_options());
  QpComparison c;
  for (int k = 0; k < kRandomQps; ++k) {
    const int n = 1 + static_cast<int>(rng() % 8), m = static_cast<int>(rng() % 9);
    testing::RandomQpOptions o;
    if (k % 2) o.equality_probability = 0.2;
    compare_on(testing::random_qp(rng, n, m, o), ipopt, c, "QP " + std::to_string(k));
    if (::testing::Test::HasFatalFailure()) return;
  }
  EXPECT_GE(c.solved, kMinCompared);
  std::cout << "[ info ] " << c.solved << " QPs (" << c.too_few_degrees_of_freedom
            << " more left out: too few degrees of freedom for Ipopt): worst x error " << c.worst_x
            << ", worst objective error " << c.worst_objective << "\n";
}

TEST(IpoptQp, InfeasibleQpsAreInfeasibleForBoth) {
  std::mt19937 rng(77);
  IpoptSolver ipopt(qp_options());
  for (int k = 0; k < kInfeasibleQps; ++k) {
    const int n = 2 + static_cast<int>(rng() % 6), m = static_cast<int>(rng() % 5);
    qp::QpProblem p = testing::random_qp(rng, n, m);
    // Two contradictory rows: a x ≥ c + 1 and a x ≤ c.
    std::normal_distribution<double> normal;
    const Eigen::RowVectorXd a = Eigen::RowVectorXd::NullaryExpr(n, [&] { return normal(rng); });
    const double level = normal(rng);
    p.A.conservativeResize(m + 2, n);
    p.A.row(m) = a;
    p.A.row(m + 1) = a;
    p.lbA.conservativeResize(m + 2);
    p.ubA.conservativeResize(m + 2);
    p.lbA(m) = level + 1.0, p.ubA(m) = kInf;
    p.lbA(m + 1) = -kInf, p.ubA(m + 1) = level;
    qp::DenseQpSolver dense(n, m + 2);
    EXPECT_EQ(dense.solve(p).status, qp::QpStatus::Infeasible) << "QP " << k;
    QpNlp nlp(p);
    const NlpResult r = ipopt.solve(nlp);
    EXPECT_EQ(r.status, SolveStatus::Infeasible)
        << "QP " << k << ": " << r.solver_status << " " << r.message;
  }
}

}  // namespace
}  // namespace stride::solvers

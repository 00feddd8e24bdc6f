// The dense QP solver (solvers/qp/) against the KKT conditions on random strictly convex QPs
// (feasible, with equalities, degenerate), against brute-force active-set enumeration on tiny
// ones, and on infeasible, non-convex and invalid input; warm starts.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <limits>
#include <random>

#include <Eigen/LU>

#include <stride/solvers/qp/dense_qp.hpp>
#include "random_qp.hpp"
#include "test_support.hpp"

namespace stride::solvers::qp {
namespace {

using stride::testing::message_of;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kKktTolerance = 1e-8;  // KktResiduals::max_scaled()

using stride::testing::RandomQpOptions;
using stride::testing::random_qp;

void expect_kkt(const QpResult& r, const std::string& what) {
  ASSERT_EQ(r.status, QpStatus::Solved) << what << ": " << r.message;
  EXPECT_LE(r.kkt.max_scaled(), kKktTolerance)
      << what << ": stationarity " << r.kkt.stationarity << ", primal " << r.kkt.primal_infeasibility
      << ", complementarity " << r.kkt.complementarity << ", dual sign " << r.kkt.dual_sign_violation;
}

// The KKT residuals recomputed from scratch by kkt_residuals (not the solver's own copy).
double recomputed_kkt(const QpProblem& p, const QpResult& r) {
  return kkt_residuals(p, r.x, r.y_bounds, r.y_constraints).max_scaled();
}

TEST(DenseQpKkt, ResidualsOfAHandExample) {
  // min ½x² − 2x, x ≤ 1: x = 1, y = −1 (upper side): 1 − 2 − (−1) = 0.
  QpProblem p{Eigen::MatrixXd::Identity(1, 1), Eigen::VectorXd::Constant(1, -2.0), Eigen::MatrixXd(0, 1),
              Eigen::VectorXd::Constant(1, -kInf), Eigen::VectorXd::Constant(1, 1.0), Eigen::VectorXd(0),
              Eigen::VectorXd(0)};
  const auto k = kkt_residuals(p, Eigen::VectorXd::Constant(1, 1.0), Eigen::VectorXd::Constant(1, -1.0),
                               Eigen::VectorXd(0));
  EXPECT_EQ(k.stationarity, 0.0);
  EXPECT_EQ(k.primal_infeasibility, 0.0);
  EXPECT_EQ(k.complementarity, 0.0);
  EXPECT_EQ(k.dual_sign_violation, 0.0);
  // Wrong sign (a lower-side multiplier on an infinite lower bound), infeasible x.
  const auto bad = kkt_residuals(p, Eigen::VectorXd::Constant(1, 1.5), Eigen::VectorXd::Constant(1, 0.5),
                                 Eigen::VectorXd(0));
  EXPECT_DOUBLE_EQ(bad.dual_sign_violation, 0.5);
  EXPECT_DOUBLE_EQ(bad.primal_infeasibility, 0.5);
  EXPECT_DOUBLE_EQ(bad.stationarity, 1.0);  // 1.5 − 2 − 0.5
}

TEST(DenseQp, HandExampleWithBoundAndRow) {
  // min ½‖x‖² − x₁ − x₂ s.t. x₁ + x₂ ≤ 1, x₁ ≥ 0.8: x = (0.8, 0.2).
  QpProblem p;
  p.H = Eigen::MatrixXd::Identity(2, 2);
  p.g = Eigen::Vector2d(-1.0, -1.0);
  p.A = Eigen::RowVector2d(1.0, 1.0);
  p.lb = Eigen::Vector2d(0.8, -kInf);
  p.ub = Eigen::Vector2d(kInf, kInf);
  p.lbA = Eigen::VectorXd::Constant(1, -kInf);
  p.ubA = Eigen::VectorXd::Constant(1, 1.0);
  DenseQpSolver solver(2, 1);
  const QpResult& r = solver.solve(p);
  expect_kkt(r, "hand example");
  EXPECT_NEAR(r.x(0), 0.8, 1e-14);
  EXPECT_NEAR(r.x(1), 0.2, 1e-14);
  // Stationarity: x − 1 = y_b + y_c: x₂: 0.2 − 1 = y_c → y_c = −0.8 (upper); x₁: −0.2 = y_b − 0.8 → y_b = 0.6.
  EXPECT_NEAR(r.y_constraints(0), -0.8, 1e-14);
  EXPECT_NEAR(r.y_bounds(0), 0.6, 1e-14);
  EXPECT_EQ(r.working_set.bounds[0], ActiveSide::Lower);
  EXPECT_EQ(r.working_set.bounds[1], ActiveSide::Inactive);
  EXPECT_EQ(r.working_set.constraints[0], ActiveSide::Upper);
  EXPECT_NEAR(r.objective, 0.5 * (0.64 + 0.04) - 1.0, 1e-14);
}

TEST(DenseQp, RandomFeasibleQpsMeetKkt) {
  std::mt19937 rng(20261214);
  double worst = 0.0;
  int solved = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const int n = 2 + static_cast<int>(rng() % 39), m = static_cast<int>(rng() % 81);
    RandomQpOptions o;
    o.equality_probability = trial % 3 == 0 ? 0.08 : 0.0;
    o.duplicate_rows = trial % 4 == 1 ? std::min(m, 1 + static_cast<int>(rng() % 8)) : 0;
    const QpProblem p = random_qp(rng, n, m, o);
    DenseQpSolver solver(n, m);
    const QpResult& r = solver.solve(p);
    const std::string what = "trial " + std::to_string(trial) + " (n = " + std::to_string(n) +
                             ", m = " + std::to_string(m) + ")";
    expect_kkt(r, what);
    EXPECT_LE(recomputed_kkt(p, r), kKktTolerance) << what;
    worst = std::max(worst, r.kkt.max_scaled());
    solved += r.status == QpStatus::Solved;
  }
  EXPECT_EQ(solved, 400);
  std::cout << "[ info     ] worst scaled KKT residual over 400 random QPs: " << worst << "\n";
}

TEST(DenseQp, IllConditionedAndHighlyDegenerateQps) {
  // H = DMᵀMD + 1e-6 I with D spanning three decades (cond(H) ~ 1e6 … 1e10), many sides tight at
  // the feasible point (vertices with more than n active constraints), parallel rows. The active
  // normals can be ill-conditioned here, so the tolerance is looser: 1e-6 scaled (a stress run of
  // 40 000 such QPs: all Solved, 4 above 1e-8, worst 2.3e-7).
  std::mt19937 rng(41);
  std::uniform_real_distribution<double> uniform;
  double worst = 0.0;
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 2 + static_cast<int>(rng() % 39), m = static_cast<int>(rng() % 121);
    RandomQpOptions o;
    o.tight_probability = 0.6;
    o.equality_probability = trial % 3 == 0 ? 0.05 : 0.0;
    o.duplicate_rows = trial % 2 ? m / 3 : 0;
    QpProblem p = random_qp(rng, n, m, o);
    const Eigen::VectorXd D = Eigen::VectorXd::NullaryExpr(n, [&] { return std::pow(1e3, uniform(rng)); });
    p.H = D.asDiagonal() * (p.H - 0.01 * Eigen::MatrixXd::Identity(n, n)) * D.asDiagonal();
    p.H += 1e-6 * Eigen::MatrixXd::Identity(n, n);
    DenseQpSolver solver(n, m);
    const QpResult& r = solver.solve(p);
    ASSERT_EQ(r.status, QpStatus::Solved) << "trial " << trial << ": " << r.message;
    EXPECT_LE(r.kkt.max_scaled(), 1e-6) << "trial " << trial;
    worst = std::max(worst, r.kkt.max_scaled());
  }
  std::cout << "[ info     ] worst scaled KKT residual over 300 ill-conditioned degenerate QPs: " << worst << "\n";
}

TEST(DenseQp, ConstraintsThroughTheSolutionWithZeroMultiplier) {
  // Degenerate: rows added through the optimum x* (active there, multiplier zero) leave x* unchanged.
  std::mt19937 rng(7);
  std::normal_distribution<double> normal;
  for (int trial = 0; trial < 60; ++trial) {
    const int n = 2 + static_cast<int>(rng() % 20), m = static_cast<int>(rng() % 30);
    const QpProblem p = random_qp(rng, n, m);
    DenseQpSolver solver(n, m);
    const QpResult first = solver.solve(p);
    ASSERT_EQ(first.status, QpStatus::Solved) << first.message;
    const int extra = 1 + static_cast<int>(rng() % 5);
    QpProblem q = p;
    q.A.conservativeResize(m + extra, n);
    q.lbA.conservativeResize(m + extra);
    q.ubA.conservativeResize(m + extra);
    for (int k = m; k < m + extra; ++k) {
      // Through x*, on the side that x* satisfies with equality and the unconstrained descent does not cut.
      q.A.row(k) = Eigen::RowVectorXd::NullaryExpr(n, [&] { return normal(rng); });
      const double v = q.A.row(k).dot(first.x);
      q.lbA(k) = k % 2 ? v : -kInf;
      q.ubA(k) = k % 2 ? kInf : v;
    }
    // Only rows that x* satisfies keep x* optimal: the feasible set shrinks, x* stays in it.
    DenseQpSolver second_solver(n, m + extra);
    const QpResult& second = second_solver.solve(q);
    expect_kkt(second, "trial " + std::to_string(trial));
    EXPECT_LE((second.x - first.x).lpNorm<Eigen::Infinity>(), 1e-8 * (1.0 + first.x.lpNorm<Eigen::Infinity>()))
        << "trial " << trial;
  }
}

// Brute force for tiny QPs: every assignment of {inactive, lower, upper} to the bounds and rows,
// the equality-constrained QP on each, the best feasible point.
Eigen::VectorXd brute_force(const QpProblem& p) {
  const int n = p.n(), m = p.m(), total = n + m;
  int patterns = 1;
  for (int i = 0; i < total; ++i) patterns *= 3;
  double best = kInf;
  Eigen::VectorXd best_x;
  for (int code = 0; code < patterns; ++code) {
    std::vector<int> side(static_cast<std::size_t>(total));
    int c = code, k = 0;
    bool finite = true;
    for (int i = 0; i < total; ++i, c /= 3) {
      side[static_cast<std::size_t>(i)] = c % 3;
      if (c % 3 == 0) continue;
      ++k;
      const double b = i < n ? (c % 3 == 1 ? p.lb(i) : p.ub(i)) : (c % 3 == 1 ? p.lbA(i - n) : p.ubA(i - n));
      finite = finite && std::isfinite(b);
    }
    if (!finite || k > n) continue;
    Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n + k, n + k);
    Eigen::VectorXd rhs(n + k);
    K.topLeftCorner(n, n) = p.H;
    rhs.head(n) = -p.g;
    int row = n;
    for (int i = 0; i < total; ++i) {
      const int s = side[static_cast<std::size_t>(i)];
      if (s == 0) continue;
      Eigen::RowVectorXd a = Eigen::RowVectorXd::Zero(n);
      if (i < n)
        a(i) = 1.0;
      else
        a = p.A.row(i - n);
      K.block(row, 0, 1, n) = a;
      K.block(0, row, n, 1) = a.transpose();
      rhs(row) = i < n ? (s == 1 ? p.lb(i) : p.ub(i)) : (s == 1 ? p.lbA(i - n) : p.ubA(i - n));
      ++row;
    }
    Eigen::FullPivLU<Eigen::MatrixXd> lu(K);
    if (lu.rank() < n + k) continue;
    const Eigen::VectorXd x = lu.solve(rhs).head(n);
    bool feasible = true;
    for (int i = 0; i < n; ++i) feasible = feasible && x(i) >= p.lb(i) - 1e-9 && x(i) <= p.ub(i) + 1e-9;
    for (int j = 0; j < m; ++j) {
      const double v = p.A.row(j).dot(x);
      feasible = feasible && v >= p.lbA(j) - 1e-9 && v <= p.ubA(j) + 1e-9;
    }
    const double f = 0.5 * x.dot(p.H * x) + p.g.dot(x);
    if (feasible && f < best) {
      best = f;
      best_x = x;
    }
  }
  return best_x;
}

TEST(DenseQp, MatchesBruteForceOnTinyQps) {
  std::mt19937 rng(11);
  double worst = 0.0;
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 1 + static_cast<int>(rng() % 3), m = static_cast<int>(rng() % 4);
    RandomQpOptions o;
    o.equality_probability = trial % 5 == 0 ? 0.2 : 0.0;
    o.duplicate_rows = trial % 7 == 3 ? std::min(m, 1) : 0;
    const QpProblem p = random_qp(rng, n, m, o);
    DenseQpSolver solver(n, m);
    const QpResult& r = solver.solve(p);
    const std::string what = "trial " + std::to_string(trial);
    expect_kkt(r, what);
    const Eigen::VectorXd reference = brute_force(p);
    ASSERT_EQ(reference.size(), n) << what;
    const double error = (r.x - reference).lpNorm<Eigen::Infinity>() / (1.0 + reference.lpNorm<Eigen::Infinity>());
    EXPECT_LE(error, 1e-8) << what;
    worst = std::max(worst, error);
  }
  std::cout << "[ info     ] worst relative distance to brute force over 300 tiny QPs: " << worst << "\n";
}

TEST(DenseQp, EqualitiesAndFixedVariables) {
  // x₀ fixed by lb = ub, x₀ + x₁ + x₂ = 1 as a row with lbA = ubA, a redundant copy of that row.
  QpProblem p;
  p.H = Eigen::MatrixXd::Identity(3, 3);
  p.g = Eigen::Vector3d(1.0, -2.0, 0.5);
  p.A.resize(2, 3);
  p.A << 1, 1, 1, 2, 2, 2;
  p.lb = Eigen::Vector3d(0.25, -kInf, -kInf);
  p.ub = Eigen::Vector3d(0.25, kInf, kInf);
  p.lbA = Eigen::Vector2d(1.0, 2.0);
  p.ubA = Eigen::Vector2d(1.0, 2.0);
  DenseQpSolver solver(3, 2);
  const QpResult& r = solver.solve(p);
  expect_kkt(r, "equalities");
  EXPECT_NEAR(r.x(0), 0.25, 1e-14);
  EXPECT_NEAR(r.x.sum(), 1.0, 1e-14);
  // x₁ − 2 = y, x₂ + 0.5 = y, x₁ + x₂ = 0.75 → x₁ = 1.625, x₂ = −0.875.
  EXPECT_NEAR(r.x(1), 1.625, 1e-13);
  EXPECT_NEAR(r.x(2), -0.875, 1e-13);
  EXPECT_EQ(r.working_set.bounds[0], ActiveSide::Equality);
  EXPECT_EQ(r.working_set.constraints[0], ActiveSide::Equality);
  EXPECT_EQ(r.working_set.constraints[1], ActiveSide::Equality);
}

QpProblem two_variable_problem() {
  QpProblem p;
  p.H = Eigen::MatrixXd::Identity(2, 2);
  p.g = Eigen::Vector2d::Zero();
  p.A = Eigen::MatrixXd(0, 2);
  p.lb = Eigen::Vector2d::Constant(-kInf);
  p.ub = Eigen::Vector2d::Constant(kInf);
  p.lbA = Eigen::VectorXd(0);
  p.ubA = Eigen::VectorXd(0);
  return p;
}

void set_rows(QpProblem& p, const Eigen::MatrixXd& A, const Eigen::VectorXd& lbA, const Eigen::VectorXd& ubA) {
  p.A = A;
  p.lbA = lbA;
  p.ubA = ubA;
}

TEST(DenseQp, InfeasibleByTwoRows) {
  QpProblem p = two_variable_problem();  // x₀ ≥ 1 and x₀ ≤ 0
  Eigen::MatrixXd A(2, 2);
  A << 1, 0, 1, 0;
  set_rows(p, A, Eigen::Vector2d(1.0, -kInf), Eigen::Vector2d(kInf, 0.0));
  DenseQpSolver solver(2, 2);
  const QpResult& r = solver.solve(p);
  EXPECT_EQ(r.status, QpStatus::Infeasible);
  EXPECT_NE(r.message.find("constraint A["), std::string::npos) << r.message;
}

TEST(DenseQp, InfeasibleByBoundsAndRow) {
  QpProblem p = two_variable_problem();  // x ≥ 0, x₀ + x₁ ≤ −1
  p.lb.setZero();
  set_rows(p, Eigen::RowVector2d(1.0, 1.0), Eigen::VectorXd::Constant(1, -kInf), Eigen::VectorXd::Constant(1, -1.0));
  DenseQpSolver solver(2, 1);
  EXPECT_EQ(solver.solve(p).status, QpStatus::Infeasible) << solver.solve(p).message;
}

TEST(DenseQp, InfeasibleByContradictoryEqualities) {
  QpProblem p = two_variable_problem();  // x₀ = 1 (bound), x₀ = 2 (row)
  p.lb(0) = p.ub(0) = 1.0;
  set_rows(p, Eigen::RowVector2d(1.0, 0.0), Eigen::VectorXd::Constant(1, 2.0), Eigen::VectorXd::Constant(1, 2.0));
  DenseQpSolver solver(2, 1);
  const QpResult& r = solver.solve(p);
  EXPECT_EQ(r.status, QpStatus::Infeasible);
  EXPECT_NE(r.message.find("contradicts"), std::string::npos) << r.message;
}

TEST(DenseQp, RandomInfeasibleQps) {
  // Feasible random rows aᵢᵀx ≥ bᵢ (i < k) plus (Σaᵢ)ᵀx ≤ Σbᵢ − 1: no x satisfies all.
  std::mt19937 rng(5);
  std::normal_distribution<double> normal;
  for (int trial = 0; trial < 100; ++trial) {
    const int n = 2 + static_cast<int>(rng() % 20), k = 1 + static_cast<int>(rng() % 10);
    const int extra = static_cast<int>(rng() % 10);
    const int m = k + 1 + extra;
    QpProblem p = random_qp(rng, n, m);
    for (int i = 0; i < k; ++i) p.ubA(i) = kInf;
    p.A.row(k) = p.A.topRows(k).colwise().sum();
    if (trial % 2) p.A.row(k) *= 3.0;  // scaled, to not rely on exact cancellation
    p.lbA(k) = -kInf;
    p.ubA(k) = (trial % 2 ? 3.0 : 1.0) * (p.lbA.head(k).sum() - 1.0);
    if (!std::isfinite(p.ubA(k))) {  // an infinite lower side in the sum: make those finite first
      for (int i = 0; i < k; ++i)
        if (!std::isfinite(p.lbA(i))) p.lbA(i) = -1.0;
      p.ubA(k) = (trial % 2 ? 3.0 : 1.0) * (p.lbA.head(k).sum() - 1.0);
    }
    DenseQpSolver solver(n, m);
    const QpResult& r = solver.solve(p);
    EXPECT_EQ(r.status, QpStatus::Infeasible) << "trial " << trial << ": " << to_string(r.status) << " " << r.message;
  }
}

TEST(DenseQp, WarmStartOnAnInfeasibleQpIsStillInfeasible) {
  QpProblem p = two_variable_problem();  // x₀ ≥ 1 and x₀ ≤ 0
  Eigen::MatrixXd A(2, 2);
  A << 1, 0, 1, 0;
  set_rows(p, A, Eigen::Vector2d(1.0, -kInf), Eigen::Vector2d(kInf, 0.0));
  DenseQpSolver solver(2, 2);
  const WorkingSet ws{{ActiveSide::Inactive, ActiveSide::Inactive}, {ActiveSide::Lower, ActiveSide::Upper}};
  EXPECT_EQ(solver.solve(p, &ws).status, QpStatus::Infeasible);
}

TEST(DenseQp, NotConvex) {
  QpProblem p = two_variable_problem();
  p.H(1, 1) = -1.0;
  DenseQpSolver solver(2, 0);
  const QpResult& r = solver.solve(p);
  EXPECT_EQ(r.status, QpStatus::NotConvex);
  EXPECT_NE(r.message.find("positive definite"), std::string::npos) << r.message;
  p.H(1, 1) = 0.0;  // semidefinite
  EXPECT_EQ(solver.solve(p).status, QpStatus::NotConvex);
}

TEST(DenseQp, InvalidInputNamesTheField) {
  DenseQpSolver solver(2, 1);
  QpProblem good = two_variable_problem();
  set_rows(good, Eigen::RowVector2d(1.0, 1.0), Eigen::VectorXd::Constant(1, -1.0), Eigen::VectorXd::Constant(1, 1.0));
  ASSERT_EQ(solver.solve(good).status, QpStatus::Solved);
  const auto expect_invalid = [&](QpProblem p, const std::string& field, const WorkingSet* ws = nullptr) {
    const QpResult& r = solver.solve(p, ws);
    EXPECT_EQ(r.status, QpStatus::InvalidInput) << field;
    EXPECT_NE(r.message.find(field), std::string::npos) << "message '" << r.message << "' should name " << field;
  };
  QpProblem p = good;
  p.H = Eigen::MatrixXd::Identity(3, 3);
  expect_invalid(p, "QpProblem.H");
  p = good;
  p.g = Eigen::VectorXd::Zero(3);
  expect_invalid(p, "QpProblem.g");
  p = good;
  p.A = Eigen::MatrixXd::Ones(1, 3);
  expect_invalid(p, "QpProblem.A is 1×3, expected 1×2");
  p = good;
  p.lb = Eigen::VectorXd::Zero(1);
  expect_invalid(p, "QpProblem.lb");
  p = good;
  p.ubA = Eigen::VectorXd::Zero(2);
  expect_invalid(p, "QpProblem.ubA");
  p = good;
  p.H(0, 1) = std::nan("");
  expect_invalid(p, "QpProblem.H(0, 1)");
  p = good;
  p.g(1) = kInf;
  expect_invalid(p, "QpProblem.g(1)");
  p = good;
  p.A(0, 1) = std::nan("");
  expect_invalid(p, "QpProblem.A(0, 1)");
  p = good;
  p.lb(1) = std::nan("");
  expect_invalid(p, "QpProblem.lb[1] is NaN");
  p = good;
  p.lb(0) = 1.0;
  p.ub(0) = 0.0;
  expect_invalid(p, "QpProblem.lb[0] = 1");
  p = good;
  p.lbA(0) = 2.0;
  expect_invalid(p, "QpProblem.lbA[0] = 2");
  p = good;
  p.H(0, 1) = 0.5;
  expect_invalid(p, "not symmetric");
  WorkingSet wrong{{ActiveSide::Inactive}, {ActiveSide::Inactive}};
  expect_invalid(good, "warm start", &wrong);
  EXPECT_EQ(solver.solve(good).status, QpStatus::Solved);  // the solver is reusable after bad input
}

TEST(DenseQp, InvalidSettingsAndSizesThrow) {
  QpSettings s;
  s.max_iterations = 0;
  EXPECT_NE(message_of([&] { DenseQpSolver(2, 1, s); }).find("max_iterations"), std::string::npos);
  s = {};
  s.tolerance = -1.0;
  EXPECT_NE(message_of([&] { DenseQpSolver(2, 1, s); }).find("QpSettings.tolerance"), std::string::npos);
  s = {};
  s.dependency_tolerance = std::nan("");
  EXPECT_NE(message_of([&] { DenseQpSolver(2, 1, s); }).find("dependency_tolerance"), std::string::npos);
  EXPECT_NE(message_of([] { DenseQpSolver(0, 1); }).find("n = 0"), std::string::npos);
  EXPECT_NE(message_of([] { DenseQpSolver(2, -1); }).find("m = -1"), std::string::npos);
}

TEST(DenseQp, IterationLimit) {
  std::mt19937 rng(3);
  QpSettings s;
  s.max_iterations = 1;
  for (int trial = 0; trial < 20; ++trial) {
    const QpProblem p = random_qp(rng, 10, 30);
    DenseQpSolver reference(10, 30);
    const int needed = reference.solve(p).iterations;
    DenseQpSolver limited(10, 30, s);
    const QpResult& r = limited.solve(p);
    EXPECT_EQ(r.status, needed > 1 ? QpStatus::IterationLimit : QpStatus::Solved) << r.message;
    if (needed > 1) {
      EXPECT_NE(r.message.find("max_iterations = 1"), std::string::npos) << r.message;
    }
  }
}

TEST(DenseQp, WarmStartFromTheOptimalWorkingSet) {
  std::mt19937 rng(17);
  long cold_iterations = 0, warm_iterations = 0;
  for (int trial = 0; trial < 100; ++trial) {
    const int n = 2 + static_cast<int>(rng() % 39), m = static_cast<int>(rng() % 81);
    RandomQpOptions o;
    o.equality_probability = trial % 3 == 0 ? 0.05 : 0.0;
    o.duplicate_rows = trial % 4 == 1 ? std::min(m, 3) : 0;
    const QpProblem p = random_qp(rng, n, m, o);
    DenseQpSolver solver(n, m);
    const QpResult cold = solver.solve(p);
    ASSERT_EQ(cold.status, QpStatus::Solved) << cold.message;
    const QpResult& warm = solver.solve(p, &cold.working_set);
    expect_kkt(warm, "trial " + std::to_string(trial));
    EXPECT_LE((warm.x - cold.x).lpNorm<Eigen::Infinity>(), 1e-10 * (1.0 + cold.x.lpNorm<Eigen::Infinity>()))
        << "trial " << trial;
    EXPECT_LE(warm.iterations, 1) << "trial " << trial << " (cold: " << cold.iterations << ")";
    cold_iterations += cold.iterations;
    warm_iterations += warm.iterations;
  }
  std::cout << "[ info     ] iterations over 100 QPs: cold " << cold_iterations << ", warm from the optimal set "
            << warm_iterations << "\n";
}

TEST(DenseQp, WarmStartFromAPerturbedProblemMatchesColdStart) {
  std::mt19937 rng(23);
  std::normal_distribution<double> normal;
  long cold_iterations = 0, warm_iterations = 0, dropped = 0;
  for (int trial = 0; trial < 150; ++trial) {
    const int n = 2 + static_cast<int>(rng() % 39), m = static_cast<int>(rng() % 81);
    RandomQpOptions o;
    o.equality_probability = trial % 3 == 0 ? 0.05 : 0.0;
    const QpProblem previous = random_qp(rng, n, m, o);
    // The next "sample": the gradient moved a little, and the constraints with the feasible
    // point x_f → x_f + δ (lb + δ ≤ x ≤ ub + δ, lbA + Aδ ≤ Ax ≤ ubA + Aδ), so it stays feasible.
    QpProblem p = previous;
    const Eigen::VectorXd delta = Eigen::VectorXd::NullaryExpr(n, [&] { return 0.05 * normal(rng); });
    for (int i = 0; i < n; ++i) p.g(i) += 0.3 * normal(rng);
    p.lb += delta;
    p.ub += delta;
    if (m > 0) {
      p.lbA += p.A * delta;
      p.ubA += p.A * delta;
    }
    DenseQpSolver solver(n, m);
    const WorkingSet previous_set = solver.solve(previous).working_set;
    const QpResult cold = solver.solve(p);
    const QpResult& warm = solver.solve(p, &previous_set);
    const std::string what = "trial " + std::to_string(trial);
    expect_kkt(cold, what);
    expect_kkt(warm, what);
    EXPECT_LE((warm.x - cold.x).lpNorm<Eigen::Infinity>(), 1e-8 * (1.0 + cold.x.lpNorm<Eigen::Infinity>())) << what;
    cold_iterations += cold.iterations;
    warm_iterations += warm.iterations;
    dropped += warm.warm_start_dropped;
  }
  std::cout << "[ info     ] iterations over 150 perturbed QPs: cold " << cold_iterations << ", warm "
            << warm_iterations << " (" << dropped << " warm-start entries dropped)\n";
}

TEST(DenseQp, WarmStartFromARandomWorkingSetStillSolves) {
  // Any working set is a valid start: dependent or wrong-sign entries are dropped.
  std::mt19937 rng(29);
  for (int trial = 0; trial < 100; ++trial) {
    const int n = 2 + static_cast<int>(rng() % 20), m = static_cast<int>(rng() % 40);
    const QpProblem p = random_qp(rng, n, m);
    WorkingSet ws;
    for (int i = 0; i < n; ++i) ws.bounds.push_back(static_cast<ActiveSide>(rng() % 4));
    for (int k = 0; k < m; ++k) ws.constraints.push_back(static_cast<ActiveSide>(rng() % 4));
    DenseQpSolver solver(n, m);
    const QpResult cold = solver.solve(p);
    const QpResult& warm = solver.solve(p, &ws);
    expect_kkt(warm, "trial " + std::to_string(trial));
    EXPECT_LE((warm.x - cold.x).lpNorm<Eigen::Infinity>(), 1e-8 * (1.0 + cold.x.lpNorm<Eigen::Infinity>()))
        << "trial " << trial;
  }
}

TEST(DenseQp, RepeatedSolvesReuseTheWorkspace) {
  // Solves of one size on one solver give the same answers as fresh solvers (no state leaks
  // between solves). That no solve allocates: test_allocations.cpp.
  std::mt19937 rng(31);
  DenseQpSolver shared(12, 25);
  for (int trial = 0; trial < 30; ++trial) {
    const QpProblem p = random_qp(rng, 12, 25, {0.05, 0.2, trial % 2 ? 3 : 0});
    const QpResult a = shared.solve(p);
    DenseQpSolver fresh(12, 25);
    const QpResult& b = fresh.solve(p);
    ASSERT_EQ(a.status, b.status);
    EXPECT_EQ((a.x - b.x).lpNorm<Eigen::Infinity>(), 0.0);
    EXPECT_EQ(a.iterations, b.iterations);
  }
}

TEST(DenseQp, TouchingTheWorkspaceChangesNoResult) {
  // touch_workspace() maps pages and leaves every value: called on a fresh solver, between
  // prepare() and a solve (the caches then hold H's factors and inner products) and between
  // warm-started solves, each solve equals the untouched solver's bit for bit.
  std::mt19937 rng(37);
  DenseQpSolver touched(12, 25), plain(12, 25);
  touched.touch_workspace();
  for (int trial = 0; trial < 12; ++trial) {
    const QpProblem p = random_qp(rng, 12, 25, {0.05, 0.2, trial % 2 ? 3 : 0});
    ASSERT_TRUE(touched.prepare(p));
    ASSERT_TRUE(plain.prepare(p));
    touched.touch_workspace();
    const QpResult a = touched.solve(p);
    const QpResult b = plain.solve(p);
    ASSERT_EQ(a.status, b.status);
    EXPECT_EQ(a.iterations, b.iterations);
    EXPECT_EQ((a.x - b.x).lpNorm<Eigen::Infinity>(), 0.0);
    touched.touch_workspace();
    const QpResult warm_a = touched.solve(p, &a.working_set);
    const QpResult warm_b = plain.solve(p, &b.working_set);
    EXPECT_EQ((warm_a.x - warm_b.x).lpNorm<Eigen::Infinity>(), 0.0);
    EXPECT_EQ((warm_a.y_constraints - warm_b.y_constraints).lpNorm<Eigen::Infinity>(), 0.0);
  }
}

TEST(DenseQp, CachesFollowChangesOfHAndA) {
  // One solver over problems that change only g and the bounds, only H, only A, or both (the
  // factorisation, the transformed normals and their inner products are cached per H and A),
  // warm-started from the previous solve: every answer equals a fresh solver's.
  std::mt19937 rng(37);
  std::normal_distribution<double> normal;
  constexpr int n = 15, m = 30;
  DenseQpSolver shared(n, m);
  QpProblem p = random_qp(rng, n, m, {0.05, 0.2, 2});
  WorkingSet previous = shared.solve(p).working_set;
  for (int trial = 0; trial < 60; ++trial) {
    const QpProblem other = random_qp(rng, n, m, {0.05, 0.2, 2});
    switch (trial % 4) {
      case 0:  // vectors only: the cached path (inner products, Cholesky start)
        for (int i = 0; i < n; ++i) p.g(i) += 0.5 * normal(rng);
        break;
      case 1:  // H only
        p.H = other.H;
        break;
      case 2:  // A only, with bounds that keep the problem feasible
        p.A = other.A;
        p.lbA = other.lbA;
        p.ubA = other.ubA;
        p.lb = other.lb;
        p.ub = other.ub;
        break;
      default:
        p = other;
    }
    const QpResult& warm = shared.solve(p, &previous);
    DenseQpSolver fresh(n, m);
    const QpResult& reference = fresh.solve(p);
    const std::string what = "trial " + std::to_string(trial);
    expect_kkt(warm, what);
    ASSERT_EQ(reference.status, QpStatus::Solved) << what;
    EXPECT_LE((warm.x - reference.x).lpNorm<Eigen::Infinity>(), 1e-9 * (1.0 + reference.x.lpNorm<Eigen::Infinity>()))
        << what;
    previous = warm.working_set;
  }
}

TEST(DenseQp, WarmStartsOfIllConditionedQpsWithRepeatedMatrices) {
  // The warm start by Cholesky of cached inner products (H and A unchanged) on ill-conditioned,
  // degenerate QPs: its pivot test hands the near-dependent sets to the Householder QR.
  std::mt19937 rng(43);
  std::uniform_real_distribution<double> uniform;
  std::normal_distribution<double> normal;
  double worst = 0.0;
  for (int trial = 0; trial < 150; ++trial) {
    const int n = 2 + static_cast<int>(rng() % 30), m = static_cast<int>(rng() % 90);
    RandomQpOptions o;
    o.tight_probability = 0.6;
    o.equality_probability = trial % 3 == 0 ? 0.05 : 0.0;
    o.duplicate_rows = trial % 2 ? m / 3 : 0;
    QpProblem p = random_qp(rng, n, m, o);
    const Eigen::VectorXd D = Eigen::VectorXd::NullaryExpr(n, [&] { return std::pow(1e3, uniform(rng)); });
    p.H = D.asDiagonal() * (p.H - 0.01 * Eigen::MatrixXd::Identity(n, n)) * D.asDiagonal();
    p.H += 1e-6 * Eigen::MatrixXd::Identity(n, n);
    DenseQpSolver solver(n, m);
    const QpResult first = solver.solve(p);
    ASSERT_EQ(first.status, QpStatus::Solved) << "trial " << trial << ": " << first.message;
    for (int i = 0; i < n; ++i) p.g(i) += normal(rng);  // same H and A, new gradient
    const QpResult cold = DenseQpSolver(n, m).solve(p);
    const QpResult& warm = solver.solve(p, &first.working_set);
    ASSERT_EQ(warm.status, QpStatus::Solved) << "trial " << trial << ": " << warm.message;
    EXPECT_LE(warm.kkt.max_scaled(), 1e-6) << "trial " << trial;
    EXPECT_LE((warm.x - cold.x).lpNorm<Eigen::Infinity>(), 1e-6 * (1.0 + cold.x.lpNorm<Eigen::Infinity>()))
        << "trial " << trial;
    worst = std::max(worst, warm.kkt.max_scaled());
  }
  std::cout << "[ info     ] worst scaled KKT residual over 150 warm-started ill-conditioned QPs: " << worst << "\n";
}

// The multipliers of the active set of `solution`, from its KKT system solved in long double.
Eigen::VectorXd reference_multipliers(const QpProblem& p, const QpResult& solution, std::vector<int>& active) {
  using Real = long double;
  const int n = p.n();
  active.clear();
  for (int i = 0; i < n; ++i)
    if (solution.working_set.bounds[static_cast<std::size_t>(i)] != ActiveSide::Inactive) active.push_back(i);
  for (int k = 0; k < p.m(); ++k)
    if (solution.working_set.constraints[static_cast<std::size_t>(k)] != ActiveSide::Inactive) active.push_back(n + k);
  const int q = static_cast<int>(active.size());
  Eigen::Matrix<Real, -1, -1> K = Eigen::Matrix<Real, -1, -1>::Zero(n + q, n + q);
  Eigen::Matrix<Real, -1, 1> rhs(n + q);
  K.topLeftCorner(n, n) = p.H.cast<Real>();
  rhs.head(n) = -p.g.cast<Real>();
  for (int j = 0; j < q; ++j) {
    const int c = active[static_cast<std::size_t>(j)];
    Eigen::VectorXd a = Eigen::VectorXd::Zero(n);
    double b = 0.0;
    if (c < n) {
      a(c) = 1.0;
      b = solution.working_set.bounds[static_cast<std::size_t>(c)] == ActiveSide::Upper ? p.ub(c) : p.lb(c);
    } else {
      a = p.A.row(c - n).transpose();
      b = solution.working_set.constraints[static_cast<std::size_t>(c - n)] == ActiveSide::Upper ? p.ubA(c - n) : p.lbA(c - n);
    }
    K.block(0, n + j, n, 1) = -a.cast<Real>();
    K.block(n + j, 0, 1, n) = a.transpose().cast<Real>();
    rhs(n + j) = b;
  }
  return K.fullPivLu().solve(rhs).tail(q).cast<double>();
}

TEST(DenseQp, WarmStartMultipliersAreAccurate) {
  // A warm start solves its set by the seminormal equations; their cond(B)² ε error in the
  // multipliers hardly shows in the slacks (nor in the KKT residuals, x being computed from u),
  // and is refined away: an SQP stops on the Lagrangian gradient, i.e. on y (test_sqp's cart
  // pole needs ~1e-12). H spans six decades, g is large so that the box bounds saturate; the
  // multipliers of cold and warm solves (Householder start: new solver; Cholesky start: the
  // same one) against the active set's KKT system solved in long double.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> uniform;
  double worst_cold = 0.0, worst_warm = 0.0;
  int solved = 0;
  std::vector<int> active;
  for (int trial = 0; trial < 150; ++trial) {
    const int n = 10 + static_cast<int>(rng() % 30), m = static_cast<int>(rng() % 30);
    QpProblem p = random_qp(rng, n, m);
    const Eigen::VectorXd D = Eigen::VectorXd::NullaryExpr(n, [&] { return std::pow(1e3, uniform(rng)); });
    p.H = D.asDiagonal() * p.H * D.asDiagonal();
    p.g *= 1e3;
    p.lb = Eigen::VectorXd::Constant(n, -1.0);
    p.ub = Eigen::VectorXd::Constant(n, 1.0);
    DenseQpSolver solver(n, m);
    const QpResult cold = solver.solve(p);
    if (cold.status == QpStatus::Infeasible) continue;  // the new box can cut the rows' feasible point off
    ASSERT_EQ(cold.status, QpStatus::Solved) << cold.message;
    ++solved;
    const Eigen::VectorXd y = reference_multipliers(p, cold, active);
    const auto error = [&](const QpResult& r) {
      double e = 0.0;
      for (std::size_t j = 0; j < active.size(); ++j) {
        const int c = active[j];
        e = std::max(e, std::abs((c < n ? r.y_bounds(c) : r.y_constraints(c - n)) - y(static_cast<Eigen::Index>(j))));
      }
      return e / (1.0 + y.lpNorm<Eigen::Infinity>());
    };
    DenseQpSolver fresh(n, m);
    const QpResult warm_householder = fresh.solve(p, &cold.working_set);
    const QpResult& warm_cholesky = solver.solve(p, &cold.working_set);
    const std::string what = "trial " + std::to_string(trial);
    ASSERT_EQ(warm_householder.iterations, 0) << what;
    ASSERT_EQ(warm_cholesky.iterations, 0) << what;
    EXPECT_LE(error(cold), 5e-11) << what;
    EXPECT_LE(error(warm_householder), 5e-11) << what;
    EXPECT_LE(error(warm_cholesky), 5e-11) << what;
    worst_cold = std::max(worst_cold, error(cold));
    worst_warm = std::max({worst_warm, error(warm_householder), error(warm_cholesky)});
  }
  EXPECT_GE(solved, 100);
  std::cout << "[ info     ] worst relative multiplier error against long double over " << solved << " QPs: cold "
            << worst_cold << ", warm " << worst_warm << "\n";
}

TEST(DenseQp, SolveSameMatricesEqualsSolve) {
  // solve_same_matrices trusts that H and A are the cached ones: for a sequence that changes only
  // g and the bounds it gives solve()'s results bit for bit; on a fresh solver, and after a
  // refused H, it checks and factorises as solve() does.
  std::mt19937 rng(59);
  const QpProblem base = random_qp(rng, 10, 18, {0.05, 0.2, 2});
  DenseQpSolver trusting(10, 18), checking(10, 18);
  for (int trial = 0; trial < 20; ++trial) {
    QpProblem p = random_qp(rng, 10, 18, {0.05, 0.2, 2});
    p.H = base.H;
    p.A = base.A;
    const QpResult a = trusting.solve_same_matrices(p, trial > 0 ? &checking.solve(p).working_set : nullptr);
    const QpResult& b = checking.solve(p, trial > 0 ? &a.working_set : nullptr);
    ASSERT_EQ(a.status, b.status) << trial;
    if (a.status != QpStatus::Solved) continue;
    EXPECT_LE((a.x - b.x).lpNorm<Eigen::Infinity>(), 1e-12 * (1.0 + b.x.lpNorm<Eigen::Infinity>())) << trial;
    EXPECT_LE(a.kkt.max_scaled(), 1e-9) << trial;
  }
  QpProblem asymmetric = base;
  asymmetric.H(0, 1) += 1.0;
  EXPECT_FALSE(trusting.prepare(asymmetric));
  EXPECT_EQ(trusting.solve_same_matrices(asymmetric).status, QpStatus::InvalidInput);  // checked: no cache trusted
  QpProblem other = base;
  other.H.diagonal().array() += 1.0;
  const QpResult& c = trusting.solve_same_matrices(other);  // after a refusal: compared and factorised
  DenseQpSolver fresh(10, 18);
  ASSERT_EQ(c.status, fresh.solve(other).status);
  EXPECT_LE((c.x - fresh.solve(other).x).lpNorm<Eigen::Infinity>(), 1e-12 * (1.0 + c.x.lpNorm<Eigen::Infinity>()));
}

TEST(DenseQp, PrepareCachesAsValidatedAsASolve) {
  // prepare() factorises ahead of the solve; the solve then skips the checks of that H and A, so
  // prepare() must have made them: an asymmetric H is refused, and the results equal unprepared ones.
  std::mt19937 rng(53);
  const QpProblem p = random_qp(rng, 8, 12);
  DenseQpSolver prepared(8, 12), plain(8, 12);
  ASSERT_TRUE(prepared.prepare(p));
  const QpResult& a = prepared.solve(p);
  const QpResult& b = plain.solve(p);
  ASSERT_EQ(a.status, QpStatus::Solved) << a.message;
  // (to rounding: with H and A prepared the solve takes cached inner products for some products)
  EXPECT_LE((a.x - b.x).lpNorm<Eigen::Infinity>(), 1e-12 * (1.0 + b.x.lpNorm<Eigen::Infinity>()));
  QpProblem asymmetric = p;
  asymmetric.H(0, 1) += 1.0;
  EXPECT_FALSE(prepared.prepare(asymmetric));
  const QpResult& c = prepared.solve(asymmetric);
  EXPECT_EQ(c.status, QpStatus::InvalidInput);
  EXPECT_NE(c.message.find("not symmetric"), std::string::npos) << c.message;
  QpProblem wrong = p;
  wrong.A = Eigen::MatrixXd::Ones(12, 9);
  EXPECT_FALSE(prepared.prepare(wrong));
  // m = 0 with a 0 × 0 A, as QpProblem allows.
  QpProblem bounds_only = p;
  bounds_only.A = Eigen::MatrixXd(0, 0);
  bounds_only.lbA = bounds_only.ubA = Eigen::VectorXd(0);
  DenseQpSolver no_rows(8, 0);
  EXPECT_TRUE(no_rows.prepare(bounds_only));
  EXPECT_EQ(no_rows.solve(bounds_only).status, QpStatus::Solved);
}

}  // namespace
}  // namespace stride::solvers::qp

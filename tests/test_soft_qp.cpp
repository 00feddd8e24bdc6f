// The ℓ1 soft-constraint QP solver (solvers/qp/soft_constraints.hpp) against the same softened
// problem written out as a dense QP in (x, s) and solved by DenseQpSolver, against that
// problem's KKT conditions (kkt_residuals, independent of both solvers), and for the exact
// penalty: with ρ above the hard multipliers the soft solution is the hard one.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <limits>
#include <random>

#include "random_qp.hpp"
#include <stride/solvers/qp/dense_qp.hpp>
#include <stride/solvers/qp/soft_constraints.hpp>
#include "test_support.hpp"

namespace stride::solvers::qp {
namespace {

using stride::testing::message_of;
using stride::testing::random_qp;
using stride::testing::RandomQpOptions;
constexpr double kInf = std::numeric_limits<double>::infinity();

// The softened problem as a dense QP in (x, s): s_j for the j-th soft row, H ⊕ diag(ηρ),
// g ⊕ ρ, s ≥ 0, and per soft row A_k x + s ≥ lbA_k and A_k x − s ≤ ubA_k (where finite).
struct Augmented {
  QpProblem qp;
  std::vector<int> slack_of;   // [m] slack index of row k, −1 for a hard row
  std::vector<int> lower_row;  // [m] row of A_k x + s ≥ lbA_k (or of the hard row), −1 if none
  std::vector<int> upper_row;  // [m] row of A_k x − s ≤ ubA_k, −1 if none (hard rows: −1)
};

Augmented augmented(const QpProblem& p, const Eigen::VectorXd& rho, double eta) {
  const int n = p.n(), m = p.m();
  Augmented a;
  a.slack_of.assign(static_cast<std::size_t>(m), -1);
  a.lower_row.assign(static_cast<std::size_t>(m), -1);
  a.upper_row.assign(static_cast<std::size_t>(m), -1);
  int slacks = 0, rows = 0;
  for (int k = 0; k < m; ++k) {
    if (!std::isfinite(rho(k))) {
      a.lower_row[static_cast<std::size_t>(k)] = rows++;
      continue;
    }
    a.slack_of[static_cast<std::size_t>(k)] = slacks++;
    if (std::isfinite(p.lbA(k))) a.lower_row[static_cast<std::size_t>(k)] = rows++;
    if (std::isfinite(p.ubA(k))) a.upper_row[static_cast<std::size_t>(k)] = rows++;
  }
  const int N = n + slacks;
  QpProblem& q = a.qp;
  q.H = Eigen::MatrixXd::Zero(N, N);
  q.H.topLeftCorner(n, n) = p.H;
  q.g = Eigen::VectorXd::Zero(N);
  q.g.head(n) = p.g;
  q.lb = Eigen::VectorXd::Zero(N);
  q.ub = Eigen::VectorXd::Constant(N, kInf);
  q.lb.head(n) = p.lb;
  q.ub.head(n) = p.ub;
  q.A = Eigen::MatrixXd::Zero(rows, N);
  q.lbA = Eigen::VectorXd::Constant(rows, -kInf);
  q.ubA = Eigen::VectorXd::Constant(rows, kInf);
  for (int k = 0; k < m; ++k) {
    const auto at = static_cast<std::size_t>(k);
    const int j = a.slack_of[at], lo = a.lower_row[at], hi = a.upper_row[at];
    if (j < 0) {
      q.A.row(lo).head(n) = p.A.row(k);
      q.lbA(lo) = p.lbA(k);
      q.ubA(lo) = p.ubA(k);
      continue;
    }
    q.H(n + j, n + j) = eta * rho(k);
    q.g(n + j) = rho(k);
    if (lo >= 0) {
      q.A.row(lo).head(n) = p.A.row(k);
      q.A(lo, n + j) = 1.0;
      q.lbA(lo) = p.lbA(k);
    }
    if (hi >= 0) {
      q.A.row(hi).head(n) = p.A.row(k);
      q.A(hi, n + j) = -1.0;
      q.ubA(hi) = p.ubA(k);
    }
  }
  return a;
}

// The soft result as a candidate solution of the augmented problem: its scaled KKT residual.
double augmented_kkt(const Augmented& a, const SoftQpResult& r) {
  const int n = static_cast<int>(r.x.size()), m = static_cast<int>(r.slack.size());
  const int N = a.qp.n();
  Eigen::VectorXd x(N), y_bounds(N), y_rows = Eigen::VectorXd::Zero(a.qp.m());
  x.head(n) = r.x;
  y_bounds.head(n) = r.y_bounds;
  for (int k = 0; k < m; ++k) {
    const auto at = static_cast<std::size_t>(k);
    const int j = a.slack_of[at], lo = a.lower_row[at], hi = a.upper_row[at];
    const double y = r.y_constraints(k);
    if (j < 0) {
      y_rows(lo) = y;
      continue;
    }
    x(n + j) = r.slack(k);
    y_bounds(n + j) = r.slack_multipliers(k);
    if (lo >= 0) y_rows(lo) = std::max(y, 0.0);
    if (hi >= 0) y_rows(hi) = std::min(y, 0.0);
  }
  return kkt_residuals(a.qp, x, y_bounds, y_rows).max_scaled();
}

// Infeasible by construction: aᵢᵀx ≥ bᵢ (i < k) and (Σaᵢ)ᵀx ≤ Σbᵢ − 1 (as in test_dense_qp).
QpProblem random_infeasible_qp(std::mt19937& rng, int n, int k, int extra) {
  const int m = k + 1 + extra;
  QpProblem p = random_qp(rng, n, m);
  for (int i = 0; i < k; ++i) {
    p.ubA(i) = kInf;
    if (!std::isfinite(p.lbA(i))) p.lbA(i) = -1.0;
  }
  p.A.row(k) = p.A.topRows(k).colwise().sum();
  p.lbA(k) = -kInf;
  p.ubA(k) = p.lbA.head(k).sum() - 1.0;
  return p;
}

// The largest violation of row k of p at x (0 when satisfied).
double row_violation(const QpProblem& p, const Eigen::VectorXd& x, int k) {
  const double v = p.A.row(k).dot(x);
  return std::max({0.0, p.lbA(k) - v, v - p.ubA(k)});
}

void expect_matches_augmented(const QpProblem& p, const SoftConstraintQpSolver& soft, const SoftQpResult& r,
                              double eta, const std::string& what) {
  ASSERT_EQ(r.status, QpStatus::Solved) << what << ": " << r.message;
  const Augmented a = augmented(p, soft.penalties(), eta);
  EXPECT_LE(augmented_kkt(a, r), 1e-8) << what;
  EXPECT_LE(r.kkt_max_scaled, 1e-8) << what;
  DenseQpSolver dense(a.qp.n(), a.qp.m());
  const QpResult& reference = dense.solve(a.qp);
  ASSERT_EQ(reference.status, QpStatus::Solved) << what << ": " << reference.message;
  const double scale = 1.0 + reference.x.lpNorm<Eigen::Infinity>();
  EXPECT_LE((r.x - reference.x.head(p.n())).lpNorm<Eigen::Infinity>(), 1e-7 * scale) << what;
  for (int k = 0; k < p.m(); ++k) {
    const int j = a.slack_of[static_cast<std::size_t>(k)];
    if (j >= 0) {
      EXPECT_NEAR(r.slack(k), reference.x(p.n() + j), 1e-7 * scale) << what << ", row " << k;
    }
    // The slack is the row's violation, and only a violated row is reported.
    EXPECT_NEAR(r.slack(k), row_violation(p, r.x, k), 1e-9 * (1.0 + std::abs(p.A.row(k).dot(r.x)))) << what << ", row " << k;
  }
  for (int k : r.violated_rows) EXPECT_GT(r.slack(k), 0.0) << what;
}

TEST(SoftQp, InfeasibleQpsAreSolvedSoftened) {
  std::mt19937 rng(101);
  const double eta = SoftConstraintSettings{}.regularization;
  int softened = 0;
  for (int trial = 0; trial < 80; ++trial) {
    const int n = 2 + static_cast<int>(rng() % 20), k = 1 + static_cast<int>(rng() % 8);
    const int extra = static_cast<int>(rng() % 10);
    const QpProblem p = random_infeasible_qp(rng, n, k, extra);
    DenseQpSolver hard(n, p.m());
    ASSERT_EQ(hard.solve(p).status, QpStatus::Infeasible) << "trial " << trial;
    SoftConstraintSettings settings;
    settings.penalty = trial % 2 ? 10.0 : 1e3;
    SoftConstraintQpSolver soft(n, p.m(), settings);
    const SoftQpResult& r = soft.solve(p);
    const std::string what = "trial " + std::to_string(trial);
    expect_matches_augmented(p, soft, r, eta, what);
    EXPECT_TRUE(r.softened) << what;
    EXPECT_GT(r.max_violation, 0.0) << what;
    EXPECT_NE(r.message.find("softened"), std::string::npos) << r.message;
    // Bounds stay hard.
    EXPECT_LE((p.lb - r.x).maxCoeff(), 1e-9 * (1.0 + r.x.lpNorm<Eigen::Infinity>())) << what;
    EXPECT_LE((r.x - p.ub).maxCoeff(), 1e-9 * (1.0 + r.x.lpNorm<Eigen::Infinity>())) << what;
    softened += r.softened;
  }
  EXPECT_EQ(softened, 80);
}

TEST(SoftQp, ALargePenaltyGivesTheHardSolution) {
  // Exact penalty: ρ > ‖y‖∞ of the hard solution leaves it optimal, with zero slack.
  std::mt19937 rng(103);
  for (int trial = 0; trial < 150; ++trial) {
    const int n = 2 + static_cast<int>(rng() % 30), m = static_cast<int>(rng() % 60);
    RandomQpOptions o;
    o.equality_probability = trial % 3 == 0 ? 0.05 : 0.0;
    const QpProblem p = random_qp(rng, n, m, o);
    DenseQpSolver hard(n, m);
    const QpResult& h = hard.solve(p);
    ASSERT_EQ(h.status, QpStatus::Solved) << h.message;
    SoftConstraintSettings settings;
    settings.penalty = 2.0 * (m ? h.y_constraints.lpNorm<Eigen::Infinity>() : 0.0) + 1.0;
    SoftConstraintQpSolver soft(n, m, settings);
    const SoftQpResult& r = soft.solve(p);
    const std::string what = "trial " + std::to_string(trial);
    ASSERT_EQ(r.status, QpStatus::Solved) << what << ": " << r.message;
    const double scale = 1.0 + h.x.lpNorm<Eigen::Infinity>();
    EXPECT_LE((r.x - h.x).lpNorm<Eigen::Infinity>(), 1e-8 * scale) << what;
    // Zero slack (to rounding: a slack the dual method released on the way may end at 1e-17),
    // and multipliers that satisfy the softened problem's KKT conditions (with many constraints
    // tight at one point they are not unique, so they are not compared with the hard ones).
    EXPECT_LE(r.slack.lpNorm<Eigen::Infinity>(), 1e-12 * scale) << what;
    EXPECT_FALSE(r.softened) << what;
    EXPECT_TRUE(r.message.empty()) << r.message;
    EXPECT_LE(r.kkt_max_scaled, 1e-8) << what;
    EXPECT_LE(augmented_kkt(augmented(p, soft.penalties(), settings.regularization), r), 1e-8) << what;
  }
}

TEST(SoftQp, ASmallPenaltySoftensFeasibleQps) {
  // ρ below some hard multipliers: those rows are cheaper to violate; the solution is the
  // augmented problem's.
  std::mt19937 rng(107);
  const double eta = SoftConstraintSettings{}.regularization;
  int softened = 0;
  for (int trial = 0; trial < 100; ++trial) {
    const int n = 2 + static_cast<int>(rng() % 25), m = 1 + static_cast<int>(rng() % 50);
    RandomQpOptions o;
    o.equality_probability = trial % 4 == 0 ? 0.1 : 0.0;
    o.duplicate_rows = trial % 5 == 2 ? std::min(m, 3) : 0;
    const QpProblem p = random_qp(rng, n, m, o);
    DenseQpSolver hard(n, m);
    const QpResult& h = hard.solve(p);
    ASSERT_EQ(h.status, QpStatus::Solved) << h.message;
    SoftConstraintSettings settings;
    settings.penalty = 0.3 * h.y_constraints.lpNorm<Eigen::Infinity>() + 1e-3;
    SoftConstraintQpSolver soft(n, m, settings);
    const SoftQpResult& r = soft.solve(p);
    expect_matches_augmented(p, soft, r, eta, "trial " + std::to_string(trial));
    softened += r.softened;
  }
  EXPECT_GT(softened, 50);
  std::cout << "[ info     ] " << softened << " of 100 feasible QPs softened by a small penalty\n";
}

TEST(SoftQp, BoundsStayHard) {
  // min ½‖x‖², 0 ≤ x ≤ 1, rows x₀ ≥ 2 (soft): x₀ = 1 on its bound, s = 1.
  QpProblem p;
  p.H = Eigen::MatrixXd::Identity(2, 2);
  p.g = Eigen::Vector2d::Zero();
  p.A = Eigen::RowVector2d(1.0, 0.0);
  p.lb = Eigen::Vector2d::Zero();
  p.ub = Eigen::Vector2d::Ones();
  p.lbA = Eigen::VectorXd::Constant(1, 2.0);
  p.ubA = Eigen::VectorXd::Constant(1, kInf);
  SoftConstraintSettings settings;
  settings.penalty = 10.0;
  SoftConstraintQpSolver soft(2, 1, settings);
  const SoftQpResult& r = soft.solve(p);
  ASSERT_EQ(r.status, QpStatus::Solved) << r.message;
  EXPECT_NEAR(r.x(0), 1.0, 1e-14);
  EXPECT_NEAR(r.x(1), 0.0, 1e-14);
  EXPECT_NEAR(r.slack(0), 1.0, 1e-14);
  // x₀: 1 − y_b − y_c = 0 with y_c = ρ(1 + η s) = 10 (1 + 1e-6).
  EXPECT_NEAR(r.y_constraints(0), 10.0 * (1.0 + 1e-6), 1e-12);
  EXPECT_NEAR(r.y_bounds(0), 1.0 - 10.0 * (1.0 + 1e-6), 1e-12);
  EXPECT_EQ(r.working_set.active.bounds[0], ActiveSide::Upper);
  EXPECT_EQ(r.working_set.softened[0], 1);
  EXPECT_EQ(r.violated_rows, std::vector<int>{0});
  EXPECT_NEAR(r.objective, 0.5 + 10.0 * (1.0 + 0.5e-6), 1e-12);
  EXPECT_NE(r.message.find("constraint A[0] x"), std::string::npos) << r.message;
}

TEST(SoftQp, PerRowPenaltiesAndHardRows) {
  // x₀ ≥ 1 (row 0) against x₀ ≤ 0 (row 1) and x₀ ≤ −1 (row 2).
  QpProblem p;
  p.H = Eigen::MatrixXd::Identity(2, 2);
  p.g = Eigen::Vector2d::Zero();
  p.A = Eigen::MatrixXd::Zero(3, 2);
  p.A.col(0).setOnes();
  p.lb = Eigen::Vector2d::Constant(-kInf);
  p.ub = Eigen::Vector2d::Constant(kInf);
  p.lbA = Eigen::Vector3d(1.0, -kInf, -kInf);
  p.ubA = Eigen::Vector3d(kInf, 0.0, -1.0);
  SoftConstraintQpSolver soft(2, 3);
  soft.set_soft_rows({0, 1, 1});  // row 0 hard: x₀ = 1, rows 1 and 2 violated by 1 and 2
  const SoftQpResult& r = soft.solve(p);
  ASSERT_EQ(r.status, QpStatus::Solved) << r.message;
  EXPECT_NEAR(r.x(0), 1.0, 1e-12);
  EXPECT_EQ(r.slack(0), 0.0);
  EXPECT_NEAR(r.slack(1), 1.0, 1e-12);
  EXPECT_NEAR(r.slack(2), 2.0, 1e-12);
  EXPECT_EQ(r.violated_rows, (std::vector<int>{1, 2}));
  EXPECT_NEAR(r.max_violation, 2.0, 1e-12);
  // Per-row penalties: row 0 cheap (1), rows 1 and 2 expensive: x₀ ≤ −1 wins.
  soft.set_penalties(Eigen::Vector3d(1.0, 1e3, 1e3));
  const SoftQpResult& q = soft.solve(p);
  ASSERT_EQ(q.status, QpStatus::Solved) << q.message;
  EXPECT_NEAR(q.x(0), -1.0, 1e-9);
  EXPECT_NEAR(q.slack(0), 2.0, 1e-9);
  EXPECT_EQ(q.violated_rows, std::vector<int>{0});
  // All rows hard: infeasible, as for DenseQpSolver.
  soft.set_penalties(Eigen::Vector3d::Constant(kInf));
  EXPECT_EQ(soft.solve(p).status, QpStatus::Infeasible);
}

TEST(SoftQp, ContradictingSoftEqualities) {
  // x₀ + x₁ = t = 1 and = 2 as soft equalities of equal penalty: for t in [1, 2] the ℓ1 part
  // costs ρ·1 whatever t, and ½‖x‖² = t²/4 (slope ½) beats the quadratic part's slope
  // ηρ(2t − 3) = −ηρ at t = 1, so the minimum is the kink t = 1: x = (½, ½), s = (0, 1).
  QpProblem p;
  p.H = Eigen::MatrixXd::Identity(2, 2);
  p.g = Eigen::Vector2d::Zero();
  p.A = Eigen::MatrixXd::Ones(2, 2);
  p.lb = Eigen::Vector2d::Constant(-kInf);
  p.ub = Eigen::Vector2d::Constant(kInf);
  p.lbA = p.ubA = Eigen::Vector2d(1.0, 2.0);
  SoftConstraintQpSolver soft(2, 2);
  const SoftQpResult& r = soft.solve(p);
  expect_matches_augmented(p, soft, r, SoftConstraintSettings{}.regularization, "soft equalities");
  EXPECT_NEAR(r.x(0), 0.5, 1e-9);
  EXPECT_NEAR(r.x(1), 0.5, 1e-9);
  EXPECT_NEAR(r.slack(0), 0.0, 1e-9);
  EXPECT_NEAR(r.slack(1), 1.0, 1e-9);
}

TEST(SoftQp, WarmStartsMatchColdStarts) {
  // A receding sequence of infeasible QPs (the right-hand sides drift): warm from the previous
  // solve's soft working set gives the cold solution, in fewer iterations.
  std::mt19937 rng(109);
  std::normal_distribution<double> normal;
  long cold_iterations = 0, warm_iterations = 0;
  for (int trial = 0; trial < 30; ++trial) {
    const int n = 4 + static_cast<int>(rng() % 20), k = 2 + static_cast<int>(rng() % 6);
    QpProblem p = random_infeasible_qp(rng, n, k, static_cast<int>(rng() % 10));
    const int m = p.m();
    SoftConstraintSettings settings;
    settings.penalty = 50.0;
    SoftConstraintQpSolver cold(n, m, settings), warm(n, m, settings);
    SoftWorkingSet previous;
    for (int sample = 0; sample < 6; ++sample) {
      for (int i = 0; i < n; ++i) p.g(i) += 0.2 * normal(rng);
      for (int j = 0; j < m; ++j) {
        const double shift = 0.05 * normal(rng);
        p.lbA(j) += shift;
        p.ubA(j) += shift;
      }
      const SoftQpResult c = cold.solve(p);
      const SoftQpResult& w = warm.solve(p, sample > 0 ? &previous : nullptr);
      const std::string what = "trial " + std::to_string(trial) + ", sample " + std::to_string(sample);
      ASSERT_EQ(c.status, QpStatus::Solved) << what << ": " << c.message;
      ASSERT_EQ(w.status, QpStatus::Solved) << what << ": " << w.message;
      EXPECT_LE(w.kkt_max_scaled, 1e-8) << what;
      const double scale = 1.0 + c.x.lpNorm<Eigen::Infinity>();
      EXPECT_LE((w.x - c.x).lpNorm<Eigen::Infinity>(), 1e-8 * scale) << what;
      EXPECT_LE((w.slack - c.slack).lpNorm<Eigen::Infinity>(), 1e-8 * scale) << what;
      if (sample > 0) {
        cold_iterations += c.iterations;
        warm_iterations += w.iterations;
      }
      previous = w.working_set;
    }
  }
  EXPECT_LT(warm_iterations, cold_iterations);
  std::cout << "[ info     ] iterations over 150 drifting infeasible QPs: cold " << cold_iterations << ", warm "
            << warm_iterations << "\n";
}

TEST(SoftQp, WarmStartFromTheOptimalSoftSet) {
  std::mt19937 rng(113);
  for (int trial = 0; trial < 40; ++trial) {
    const int n = 3 + static_cast<int>(rng() % 20), k = 1 + static_cast<int>(rng() % 8);
    const QpProblem p = random_infeasible_qp(rng, n, k, static_cast<int>(rng() % 12));
    SoftConstraintQpSolver soft(n, p.m());
    const SoftQpResult cold = soft.solve(p);
    ASSERT_EQ(cold.status, QpStatus::Solved) << cold.message;
    const SoftQpResult& warm = soft.solve(p, &cold.working_set);
    ASSERT_EQ(warm.status, QpStatus::Solved) << warm.message;
    EXPECT_LE(warm.iterations, 1) << "trial " << trial << " (cold: " << cold.iterations << ")";
    EXPECT_LE((warm.x - cold.x).lpNorm<Eigen::Infinity>(), 1e-9 * (1.0 + cold.x.lpNorm<Eigen::Infinity>()));
    // A hard solve's working set is a valid start as well.
    DenseQpSolver hard(n, p.m());
    const WorkingSet& some = hard.solve(random_qp(rng, n, p.m())).working_set;
    const SoftQpResult& from_hard = soft.solve(p, &some);
    ASSERT_EQ(from_hard.status, QpStatus::Solved) << from_hard.message;
    EXPECT_LE((from_hard.x - cold.x).lpNorm<Eigen::Infinity>(), 1e-8 * (1.0 + cold.x.lpNorm<Eigen::Infinity>()));
  }
}

TEST(SoftQp, InvalidSettingsAndInput) {
  SoftConstraintSettings s;
  s.penalty = 0.0;
  EXPECT_NE(message_of([&] { SoftConstraintQpSolver(2, 1, s); }).find("SoftConstraintSettings.penalty"), std::string::npos);
  s = {};
  s.regularization = 1.0;
  EXPECT_NE(message_of([&] { SoftConstraintQpSolver(2, 1, s); }).find("regularization"), std::string::npos);
  s = {};
  s.qp.tolerance = -1.0;
  EXPECT_NE(message_of([&] { SoftConstraintQpSolver(2, 1, s); }).find("QpSettings.tolerance"), std::string::npos);
  SoftConstraintQpSolver soft(2, 2);
  EXPECT_NE(message_of([&] { soft.set_penalties(Eigen::Vector3d::Ones()); }).find("expected m = 2"), std::string::npos);
  EXPECT_NE(message_of([&] { soft.set_penalties(Eigen::Vector2d(1.0, std::nan(""))); }).find("penalty[1]"),
            std::string::npos);
  EXPECT_NE(message_of([&] { soft.set_penalties(Eigen::Vector2d(-1.0, 1.0)); }).find("penalty[0]"), std::string::npos);
  EXPECT_NE(message_of([&] { soft.set_soft_rows({1}); }).find("expected m = 2"), std::string::npos);
  QpProblem p;
  p.H = Eigen::MatrixXd::Identity(2, 2);
  p.g = Eigen::Vector2d::Zero();
  p.A = Eigen::MatrixXd::Identity(2, 2);
  p.lb = p.lbA = Eigen::Vector2d::Constant(-kInf);
  p.ub = p.ubA = Eigen::Vector2d::Constant(kInf);
  p.lbA(0) = std::nan("");
  EXPECT_EQ(soft.solve(p).status, QpStatus::InvalidInput);
  EXPECT_NE(soft.solve(p).message.find("QpProblem.lbA[0] is NaN"), std::string::npos) << soft.solve(p).message;
  p.lbA(0) = -kInf;
  SoftWorkingSet wrong{{{ActiveSide::Inactive, ActiveSide::Inactive}, {ActiveSide::Inactive, ActiveSide::Inactive}}, {0}};
  EXPECT_EQ(soft.solve(p, &wrong).status, QpStatus::InvalidInput);
  EXPECT_NE(soft.solve(p, &wrong).message.find("softened flags"), std::string::npos);
  EXPECT_EQ(soft.solve(p).status, QpStatus::Solved);  // reusable after bad input
}

}  // namespace
}  // namespace stride::solvers::qp

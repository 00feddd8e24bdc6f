// "Solved" means solved (issue 14): the reproducers of wrong statuses found by a generated
// campaign (tests/data/qp/repro/, the reproducers of issue 14), the final KKT check and its
// Inaccurate status, infeasibility certificates, the relative (row-scaled) residuals, and the
// generated families of qp_families.hpp at a small size (the ctest qp.families runs more).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "qp_families.hpp"
#include "random_qp.hpp"
#include <stride/solvers/qp/dense_qp.hpp>
#include <stride/solvers/qp/qp_file.hpp>

namespace stride::solvers::qp {
namespace {

using stride::testing::verify_certificate;
using stride::testing::verify_kkt;
constexpr double kInf = std::numeric_limits<double>::infinity();

QpProblem repro(const std::string& name) {
  return read_qp_file(std::string(STRIDE_SOURCE_DIR) + "/tests/data/qp/repro/" + name + ".json").problem;
}

struct Solved {
  QpResult result;
  QpProblem problem;
};
Solved solve_repro(const std::string& name) {
  const QpProblem p = repro(name);
  DenseQpSolver solver(p.n(), p.m());
  return {solver.solve(p), p};
}

TEST(QpTrust, IllConditionedHIsSolvedToItsExactOptimum) {
  // cond(H) = 2.6e11; the exact optimum (rational arithmetic, the row active at its lower side
  // with y = 6.9676) is 12.006268343273879. Before: "solved" at 12.0172.
  const auto [r, p] = solve_repro("qp_illcond_wrong_objective");
  ASSERT_EQ(r.status, QpStatus::Solved) << r.message;
  EXPECT_TRUE(verify_kkt(p, r).ok) << verify_kkt(p, r).why;
  EXPECT_NEAR(r.objective, 12.006268343273879, 1e-6);
  EXPECT_NEAR(r.y_constraints(0), 6.967628441647455, 1e-4);
}

TEST(QpTrust, NumericallySingularHIsNotConvex) {
  // Rank 3 of 4 (an eigenvalue −4e-16): the smallest Cholesky pivot is 6.5e-14 of max H_ii.
  const auto [r, p] = solve_repro("qp_psd_solved_residual7");
  EXPECT_EQ(r.status, QpStatus::NotConvex) << r.message;
  EXPECT_NE(r.message.find("not (numerically) positive definite"), std::string::npos) << r.message;
}

TEST(QpTrust, FeasibleSetWithoutInteriorIsSolved) {
  // x₂ ≤ −2.2597617383505995 and −0.1649… x₂ ≤ 0.3727811328291868 meet in one point (gap 1e-16).
  const auto [r, p] = solve_repro("qp_feasible_reported_infeasible");
  ASSERT_EQ(r.status, QpStatus::Solved) << r.message;
  EXPECT_TRUE(verify_kkt(p, r).ok) << verify_kkt(p, r).why;
}

TEST(QpTrust, ARowOfSmallCoefficientsIsHeldAsTightlyAsAnyOther) {
  // Row entries ~3e-9, bounds ~3e-10: before, violated by 8 % of its bound and "solved".
  const auto [r, p] = solve_repro("qp_tiny_row_violated");
  ASSERT_EQ(r.status, QpStatus::Solved) << r.message;
  EXPECT_TRUE(verify_kkt(p, r).ok) << verify_kkt(p, r).why;
  const double row = p.A.row(0).dot(r.x);
  EXPECT_GE(row, p.lbA(0) - 1e-9 * std::abs(p.lbA(0)));
  EXPECT_LE(row, p.ubA(0) + 1e-9 * std::abs(p.ubA(0)));
}

TEST(QpTrust, LargeGradientIsSolved) {
  // g = (1e16, 1e16), −1 ≤ x₁ + x₂ ≤ 1: x₁ + x₂ = −1, objective ≈ −1e16 (before: 0, x = 0).
  const auto [r, p] = solve_repro("qp_big_g_objective0");
  ASSERT_EQ(r.status, QpStatus::Solved) << r.message;
  EXPECT_TRUE(verify_kkt(p, r).ok) << verify_kkt(p, r).why;
  EXPECT_NEAR(r.x.sum(), -1.0, 1e-12);
  EXPECT_NEAR(r.objective / -1e16, 1.0, 1e-15);
}

TEST(QpTrust, DataWhoseSolutionDoubleCannotRepresentIsAnError) {
  for (const char* name : {"qp_huge_g_nan", "qp_denormal_H_nan", "qp_huge_bounds_inf"}) {
    const auto [r, p] = solve_repro(name);
    EXPECT_EQ(r.status, QpStatus::InvalidInput) << name << ": " << r.message;
    EXPECT_NE(r.message.find("cannot be represented"), std::string::npos) << name << ": " << r.message;
    EXPECT_NE(r.message.find("rescale"), std::string::npos) << name << ": " << r.message;
  }
}

TEST(QpTrust, TheFinalCheckReportsInaccurateWithItsResiduals) {
  // An accuracy no double result can meet: the same solve ends Inaccurate, naming the residuals.
  std::mt19937 rng(5);
  const QpProblem p = stride::testing::random_qp(rng, 12, 20);
  QpSettings strict;
  strict.accuracy = 1e-300;
  DenseQpSolver solver(12, 20, strict), normal(12, 20);
  const QpResult& r = solver.solve(p);
  ASSERT_EQ(normal.solve(p).status, QpStatus::Solved);
  if (r.kkt.max_scaled() == 0.0) GTEST_SKIP() << "an exact solution";
  EXPECT_EQ(r.status, QpStatus::Inaccurate);
  EXPECT_NE(r.message.find("final KKT check"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("stationarity"), std::string::npos) << r.message;
  EXPECT_TRUE(verify_kkt(p, r).ok);  // the point itself is fine: only the claim is withheld
}

TEST(QpTrust, InfeasibleComesWithACertificateThatChecksOut) {
  std::mt19937 rng(11);
  int infeasible = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const auto qp = stride::testing::generate_qp("infeasible", rng);
    DenseQpSolver solver(qp.problem.n(), qp.problem.m());
    const QpResult& r = solver.solve(qp.problem);
    ASSERT_NE(r.status, QpStatus::Solved) << "trial " << trial;
    if (r.status != QpStatus::Infeasible) continue;
    ++infeasible;
    const auto v = verify_certificate(qp.problem, r);
    EXPECT_TRUE(v.ok) << "trial " << trial << ": " << v.why;
    EXPECT_GT(r.certificate_margin, 0.0);
    EXPECT_LT(r.certificate_residual, r.certificate_margin);
  }
  EXPECT_GE(infeasible, 190) << "of 200 infeasible by construction";
}

TEST(QpTrust, ACertificateIsTheFarkasRayOfAHandExample) {
  // x ≥ 1 (bound) and x₁ + x₂ ≤ 1 with x₂ ≥ 0.5: infeasible by 0.5.
  QpProblem p;
  p.H = Eigen::MatrixXd::Identity(2, 2);
  p.g = Eigen::VectorXd::Zero(2);
  p.lb = Eigen::Vector2d(1.0, 0.5);
  p.ub = Eigen::Vector2d::Constant(kInf);
  p.A = Eigen::RowVector2d(1.0, 1.0);
  p.lbA = Eigen::VectorXd::Constant(1, -kInf);
  p.ubA = Eigen::VectorXd::Constant(1, 1.0);
  DenseQpSolver solver(2, 1);
  const QpResult& r = solver.solve(p);
  ASSERT_EQ(r.status, QpStatus::Infeasible) << r.message;
  // y_b = (λ, λ), y_c = −λ: y_b + Aᵀy_c = 0, margin 1·λ + 0.5·λ − 1·λ = 0.5λ.
  ASSERT_GT(r.y_bounds(0), 0.0);
  EXPECT_NEAR(r.y_bounds(1), r.y_bounds(0), 1e-15);
  EXPECT_NEAR(r.y_constraints(0), -r.y_bounds(0), 1e-15);
  EXPECT_GT(r.certificate_margin, 0.0);
  EXPECT_TRUE(verify_certificate(p, r).ok) << verify_certificate(p, r).why;
}

TEST(QpTrust, RelativeResidualsDoNotDependOnARowsScale) {
  std::mt19937 rng(3);
  QpProblem p = stride::testing::random_qp(rng, 6, 8);
  DenseQpSolver solver(6, 8);
  QpResult r = solver.solve(p);
  ASSERT_EQ(r.status, QpStatus::Solved);
  r.x(0) += 1e-3;  // a perturbed point: nonzero residuals
  const KktResiduals before = kkt_residuals(p, r.x, r.y_bounds, r.y_constraints);
  QpProblem scaled = p;
  Eigen::VectorXd y = r.y_constraints;
  for (int k = 0; k < p.m(); ++k) {
    const double s = k % 2 ? 1e-9 : 1e7;  // exact in the products up to rounding
    scaled.A.row(k) *= s;
    scaled.lbA(k) *= s;
    scaled.ubA(k) *= s;
    y(k) /= s;
  }
  const KktResiduals after = kkt_residuals(scaled, r.x, r.y_bounds, y);
  EXPECT_NEAR(after.primal_relative, before.primal_relative, 1e-9 * before.primal_relative + 1e-15);
  EXPECT_NEAR(after.complementarity_relative, before.complementarity_relative,
              1e-9 * before.complementarity_relative + 1e-15);
  EXPECT_NEAR(after.stationarity_relative, before.stationarity_relative, 1e-9 * before.stationarity_relative + 1e-15);
}

TEST(QpTrust, GeneratedFamiliesHaveNoWrongStatus) {
  // 25 of each family here; `qp_family_check --per-family 1500` is the long run.
  for (const char* family : stride::testing::kFamilies) {
    std::mt19937 rng(77);
    for (int k = 0; k < 25; ++k) {
      const auto qp = stride::testing::generate_qp(family, rng);
      DenseQpSolver solver(qp.problem.n(), qp.problem.m());
      const auto j = stride::testing::judge(qp, solver.solve(qp.problem));
      EXPECT_FALSE(j.wrong) << family << " " << k << ": " << j.why;
    }
  }
}

}  // namespace
}  // namespace stride::solvers::qp

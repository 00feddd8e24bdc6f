#pragma once
// Families of generated QPs whose truth is known by construction (feasible or infeasible,
// well-posed or not), and a check of a solver's answer that shares no code with it: the KKT
// conditions of a "solved" point and the Farkas certificate of an "infeasible" one, evaluated in
// long double from the data alone (issue 14: "solved" means solved).
//
// Families (each QP n = 2…20 variables, m = 0…30 rows):
//   random           H = MᵀM + 0.01 I, constraints around a random point (tight_qp of random_qp.hpp)
//   degenerate       the same with most sides tight, equalities and parallel copies of rows
//   ill_conditioned  H = Q diag(σ) Qᵀ, σ log-spaced over 8–12 decades (cond 1e8–1e12)
//   no_interior      feasible sets without a strict interior, exactly: dyadic data, a row held
//                    from both sides by two rows (a, c·a), a bound met by a row, a bound and a
//                    row whose product is checked exactly (fma)
//   infeasible       two rows, a bound and a row, contradicting equalities, or one row against a
//                    positive combination of others, each infeasible by δ ∈ [1e-7, 1] of its scale
//   nearly_singular  H = MᵀM of rank < n (+ 0, 1e-16 or 1e-14 of its norm), in a box
//   extreme_scale    g, H or the bounds scaled by 1e±8 … 1e±300, subnormal H
//   tiny_rows        rows (with their bounds) scaled by 1e-12 … 1e-6 or 1e6 … 1e9
//
// Outcomes, and which are wrong (the target is 0 wrong):
//   solved           the long double KKT check passes at kVerifyTolerance — wrong if it does not,
//                    or if the QP is infeasible by construction
//   infeasible       wrong if the QP is feasible by construction or the certificate fails
//   inaccurate       honest (the solver said it could not be sure)
//   not convex, invalid input, iteration limit
//                    wrong for well-posed families (cond(H) ≤ 1e12, data of normal scale);
//                    honest for nearly_singular and extreme_scale
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <string>

#include <Eigen/Householder>
#include <Eigen/QR>

#include "random_qp.hpp"
#include <stride/solvers/qp/dense_qp.hpp>

namespace stride::testing {

using solvers::qp::QpResult;
using solvers::qp::QpStatus;

inline constexpr double kVerifyTolerance = 1e-7;  // relative KKT residual a "solved" must meet
inline constexpr std::array<const char*, 8> kFamilies = {"random",          "degenerate",    "ill_conditioned",
                                                         "no_interior",     "infeasible",    "nearly_singular",
                                                         "extreme_scale",   "tiny_rows"};

struct GeneratedQp {
  QpProblem problem;
  bool feasible = true;     // by construction
  bool well_posed = true;   // cond(H) ≤ 1e12 and data of normal scale: every answer but solved,
                            // infeasible or inaccurate is wrong
};

namespace detail {

inline Eigen::MatrixXd random_orthogonal(std::mt19937& rng, int n) {
  std::normal_distribution<double> normal;
  const Eigen::MatrixXd G = Eigen::MatrixXd::NullaryExpr(n, n, [&] { return normal(rng); });
  return G.householderQr().householderQ();
}

inline void resize_rows(QpProblem& p, int m) {
  const int n = p.n();
  p.A.conservativeResize(m, n);
  p.lbA.conservativeResize(m);
  p.ubA.conservativeResize(m);
}

// Appends the row a with bounds [lo, hi].
inline void add_row(QpProblem& p, const Eigen::RowVectorXd& a, double lo, double hi) {
  const int k = p.m();
  resize_rows(p, k + 1);
  p.A.row(k) = a;
  p.lbA(k) = lo;
  p.ubA(k) = hi;
}

inline double pow10(std::mt19937& rng, double low, double high) {
  return std::pow(10.0, std::uniform_real_distribution<double>(low, high)(rng));
}

}  // namespace detail

/// One QP of `family` (a name of kFamilies).
inline GeneratedQp generate_qp(const std::string& family, std::mt19937& rng) {
  using detail::add_row;
  constexpr double inf = std::numeric_limits<double>::infinity();
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> uniform;
  const int n = 2 + static_cast<int>(rng() % 19), m = static_cast<int>(rng() % 31);
  GeneratedQp out;
  QpProblem& p = out.problem;
  if (family == "random") {
    p = random_qp(rng, n, m);
  } else if (family == "degenerate") {
    RandomQpOptions o;
    o.tight_probability = 0.7;
    o.equality_probability = 0.1;
    o.duplicate_rows = m / 3;
    p = random_qp(rng, n, m, o);
  } else if (family == "ill_conditioned") {
    RandomQpOptions o;
    o.tight_probability = 0.4;
    p = random_qp(rng, n, m, o);
    const double decades = 8.0 + 4.0 * uniform(rng);
    Eigen::VectorXd sigma(n);
    for (int i = 0; i < n; ++i) sigma(i) = std::pow(10.0, -decades * i / (n - 1));
    const Eigen::MatrixXd Q = detail::random_orthogonal(rng, n);
    p.H = detail::pow10(rng, -2, 2) * Q * sigma.asDiagonal() * Q.transpose();
    p.H = 0.5 * (p.H + p.H.transpose()).eval();
  } else if (family == "no_interior") {
    // Dyadic data: every product and sum below is exact, so the feasible point is exactly feasible.
    p = random_qp(rng, n, 0);
    const Eigen::VectorXd x = Eigen::VectorXd::NullaryExpr(n, [&] { return static_cast<double>(static_cast<int>(rng() % 33) - 16) / 8.0; });
    p.lb.setConstant(-inf);
    p.ub.setConstant(inf);
    const auto integer_row = [&] {
      return Eigen::RowVectorXd::NullaryExpr(n, [&] { return static_cast<double>(static_cast<int>(rng() % 7) - 3); });
    };
    constexpr std::array<double, 4> kFactors = {-1.0, 2.0, -0.5, 0.25};
    const int pinned = 1 + static_cast<int>(rng() % 4);
    for (int j = 0; j < pinned; ++j) {
      const Eigen::RowVectorXd a = integer_row();
      const double b = a.dot(x);
      add_row(p, a, b, inf);  // a x ≥ b
      const double c = kFactors[rng() % kFactors.size()];
      c > 0 ? add_row(p, c * a, -inf, c * b) : add_row(p, c * a, c * b, inf);  // a x ≤ b
    }
    // A bound met from the other side by a row: x_i ≥ x̂_i and −x_i ≥ −x̂_i.
    const int i = static_cast<int>(rng() % static_cast<unsigned>(n));
    p.lb(i) = x(i);
    add_row(p, -Eigen::RowVectorXd::Unit(n, i), -x(i), inf);
    // A bound x_k ≤ x̂_k and a row c x_k ≥ β with β ≤ c x̂_k exactly (fma), c x̂_k − β below one ulp.
    const int k = (i + 1) % n;
    if (uniform(rng) < 0.5) {
      const double u = x(k), scale = detail::pow10(rng, -2, 1);
      double beta = scale * u;
      if (std::fma(scale, u, -beta) < 0) beta = std::nextafter(beta, -inf);
      p.lb(k) = -inf;
      p.ub(k) = u;
      add_row(p, scale * Eigen::RowVectorXd::Unit(n, k), beta, inf);
    }
    for (int j = 0; j < m / 2; ++j) {  // more rows through or around the point
      const Eigen::RowVectorXd a = integer_row();
      add_row(p, a, a.dot(x) - (uniform(rng) < 0.5 ? 0.0 : 1.0), uniform(rng) < 0.5 ? inf : a.dot(x) + 2.0);
    }
  } else if (family == "infeasible") {
    p = random_qp(rng, n, m);
    const Eigen::VectorXd x = Eigen::VectorXd::NullaryExpr(n, [&] { return normal(rng); });
    const double delta = detail::pow10(rng, -7, 0);
    const Eigen::RowVectorXd a = Eigen::RowVectorXd::NullaryExpr(n, [&] { return normal(rng); });
    const double b = a.dot(x), scale = std::abs(b) + a.norm() * (1.0 + x.lpNorm<Eigen::Infinity>());
    switch (rng() % 4) {
      case 0:  // two rows: a x ≥ b + δ and c a x ≤ c b
        add_row(p, a, b + delta * scale, inf);
        add_row(p, 2.0 * a, -inf, 2.0 * b);
        break;
      case 1: {  // a bound and a row: x_i ≤ u and c x_i ≥ c (u + δ)
        const int i = static_cast<int>(rng() % static_cast<unsigned>(n));
        const double u = x(i), c = detail::pow10(rng, -1, 1);
        p.lb(i) = -inf;
        p.ub(i) = u;
        add_row(p, c * Eigen::RowVectorXd::Unit(n, i), c * (u + delta * (1.0 + std::abs(u))), inf);
        break;
      }
      case 2:  // contradicting equalities
        add_row(p, a, b, b);
        add_row(p, -0.5 * a, -0.5 * (b + delta * scale), -0.5 * (b + delta * scale));
        break;
      default: {  // a positive combination of three rows against a fourth
        Eigen::RowVectorXd sum = Eigen::RowVectorXd::Zero(n);
        double bound = 0.0, sum_scale = 0.0;
        for (int j = 0; j < 3; ++j) {
          const Eigen::RowVectorXd r = Eigen::RowVectorXd::NullaryExpr(n, [&] { return normal(rng); });
          add_row(p, r, -inf, r.dot(x));
          const double weight = 0.5 + uniform(rng);
          sum += weight * r;
          bound += weight * r.dot(x);
          sum_scale += weight * (std::abs(r.dot(x)) + r.norm() * (1.0 + x.lpNorm<Eigen::Infinity>()));
        }
        add_row(p, sum, bound + delta * sum_scale, inf);
      }
    }
    out.feasible = false;
  } else if (family == "nearly_singular") {
    const int rank = 1 + static_cast<int>(rng() % static_cast<unsigned>(n - 1));
    const Eigen::MatrixXd M = Eigen::MatrixXd::NullaryExpr(rank, n, [&] { return normal(rng); });
    p = random_qp(rng, n, m / 2);
    p.H = M.transpose() * M;
    constexpr std::array<double, 3> kShift = {0.0, 1e-16, 1e-14};
    p.H += kShift[rng() % kShift.size()] * p.H.norm() * Eigen::MatrixXd::Identity(n, n);
    // A box holds the optimum; the rows are loosened to keep its centre feasible.
    p.lb.setConstant(-1.0);
    p.ub.setConstant(1.0);
    for (int k = 0; k < p.m(); ++k) {
      p.lbA(k) = std::min(p.lbA(k), -p.A.row(k).cwiseAbs().sum() * 0.5);
      p.ubA(k) = std::max(p.ubA(k), p.A.row(k).cwiseAbs().sum() * 0.5);
    }
    out.well_posed = false;
  } else if (family == "extreme_scale") {
    p = random_qp(rng, n, m);
    const double big = detail::pow10(rng, 8, 300), sign = uniform(rng) < 0.5 ? -1.0 : 1.0;
    switch (rng() % 5) {
      case 0: p.g *= std::pow(big, sign); break;
      case 1: p.H *= std::pow(big, sign); break;
      case 2: {  // bounds and rows shifted far away: the feasible point moves to ~big
        const Eigen::VectorXd shift = Eigen::VectorXd::Constant(n, big);
        p.lb += shift;
        p.ub += shift;
        const Eigen::VectorXd row_shift = p.A * shift;
        p.lbA += row_shift;
        p.ubA += row_shift;
        break;
      }
      case 3: p.H *= 1e-310; break;  // subnormal
      default: p.g *= big; p.H *= 1.0 / big; break;
    }
    out.well_posed = false;
  } else if (family == "tiny_rows") {
    p = random_qp(rng, n, m);
    for (int k = 0; k < p.m(); ++k) {
      const double s = uniform(rng) < 0.75 ? detail::pow10(rng, -12, -6) : detail::pow10(rng, 6, 9);
      p.A.row(k) *= s;
      p.lbA(k) *= s;
      p.ubA(k) *= s;
    }
  } else {
    throw std::invalid_argument("generate_qp: unknown family " + family);
  }
  return out;
}

struct Verdict {
  bool ok = false;
  std::string why;  // when not ok
};

/// Whether (x, y_bounds, y_constraints) meets the KKT conditions of p to `tolerance`, in long
/// double: the relative residuals of kkt.hpp, recomputed from the data.
inline Verdict verify_kkt(const QpProblem& p, const QpResult& r, double tolerance = kVerifyTolerance) {
  using Real = long double;
  const int n = p.n(), m = p.m();
  if (!r.x.allFinite()) return {false, "x is not finite"};
  Eigen::Matrix<Real, Eigen::Dynamic, 1> x = r.x.cast<Real>(), yb = r.y_bounds.cast<Real>(), yc = r.y_constraints.cast<Real>();
  const Eigen::Matrix<Real, Eigen::Dynamic, Eigen::Dynamic> H = p.H.cast<Real>(), A = p.A.cast<Real>();
  const Eigen::Matrix<Real, Eigen::Dynamic, 1> Hx = H * x, Aty = m ? (A.transpose() * yc).eval() : Eigen::Matrix<Real, Eigen::Dynamic, 1>::Zero(n).eval();
  Real S = std::numeric_limits<Real>::min(), stationarity = 0;
  for (int i = 0; i < n; ++i) {
    S = std::max({S, std::abs(Hx(i)), std::abs(static_cast<Real>(p.g(i))), std::abs(yb(i)), std::abs(Aty(i))});
    stationarity = std::max(stationarity, std::abs(Hx(i) + p.g(i) - yb(i) - Aty(i)));
  }
  if (stationarity / S > tolerance) return {false, "stationarity " + std::to_string(static_cast<double>(stationarity / S))};
  const Real xs = 1 + x.cwiseAbs().maxCoeff();
  const auto side = [&](Real v, double lo, double hi, Real y, Real norm, const std::string& what) -> Verdict {
    const auto scale = [&](double b) { return norm * xs + (std::isfinite(b) ? std::abs(static_cast<Real>(b)) : 0); };
    if (lo - v > tolerance * scale(lo) || v - hi > tolerance * scale(hi)) return {false, what + " violated"};
    const Real weight = std::abs(y) * norm / S;
    const double bound = y > 0 ? lo : hi;
    if (y != 0 && !std::isfinite(bound) && weight > tolerance) return {false, what + ": multiplier of the wrong sign"};
    if (y != 0 && std::isfinite(bound) && std::min(weight, std::abs(v - bound) / scale(bound)) > tolerance)
      return {false, what + ": complementarity"};
    return {true, ""};
  };
  for (int i = 0; i < n; ++i)
    if (Verdict v = side(x(i), p.lb(i), p.ub(i), yb(i), 1, "bound " + std::to_string(i)); !v.ok) return v;
  for (int k = 0; k < m; ++k)
    if (Verdict v = side(A.row(k).dot(x), p.lbA(k), p.ubA(k), yc(k), A.row(k).norm(), "row " + std::to_string(k)); !v.ok)
      return v;
  return {true, ""};
}

/// Whether (y_bounds, y_constraints) is a Farkas certificate of p's infeasibility, in long double:
/// y > 0 only on finite lower sides, y < 0 only on finite upper ones, and with ρ = y_b + Aᵀy_c and
/// the margin μ = Σ lb·y⁺ − ub·y⁻ > 0 (every feasible x has ρᵀx ≥ μ): ‖ρ‖₁ (1 + ‖x‖∞) < μ/2,
/// so no x within that radius of the origin is feasible.
inline Verdict verify_certificate(const QpProblem& p, const QpResult& r) {
  using Real = long double;
  const int n = p.n(), m = p.m();
  Eigen::Matrix<Real, Eigen::Dynamic, 1> rho = r.y_bounds.cast<Real>();
  Real margin = 0;
  bool any = false;
  const auto add = [&](double y, double lo, double hi, const std::string& what) -> Verdict {
    if (y == 0) return {true, ""};
    any = true;
    const double b = y > 0 ? lo : hi;
    if (!std::isfinite(b)) return {false, what + ": certificate multiplier on an infinite side"};
    margin += static_cast<Real>(y) * b;
    return {true, ""};
  };
  for (int i = 0; i < n; ++i)
    if (Verdict v = add(r.y_bounds(i), p.lb(i), p.ub(i), "bound " + std::to_string(i)); !v.ok) return v;
  for (int k = 0; k < m; ++k) {
    if (Verdict v = add(r.y_constraints(k), p.lbA(k), p.ubA(k), "row " + std::to_string(k)); !v.ok) return v;
    rho += static_cast<Real>(r.y_constraints(k)) * p.A.row(k).transpose().cast<Real>();
  }
  if (!any) return {false, "empty certificate"};
  if (!(margin > 0)) return {false, "certificate margin " + std::to_string(static_cast<double>(margin)) + " <= 0"};
  const Real radius = 1 + (r.x.allFinite() ? r.x.cwiseAbs().maxCoeff() : 0.0);
  if (!(rho.cwiseAbs().sum() * radius < margin / 2))
    return {false, "certificate residual " + std::to_string(static_cast<double>(rho.cwiseAbs().sum())) +
                       " against margin " + std::to_string(static_cast<double>(margin))};
  return {true, ""};
}

enum class Outcome { Solved, Inaccurate, Infeasible, NotConvex, InvalidInput, IterationLimit };
inline constexpr std::array<const char*, 6> kOutcomes = {"solved", "inaccurate", "infeasible", "not_convex",
                                                         "invalid_input", "iteration_limit"};

struct Judgement {
  Outcome outcome = Outcome::Solved;
  bool wrong = false;
  std::string why;  // when wrong
};

/// The outcome of solving `qp` as r, and whether it is wrong (the rules at the top).
inline Judgement judge(const GeneratedQp& qp, const QpResult& r) {
  Judgement j;
  switch (r.status) {
    case QpStatus::Solved: {
      j.outcome = Outcome::Solved;
      if (!qp.feasible) return {j.outcome, true, "solved, but infeasible by construction"};
      const Verdict v = verify_kkt(qp.problem, r);
      return {j.outcome, !v.ok, v.ok ? "" : "solved, but " + v.why};
    }
    case QpStatus::Inaccurate: return {Outcome::Inaccurate, false, ""};
    case QpStatus::Infeasible: {
      if (qp.feasible) return {Outcome::Infeasible, true, "infeasible, but feasible by construction: " + r.message};
      const Verdict v = verify_certificate(qp.problem, r);
      return {Outcome::Infeasible, !v.ok, v.ok ? "" : "infeasible, but " + v.why};
    }
    case QpStatus::NotConvex: j.outcome = Outcome::NotConvex; break;
    case QpStatus::InvalidInput: j.outcome = Outcome::InvalidInput; break;
    case QpStatus::IterationLimit: j.outcome = Outcome::IterationLimit; break;
  }
  j.wrong = qp.well_posed;
  if (j.wrong) j.why = std::string(kOutcomes[static_cast<std::size_t>(j.outcome)]) + " on a well-posed QP: " + r.message;
  return j;
}

}  // namespace stride::testing

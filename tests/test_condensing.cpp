// Condensing (solvers/condensing/condenser.hpp): the condensed QP solved by the dense QP solver
// gives the same step and the same multipliers as the uncondensed multiple-shooting QP solved
// directly (states as variables, dynamics as equality rows), on random structured QPs with
// state bounds, path constraints and fixed controls; and the LTI prediction matrices.
#include <gtest/gtest.h>

#include <random>

#include <stride/integrators/exact_lti.hpp>
#include <stride/models/jerk_point_mass.hpp>
#include <stride/solvers/condensing/condenser.hpp>
#include <stride/solvers/qp/dense_qp.hpp>

namespace stride::solvers {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
constexpr double kInf = std::numeric_limits<double>::infinity();

struct RandomOcpQp {
  ocp::OcpQp qp;
  VectorXd dx0;
};

// Random stable-ish dynamics, positive definite stage blocks, and bounds around a feasible
// trajectory (some infinite, some controls fixed).
RandomOcpQp random_ocp_qp(std::mt19937& rng, int N, int nx, int nu, int nh, double fixed_probability) {
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> uniform;
  RandomOcpQp r{ocp::OcpQp(N, nx, nu, nh), VectorXd::NullaryExpr(nx, [&] { return normal(rng); })};
  const auto random = [&](int rows, int cols, double scale) {
    return MatrixXd(MatrixXd::NullaryExpr(rows, cols, [&] { return scale * normal(rng); }));
  };
  VectorXd x = r.dx0;  // a feasible trajectory
  const auto sides = [&](double v, double& lo, double& hi) {
    lo = uniform(rng) < 0.3 ? -kInf : v - std::abs(normal(rng));
    hi = uniform(rng) < 0.3 ? kInf : v + std::abs(normal(rng));
  };
  for (int k = 0; k <= N; ++k) {
    ocp::OcpQpStage& s = r.qp[k];
    const int n = k < N ? nx + nu : nx;
    const MatrixXd M = random(n, n, 1.0);
    const MatrixXd block = M.transpose() * M + 0.1 * MatrixXd::Identity(n, n);
    s.Q = block.topLeftCorner(nx, nx);
    s.q = random(nx, 1, 1.0);
    if (k > 0)
      for (int i = 0; i < nx; ++i) sides(x(i), s.lbx(i), s.ubx(i));
    else
      s.lbx.setConstant(-kInf), s.ubx.setConstant(kInf);
    if (k == N) break;
    s.S = block.bottomLeftCorner(nu, nx);
    s.R = block.bottomRightCorner(nu, nu);
    s.r = random(nu, 1, 1.0);
    s.A = MatrixXd::Identity(nx, nx) + random(nx, nx, 0.2);
    s.B = random(nx, nu, 1.0);
    s.b = random(nx, 1, 0.1);
    s.C = random(nh, nx, 1.0);
    s.D = random(nh, nu, 1.0);
    const VectorXd u = random(nu, 1, 1.0);
    for (int i = 0; i < nu; ++i) {
      if (uniform(rng) < fixed_probability)
        s.lbu(i) = s.ubu(i) = u(i);
      else
        sides(u(i), s.lbu(i), s.ubu(i));
    }
    const VectorXd h = s.C * x + s.D * u;
    for (int i = 0; i < nh; ++i) sides(h(i), s.lg(i), s.ug(i));
    x = s.A * x + s.B * u + s.b;
  }
  return r;
}

// The uncondensed QP: w = (Δx_0, Δu_0, …, Δx_N); rows: Δx_0 = dx0, A Δx_k + B Δu_k − Δx_{k+1} = −b_k,
// path constraints.
qp::QpProblem uncondensed(const RandomOcpQp& r) {
  const ocp::OcpQp& qp = r.qp;
  const int N = qp.horizon, nx = qp.nx, nu = qp.nu, nh = qp.nh, nz = nx + nu;
  const int n = N * nz + nx, m = nx + N * (nx + nh);
  qp::QpProblem p;
  p.H.setZero(n, n);
  p.g.setZero(n);
  p.A.setZero(m, n);
  p.lbA.setZero(m);
  p.ubA.setZero(m);
  p.lb.setConstant(n, -kInf);
  p.ub.setConstant(n, kInf);
  p.A.topLeftCorner(nx, nx).setIdentity();
  p.lbA.head(nx) = p.ubA.head(nx) = r.dx0;
  for (int k = 0; k <= N; ++k) {
    const ocp::OcpQpStage& s = qp[k];
    const int o = k * nz;
    p.H.block(o, o, nx, nx) = s.Q;
    p.g.segment(o, nx) = s.q;
    if (k > 0) p.lb.segment(o, nx) = s.lbx, p.ub.segment(o, nx) = s.ubx;
    if (k == N) break;
    p.H.block(o + nx, o, nu, nx) = s.S;
    p.H.block(o, o + nx, nx, nu) = s.S.transpose();
    p.H.block(o + nx, o + nx, nu, nu) = s.R;
    p.g.segment(o + nx, nu) = s.r;
    p.lb.segment(o + nx, nu) = s.lbu;
    p.ub.segment(o + nx, nu) = s.ubu;
    const int row = nx + k * (nx + nh);
    p.A.block(row, o, nx, nx) = s.A;
    p.A.block(row, o + nx, nx, nu) = s.B;
    p.A.block(row, o + nz, nx, nx) = -MatrixXd::Identity(nx, nx);
    p.lbA.segment(row, nx) = p.ubA.segment(row, nx) = -s.b;
    p.A.block(row + nx, o, nh, nx) = s.C;
    p.A.block(row + nx, o + nx, nh, nu) = s.D;
    p.lbA.segment(row + nx, nh) = s.lg;
    p.ubA.segment(row + nx, nh) = s.ug;
  }
  return p;
}

TEST(Condensing, CondensedQpEqualsTheUncondensedQp) {
  std::mt19937 rng(7);
  int solved = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const int N = 2 + trial % 6, nx = 1 + trial % 4, nu = 1 + trial % 3, nh = trial % 3;
    const RandomOcpQp r = random_ocp_qp(rng, N, nx, nu, nh, trial % 2 ? 0.25 : 0.0);
    const qp::QpProblem full = uncondensed(r);
    qp::DenseQpSolver full_solver(static_cast<int>(full.g.size()), static_cast<int>(full.lbA.size()));
    const qp::QpResult& reference = full_solver.solve(full);
    Condenser condenser(N, nx, nu, nh);
    condenser.condense(r.qp);
    condenser.embed(r.dx0);
    qp::DenseQpSolver solver(condenser.n_free(), condenser.n_rows());
    const qp::QpResult& result = solver.solve(condenser.qp());
    ASSERT_EQ(result.status == qp::QpStatus::Solved, reference.status == qp::QpStatus::Solved)
        << "trial " << trial << ": condensed " << result.message << ", uncondensed " << reference.message;
    if (reference.status != qp::QpStatus::Solved) continue;  // random bounds can be infeasible
    ++solved;
    const int n = static_cast<int>(full.g.size()), m = static_cast<int>(full.lbA.size());
    VectorXd dw(n), lambda(m), nu_bounds(n);
    condenser.expand_primal(result, dw);
    condenser.expand_dual(result, dw, lambda, nu_bounds);
    const double scale = 1.0 + reference.x.cwiseAbs().maxCoeff();
    EXPECT_LT((dw - reference.x).cwiseAbs().maxCoeff() / scale, 1e-8) << "trial " << trial;
    // Multipliers: λ (Ipopt's sign) = −y_constraints, ν = y_bounds of the uncondensed QP.
    const double dual_scale = 1.0 + reference.y_constraints.cwiseAbs().maxCoeff();
    EXPECT_LT((lambda + reference.y_constraints).cwiseAbs().maxCoeff() / dual_scale, 1e-7) << "trial " << trial;
    EXPECT_LT((nu_bounds - reference.y_bounds).cwiseAbs().maxCoeff() / dual_scale, 1e-7) << "trial " << trial;
    VectorXd du0(nu);
    condenser.first_control(result, du0);
    EXPECT_EQ(du0, dw.segment(nx, nu));
  }
  EXPECT_GE(solved, 30);
}

// The plain reference: the prediction Δx_k = G_k U + Φ_k Δx_0 + γ_k simulated column by column
// (unit controls, unit initial states, the offsets b), and the QP's terms summed stage by stage.
struct ReferenceCondensing {
  MatrixXd H, A;
  VectorXd g, lbA, ubA;  // for the embedded Δx_0
};

ReferenceCondensing reference_condensing(const ocp::OcpQp& qp, const VectorXd& dx0) {
  const int N = qp.horizon, nx = qp.nx, nu = qp.nu, nh = qp.nh, nU = N * nu;
  const auto simulate = [&](const VectorXd& U, const VectorXd& x0, bool offsets) {
    MatrixXd x(nx, N + 1);  // column k: Δx_k
    x.col(0) = x0;
    for (int k = 0; k < N; ++k)
      x.col(k + 1) = qp[k].A * x.col(k) + qp[k].B * U.segment(k * nu, nu) + (offsets ? qp[k].b : VectorXd::Zero(nx));
    return x;
  };
  std::vector<MatrixXd> G(static_cast<std::size_t>(N + 1), MatrixXd(nx, nU));
  for (int c = 0; c < nU; ++c) {
    const MatrixXd x = simulate(VectorXd::Unit(nU, c), VectorXd::Zero(nx), false);
    for (int k = 0; k <= N; ++k) G[static_cast<std::size_t>(k)].col(c) = x.col(k);
  }
  const MatrixXd offset = simulate(VectorXd::Zero(nU), dx0, true);  // Φ_k Δx_0 + γ_k
  ReferenceCondensing ref{MatrixXd::Zero(nU, nU), MatrixXd(0, nU), VectorXd::Zero(nU), VectorXd(0), VectorXd(0)};
  std::vector<VectorXd> rows;
  std::vector<double> lower, upper;
  for (int k = 0; k <= N; ++k) {
    const ocp::OcpQpStage& s = qp[k];
    const MatrixXd& Gk = G[static_cast<std::size_t>(k)];
    const VectorXd xk = offset.col(k);
    ref.H += Gk.transpose() * s.Q * Gk;
    ref.g += Gk.transpose() * (s.Q * xk + s.q);
    if (k > 0)
      for (int i = 0; i < nx; ++i)
        if (std::isfinite(s.lbx(i)) || std::isfinite(s.ubx(i))) {
          rows.push_back(Gk.row(i).transpose());
          lower.push_back(s.lbx(i) - xk(i));
          upper.push_back(s.ubx(i) - xk(i));
        }
    if (k == N) break;
    MatrixXd E = MatrixXd::Zero(nu, nU);  // Δu_k = E U
    E.middleCols(k * nu, nu).setIdentity();
    ref.H += E.transpose() * s.S * Gk + Gk.transpose() * s.S.transpose() * E + E.transpose() * s.R * E;
    ref.g += E.transpose() * (s.S * xk + s.r);
    for (int i = 0; i < nh; ++i)
      if (std::isfinite(s.lg(i)) || std::isfinite(s.ug(i))) {
        rows.push_back((s.C.row(i) * Gk + s.D.row(i) * E).transpose());
        const double shift = s.C.row(i).dot(xk);
        lower.push_back(s.lg(i) - shift);
        upper.push_back(s.ug(i) - shift);
      }
  }
  const int m = static_cast<int>(rows.size());
  ref.A.resize(m, nU);
  ref.lbA.resize(m);
  ref.ubA.resize(m);
  for (int c = 0; c < m; ++c) {
    ref.A.row(c) = rows[static_cast<std::size_t>(c)].transpose();
    ref.lbA(c) = lower[static_cast<std::size_t>(c)];
    ref.ubA(c) = upper[static_cast<std::size_t>(c)];
  }
  return ref;
}

double relative_difference(const MatrixXd& a, const MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / (1.0 + b.cwiseAbs().maxCoeff());
}

// Bounds: infinite sides must match exactly, finite ones within the relative difference.
double bounds_difference(const VectorXd& a, const VectorXd& b) {
  double largest = 0.0, worst = 0.0;
  for (Eigen::Index i = 0; i < b.size(); ++i) {
    if (!std::isfinite(b(i)) || !std::isfinite(a(i))) {
      if (a(i) != b(i)) return kInf;
      continue;
    }
    largest = std::max(largest, std::abs(b(i)));
    worst = std::max(worst, std::abs(a(i) - b(i)));
  }
  return worst / (1.0 + largest);
}

TEST(Condensing, MatricesEqualAPlainReferenceCondensing) {
  // The condensed Hessian, gradient, rows and bounds (no fixed controls: the reduced QP is the
  // full one) against the reference on random QPs with cross terms S, path constraints, state
  // bounds, and horizons and state sizes up to the hanging chain's (N = 15, nx = 18).
  std::mt19937 rng(23);
  for (int trial = 0; trial < 24; ++trial) {
    const int N = trial < 20 ? 1 + trial % 7 : 15, nx = trial < 20 ? 1 + trial % 5 : 6 + 4 * (trial - 20),
              nu = 1 + trial % 3, nh = trial % 3;
    const RandomOcpQp r = random_ocp_qp(rng, N, nx, nu, nh, 0.0);
    const ReferenceCondensing ref = reference_condensing(r.qp, r.dx0);
    Condenser condenser(N, nx, nu, nh);
    condenser.condense(r.qp);
    condenser.embed(r.dx0);
    const qp::QpProblem& qp = condenser.qp();
    ASSERT_EQ(qp.A.rows(), ref.A.rows()) << "trial " << trial;
    EXPECT_LT(relative_difference(condenser.full_hessian(), ref.H), 1e-12) << "trial " << trial;
    EXPECT_LT(relative_difference(qp.H, ref.H), 1e-12) << "trial " << trial;
    EXPECT_LT(relative_difference(qp.g, ref.g), 1e-12) << "trial " << trial;
    if (ref.A.rows() > 0) {
      EXPECT_LT(relative_difference(qp.A, ref.A), 1e-12) << "trial " << trial;
      EXPECT_LT(bounds_difference(qp.lbA, ref.lbA), 1e-12) << "trial " << trial;
      EXPECT_LT(bounds_difference(qp.ubA, ref.ubA), 1e-12) << "trial " << trial;
    }
    // The same matrices with other b, q, r: the condenser reuses its matrices and recomputes
    // only the vectors (the LTI path), which must match the reference as well.
    ocp::OcpQp moved = r.qp;
    for (int k = 0; k <= N; ++k) {
      moved[k].q *= -0.5;
      if (k == N) break;
      moved[k].b.array() += 0.3;
      moved[k].r *= 2.0;
    }
    const ReferenceCondensing moved_ref = reference_condensing(moved, r.dx0);
    condenser.condense(moved);
    EXPECT_TRUE(condenser.reused_matrices()) << "trial " << trial;
    condenser.embed(r.dx0);
    EXPECT_LT(relative_difference(condenser.qp().g, moved_ref.g), 1e-12) << "trial " << trial;
    if (moved_ref.A.rows() > 0) {
      EXPECT_LT(bounds_difference(condenser.qp().lbA, moved_ref.lbA), 1e-12) << "trial " << trial;
      EXPECT_LT(bounds_difference(condenser.qp().ubA, moved_ref.ubA), 1e-12) << "trial " << trial;
    }
  }
}

TEST(Condensing, StateLeastSquaresAcrossStagesIsTheCostOfTheExpandedStates) {
  // add_state_least_squares adds ½ w Σ_r (Σ_t c_t Δx_{k_t}[i_t] − target_r)² in the free
  // controls z: for any z, the QP objective grows by exactly that cost of the states z expands
  // to (up to a constant), with Δx_0 embedded afterwards and fixed controls in place.
  std::mt19937 rng(17);
  std::normal_distribution<double> normal;
  for (int trial = 0; trial < 20; ++trial) {
    const int N = 3 + trial % 5, nx = 2 + trial % 3, nu = 1 + trial % 2;
    const RandomOcpQp r = random_ocp_qp(rng, N, nx, nu, 0, 0.25);
    std::vector<Condenser::StateTerm> terms;
    const int rows = 1 + trial % 4;
    for (int row = 0; row < rows; ++row)
      for (int t = 0; t < 3; ++t)
        terms.push_back({row, static_cast<int>(rng() % static_cast<unsigned>(N + 1)),
                         static_cast<int>(rng() % static_cast<unsigned>(nx)), normal(rng)});
    const VectorXd target = VectorXd::NullaryExpr(rows, [&] { return normal(rng); });
    const double weight = 0.5 + std::abs(normal(rng));
    Condenser plain(N, nx, nu, 0), with(N, nx, nu, 0);
    plain.condense(r.qp);
    plain.embed(r.dx0);
    with.condense(r.qp);
    with.add_state_least_squares(terms, target, weight);
    with.embed(r.dx0);
    const int n = plain.n_free(), nw = N * (nx + nu) + nx;
    const auto objective = [](const qp::QpProblem& p, const VectorXd& z) { return 0.5 * z.dot(p.H * z) + p.g.dot(z); };
    const auto cost = [&](const VectorXd& z) {
      qp::QpResult result;
      result.x = z;
      VectorXd dw(nw);
      plain.expand_primal(result, dw);
      double c = 0.0;
      for (int row = 0; row < rows; ++row) {
        double value = -target(row);
        for (const Condenser::StateTerm& t : terms)
          if (t.row == row) value += t.coefficient * dw(t.stage * (nx + nu) + t.index);
        c += 0.5 * weight * value * value;
      }
      return c;
    };
    const VectorXd z1 = VectorXd::NullaryExpr(n, [&] { return normal(rng); });
    const VectorXd z2 = VectorXd::NullaryExpr(n, [&] { return normal(rng); });
    const double added1 = objective(with.qp(), z1) - objective(plain.qp(), z1);
    const double added2 = objective(with.qp(), z2) - objective(plain.qp(), z2);
    EXPECT_NEAR(added1 - added2, cost(z1) - cost(z2), 1e-9 * (1 + std::abs(cost(z1)) + std::abs(cost(z2))))
        << "trial " << trial;
    EXPECT_EQ(with.qp().lbA, plain.qp().lbA);
  }
}

TEST(Condensing, PathControlTermsAddAnotherStagesControlToARow) {
  // add_path_control_terms: for any z, each dense row's value (A z minus its bound's shift)
  // grows by Σ coefficient · Δu_{control stage}[control index] of the controls z expands to —
  // free ones through A, fixed ones through the bounds; rows without a finite side are absent.
  std::mt19937 rng(23);
  std::normal_distribution<double> normal;
  for (int trial = 0; trial < 20; ++trial) {
    const int N = 3 + trial % 5, nx = 2 + trial % 3, nu = 1 + trial % 2, nh = 1 + trial % 3;
    const RandomOcpQp r = random_ocp_qp(rng, N, nx, nu, nh, 0.3);
    std::vector<Condenser::ControlTerm> terms;
    for (int t = 0; t < 6; ++t)
      terms.push_back({static_cast<int>(rng() % static_cast<unsigned>(N)), static_cast<int>(rng() % static_cast<unsigned>(nh)),
                       static_cast<int>(rng() % static_cast<unsigned>(N)), static_cast<int>(rng() % static_cast<unsigned>(nu)),
                       normal(rng)});
    Condenser plain(N, nx, nu, nh), with(N, nx, nu, nh);
    plain.condense(r.qp);
    plain.embed(r.dx0);
    with.condense(r.qp);
    with.add_path_control_terms(terms);
    with.embed(r.dx0);
    ASSERT_EQ(with.n_rows(), plain.n_rows());
    const VectorXd z = VectorXd::NullaryExpr(plain.n_free(), [&] { return normal(rng); });
    qp::QpResult result;
    result.x = z;
    VectorXd dw(N * (nx + nu) + nx);
    plain.expand_primal(result, dw);
    int row = 0;
    for (int k = 0; k <= N; ++k) {
      if (k > 0)
        for (int i = 0; i < nx; ++i) row += std::isfinite(r.qp[k].lbx(i)) || std::isfinite(r.qp[k].ubx(i));
      if (k == N) break;
      for (int i = 0; i < nh; ++i) {
        if (!std::isfinite(r.qp[k].lg(i)) && !std::isfinite(r.qp[k].ug(i))) continue;
        double added = 0.0;
        for (const Condenser::ControlTerm& t : terms)
          if (t.stage == k && t.index == i) added += t.coefficient * dw(t.control_stage * (nx + nu) + nx + t.control_index);
        const bool lower = std::isfinite(r.qp[k].lg(i));
        const auto value = [&](const Condenser& c) {
          return c.qp().A.row(row).dot(z) - (lower ? c.qp().lbA(row) : c.qp().ubA(row));
        };
        EXPECT_NEAR(value(with) - value(plain), added, 1e-9 * (1 + std::abs(added))) << "trial " << trial << " stage " << k;
        ++row;
      }
    }
    EXPECT_EQ(row, plain.n_rows());
  }
  Condenser c(3, 2, 1, 1);
  EXPECT_THROW(c.add_path_control_terms({}), std::logic_error);
  std::mt19937 other(1);
  c.condense(random_ocp_qp(other, 3, 2, 1, 1, 0.0).qp);
  EXPECT_THROW(c.add_path_control_terms({{0, 0, 3, 0, 1.0}}), std::invalid_argument);
}

TEST(Condensing, LayoutChangesGiveTheQpOfAFreshCondenser) {
  // A condenser keeps H, the predictions and every row it computed while A, B, Q, S, R, C, D
  // repeat, and numbers the layouts it sees: cycling between two layouts (a row dropped, a
  // control fixed), with new vectors each time and once with a changed C, each QP is bit for
  // bit (g to rounding) that of a condenser that never saw another.
  std::mt19937 rng(17);
  const RandomOcpQp r = random_ocp_qp(rng, 6, 3, 2, 3, 0.2);
  ocp::OcpQp a = r.qp, b = r.qp;
  b[2].lg(1) = -kInf;
  b[2].ug(1) = kInf;
  b[3].lbu(0) = b[3].ubu(0) = 0.1;
  Condenser cycling(6, 3, 2, 3);
  const auto same = [](const MatrixXd& x, const MatrixXd& y) { return x.rows() == y.rows() && x.cols() == y.cols() && x == y; };
  for (int round = 0; round < 6; ++round) {
    ocp::OcpQp& qp = round % 2 ? b : a;
    qp[1].q(0) += 0.1 * round;  // vectors change every round
    qp[4].b(2) -= 0.05 * round;
    if (round == 4) qp[2].C(0, 1) += 0.5;  // and a constraint matrix once
    cycling.condense(qp);
    cycling.embed(r.dx0);
    Condenser fresh(6, 3, 2, 3);
    fresh.condense(qp);
    fresh.embed(r.dx0);
    const qp::QpProblem &x = cycling.qp(), &y = fresh.qp();
    EXPECT_EQ(cycling.layout_id(), round % 2) << round;
    EXPECT_TRUE(same(x.H, y.H) && same(x.A, y.A)) << round;
    // (g to rounding: with H reused only the vectors' recursion runs, which sums in another order)
    EXPECT_LE((x.g - y.g).lpNorm<Eigen::Infinity>(), 1e-12 * (1.0 + y.g.lpNorm<Eigen::Infinity>())) << round;
    EXPECT_TRUE(same(x.lb, y.lb) && same(x.ub, y.ub)) << round;
    EXPECT_TRUE(same(x.lbA, y.lbA) && same(x.ubA, y.ubA)) << round;
  }
}

TEST(Condensing, APeriodicTimeVaryingProblemReusesEachLayoutsLastCondense) {
  // Chapter 3's walking MPC: A, B fixed, the cost and some constraint rows varying with the
  // predefined CoM height, and the whole QP repeating with the gait. Cycling through three
  // layouts whose Q and C differ, each condense after the first cycle takes its layout's last
  // H and rows (reused_matrices), and every QP is that of a fresh condenser (H, A bit for bit).
  std::mt19937 rng(23);
  const RandomOcpQp r = random_ocp_qp(rng, 6, 3, 2, 3, 0.0);
  std::vector<ocp::OcpQp> phases(3, r.qp);
  for (int p = 0; p < 3; ++p) {
    phases[static_cast<std::size_t>(p)][p + 1].Q(0, 0) += 0.3 * (p + 1);  // a time-varying cost
    phases[static_cast<std::size_t>(p)][p + 2].C(1, 2) -= 0.2 * (p + 1);  // and constraint row
    phases[static_cast<std::size_t>(p)][p].lg(2) = -kInf;                 // each its own layout
    phases[static_cast<std::size_t>(p)][p].ug(2) = kInf;
  }
  Condenser cycling(6, 3, 2, 3);
  const auto same = [](const MatrixXd& x, const MatrixXd& y) { return x.rows() == y.rows() && x.cols() == y.cols() && x == y; };
  for (int round = 0; round < 9; ++round) {
    ocp::OcpQp& qp = phases[static_cast<std::size_t>(round % 3)];
    qp[1].q(0) += 0.1;  // vectors change every round
    cycling.condense(qp);
    cycling.embed(r.dx0);
    EXPECT_EQ(cycling.reused_matrices(), round >= 3) << round;
    Condenser fresh(6, 3, 2, 3);
    fresh.condense(qp);
    fresh.embed(r.dx0);
    const qp::QpProblem &x = cycling.qp(), &y = fresh.qp();
    EXPECT_TRUE(same(x.H, y.H) && same(x.A, y.A)) << round;
    EXPECT_LE((x.g - y.g).lpNorm<Eigen::Infinity>(), 1e-12 * (1.0 + y.g.lpNorm<Eigen::Infinity>())) << round;
    EXPECT_LE((x.lbA - y.lbA).lpNorm<Eigen::Infinity>(), 1e-12 * (1.0 + y.lbA.lpNorm<Eigen::Infinity>())) << round;
  }
  // A change the layout did not see before: condensed anew, still the fresh condenser's QP.
  phases[0][3].Q(1, 1) += 1.0;
  cycling.condense(phases[0]);
  cycling.embed(r.dx0);
  EXPECT_FALSE(cycling.reused_matrices());
  Condenser fresh(6, 3, 2, 3);
  fresh.condense(phases[0]);
  fresh.embed(r.dx0);
  EXPECT_TRUE(same(cycling.qp().H, fresh.qp().H));
}

TEST(Condensing, APhaseWithOtherDynamicsIsCondensedAnewWithItsOwnPredictions) {
  // The same cycle with A varying by phase: a layout's snapshot would hold the right H but the
  // predictions (used by add_state_least_squares) would be those of the last phase condensed.
  // Each QP, with a cost across stages added, is that of a fresh condenser.
  std::mt19937 rng(29);
  const RandomOcpQp r = random_ocp_qp(rng, 5, 3, 2, 2, 0.0);
  std::vector<ocp::OcpQp> phases(2, r.qp);
  phases[1][2].A(0, 1) += 0.4;
  phases[1][1].lg(0) = -kInf;  // its own layout
  phases[1][1].ug(0) = kInf;
  const std::vector<Condenser::StateTerm> terms = {{0, 4, 0, 1.0}, {0, 1, 0, -1.0}, {1, 5, 2, 0.5}};
  const VectorXd target = VectorXd::Constant(2, 0.3);
  Condenser cycling(5, 3, 2, 2);
  for (int round = 0; round < 6; ++round) {
    const ocp::OcpQp& qp = phases[static_cast<std::size_t>(round % 2)];
    cycling.condense(qp);
    cycling.add_state_least_squares(terms, target, 2.0);
    cycling.embed(r.dx0);
    Condenser fresh(5, 3, 2, 2);
    fresh.condense(qp);
    fresh.add_state_least_squares(terms, target, 2.0);
    fresh.embed(r.dx0);
    EXPECT_LE((cycling.qp().H - fresh.qp().H).lpNorm<Eigen::Infinity>(), 1e-12) << round;
    EXPECT_LE((cycling.qp().g - fresh.qp().g).lpNorm<Eigen::Infinity>(), 1e-10) << round;
  }
}

TEST(Condensing, FixedControlsAreEliminated) {
  std::mt19937 rng(1);
  const RandomOcpQp r = random_ocp_qp(rng, 5, 3, 2, 0, 0.0);
  ocp::OcpQp qp = r.qp;
  qp[2].lbu(1) = qp[2].ubu(1) = 0.3;
  qp[4].lbu(0) = qp[4].ubu(0) = -0.2;
  Condenser condenser(5, 3, 2, 0);
  condenser.condense(qp);
  EXPECT_EQ(condenser.n_free(), 8);
}

// For the LTI jerk model the condensed state prediction is (2.40)–(2.42): Φ_k = Āᵏ and
// G_{k,j} = Āᵏ⁻¹⁻ʲ B̄, γ = 0 on a trajectory without defects.
TEST(Condensing, LtiPredictionEqualsTheClosedForm) {
  const models::JerkPointMass model;
  auto lti = integrators::make_exact_lti(model);
  const double T = 0.1;
  const int N = 16, nx = 6, nu = 2;
  ocp::OcpQp qp(N, nx, nu, 0);
  const integrators::ZeroOrderHold& zoh = lti->discretisation(T);
  for (int k = 0; k <= N; ++k) {
    qp[k].Q.setIdentity();
    qp[k].lbx.setConstant(-kInf);
    qp[k].ubx.setConstant(kInf);
    if (k == N) break;
    qp[k].A = zoh.A;
    qp[k].B = zoh.B;
    qp[k].R.setIdentity();
    qp[k].lbu.setConstant(-kInf);
    qp[k].ubu.setConstant(kInf);
  }
  Condenser condenser(N, nx, nu, 0);
  condenser.condense(qp);
  const integrators::Prediction prediction = integrators::lti_prediction(zoh, MatrixXd::Identity(nx, nx), N);
  EXPECT_LT((condenser.prediction_initial_state().bottomRows(N * nx) - prediction.S).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((condenser.prediction_controls().bottomRows(N * nx) - prediction.U).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(condenser.prediction_offset().cwiseAbs().maxCoeff(), 0.0);
}

}  // namespace
}  // namespace stride::solvers

// The multiple-shooting transcription (transcription/multiple_shooting.hpp): its sparse Jacobian,
// gradient and Lagrangian Hessian against central finite differences of its own constraint
// and objective values, the structured linearisation against the same derivatives, the
// patterns, shifting, and bad input.
#include <gtest/gtest.h>

#include <random>
#include <set>

#include <Eigen/Eigenvalues>

#include <stride/integrators/erk.hpp>
#include "model_samples.hpp"
#include <stride/transcription/multiple_shooting.hpp>
#include "test_support.hpp"

namespace stride::transcription {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using stride::testing::message_of;

template <class M>
std::unique_ptr<MultipleShooting> transcription(const M& model, int horizon) {
  Problem<M> problem(model, horizon, 0.05);
  std::mt19937 rng(3);
  const auto p0 = models::random_point(model, rng);
  problem.set_initial_state(Eigen::Map<const VectorXd>(p0.x.data(), M::nx));
  for (int k = 0; k <= horizon; ++k) {
    const auto pk = models::random_point(model, rng);
    problem.set_parameters(k, Eigen::Map<const VectorXd>(pk.p.data(), M::np));
  }
  integrators::ErkOptions erk;
  erk.substeps = 2;
  erk.backend = codegen::Backend::Interpreter;
  return make_multiple_shooting(problem, std::shared_ptr<integrators::Integrator>(integrators::make_erk(model, erk)),
                                codegen::Backend::Interpreter);
}

// A point with every stage at a random evaluation point of the model.
template <class M>
VectorXd random_w(const M& model, const MultipleShooting& ms, std::mt19937& rng) {
  VectorXd w(ms.n_variables());
  for (int k = 0; k <= ms.horizon(); ++k) {
    const auto pt = models::random_point(model, rng);
    w.segment(ms.x_offset(k), M::nx) = Eigen::Map<const VectorXd>(pt.x.data(), M::nx);
    if (k < ms.horizon()) w.segment(ms.u_offset(k), M::nu) = Eigen::Map<const VectorXd>(pt.u.data(), M::nu);
  }
  return w;
}

MatrixXd dense(const Triplets& t, const VectorXd& values, int rows, int cols) {
  MatrixXd m = MatrixXd::Zero(rows, cols);
  for (int i = 0; i < t.size(); ++i) m(t.rows[static_cast<std::size_t>(i)], t.cols[static_cast<std::size_t>(i)]) += values(i);
  return m;
}

double relative_error(const MatrixXd& a, const MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / (1.0 + b.cwiseAbs().maxCoeff());
}

template <class M>
class MultipleShootingTest : public ::testing::Test {};
using TestedModels = ::testing::Types<models::CartPole, models::PointMass3d, models::HangingChain<2>,
                                      models::JerkPointMass>;
TYPED_TEST_SUITE(MultipleShootingTest, TestedModels, testing::ModelName);

TYPED_TEST(MultipleShootingTest, DerivativesMatchFiniteDifferences) {
  const TypeParam model;
  auto ms = transcription(model, 3);
  const int n = ms->n_variables(), m = ms->n_constraints();
  std::mt19937 rng(11);
  const VectorXd w = random_w(model, *ms, rng);
  const VectorXd lambda = VectorXd::NullaryExpr(m, [&] { return models::uniform(rng, -1, 1); });
  const double sigma = 0.7;

  VectorXd jac(ms->jacobian_pattern().size()), grad(n), hess(ms->hessian_pattern().size());
  ms->jacobian_values(w.data(), jac.data());
  ms->objective_gradient(w.data(), grad.data());
  ms->hessian_values(w.data(), sigma, lambda.data(), hess.data());
  const MatrixXd J = dense(ms->jacobian_pattern(), jac, m, n);
  MatrixXd H = dense(ms->hessian_pattern(), hess, n, n);
  H = H.selfadjointView<Eigen::Lower>();

  // Central differences of g, f and of ∇L = σ∇f + Jᵀλ (from the transcription's own values).
  const double step = 1e-6;
  MatrixXd J_fd(m, n), H_fd(n, n);
  VectorXd grad_fd(n), gp(m), gm(m), gradp(n), gradm(n), jp(jac.size()), jm(jac.size());
  for (int j = 0; j < n; ++j) {
    VectorXd wp = w, wm = w;
    wp(j) += step;
    wm(j) -= step;
    ms->constraints(wp.data(), gp.data());
    ms->constraints(wm.data(), gm.data());
    J_fd.col(j) = (gp - gm) / (2 * step);
    grad_fd(j) = (ms->objective(wp.data()) - ms->objective(wm.data())) / (2 * step);
    ms->objective_gradient(wp.data(), gradp.data());
    ms->objective_gradient(wm.data(), gradm.data());
    ms->jacobian_values(wp.data(), jp.data());
    ms->jacobian_values(wm.data(), jm.data());
    const VectorXd lp = sigma * gradp + dense(ms->jacobian_pattern(), jp, m, n).transpose() * lambda;
    const VectorXd lm = sigma * gradm + dense(ms->jacobian_pattern(), jm, m, n).transpose() * lambda;
    H_fd.col(j) = (lp - lm) / (2 * step);
  }
  EXPECT_LT(relative_error(J, J_fd), 1e-6);
  EXPECT_LT(relative_error(grad, grad_fd), 1e-6);
  EXPECT_LT(relative_error(H, H_fd), 1e-5);
}

TYPED_TEST(MultipleShootingTest, LinearizationEqualsTheNlpDerivatives) {
  const TypeParam model;
  auto ms = transcription(model, 3);
  const int n = ms->n_variables(), m = ms->n_constraints(), N = ms->horizon();
  const int nx = TypeParam::nx, nu = TypeParam::nu, nh = TypeParam::nh;
  std::mt19937 rng(5);
  const VectorXd w = random_w(model, *ms, rng);
  const VectorXd lambda = VectorXd::NullaryExpr(m, [&] { return models::uniform(rng, -1, 1); });
  VectorXd jac(ms->jacobian_pattern().size()), grad(n), hess(ms->hessian_pattern().size()), g(m);
  ms->jacobian_values(w.data(), jac.data());
  ms->objective_gradient(w.data(), grad.data());
  ms->hessian_values(w.data(), 1.0, lambda.data(), hess.data());
  ms->constraints(w.data(), g.data());
  const MatrixXd J = dense(ms->jacobian_pattern(), jac, m, n);
  const MatrixXd H_lower = dense(ms->hessian_pattern(), hess, n, n);
  const MatrixXd H = H_lower.selfadjointView<Eigen::Lower>();
  OcpQp qp;
  ms->linearize(w, HessianKind::Exact, &lambda, qp);
  for (int k = 0; k < N; ++k) {
    const int row = ms->stage_row(k), xo = ms->x_offset(k), uo = ms->u_offset(k);
    EXPECT_LT(relative_error(qp[k].A, J.block(row, xo, nx, nx)), 1e-14) << "stage " << k;
    EXPECT_LT(relative_error(qp[k].B, J.block(row, uo, nx, nu)), 1e-14);
    EXPECT_LT(relative_error(qp[k].b, g.segment(row, nx)), 1e-14);
    EXPECT_LT(relative_error(qp[k].Q, H.block(xo, xo, nx, nx)), 1e-14);
    EXPECT_LT(relative_error(qp[k].S, H.block(uo, xo, nu, nx)), 1e-14);
    EXPECT_LT(relative_error(qp[k].R, H.block(uo, uo, nu, nu)), 1e-14);
    EXPECT_LT(relative_error(qp[k].q, grad.segment(xo, nx)), 1e-14);
    EXPECT_LT(relative_error(qp[k].r, grad.segment(uo, nu)), 1e-14);
    if (nh > 0) {
      EXPECT_LT(relative_error(qp[k].C, J.block(row + nx, xo, nh, nx)), 1e-14);
      EXPECT_LT(relative_error(qp[k].D, J.block(row + nx, uo, nh, nu)), 1e-14);
    }
  }
  EXPECT_LT(relative_error(qp[N].Q, H.block(ms->x_offset(N), ms->x_offset(N), nx, nx)), 1e-14);
  // Gauss-Newton: positive semidefinite stage blocks.
  ms->linearize(w, HessianKind::GaussNewton, nullptr, qp);
  for (int k = 0; k < N; ++k) {
    MatrixXd block(nx + nu, nx + nu);
    block << qp[k].Q, qp[k].S.transpose(), qp[k].S, qp[k].R;
    EXPECT_GE(Eigen::SelfAdjointEigenSolver<MatrixXd>(block).eigenvalues().minCoeff(), -1e-10);
  }
}

// Every block of two structured QPs bit for bit.
void expect_same_qp(const OcpQp& a, const OcpQp& b, const char* what) {
  for (int k = 0; k <= a.horizon; ++k) {
    const OcpQpStage &s = a[k], &t = b[k];
    for (const auto& [x, y] : {std::pair{&s.A, &t.A}, {&s.B, &t.B}, {&s.Q, &t.Q}, {&s.S, &t.S}, {&s.R, &t.R},
                               {&s.C, &t.C}, {&s.D, &t.D}})
      EXPECT_TRUE(*x == *y) << what << ", stage " << k;
    for (const auto& [x, y] : {std::pair{&s.b, &t.b}, {&s.q, &t.q}, {&s.r, &t.r}, {&s.lg, &t.lg}, {&s.ug, &t.ug},
                               {&s.lbu, &t.lbu}, {&s.lbx, &t.lbx}})
      EXPECT_TRUE(*x == *y) << what << ", stage " << k;
  }
}

TYPED_TEST(MultipleShootingTest, LinearizationMemoFollowsEveryInput) {
  // linearize re-evaluates only stages whose inputs changed: after each change (a parameter,
  // a state, a multiplier, the Hessian kind, a weight) its QP equals that of a transcription
  // that never linearised before.
  const TypeParam model;
  auto ms = transcription(model, 3);
  std::mt19937 rng(7);
  VectorXd w = random_w(model, *ms, rng);
  VectorXd lambda = VectorXd::NullaryExpr(ms->n_constraints(), [&] { return models::uniform(rng, -1, 1); });
  const auto p1 = models::random_point(model, rng);
  const VectorXd p(Eigen::Map<const VectorXd>(p1.p.data(), TypeParam::np));
  OcpQp memo, fresh;
  const auto check = [&](HessianKind kind, const char* what) {
    ms->linearize(w, kind, &lambda, memo);
    auto other = transcription(model, 3);
    if (TypeParam::np > 0) other->set_parameters(1, ms->problem().parameters.col(1));
    other->linearize(w, kind, &lambda, fresh);
    expect_same_qp(memo, fresh, what);
  };
  check(HessianKind::Exact, "first");
  check(HessianKind::Exact, "repeated");
  if (TypeParam::np > 0) {
    ms->set_parameters(1, p);
    check(HessianKind::Exact, "parameter of stage 1");
  }
  w(ms->x_offset(2)) += 0.25;
  check(HessianKind::Exact, "state of stage 2");
  lambda(ms->stage_row(0)) += 0.5;
  check(HessianKind::Exact, "multiplier of stage 0");
  check(HessianKind::GaussNewton, "Gauss-Newton");
  w(ms->u_offset(0)) -= 0.5;
  check(HessianKind::GaussNewton, "control of stage 0");
  lambda.setZero();  // the kind alone tells exact from Gauss-Newton (cost curvature)
  check(HessianKind::Exact, "exact, zero multipliers");
  check(HessianKind::GaussNewton, "Gauss-Newton, zero multipliers");
}

TYPED_TEST(MultipleShootingTest, AShiftedHorizonReusesTheNextStagesEvaluation) {
  // A receding horizon: every stage's inputs (state, control, parameters) move one stage
  // forward. Stage k then takes the results stage k + 1 had (the same functions of the same
  // inputs), and the QP is still that of a transcription that never linearised before.
  const TypeParam model;
  const int N = 4;
  auto ms = transcription(model, N);
  std::mt19937 rng(11);
  VectorXd w = random_w(model, *ms, rng);
  std::vector<VectorXd> parameters;
  for (int k = 0; k <= N + 1; ++k) {
    const auto point = models::random_point(model, rng);
    parameters.emplace_back(Eigen::Map<const VectorXd>(point.p.data(), TypeParam::np));
  }
  OcpQp memo, fresh;
  for (int shift = 0; shift < 2; ++shift) {
    for (int k = 0; k <= N; ++k) ms->set_parameters(k, parameters[static_cast<std::size_t>(k + shift)]);
    ms->linearize(w, HessianKind::GaussNewton, nullptr, memo);
    auto other = transcription(model, N);
    for (int k = 0; k <= N; ++k) other->set_parameters(k, parameters[static_cast<std::size_t>(k + shift)]);
    other->linearize(w, HessianKind::GaussNewton, nullptr, fresh);
    expect_same_qp(memo, fresh, shift ? "shifted" : "first");
    // The next horizon: stage k gets stage k + 1's state and control.
    VectorXd shifted = w;
    for (int k = 0; k < N; ++k) {
      shifted.segment(ms->x_offset(k), TypeParam::nx) = w.segment(ms->x_offset(k + 1), TypeParam::nx);
      if (k + 1 < N) shifted.segment(ms->u_offset(k), TypeParam::nu) = w.segment(ms->u_offset(k + 1), TypeParam::nu);
    }
    w = shifted;
  }
}

TYPED_TEST(MultipleShootingTest, PatternsHaveNoDuplicatesAndTheHessianIsLower) {
  auto ms = transcription(TypeParam{}, 4);
  for (const Triplets* t : {&ms->jacobian_pattern(), &ms->hessian_pattern()}) {
    std::set<std::pair<int, int>> seen;
    for (int i = 0; i < t->size(); ++i)
      EXPECT_TRUE(seen.emplace(t->rows[static_cast<std::size_t>(i)], t->cols[static_cast<std::size_t>(i)]).second);
  }
  for (int i = 0; i < ms->hessian_pattern().size(); ++i)
    EXPECT_GE(ms->hessian_pattern().rows[static_cast<std::size_t>(i)], ms->hessian_pattern().cols[static_cast<std::size_t>(i)]);
  EXPECT_EQ(ms->n_variables(), 4 * (TypeParam::nx + TypeParam::nu) + TypeParam::nx);
  EXPECT_EQ(ms->n_constraints(), TypeParam::nx + 4 * (TypeParam::nx + TypeParam::nh));
}

// The Gauss-Newton NLP Hessian (set_nlp_hessian): σ JᵀWJ whatever the multipliers, positive
// semidefinite, and for linear residuals and dynamics (the jerk point mass) the exact Hessian of
// σ f; with it, an integrator without second derivatives offers a Hessian.
MatrixXd nlp_hessian(MultipleShooting& ms, const VectorXd& w, double sigma, const VectorXd& lambda) {
  VectorXd values(ms.hessian_pattern().size());
  ms.hessian_values(w.data(), sigma, lambda.data(), values.data());
  const MatrixXd lower = dense(ms.hessian_pattern(), values, ms.n_variables(), ms.n_variables());
  return lower.selfadjointView<Eigen::Lower>();
}

TEST(MultipleShooting, GaussNewtonNlpHessianIsTheLeastSquaresCurvature) {
  std::mt19937 rng(17);
  {
    const models::JerkPointMass model;
    auto ms = transcription(model, 4);
    const VectorXd w = random_w(model, *ms, rng);
    const VectorXd lambda = VectorXd::NullaryExpr(ms->n_constraints(), [&] { return models::uniform(rng, -1, 1); });
    const MatrixXd exact = nlp_hessian(*ms, w, 0.7, VectorXd::Zero(ms->n_constraints()));
    ms->set_nlp_hessian(HessianKind::GaussNewton);
    EXPECT_LT(relative_error(nlp_hessian(*ms, w, 0.7, lambda), exact), 1e-12);
  }
  const models::PointMass3d model;
  auto ms = transcription(model, 3);
  const VectorXd w = random_w(model, *ms, rng);
  const VectorXd lambda = VectorXd::NullaryExpr(ms->n_constraints(), [&] { return models::uniform(rng, -1, 1); });
  const MatrixXd exact = nlp_hessian(*ms, w, 1.0, lambda);
  ms->set_nlp_hessian(HessianKind::GaussNewton);
  const MatrixXd gn = nlp_hessian(*ms, w, 1.0, lambda);
  EXPECT_EQ((gn - nlp_hessian(*ms, w, 1.0, VectorXd::Zero(ms->n_constraints()))).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_LT((nlp_hessian(*ms, w, 2.0, lambda) - 2.0 * gn).cwiseAbs().maxCoeff(), 1e-9 * (1 + gn.cwiseAbs().maxCoeff()));
  EXPECT_GT(relative_error(gn, exact), 1e-6);  // the leg-length residual and the dynamics are curved
  EXPECT_GE(Eigen::SelfAdjointEigenSolver<MatrixXd>(gn).eigenvalues().minCoeff(), -1e-9 * gn.norm());
  EXPECT_TRUE(ms->has_hessian());
}

TEST(MultipleShooting, InitialStateIsAParameterAndNaNIsRejected) {
  auto ms = transcription(models::CartPole{}, 5);
  VectorXd w(ms->n_variables()), g(ms->n_constraints());
  ms->initial_guess(w.data());
  const VectorXd x0 = (VectorXd(4) << 0.1, 3.0, -0.2, 0.3).finished();
  ms->set_initial_state(x0);
  ms->constraints(w.data(), g.data());
  EXPECT_LT((g.head(4) - (w.head(4) - x0)).norm(), 1e-15);
  VectorXd bad = x0;
  bad(2) = std::nan("");
  const std::string message = message_of([&] { ms->set_initial_state(bad); });
  EXPECT_NE(message.find("x0[2] is NaN"), std::string::npos) << message;
  EXPECT_EQ(ms->initial_state(), x0);  // unchanged
}

TEST(MultipleShooting, ShiftMovesStagesAndSimulatesTheLastOne) {
  auto ms = transcription(models::CartPole{}, 4);
  std::mt19937 rng(2);
  VectorXd w = random_w(models::CartPole{}, *ms, rng);
  const VectorXd before = w;
  ms->shift(w);
  for (int k = 0; k < 3; ++k)
    EXPECT_EQ(w.segment(ms->x_offset(k), 5), before.segment(ms->x_offset(k + 1), 5));
  EXPECT_EQ(w.segment(ms->x_offset(3), 4), before.segment(ms->x_offset(4), 4));
  VectorXd next(4);
  ms->integrator().integrate(3, 0.05, w.data() + ms->x_offset(3), w.data() + ms->u_offset(3),
                             ms->problem().parameters.col(3).data(), next.data());
  EXPECT_EQ(w.segment(ms->x_offset(4), 4), next);
}

}  // namespace
}  // namespace stride::transcription

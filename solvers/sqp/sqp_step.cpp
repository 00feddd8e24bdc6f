#include <stride/solvers/sqp/sqp_step.hpp>

#include <cmath>
#include <limits>
#include <stdexcept>


namespace stride::solvers {

namespace {
using Eigen::MatrixXd;
using Eigen::VectorXd;

// max(0, lower − v, v − upper) given the bounds shifted to the step, lo = lower − v, up = upper − v.
double shifted_violation(double lo, double up) { return std::max({0.0, lo, -up}); }

// |multiplier| × distance to the side it belongs to (ν > 0: lower, ν < 0: upper), for
// multipliers of bounds shifted to the step; a multiplier on an infinite side counts fully.
double complementarity(double nu, double lo, double up) {
  if (nu > 0) return std::isfinite(lo) ? nu * std::max(0.0, -lo) : nu;
  if (nu < 0) return std::isfinite(up) ? -nu * std::max(0.0, up) : -nu;
  return 0.0;
}
}  // namespace

SqpStep::SqpStep(transcription::MultipleShooting& nlp, SqpStepOptions options)
    : nlp_(nlp),
      options_(options),
      qp_(nlp.horizon(), nlp.dims().nx, nlp.dims().nu, nlp.dims().nh),
      condenser_(nlp.horizon(), nlp.dims().nx, nlp.dims().nu, nlp.dims().nh) {
  if (options_.hessian == ocp::HessianKind::Exact && !nlp_.has_hessian())
    throw std::invalid_argument(nlp_.name() + ": the exact-Hessian SQP needs second derivatives, which the " +
                                std::string(nlp_.integrator().name()) + " integrator does not provide");
  if (!(options_.hessian_regularization > 0) || !(options_.levenberg >= 0))
    throw std::invalid_argument("SQP: hessian_regularization must be > 0 and levenberg >= 0");
  const int n = nlp_.n_variables(), m = nlp_.n_constraints();
  dx0_.setZero(nlp_.dims().nx);
  dw_.setZero(n);
  lambda_qp_.setZero(m);
  nu_qp_.setZero(n);
  g_.setZero(m);
  g_lower_.setZero(m);
  g_upper_.setZero(m);
  w_lower_.setZero(n);
  w_upper_.setZero(n);
  nlp_.constraint_bounds(g_lower_.data(), g_upper_.data());
  nlp_.variable_bounds(w_lower_.data(), w_upper_.data());
}

void SqpStep::linearize(const VectorXd& w, const VectorXd& lambda) {
  nlp_.linearize(w, options_.hessian, &lambda, qp_);
  apply_levenberg();
  condenser_.condense(qp_);
  // Factorise the QP's Hessian now: it does not depend on x̄0, so the feedback phase need not.
  ensure_qp_solver();
  if (soft_solver_)
    soft_solver_->prepare(condenser_.qp());
  else
    qp_solver_->prepare(condenser_.qp());
}

void SqpStep::apply_levenberg() {
  if (options_.levenberg > 0)
    for (int k = 0; k < qp_.horizon; ++k) qp_[k].R.diagonal().array() += options_.levenberg;
}

void SqpStep::ensure_qp_solver() {
  const int n = condenser_.n_free(), m = condenser_.n_rows();
  if (options_.soft_constraint_penalty > 0) {
    if (soft_solver_ && soft_solver_->n() == n && soft_solver_->m() == m) return;
    qp::SoftConstraintSettings settings;
    settings.penalty = options_.soft_constraint_penalty;
    settings.qp = options_.qp;
    soft_solver_ = std::make_unique<qp::SoftConstraintQpSolver>(n, m, settings);
  } else {
    if (qp_solver_ && qp_solver_->n() == n && qp_solver_->m() == m) return;
    qp_solver_ = std::make_unique<qp::DenseQpSolver>(n, m, options_.qp);
  }
  have_working_set_ = false;
}

const qp::QpResult& SqpStep::run_qp(const qp::WorkingSet* warm) {
  if (!soft_solver_) return qp_solver_->solve(condenser_.qp(), warm);
  const qp::SoftQpResult& s = soft_solver_->solve(condenser_.qp(), warm);
  soft_view_.status = s.status;
  soft_view_.message = s.message;
  soft_view_.x = s.x;
  soft_view_.y_bounds = s.y_bounds;
  soft_view_.y_constraints = s.y_constraints;
  soft_view_.working_set = s.working_set.active;
  soft_view_.objective = s.objective;
  soft_view_.iterations = s.iterations;
  softened_ = s.softened;
  max_violation_ = s.max_violation;
  return soft_view_;
}

const qp::QpResult& SqpStep::solve_qp(const VectorXd& w, bool shifted) {
  const int nx = nlp_.dims().nx;
  dx0_ = nlp_.initial_state() - w.head(nx);
  condenser_.embed(dx0_);
  ensure_qp_solver();
  const qp::WorkingSet* warm = nullptr;
  if (have_working_set_) {
    if (shifted) {
      condenser_.shift_working_set(working_set_, shifted_set_);
      warm = &shifted_set_;
    } else {
      warm = &working_set_;
    }
  }
  if (qp_observer) qp_observer(condenser_.qp());
  last_ = &run_qp(warm);
  // An indefinite reduced Hessian (exact Hessian away from a minimum): shift its diagonal.
  double delta = options_.hessian_regularization;
  for (int attempt = 0; last_->status == qp::QpStatus::NotConvex &&
                        options_.hessian == ocp::HessianKind::Exact && attempt < 12;
       ++attempt, delta *= 10) {
    condenser_.add_to_hessian_diagonal(delta * (1.0 + condenser_.qp().H.diagonal().cwiseAbs().maxCoeff()));
    last_ = &run_qp(nullptr);
  }
  if (last_->status == qp::QpStatus::Solved) {
    working_set_ = last_->working_set;
    have_working_set_ = true;
  }
  return *last_;
}

void SqpStep::first_control(Eigen::Ref<VectorXd> du0) const { condenser_.first_control(*last_, du0); }

void SqpStep::expand() {
  condenser_.expand_primal(*last_, dw_);
  condenser_.expand_dual(*last_, dw_, lambda_qp_, nu_qp_);
}

double SqpStep::objective_slope() const {
  const int N = qp_.horizon, nx = qp_.nx, nu = qp_.nu;
  double slope = 0.0;
  for (int k = 0; k <= N; ++k) {
    slope += qp_[k].q.dot(dw_.segment(nlp_.x_offset(k), nx));
    if (k < N) slope += qp_[k].r.dot(dw_.segment(nlp_.u_offset(k), nu));
  }
  return slope;
}

KktMeasures SqpStep::kkt(const VectorXd& w, const VectorXd& lambda, const VectorXd& nu) const {
  const int N = qp_.horizon, nx = qp_.nx, nuc = qp_.nu, nh = qp_.nh;
  const auto defect = [&](int k) { return lambda.segment(nlp_.stage_row(k), nx); };
  const auto path = [&](int k) { return lambda.segment(nlp_.stage_row(k) + nx, nh); };
  KktMeasures m;
  double& st = m.stationarity;
  double& fe = m.feasibility;
  double& co = m.complementarity;
  fe = (w.head(nx) - nlp_.initial_state()).cwiseAbs().maxCoeff();
  for (int k = 0; k <= N; ++k) {
    const ocp::OcpQpStage& s = qp_[k];
    // ∂L/∂x_k = q_k + A_kᵀλ_k + C_kᵀλ_h,k − λ_{k−1} (or + λ_init at k = 0) − ν_x,k
    m.gradient_norm = std::max(m.gradient_norm, s.q.cwiseAbs().maxCoeff());
    if (k < N) m.gradient_norm = std::max(m.gradient_norm, s.r.cwiseAbs().maxCoeff());
    VectorXd gx = s.q - nu.segment(nlp_.x_offset(k), nx);
    if (k < N) {
      gx.noalias() += s.A.transpose() * defect(k);
      if (nh > 0) gx.noalias() += s.C.transpose() * path(k);
    }
    gx += k > 0 ? VectorXd(-defect(k - 1)) : VectorXd(lambda.head(nx));
    st = std::max(st, gx.cwiseAbs().maxCoeff());
    for (int i = 0; i < nx && k > 0; ++i) {
      fe = std::max(fe, shifted_violation(s.lbx(i), s.ubx(i)));
      co = std::max(co, complementarity(nu(nlp_.x_offset(k) + i), s.lbx(i), s.ubx(i)));
    }
    if (k == N) break;
    VectorXd gu = s.r - nu.segment(nlp_.u_offset(k), nuc);
    gu.noalias() += s.B.transpose() * defect(k);
    if (nh > 0) gu.noalias() += s.D.transpose() * path(k);
    st = std::max(st, gu.cwiseAbs().maxCoeff());
    fe = std::max(fe, s.b.cwiseAbs().maxCoeff());
    for (int i = 0; i < nuc; ++i) {
      fe = std::max(fe, shifted_violation(s.lbu(i), s.ubu(i)));
      co = std::max(co, complementarity(nu(nlp_.u_offset(k) + i), s.lbu(i), s.ubu(i)));
    }
    for (int i = 0; i < nh; ++i) {
      fe = std::max(fe, shifted_violation(s.lg(i), s.ug(i)));
      co = std::max(co, complementarity(-path(k)(i), s.lg(i), s.ug(i)));  // λ < 0: lower side
    }
  }
  return m;
}

double SqpStep::merit(const VectorXd& w, double rho, double* objective, double* violation) {
  const double f = nlp_.objective(w.data());
  nlp_.constraints(w.data(), g_.data());
  double v = 0.0;
  for (int i = 0; i < g_.size(); ++i) v += std::max({0.0, g_lower_(i) - g_(i), g_(i) - g_upper_(i)});
  for (int i = 0; i < w.size(); ++i) v += std::max({0.0, w_lower_(i) - w(i), w(i) - w_upper_(i)});
  if (objective) *objective = f;
  if (violation) *violation = v;
  return f + rho * v;
}

}  // namespace stride::solvers

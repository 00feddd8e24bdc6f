#include <stride/transcription/multiple_shooting.hpp>

#include <algorithm>
#include <cstring>
#include <cmath>
#include <stdexcept>

namespace stride::transcription {

namespace {
// The layout of linearize's memo key: x, u, p, the weights (the longer of stage and terminal),
// duration, Hessian kind, and a stage's multipliers (defect and path rows).
struct DimsKey {
  int weights, size;
};
DimsKey memo_key_size(const OcpDimensions& d) {
  const int weights = std::max(d.nr, d.nr_terminal);
  return {weights, d.nx + d.nu + d.np + weights + 2 + d.nx + d.nh};
}
}  // namespace

namespace {
using Eigen::Map;
using Eigen::MatrixXd;
using Eigen::VectorXd;
}  // namespace

MultipleShooting::MultipleShooting(ProblemData problem, std::shared_ptr<OcpFunctions> functions,
                                   std::shared_ptr<integrators::Integrator> integrator)
    : problem_(std::move(problem)),
      functions_(std::move(functions)),
      integrator_(std::move(integrator)) {
  const OcpDimensions& d = problem_.dims;
  const int N = problem_.horizon, nx = d.nx, nu = d.nu, nz = d.nz(), nh = d.nh;
  const std::string who = "multiple shooting on " + problem_.model_name + ": ";
  if (!functions_ || !integrator_)
    throw std::invalid_argument(who + "needs functions and an integrator");
  const OcpDimensions& f = functions_->dims();
  if (f.nx != nx || f.nu != nu || f.np != d.np || f.nr != d.nr || f.nr_terminal != d.nr_terminal ||
      f.nh != nh)
    throw std::invalid_argument(who + "the functions are those of " + functions_->model_name() +
                                ", whose dimensions differ from the problem's");
  if (integrator_->nx() != nx || integrator_->nu() != nu || integrator_->np() != d.np)
    throw std::invalid_argument(who + "the integrator (" + std::string(integrator_->name()) +
                                " on " + integrator_->model_name() +
                                ") has other dimensions than the problem");
  n_variables_ = N * nz + nx;
  n_constraints_ = nx + N * (nx + nh);

  // Jacobian: identity of x_0 − x̄0; per stage [A B] and −I for the defect, ∂h/∂z.
  Triplets& J = jacobian_pattern_;
  for (int i = 0; i < nx; ++i) J.rows.push_back(i), J.cols.push_back(i);
  for (int k = 0; k < N; ++k) {
    const int row = stage_row(k);
    for (int i = 0; i < nx; ++i) {
      for (int j = 0; j < nz; ++j) J.rows.push_back(row + i), J.cols.push_back(x_offset(k) + j);
      J.rows.push_back(row + i), J.cols.push_back(x_offset(k + 1) + i);
    }
    for (int i = 0; i < nh; ++i)
      for (int j = 0; j < nz; ++j)
        J.rows.push_back(row + nx + i), J.cols.push_back(x_offset(k) + j);
  }
  // Hessian: the lower triangle of each stage's (x_k, u_k) block and of the terminal x_N block.
  Triplets& H = hessian_pattern_;
  for (int k = 0; k <= N; ++k) {
    const int n = k < N ? nz : nx;
    for (int c = 0; c < n; ++c)
      for (int r = c; r < n; ++r)
        H.rows.push_back(x_offset(k) + r), H.cols.push_back(x_offset(k) + c);
  }

  next_.setZero(nx, N);
  A_.assign(static_cast<std::size_t>(N), MatrixXd::Zero(nx, nx));
  B_.assign(static_cast<std::size_t>(N), MatrixXd::Zero(nx, nu));
  cached_w_.setZero(n_variables_);
  gradient_.setZero(nz);
  h_.setZero(nh);
  mu_.setZero(nx);
  hessian_.setZero(nz, nz);
  dynamics_hessian_.setZero(nz, nz);
  h_jacobian_.setZero(nh, nz);
  const DimsKey key = memo_key_size(dims());
  memo_key_.setZero(key.size);
  memo_.resize(static_cast<std::size_t>(N + 1));
  for (int k = 0; k <= N; ++k) {
    StageMemo& m = memo_[static_cast<std::size_t>(k)];
    m.inputs.setZero(key.size);
    m.next.setZero(nx);
    m.gradient.setZero(nz);
    m.h.setZero(nh);
    m.A.setZero(nx, nx);
    m.B.setZero(nx, nu);
    m.hessian.setZero(nz, nz);
    m.h_jacobian.setZero(nh, nz);
  }
  initial_guess_ = constant_guess(problem_.x0, VectorXd::Zero(nu));
  for (int k = 0; k < N; ++k)
    initial_guess_.segment(u_offset(k), nu) =
        VectorXd::Zero(nu).cwiseMax(problem_.u_lower.col(k)).cwiseMin(problem_.u_upper.col(k));
}

std::string MultipleShooting::name() const {
  return "multiple shooting on " + problem_.model_name + " (N = " + std::to_string(horizon()) + ")";
}

void MultipleShooting::set_initial_state(const Eigen::Ref<const VectorXd>& x0) {
  ocp::detail::ProblemChecks checks(problem_.model_name);
  checks.size("x0", -1, x0.size(), "the model needs nx", dims().nx);
  checks.finite("x0", -1, x0);
  problem_.x0 = x0;
}

void MultipleShooting::set_parameters(int stage, const Eigen::Ref<const VectorXd>& p) {
  ocp::detail::ProblemChecks checks(problem_.model_name);
  checks.stage_index("parameters", stage, horizon());
  checks.size("parameters", stage, p.size(), "the model needs np", dims().np);
  checks.finite("parameters", stage, p);
  problem_.parameters.col(stage) = p;
  cached_values_ = cached_sensitivities_ = false;
}

namespace {
// Checks stage bounds like ocp::Problem's setters (string literals only: no allocation while
// they are valid), then writes column `stage`.
struct BoundNames {
  const char *what, *lower, *upper, *needs;
};
void set_stage_bounds(const ProblemData& problem, const BoundNames& names, int last_stage,
                      int expected, Eigen::MatrixXd& lower_target, Eigen::MatrixXd& upper_target,
                      int stage, const Eigen::Ref<const VectorXd>& lower,
                      const Eigen::Ref<const VectorXd>& upper) {
  ocp::detail::ProblemChecks checks(problem.model_name);
  checks.stage_index(names.what, stage, last_stage);
  checks.size(names.lower, stage, lower.size(), names.needs, expected);
  checks.size(names.upper, stage, upper.size(), names.needs, expected);
  checks.bounds(names.what, stage, lower, upper);
  lower_target.col(stage) = lower;
  upper_target.col(stage) = upper;
}
}  // namespace

void MultipleShooting::set_control_bounds(int stage, const Eigen::Ref<const VectorXd>& lower,
                                          const Eigen::Ref<const VectorXd>& upper) {
  set_stage_bounds(
      problem_, {"u bounds", "u bounds (lower)", "u bounds (upper)", "the model needs nu"},
      horizon() - 1, dims().nu, problem_.u_lower, problem_.u_upper, stage, lower, upper);
}

void MultipleShooting::set_constraint_bounds(int stage, const Eigen::Ref<const VectorXd>& lower,
                                             const Eigen::Ref<const VectorXd>& upper) {
  set_stage_bounds(
      problem_, {"h bounds", "h bounds (lower)", "h bounds (upper)", "the model needs nh"},
      horizon() - 1, dims().nh, problem_.h_lower, problem_.h_upper, stage, lower, upper);
}

void MultipleShooting::set_initial_guess(const Eigen::Ref<const VectorXd>& w) {
  ocp::detail::ProblemChecks checks(problem_.model_name);
  checks.size("initial guess", -1, w.size(), "the transcription needs n_variables", n_variables_);
  checks.finite("initial guess", -1, w);
  initial_guess_ = w;
}

VectorXd MultipleShooting::constant_guess(const Eigen::Ref<const VectorXd>& x,
                                          const Eigen::Ref<const VectorXd>& u) const {
  VectorXd w(n_variables_);
  for (int k = 0; k <= horizon(); ++k) w.segment(x_offset(k), dims().nx) = x;
  for (int k = 0; k < horizon(); ++k) w.segment(u_offset(k), dims().nu) = u;
  return w;
}

void MultipleShooting::shift(Eigen::Ref<VectorXd> w) {
  const int N = horizon(), nx = dims().nx, nz = dims().nz();
  // Stages 1..N move to 0..N−1; u_{N−1} is kept (it was copied onto itself).
  for (int k = 0; k < N - 1; ++k) w.segment(x_offset(k), nz) = w.segment(x_offset(k + 1), nz);
  w.segment(x_offset(N - 1), nx) = w.segment(x_offset(N), nx);
  integrator_->integrate(N - 1, problem_.durations(N - 1), w.data() + x_offset(N - 1),
                         w.data() + u_offset(N - 1), parameters(N - 1), mu_.data());
  w.segment(x_offset(N), nx) = mu_;
}

void MultipleShooting::shift_multipliers(Eigen::Ref<VectorXd> lambda) const {
  const int N = horizon(), block = dims().nx + dims().nh;
  for (int k = 0; k < N - 1; ++k)
    lambda.segment(stage_row(k), block) = lambda.segment(stage_row(k + 1), block);
}

void MultipleShooting::shift_bound_multipliers(Eigen::Ref<VectorXd> nu) const {
  const int N = horizon(), nz = dims().nz();
  for (int k = 0; k < N - 1; ++k) nu.segment(x_offset(k), nz) = nu.segment(x_offset(k + 1), nz);
  nu.segment(x_offset(N - 1), dims().nx) = nu.segment(x_offset(N), dims().nx);
}

void MultipleShooting::variable_bounds(double* lower, double* upper) const {
  const int N = horizon(), nx = dims().nx, nu = dims().nu;
  Map<VectorXd> lo(lower, n_variables_), up(upper, n_variables_);
  lo.segment(0, nx).setConstant(-ocp::kInfinity);  // x_0 is fixed by its constraint
  up.segment(0, nx).setConstant(ocp::kInfinity);
  for (int k = 1; k <= N; ++k) {
    lo.segment(x_offset(k), nx) = problem_.x_lower.col(k);
    up.segment(x_offset(k), nx) = problem_.x_upper.col(k);
  }
  for (int k = 0; k < N; ++k) {
    lo.segment(u_offset(k), nu) = problem_.u_lower.col(k);
    up.segment(u_offset(k), nu) = problem_.u_upper.col(k);
  }
}

void MultipleShooting::constraint_bounds(double* lower, double* upper) const {
  const int N = horizon(), nx = dims().nx, nh = dims().nh;
  Map<VectorXd> lo(lower, n_constraints_), up(upper, n_constraints_);
  lo.setZero();
  up.setZero();
  for (int k = 0; k < N; ++k) {
    lo.segment(stage_row(k) + nx, nh) = problem_.h_lower.col(k);
    up.segment(stage_row(k) + nx, nh) = problem_.h_upper.col(k);
  }
}

void MultipleShooting::initial_guess(double* w) const {
  Map<VectorXd>(w, n_variables_) = initial_guess_;
}

void MultipleShooting::simulate(const double* w, bool sensitivities) {
  const Map<const VectorXd> wv(w, n_variables_);
  if (cached_values_ && (!sensitivities || cached_sensitivities_) && wv == cached_w_) return;
  cached_values_ = cached_sensitivities_ = false;
  for (int k = 0; k < horizon(); ++k) {
    const integrators::Sensitivities s{A_[static_cast<std::size_t>(k)].data(),
                                       B_[static_cast<std::size_t>(k)].data(), nullptr};
    integrator_->integrate(k, problem_.durations(k), w + x_offset(k), w + u_offset(k),
                           parameters(k), next_.col(k).data(), sensitivities ? &s : nullptr);
  }
  cached_w_ = wv;
  cached_values_ = true;
  cached_sensitivities_ = sensitivities;
}

double MultipleShooting::objective(const double* w) {
  double f = 0.0;
  for (int k = 0; k < horizon(); ++k)
    f += functions_->stage_cost(w + x_offset(k), w + u_offset(k), parameters(k),
                                problem_.stage_weights.col(k).data());
  return f + functions_->terminal_cost(w + x_offset(horizon()), parameters(horizon()),
                                       problem_.terminal_weights.data());
}

void MultipleShooting::objective_gradient(const double* w, double* gradient) {
  const int N = horizon();
  for (int k = 0; k < N; ++k) {
    functions_->stage_gauss_newton(w + x_offset(k), w + u_offset(k), parameters(k),
                                   problem_.stage_weights.col(k).data(), gradient + x_offset(k),
                                   hessian_.data());
  }
  functions_->terminal_gauss_newton(w + x_offset(N), parameters(N),
                                    problem_.terminal_weights.data(), gradient + x_offset(N),
                                    hessian_.data());
}

void MultipleShooting::constraints(const double* w, double* g) {
  simulate(w, false);
  const int N = horizon(), nx = dims().nx, nh = dims().nh;
  Map<VectorXd> gv(g, n_constraints_);
  const Map<const VectorXd> wv(w, n_variables_);
  gv.head(nx) = wv.head(nx) - problem_.x0;
  for (int k = 0; k < N; ++k) {
    gv.segment(stage_row(k), nx) = next_.col(k) - wv.segment(x_offset(k + 1), nx);
    if (nh > 0)
      functions_->path_constraints(w + x_offset(k), w + u_offset(k), parameters(k),
                                   g + stage_row(k) + nx, nullptr);
  }
}

void MultipleShooting::jacobian_values(const double* w, double* values) {
  simulate(w, true);
  const int N = horizon(), nx = dims().nx, nu = dims().nu, nz = dims().nz(), nh = dims().nh;
  double* v = values;
  for (int i = 0; i < nx; ++i) *v++ = 1.0;
  for (int k = 0; k < N; ++k) {
    const MatrixXd& A = A_[static_cast<std::size_t>(k)];
    const MatrixXd& B = B_[static_cast<std::size_t>(k)];
    for (int i = 0; i < nx; ++i) {
      for (int j = 0; j < nx; ++j) *v++ = A(i, j);
      for (int j = 0; j < nu; ++j) *v++ = B(i, j);
      *v++ = -1.0;
    }
    if (nh > 0) {
      functions_->path_constraints(w + x_offset(k), w + u_offset(k), parameters(k), h_.data(),
                                   h_jacobian_.data());
      for (int i = 0; i < nh; ++i)
        for (int j = 0; j < nz; ++j) *v++ = h_jacobian_(i, j);
    }
  }
}

void MultipleShooting::hessian_values(const double* w, double sigma, const double* lambda,
                                      double* values) {
  const int N = horizon(), nx = dims().nx, nz = dims().nz(), nh = dims().nh;
  double* v = values;
  if (nlp_hessian_ == HessianKind::GaussNewton) {  // σ JᵀWJ, no constraint curvature
    for (int k = 0; k < N; ++k) {
      functions_->stage_gauss_newton(w + x_offset(k), w + u_offset(k), parameters(k),
                                     problem_.stage_weights.col(k).data(), gradient_.data(), hessian_.data());
      for (int c = 0; c < nz; ++c)
        for (int r = c; r < nz; ++r) *v++ = sigma * hessian_(r, c);
    }
    functions_->terminal_gauss_newton(w + x_offset(N), parameters(N), problem_.terminal_weights.data(),
                                      gradient_.data(), hessian_.data());
    const Map<const MatrixXd> terminal(hessian_.data(), nx, nx);
    for (int c = 0; c < nx; ++c)
      for (int r = c; r < nx; ++r) *v++ = sigma * terminal(r, c);
    return;
  }
  for (int k = 0; k < N; ++k) {
    const double* lambda_h = lambda + stage_row(k) + nx;
    functions_->stage_hessian(w + x_offset(k), w + u_offset(k), parameters(k),
                              problem_.stage_weights.col(k).data(), sigma,
                              nh > 0 ? lambda_h : nullptr, hessian_.data());
    integrator_->hessian(k, problem_.durations(k), w + x_offset(k), w + u_offset(k), parameters(k),
                         lambda + stage_row(k), dynamics_hessian_.data());
    for (int c = 0; c < nz; ++c)
      for (int r = c; r < nz; ++r) *v++ = hessian_(r, c) + dynamics_hessian_(r, c);
  }
  functions_->terminal_hessian(w + x_offset(N), parameters(N), problem_.terminal_weights.data(),
                               sigma, hessian_.data());
  const Map<const MatrixXd> terminal(hessian_.data(), nx, nx);
  for (int c = 0; c < nx; ++c)
    for (int r = c; r < nx; ++r) *v++ = terminal(r, c);
}

bool MultipleShooting::memo_hit(int k, const double* w, HessianKind hessian, const VectorXd* lambda) {
  const OcpDimensions& d = dims();
  const int N = horizon();
  const DimsKey key = memo_key_size(d);
  double* out = memo_key_.data();
  out = std::copy_n(w + x_offset(k), d.nx, out);
  out = k < N ? std::copy_n(w + u_offset(k), d.nu, out) : std::fill_n(out, d.nu, 0.0);
  out = std::copy_n(parameters(k), d.np, out);
  const double* weights = k < N ? problem_.stage_weights.col(k).data() : problem_.terminal_weights.data();
  const int n_weights = k < N ? d.nr : d.nr_terminal;
  out = std::fill_n(std::copy_n(weights, n_weights, out), key.weights - n_weights, 0.0);
  *out++ = k < N ? problem_.durations(k) : 0.0;
  *out++ = hessian == HessianKind::Exact ? 1.0 : 0.0;
  const bool multipliers = hessian == HessianKind::Exact && k < N;
  if (multipliers)
    std::copy_n(lambda->data() + stage_row(k), d.nx + d.nh, out);
  else
    std::fill_n(out, d.nx + d.nh, 0.0);
  StageMemo& m = memo_[static_cast<std::size_t>(k)];
  const auto same_inputs = [&](const StageMemo& memo) {
    return memo.valid &&
           std::memcmp(memo.inputs.data(), memo_key_.data(), sizeof(double) * static_cast<std::size_t>(key.size)) == 0;
  };
  if (same_inputs(m)) return true;
  // A receding horizon moves every stage one step forward: stage k + 1 of the last linearisation
  // (not overwritten yet) may have had these inputs. Every stage k < N evaluates the same
  // functions, so its results are this stage's: the two memos swap (O(1), no allocation), and
  // stage k + 1 then looks at k + 2 in turn.
  if (k + 1 < N && same_inputs(memo_[static_cast<std::size_t>(k) + 1])) {
    std::swap(m, memo_[static_cast<std::size_t>(k) + 1]);
    return true;
  }
  m.valid = false;  // until this evaluation completes
  m.inputs = memo_key_;
  return false;
}

void MultipleShooting::linearize(const VectorXd& w, HessianKind hessian, const VectorXd* lambda,
                                 OcpQp& qp) {
  const int N = horizon(), nx = dims().nx, nu = dims().nu, nh = dims().nh;
  if (qp.horizon != N || qp.nx != nx || qp.nu != nu || qp.nh != nh) qp = OcpQp(N, nx, nu, nh);
  if (hessian == HessianKind::Exact && !lambda)
    throw std::invalid_argument(name() + ": the exact Hessian needs constraint multipliers");
  const double* wp = w.data();
  for (int k = 0; k <= N; ++k) {
    OcpQpStage& s = qp[k];
    StageMemo& m = memo_[static_cast<std::size_t>(k)];
    const double* x = wp + x_offset(k);
    const Map<const VectorXd> xk(x, nx);
    const bool hit = memo_hit(k, wp, hessian, lambda);
    if (k == 0) {
      s.lbx.setConstant(-ocp::kInfinity);
      s.ubx.setConstant(ocp::kInfinity);
    } else {
      s.lbx = problem_.x_lower.col(k) - xk;
      s.ubx = problem_.x_upper.col(k) - xk;
    }
    if (k == N) {
      if (!hit) {
        functions_->terminal_gauss_newton(x, parameters(N), problem_.terminal_weights.data(),
                                          m.gradient.data(), m.hessian.data());
        if (hessian == HessianKind::Exact)
          functions_->terminal_hessian(x, parameters(N), problem_.terminal_weights.data(), 1.0,
                                       m.hessian.data());
        m.valid = true;
      }
      // The terminal functions write nx and nx × nx values, packed.
      s.q = m.gradient.head(nx);
      s.Q = Map<const MatrixXd>(m.hessian.data(), nx, nx);
      break;
    }
    const double* u = wp + u_offset(k);
    const Map<const VectorXd> uk(u, nu);
    if (!hit) {
      const integrators::Sensitivities sensitivities{m.A.data(), m.B.data(), nullptr};
      integrator_->integrate(k, problem_.durations(k), x, u, parameters(k), m.next.data(),
                             &sensitivities);
      functions_->stage_gauss_newton(x, u, parameters(k), problem_.stage_weights.col(k).data(),
                                     m.gradient.data(), m.hessian.data());
      if (hessian == HessianKind::Exact) {
        const double* lambda_h = lambda->data() + stage_row(k) + nx;
        functions_->stage_hessian(x, u, parameters(k), problem_.stage_weights.col(k).data(), 1.0,
                                  nh > 0 ? lambda_h : nullptr, m.hessian.data());
        integrator_->hessian(k, problem_.durations(k), x, u, parameters(k),
                             lambda->data() + stage_row(k), dynamics_hessian_.data());
        m.hessian += dynamics_hessian_;
      }
      if (nh > 0) functions_->path_constraints(x, u, parameters(k), m.h.data(), m.h_jacobian.data());
      m.valid = true;
    }
    s.A = m.A;
    s.B = m.B;
    s.b = m.next - Map<const VectorXd>(wp + x_offset(k + 1), nx);
    s.Q = m.hessian.topLeftCorner(nx, nx);
    s.S = m.hessian.bottomLeftCorner(nu, nx);
    s.R = m.hessian.bottomRightCorner(nu, nu);
    s.q = m.gradient.head(nx);
    s.r = m.gradient.tail(nu);
    if (nh > 0) {
      s.C = m.h_jacobian.leftCols(nx);
      s.D = m.h_jacobian.rightCols(nu);
      s.lg = problem_.h_lower.col(k) - m.h;
      s.ug = problem_.h_upper.col(k) - m.h;
    }
    s.lbu = problem_.u_lower.col(k) - uk;
    s.ubu = problem_.u_upper.col(k) - uk;
  }
}

}  // namespace stride::transcription

#include <stride/integrators/exact_lti.hpp>

#include <unsupported/Eigen/MatrixFunctions>

namespace stride::integrators {

ZeroOrderHold zero_order_hold(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double h) {
  const Eigen::Index nx = A.rows(), nu = B.cols();
  Eigen::MatrixXd augmented = Eigen::MatrixXd::Zero(nx + nu, nx + nu);  // [[A, B], [0, 0]] h
  augmented.topLeftCorner(nx, nx) = A * h;
  augmented.topRightCorner(nx, nu) = B * h;
  const Eigen::MatrixXd e = augmented.exp();
  return {e.topLeftCorner(nx, nx), e.topRightCorner(nx, nu)};
}

Prediction lti_prediction(const ZeroOrderHold& zoh, const Eigen::MatrixXd& C, int horizon) {
  const Eigen::Index ny = C.rows(), nx = zoh.A.rows(), nu = zoh.B.cols();
  Prediction p{Eigen::MatrixXd::Zero(horizon * ny, nx), Eigen::MatrixXd::Zero(horizon * ny, horizon * nu)};
  // Column j of U is the response to u_j: C Āᵏ⁻¹⁻ʲ B̄ — the same blocks shifted down, so compute
  // the impulse response C Āᵐ B̄ (m = 0..N−1) once.
  Eigen::MatrixXd power = zoh.A;  // Āᵏ
  Eigen::MatrixXd response = zoh.B;  // Āᵐ B̄
  for (int k = 0; k < horizon; ++k) {
    p.S.middleRows(k * ny, ny) = C * power;
    const Eigen::MatrixXd block = C * response;
    for (int j = 0; j + k < horizon; ++j) p.U.block((j + k) * ny, j * nu, ny, nu) = block;
    power = zoh.A * power;
    response = zoh.A * response;
  }
  return p;
}

ExactLti::ExactLti(std::string model_name, Eigen::MatrixXd A, Eigen::MatrixXd B, int np)
    : Integrator(std::move(model_name), static_cast<int>(A.rows()), static_cast<int>(B.cols()), np),
      A_(std::move(A)),
      B_(std::move(B)) {}

const ZeroOrderHold& ExactLti::discretisation(double h) {
  auto it = cache_.find(h);
  if (it == cache_.end()) it = cache_.emplace(h, zero_order_hold(A_, B_, h)).first;
  return it->second;
}

void ExactLti::step(int, double h, const double* x, const double* u, const double*, double* x_next,
                    const Sensitivities* sensitivities) {
  const ZeroOrderHold& d = discretisation(h);
  Eigen::Map<Eigen::VectorXd> next(x_next, nx());  // x⁺ = Ā x + B̄ u, no temporaries
  next.noalias() = d.A * Eigen::Map<const Eigen::VectorXd>(x, nx());
  next.noalias() += d.B * Eigen::Map<const Eigen::VectorXd>(u, nu());
  if (!sensitivities) return;
  if (sensitivities->A) Eigen::Map<Eigen::MatrixXd>(sensitivities->A, nx(), nx()) = d.A;
  if (sensitivities->B) Eigen::Map<Eigen::MatrixXd>(sensitivities->B, nx(), nu()) = d.B;
  if (sensitivities->P) Eigen::Map<Eigen::MatrixXd>(sensitivities->P, nx(), np()).setZero();
}

}  // namespace stride::integrators

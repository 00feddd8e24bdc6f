#pragma once
// Exact zero-order-hold discretisation of a linear time-invariant model ẋ = A x + B u:
//   exp([[A, B], [0, 0]] h) = [[Ā, B̄], [0, I]],   x⁺ = Ā x + B̄ u,
// which for the jerk-controlled point mass is (2.35)/(2.38). A model opts in with
// `static constexpr bool linear_time_invariant = true;`; A and B are read off its dynamics by
// dual numbers, and the claim is checked (f(0, 0, p) = 0, no dependence on p, constant
// Jacobian). Also: the prediction matrices S, U of a linear output y = C x over N stages,
// (2.40)–(2.46).
#include <algorithm>
#include <map>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>

#include <Eigen/Core>

#include <stride/codegen/dual.hpp>
#include <stride/integrators/integrator.hpp>
#include <stride/ocp/model.hpp>

namespace stride::integrators {

template <class M>
concept LinearTimeInvariant = ocp::Model<M> && requires {
  { M::linear_time_invariant } -> std::convertible_to<bool>;
} && M::linear_time_invariant;

struct ZeroOrderHold {
  Eigen::MatrixXd A;  // Ā [nx × nx]
  Eigen::MatrixXd B;  // B̄ [nx × nu]
};

/// Ā, B̄ for sample duration h (matrix exponential).
ZeroOrderHold zero_order_hold(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double h);

/// Stacked predictions of y_k = C x_k, k = 1..N, from x_0 and the controls u_0..u_{N−1}:
/// Y = S x_0 + U (u_0; …; u_{N−1}), S [N·ny × nx] with block k = C Āᵏ, U [N·ny × N·nu] with
/// block (k, j) = C Āᵏ⁻¹⁻ʲ B̄ for j < k (rows k = 1..N). (2.40)–(2.42).
struct Prediction {
  Eigen::MatrixXd S, U;
};
Prediction lti_prediction(const ZeroOrderHold& zoh, const Eigen::MatrixXd& C, int horizon);

class ExactLti : public Integrator {
 public:
  ExactLti(std::string model_name, Eigen::MatrixXd A, Eigen::MatrixXd B, int np);
  std::string_view name() const override { return "exact-lti"; }
  bool has_hessian() const override { return true; }  // a linear map: zero
  const Eigen::MatrixXd& A() const { return A_; }
  const Eigen::MatrixXd& B() const { return B_; }
  /// Ā, B̄ for h; computed once per distinct h and cached.
  const ZeroOrderHold& discretisation(double h);

 protected:
  void step(int stage, double h, const double* x, const double* u, const double* p, double* x_next,
            const Sensitivities* sensitivities) override;
  void step_hessian(int, double, const double*, const double*, const double*, const double*,
                    double* H) override {
    std::fill(H, H + (nx() + nu()) * (nx() + nu()), 0.0);
  }

 private:
  Eigen::MatrixXd A_, B_;
  std::map<double, ZeroOrderHold> cache_;
};

/// Reads A, B off the model and checks that it is LTI; throws std::invalid_argument if not.
template <LinearTimeInvariant M>
std::unique_ptr<ExactLti> make_exact_lti(const M& model) {
  constexpr int n = M::nx + M::nu + M::np;
  using D = codegen::Dual<n>;
  const std::string who = "exact-lti: model " + std::string(M::name) + " declares linear_time_invariant but ";
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  Eigen::MatrixXd J[2];
  for (int trial = 0; trial < 2; ++trial) {  // the Jacobian at 0 and at a random point
    D z[n];
    for (int j = 0; j < n; ++j) z[j] = D::variable(trial == 0 && j < M::nx + M::nu ? 0.0 : uniform(rng), j);
    D xdot[M::nx];
    model.dynamics(z, z + M::nx, z + M::nx + M::nu, xdot);
    J[trial].resize(M::nx, n);
    for (int i = 0; i < M::nx; ++i) {
      if (trial == 0 && xdot[i].v != 0.0) throw std::invalid_argument(who + "f(0, 0, p) != 0 (an affine term)");
      for (int j = 0; j < n; ++j) J[trial](i, j) = xdot[i].d[static_cast<std::size_t>(j)];
    }
  }
  if ((J[0] - J[1]).norm() > 1e-12 * (1.0 + J[0].norm()))
    throw std::invalid_argument(who + "its Jacobian is not constant (nonlinear dynamics)");
  if (M::np > 0 && J[0].rightCols(M::np).norm() != 0.0)
    throw std::invalid_argument(who + "its dynamics depend on the stage parameters p");
  return std::make_unique<ExactLti>(std::string(M::name), J[0].leftCols(M::nx), J[0].middleCols(M::nx, M::nu), M::np);
}

}  // namespace stride::integrators

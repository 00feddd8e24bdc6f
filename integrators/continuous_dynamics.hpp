#pragma once
// A model's continuous dynamics ẋ = f(x, u, p) and its dense Jacobian [∂f/∂x ∂f/∂u ∂f/∂p],
// traced once and evaluated by codegen (JIT by default): what a variable-step integrator
// (CVODES) calls. No allocation per call; not thread-safe (it owns its workspace).
#include <string>
#include <vector>

#include <stride/codegen/derivatives.hpp>
#include <stride/codegen/evaluator.hpp>
#include <stride/ocp/model_functions.hpp>

namespace stride::integrators {

class ContinuousDynamics {
 public:
  template <ocp::Model M>
  static ContinuousDynamics of(const M& model, codegen::Backend backend = codegen::Backend::Jit);

  const std::string& model_name() const { return model_name_; }
  int nx() const { return nx_; }
  int nu() const { return nu_; }
  int np() const { return np_; }

  /// xdot[nx] = f(x, u, p).
  void rhs(const double* x, const double* u, const double* p, double* xdot) const;
  /// jacobian[nx × (nx + nu + np)], column-major: [∂f/∂x ∂f/∂u ∂f/∂p] (zeros included).
  void jacobian(const double* x, const double* u, const double* p, double* jacobian) const;

 private:
  ContinuousDynamics(std::string model_name, int nx, int nu, int np,
                     std::vector<codegen::Evaluator> evaluators);

  std::string model_name_;
  int nx_, nu_, np_;
  codegen::Evaluator f_, jac_;
  codegen::Sparsity jac_sparsity_;
  mutable std::vector<double> work_, nonzeros_;
};

template <ocp::Model M>
ContinuousDynamics ContinuousDynamics::of(const M& model, codegen::Backend backend) {
  static_assert(ocp::check_model<M>());
  codegen::Tracer t;
  const auto x = t.input("x", M::nx), u = t.input("u", M::nu), p = t.input("p", M::np);
  const auto xdot = ocp::traced_output(M::name, "dynamics", "xdot", M::nx, [&](codegen::Sym* out) {
    model.dynamics(x.data(), u.data(), p.data(), out);
  });
  const codegen::Function f = t.function("dynamics", {{"xdot", xdot}});
  const codegen::Function jac = codegen::jacobian(f, 0, {0, 1, 2}, "dynamics_sensitivity");
  return ContinuousDynamics(std::string(M::name), M::nx, M::nu, M::np,
                            codegen::Evaluator::make({f, jac}, backend));
}

}  // namespace stride::integrators

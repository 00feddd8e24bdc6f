#pragma once
// The discretisation interface: one stage of the multiple-shooting map
// x⁺ = F(x, u, p; h) with u held constant over the stage, and its sensitivities
// A = ∂F/∂x, B = ∂F/∂u, P = ∂F/∂p. Implementations, one file each: erk.* (explicit
// Runge–Kutta traced through codegen), exact_lti.* (matrix exponential), cvodes.* (SUNDIALS).
// Select by name with make_integrator (factory.hpp).
#include <stdexcept>
#include <string>
#include <string_view>

namespace stride::integrators {

/// An integration failed or was given bad input; the message names the stage.
class IntegrationError : public std::runtime_error {
 public:
  IntegrationError(int stage, const std::string& message);
  int stage() const { return stage_; }

 private:
  int stage_;
};

/// Sensitivities of one stage, column-major, caller-owned. A null pointer: not wanted.
struct Sensitivities {
  double* A = nullptr;  // ∂F/∂x [nx × nx]
  double* B = nullptr;  // ∂F/∂u [nx × nu]
  double* P = nullptr;  // ∂F/∂p [nx × np]
};

class Integrator {
 public:
  Integrator(std::string model_name, int nx, int nu, int np)
      : model_name_(std::move(model_name)), nx_(nx), nu_(nu), np_(np) {}
  virtual ~Integrator() = default;
  Integrator(const Integrator&) = delete;
  Integrator& operator=(const Integrator&) = delete;

  /// "erk", "exact-lti" or "cvodes".
  virtual std::string_view name() const = 0;
  const std::string& model_name() const { return model_name_; }
  int nx() const { return nx_; }
  int nu() const { return nu_; }
  int np() const { return np_; }

  /// x_next = F(x, u, p; h) over a stage of duration h > 0 (x: nx, u: nu, p: np values), and the
  /// sensitivities if `sensitivities` is non-null. Throws IntegrationError naming `stage` for a
  /// non-finite x, u or p, a non-positive or non-finite h, a failure of the method, or a
  /// non-finite result (a model returning NaN mid-integration). Not thread-safe: an integrator
  /// owns its workspace; use one per thread.
  void integrate(int stage, double h, const double* x, const double* u, const double* p,
                 double* x_next, const Sensitivities* sensitivities = nullptr);

  /// Whether `hessian` is available (second derivatives of the discrete map; the exact-Hessian
  /// SQP and Ipopt's exact Hessian need it, Gauss-Newton does not).
  virtual bool has_hessian() const { return false; }
  /// H = ∇²_(x,u) μᵀF(x, u, p; h), dense [(nx+nu) × (nx+nu)] column-major, μ [nx]. Throws
  /// std::logic_error if !has_hessian(), IntegrationError for non-finite input or output.
  void hessian(int stage, double h, const double* x, const double* u, const double* p,
               const double* mu, double* H);

 protected:
  /// The method itself; inputs are already checked, the result is checked afterwards.
  virtual void step(int stage, double h, const double* x, const double* u, const double* p,
                    double* x_next, const Sensitivities* sensitivities) = 0;
  virtual void step_hessian(int stage, double h, const double* x, const double* u, const double* p,
                            const double* mu, double* H);

 private:
  void check_inputs(int stage, double h, const double* x, const double* u, const double* p) const;

  std::string model_name_;
  int nx_, nu_, np_;
};

}  // namespace stride::integrators

#pragma once
// CVODES (SUNDIALS 6.4) behind the Integrator interface: variable-step, variable-order BDF or
// Adams–Moulton on ẋ = f(x, u, p) over t ∈ [0, h], u held constant, with Newton iterations on
// a dense linear solver fed by the model's generated Jacobian. Sensitivities are forward
// sensitivities S = ∂x(t)/∂q for q = (x0, u, p), in the directions of the blocks asked for
// (A: the nx of x0, B: the nu of u, P: the np of p), staggered corrector:
//   Ṡ_j = ∂f/∂x S_j + ∂f/∂q_j,  S(0) = [I 0 0],
// where ∂f/∂q_j is 0 for the x0 directions and the j-th column of [∂f/∂u ∂f/∂p] otherwise.
// Every SUNDIALS object is created once in the constructor; each stage re-initialises them
// (the sensitivity memory is rebuilt only when the blocks asked for change). With
// sensitivity_error_control the step sequence, and so x⁺ in its last digits, depends on which
// blocks are asked for.
#include <memory>
#include <optional>
#include <string_view>

#include <stride/integrators/continuous_dynamics.hpp>
#include <stride/integrators/integrator.hpp>

namespace stride::integrators {

enum class CvodesMethod {
  Bdf,    // backward differentiation formulas, orders 1–5: stiff and non-stiff problems
  Adams,  // Adams–Moulton, orders 1–12: non-stiff problems, fewer steps at tight tolerances
};

/// The settings of Cvodes; every value is checked by the constructor, which throws
/// std::invalid_argument naming the first bad one.
struct CvodesOptions {
  CvodesMethod method = CvodesMethod::Bdf;
  /// Local error test ‖e_i‖ <= relative_tolerance |x_i| + absolute_tolerance (CVodeSStolerances).
  /// relative_tolerance >= 0, absolute_tolerance > 0, both finite.
  double relative_tolerance = 1e-10;
  double absolute_tolerance = 1e-10;
  /// Internal steps per stage before giving up with CV_TOO_MUCH_WORK; > 0.
  long max_steps = 5000;
  /// Highest order used; 0: the method's maximum (5 for BDF, 12 for Adams).
  int max_order = 0;
  /// Include the sensitivities in the local error test (CVodeSetSensErrCon). Off, they are
  /// only as accurate as the state's step sequence makes them.
  bool sensitivity_error_control = true;
  /// Sensitivity tolerances, both or neither. Unset: derived by CVODES from the state's
  /// (CVodeSensEEtolerances); set: used for every direction (CVodeSensSStolerances).
  std::optional<double> sensitivity_relative_tolerance = std::nullopt;
  std::optional<double> sensitivity_absolute_tolerance = std::nullopt;
};

class Cvodes final : public Integrator {
 public:
  /// Throws std::invalid_argument for a bad option, std::runtime_error if SUNDIALS fails.
  explicit Cvodes(ContinuousDynamics dynamics, const CvodesOptions& options = {});
  ~Cvodes() override;

  std::string_view name() const override { return "cvodes"; }
  const CvodesOptions& options() const;

 protected:
  void step(int stage, double h, const double* x, const double* u, const double* p,
            double* x_next, const Sensitivities* sensitivities) override;

 private:
  struct Solver;  // the SUNDIALS objects and the workspace; cvodes.cpp
  std::unique_ptr<Solver> solver_;
};

}  // namespace stride::integrators

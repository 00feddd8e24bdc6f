#pragma once
// A sparse nonlinear program, the form every NLP solver of stride (Ipopt, SQP) reads:
//
//   min f(w)   s.t.   g_lower ≤ g(w) ≤ g_upper,   w_lower ≤ w ≤ w_upper
//
// with the Jacobian of g and the Hessian of the Lagrangian σ f + λᵀg in fixed sparse patterns
// (triplets, 0-based; the Hessian's lower triangle only). The multiple-shooting transcription
// of an OCP (transcription/multiple_shooting.hpp) is one; tests write small ones by hand.
//
// Evaluations may throw (an integrator failing at a trial point): solvers treat that as an
// evaluation error at that point, not as the end of the solve. They are non-const because
// an NLP owns its evaluation workspaces.
#include <string>
#include <vector>

namespace stride::ocp {

/// Which Hessian an NLP provides (transcription/multiple_shooting.hpp, SQP, Ipopt).
enum class HessianKind {
  GaussNewton,  // Σ JᵀWJ of the least-squares residuals; no constraint curvature
  Exact,        // ∇² of the Lagrangian (needs the integrator's second derivatives)
};

/// Positions of the nonzeros of a sparse matrix; values are passed in the same order.
struct Triplets {
  std::vector<int> rows;
  std::vector<int> cols;
  int size() const { return static_cast<int>(rows.size()); }
};

class Nlp {
 public:
  virtual ~Nlp() = default;

  /// For messages: "multiple shooting on cart_pole (N = 20)".
  virtual std::string name() const = 0;
  virtual int n_variables() const = 0;
  virtual int n_constraints() const = 0;

  /// ±infinity (ocp::kInfinity) where unbounded; equal bounds fix a variable or make g_i an equality.
  virtual void variable_bounds(double* lower, double* upper) const = 0;
  virtual void constraint_bounds(double* lower, double* upper) const = 0;
  /// The starting point [n_variables].
  virtual void initial_guess(double* w) const = 0;

  virtual double objective(const double* w) = 0;
  virtual void objective_gradient(const double* w, double* gradient) = 0;
  virtual void constraints(const double* w, double* g) = 0;

  /// ∂g/∂w: the pattern is fixed; values in the pattern's order.
  virtual const Triplets& jacobian_pattern() const = 0;
  virtual void jacobian_values(const double* w, double* values) = 0;

  /// Whether hessian_values is available (exact second derivatives); a solver falls back to a
  /// quasi-Newton approximation otherwise.
  virtual bool has_hessian() const = 0;
  /// ∇²(σ f + λᵀg), lower triangle (row ≥ col).
  virtual const Triplets& hessian_pattern() const = 0;
  virtual void hessian_values(const double* w, double sigma, const double* lambda,
                              double* values) = 0;
};

}  // namespace stride::ocp

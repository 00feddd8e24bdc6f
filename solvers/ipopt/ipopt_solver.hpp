#pragma once
// The full-Ipopt backend: an ocp::Nlp solved by Ipopt (interior point, filter line search;
// Debian 12 ships 3.11.9 with sequential MUMPS). Ipopt's headers stay in ipopt_solver.cpp, so
// including this header needs no Ipopt flags.
//
//   stride::solvers::IpoptOptions options;
//   options.set("max_iter", 200).set("mu_strategy", "adaptive");
//   stride::solvers::IpoptSolver solver(options);
//   const NlpResult result = solver.solve(nlp);            // cold
//   const NlpResult next = solver.solve(nlp, &warm_start);  // from a primal-dual point
//
// Statuses: Ipopt's ApplicationReturnStatus, by name, in NlpResult::solver_status, mapped to
// SolveStatus as in the table of README.md ("Ipopt backend"). When solve() rejects input before
// Ipopt runs, solver_status is "Invalid_Option" for a bad option and empty for bad problem data
// or warm start. Multipliers follow solvers/nlp_result.hpp, which is Ipopt's own
// convention: ∇f + ∂gᵀλ − z_lower + z_upper = 0.
#include <memory>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include <stride/ocp/nlp.hpp>
#include <stride/solvers/nlp_result.hpp>

namespace stride::solvers {

/// Ipopt options by name, as in Ipopt's options reference ("tol", "max_iter", "mu_strategy",
/// "hessian_approximation", …). They are handed to Ipopt in the order they were first set;
/// setting a name again replaces its value in place. The value's type must match the option's:
/// a double for a real option (an int is accepted and converted), an int for an integer option,
/// a string for a string option — otherwise, and for an unknown name or a value Ipopt rejects,
/// solve() returns InvalidInput naming the option.
///
/// Ipopt 3.11 stores real options as text with printf's "%g", i.e. 6 significant digits:
/// 0.123456789 arrives as 0.123457.
struct IpoptOptions {
  using Value = std::variant<int, double, std::string>;
  struct Entry {
    std::string name;
    Value value;
  };

  /// print_level 0 (silent), sb yes (no banner), tol 1e-8.
  IpoptOptions();

  IpoptOptions& set(std::string_view name, int value);
  IpoptOptions& set(std::string_view name, double value);
  IpoptOptions& set(std::string_view name, std::string value);
  IpoptOptions& set(std::string_view name, const char* value) {
    return set(name, std::string(value));
  }

  /// The value set for `name`, or nullptr.
  const Value* find(std::string_view name) const;
  /// Removes `name` (a default included); false if it was not set.
  bool erase(std::string_view name);

  std::vector<Entry> entries;
};

/// How solve() maps an Ipopt ApplicationReturnStatus, given by its value in Ipopt's
/// IpReturnCodes_inc.h (Maximum_CpuTime_Exceeded = -4, …), to a SolveStatus; `name`, if given,
/// receives Ipopt's name for it ("unknown" for a value Ipopt does not define).
SolveStatus ipopt_status(int application_return_status, std::string* name = nullptr);

/// Solves ocp::Nlp problems with Ipopt. One IpoptApplication is kept and reused across solves;
/// before each solve its option list is cleared and rebuilt from the IpoptOptions, so nothing of
/// one solve's settings leaks into the next. Options from a file (ipopt.opt) are never read.
///
/// Per solve, stride adds to the options:
///   - hessian_approximation limited-memory when the Nlp has no exact Hessian (has_hessian()
///     false), unless the options set hessian_approximation themselves; asking for "exact" from
///     an Nlp without one is InvalidInput;
///   - warm_start_init_point yes with a warm start, no without. The options may not set it
///     (InvalidInput): the warm-start argument decides. Ipopt's other warm-start settings
///     (warm_start_bound_push, warm_start_mult_bound_push, mu_init, …) are the caller's; see
///     README.md for a set that makes warm starts pay off.
///
/// Before calling Ipopt, solve() checks the Nlp's data and the warm start: sizes, sparsity
/// indices (Hessian: lower triangle), bounds (no NaN, lower ≤ upper), a finite initial guess and
/// finite warm-start values; a failure is InvalidInput naming the field and index.
///
/// An exception thrown by an Nlp evaluation is caught, reported to Ipopt as a failed evaluation
/// (Ipopt then cuts the step back), and the first one is kept: for any status but Solved,
/// NlpResult::message contains its what(). Ipopt's own error output (level J_ERROR) is captured
/// into the message too, whatever print_level is.
///
/// Result: w, lambda, z_lower, z_upper are Ipopt's final iterate (sized but zero if Ipopt
/// returned none, e.g. for InvalidInput). primal_infeasibility, dual_infeasibility and kkt_inf
/// are recomputed by stride from that point (one more evaluation of the gradient, constraints
/// and Jacobian) with unscaled values, by the definitions in nlp_result.hpp; kkt_inf's
/// complementarity part counts, per finite bound side, multiplier × distance to the bound, and a
/// multiplier on an infinite side as itself. They are NaN when there is no point or an evaluation
/// at it threw. For a fixed variable (lower == upper) Ipopt 3.11 removes it from the problem and
/// returns zero bound multipliers; stride sets them from the stationarity residual there, so the
/// KKT conditions hold for the returned multipliers. iterations: Ipopt's iteration count
/// (restoration iterations included); time_ms: wall time of the whole solve() call.
///
/// Not thread-safe: one IpoptSolver per thread. Concurrent solves in several threads are untested
/// with Debian's Ipopt 3.11 and MUMPS.
class IpoptSolver {
 public:
  explicit IpoptSolver(IpoptOptions options = {});
  ~IpoptSolver();
  IpoptSolver(IpoptSolver&&) noexcept;
  IpoptSolver& operator=(IpoptSolver&&) noexcept;
  IpoptSolver(const IpoptSolver&) = delete;
  IpoptSolver& operator=(const IpoptSolver&) = delete;

  /// Solves `nlp` from its initial guess, or from `warm` (w, lambda, z_lower, z_upper, all of
  /// the Nlp's sizes) if non-null.
  NlpResult solve(ocp::Nlp& nlp, const NlpWarmStart* warm = nullptr);

  const IpoptOptions& options() const { return options_; }
  /// Why Ipopt would reject `options` (unknown name, wrong type, value out of range, a
  /// warm_start_init_point set by hand, hessian_approximation exact for an Nlp without a
  /// Hessian), or "" if it takes them: what solve() would return as InvalidInput, found without
  /// a problem to solve.
  static std::string check_options(const IpoptOptions& options, bool nlp_has_hessian = true);
  /// Replaces the options for the following solves.
  void set_options(IpoptOptions options);

 private:
  struct Application;  // the Ipopt objects (ipopt_solver.cpp)
  IpoptOptions options_;
  std::unique_ptr<Application> application_;
};

}  // namespace stride::solvers

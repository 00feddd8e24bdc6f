#pragma once
// One NMPC controller over the three NLP solvers, for closed loops that do not care which runs:
// per sample, the caller sets the stage parameters of the new horizon (transcription::MultipleShooting::
// set_parameters), then sample(x̄0) returns u_0.
//   - Ipopt: the previous solution and its multipliers, shifted by one sample, warm-start a full
//     solve;
//   - SQP: the same warm start, then at most `iterations` SQP iterations (0: to convergence). A
//     stop at that limit is the design, not a failure (§4.3.2 uses 2 iterations);
//   - RTI: preparation (shift, linearise, condense) and feedback (the QP with x̄0), `iterations`
//     SQP iterations per sample (0 means 1).
// A failed sample (any status but Solved / SolvedAcceptable, or IterationLimit where the limit
// is the design; an integration failure included) applies the previous plan shifted by one
// sample, and counts the failures in a row: a plan of N stages covers N − 1 failures with planned
// controls, the N-th would hold an extrapolated one, so a closed loop should stop when
// consecutive_failures() reaches the horizon.
#include <optional>
#include <string>
#include <string_view>

#include <Eigen/Core>

#include <stride/transcription/multiple_shooting.hpp>
#include <stride/solvers/ipopt/ipopt_solver.hpp>
#include <stride/solvers/sqp/real_time_iteration.hpp>
#include <stride/solvers/sqp/sqp_solver.hpp>

namespace stride::solvers {

enum class MpcSolver { Ipopt, Sqp, Rti };

/// "ipopt", "sqp", "rti".
std::string_view to_string(MpcSolver solver);
/// The solver of that name, or nullopt.
std::optional<MpcSolver> parse_mpc_solver(std::string_view name);

struct MpcControllerOptions {
  MpcSolver solver = MpcSolver::Rti;
  int iterations = 0;   // sqp: the limit per sample (0: SqpOptions::max_iterations); rti: per sample (0: 1)
  SqpOptions sqp;       // the SQP's and the RTI's step options are sqp.step
  IpoptOptions ipopt;   // warm-start settings are added by the controller unless set here
};

struct MpcSample {
  SolveStatus status = SolveStatus::Solved;
  std::string message;       // why, if the sample failed
  bool failed = false;       // the previous plan, shifted, was applied
  int iterations = 0;        // SQP / Ipopt iterations of the sample (RTI: per sample)
  int qp_iterations = 0;     // RTI: active-set iterations of its QPs
  double solve_us = 0.0;     // wall time of sample(): the whole solve (RTI: preparation + feedback),
                             // JIT compiles left out
  double cpu_us = 0.0;       // thread CPU time of sample() (benchmarks: what the machine's load leaves alone)
  double compile_ms = 0.0;   // JIT compile time during sample() (a function compiled on first use)
  double preparation_us = 0.0, feedback_us = 0.0;  // RTI's phases (0 for the others)
};

class MpcController {
 public:
  /// Throws std::invalid_argument for a negative iteration count.
  MpcController(transcription::MultipleShooting& nlp, MpcControllerOptions options);

  /// The trajectory the first sample starts from (default: the NLP's initial guess).
  void initialize(const Eigen::VectorXd& w);
  /// The control u_0 [nu] for the measured state x̄0; a non-finite x̄0 is rejected
  /// (ocp::ProblemError) before any solve. Never throws for a solver failure: see last_sample().
  const Eigen::VectorXd& sample(const Eigen::VectorXd& x0);

  const MpcSample& last_sample() const { return sample_; }
  /// Failed samples in a row up to the last one.
  int consecutive_failures() const { return consecutive_failures_; }
  /// The plan the last control came from (the solution, or the shifted previous plan), at the
  /// last sample's time.
  const Eigen::VectorXd& plan() const { return plan_; }
  const MpcControllerOptions& options() const { return options_; }
  /// The SQP's or the RTI's iteration machinery (to observe its QPs); nullptr for Ipopt.
  SqpStep* step() { return sqp_ ? &sqp_->step() : rti_ ? &rti_->step() : nullptr; }

 private:
  void solve_rti(const Eigen::VectorXd& x0);
  void solve_nlp();
  void fail_sample();

  transcription::MultipleShooting& nlp_;
  MpcControllerOptions options_;
  std::optional<IpoptSolver> ipopt_;
  std::optional<SqpSolver> sqp_;
  std::optional<RealTimeIteration> rti_;
  NlpWarmStart warm_;     // the last successful solution (Ipopt, SQP), shifted before use
  bool have_warm_ = false;
  bool rti_restart_ = false;  // the RTI failed to prepare; restart it from plan_
  Eigen::VectorXd plan_, u0_;
  MpcSample sample_;
  int consecutive_failures_ = 0, samples_ = 0;
};

}  // namespace stride::solvers

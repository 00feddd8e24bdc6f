#pragma once
// Real-time iteration (Diehl 2005): per sample, one SQP iteration split into
//   prepare()  — shift the previous trajectory by a sample, linearise on it, condense: all the
//                work that does not need the new measurement (done while the plant runs);
//   feedback() — embed the measured state x̄0, solve the dense QP (warm-started from the
//                previous working set, shifted), return u_0 (the only latency the plant sees).
// With iterations_per_sample = K > 1, feedback() does K − 1 further full SQP iterations after
// the first QP (the thesis' §4.3 uses 2). Both phases are timed separately.
#include <Eigen/Core>

#include <stride/solvers/status.hpp>
#include <stride/solvers/sqp/sqp_step.hpp>

namespace stride::solvers {

struct RtiOptions {
  SqpStepOptions step;
  int iterations_per_sample = 1;  // K >= 1
  bool shift = true;              // shift the trajectory between samples (else re-linearise in place)
};

struct RtiSample {
  SolveStatus status = SolveStatus::Solved;  // Solved, or why the QP failed (u0 then falls back
                                             // to the shifted previous plan)
  std::string message;
  double preparation_us = 0.0;
  double feedback_us = 0.0;
  int qp_iterations = 0;
  bool softened = false;       // soft constraints (RtiOptions::step.soft_constraint_penalty) were violated
  double max_violation = 0.0;  // by this much
};

class RealTimeIteration {
 public:
  RealTimeIteration(transcription::MultipleShooting& nlp, RtiOptions options = {});

  /// The trajectory to start from (default: the NLP's initial guess), multipliers zero.
  void initialize(const Eigen::VectorXd& w);
  /// Preparation phase; throws on evaluation failure (IntegrationError naming the stage).
  void prepare();
  /// Feedback phase for the measured state x0 [nx]; a non-finite x0 is rejected
  /// (ocp::ProblemError) before any solve. Returns u_0 [nu].
  const Eigen::VectorXd& feedback(const Eigen::VectorXd& x0);

  const RtiSample& last_sample() const { return sample_; }
  /// The current iterate. After feedback() it lacks the last QP step, whose expansion waits
  /// for the next prepare(); use plan() for the trajectory u_0 came from.
  const Eigen::VectorXd& trajectory() const { return w_; }
  /// The trajectory the last feedback()'s u_0 belongs to: applies the pending step now (work
  /// the next prepare() then skips) and returns the iterate.
  const Eigen::VectorXd& plan();
  const Eigen::VectorXd& multipliers() const { return lambda_; }
  /// Signed bound multipliers ν = z_lower − z_upper of the last applied step.
  const Eigen::VectorXd& bound_multipliers() const { return nu_; }
  const RtiOptions& options() const { return options_; }
  SqpStep& step() { return step_; }

 private:
  void apply_step();

  transcription::MultipleShooting& nlp_;
  RtiOptions options_;
  SqpStep step_;
  Eigen::VectorXd w_, lambda_, nu_, u0_, du0_;
  bool prepared_ = false, pending_step_ = false, fed_back_ = false, shifted_ = false;
  RtiSample sample_;
};

}  // namespace stride::solvers

#include <stride/solvers/mpc_controller.hpp>

#include <stdexcept>

#include <stride/platform/stopwatch.hpp>

namespace stride::solvers {

namespace {

// Ipopt's warm starts pay off only with the barrier and the bound pushes small (README.md,
// "Ipopt backend"); the caller's settings win.
IpoptOptions warm_options(IpoptOptions options) {
  for (const char* name : {"mu_init", "warm_start_bound_push", "warm_start_slack_bound_push",
                           "warm_start_mult_bound_push"})
    if (!options.find(name)) options.set(name, 1e-6);
  return options;
}

}  // namespace

std::string_view to_string(MpcSolver solver) {
  switch (solver) {
    case MpcSolver::Ipopt: return "ipopt";
    case MpcSolver::Sqp: return "sqp";
    case MpcSolver::Rti: return "rti";
  }
  return "unknown";
}

std::optional<MpcSolver> parse_mpc_solver(std::string_view name) {
  for (const MpcSolver s : {MpcSolver::Ipopt, MpcSolver::Sqp, MpcSolver::Rti})
    if (name == to_string(s)) return s;
  return std::nullopt;
}

MpcController::MpcController(transcription::MultipleShooting& nlp, MpcControllerOptions options)
    : nlp_(nlp), options_(std::move(options)) {
  if (options_.iterations < 0)
    throw std::invalid_argument("MPC controller: iterations = " + std::to_string(options_.iterations) +
                                ", needs >= 0 (0: the solver's default)");
  switch (options_.solver) {
    case MpcSolver::Ipopt:
      ipopt_.emplace(options_.ipopt);
      break;
    case MpcSolver::Sqp: {
      SqpOptions o = options_.sqp;
      if (options_.iterations > 0) o.max_iterations = options_.iterations;
      sqp_.emplace(nlp_, o);
      break;
    }
    case MpcSolver::Rti: {
      RtiOptions o;
      o.step = options_.sqp.step;
      o.iterations_per_sample = options_.iterations > 0 ? options_.iterations : 1;
      rti_.emplace(nlp_, o);
      break;
    }
  }
  plan_.setZero(nlp_.n_variables());
  nlp_.initial_guess(plan_.data());
  initialize(plan_);
}

void MpcController::initialize(const Eigen::VectorXd& w) {
  if (w.size() != nlp_.n_variables())
    throw std::invalid_argument(nlp_.name() + ": MPC initial trajectory has " + std::to_string(w.size()) +
                                " entries, needs " + std::to_string(nlp_.n_variables()));
  plan_ = w;
  u0_ = w.segment(nlp_.u_offset(0), nlp_.dims().nu);
  if (rti_) rti_->initialize(w);
  have_warm_ = rti_restart_ = false;
  consecutive_failures_ = 0;
  samples_ = 0;
}

const Eigen::VectorXd& MpcController::sample(const Eigen::VectorXd& x0) {
  nlp_.set_initial_state(x0);  // rejects NaN before any solve
  const platform::Stopwatch stopwatch;
  const double cpu_start_us = platform::thread_cpu_us();
  sample_ = MpcSample{};
  try {
    if (rti_) {
      solve_rti(x0);
    } else {
      solve_nlp();
    }
  } catch (const std::runtime_error& e) {  // an integration failure (shift, linearisation)
    sample_.status = SolveStatus::EvaluationError;
    sample_.message = e.what();
    if (rti_) {  // restart the RTI from the plan at the next sample
      if (samples_ > 0) nlp_.shift(plan_);
      rti_restart_ = true;
    }
    fail_sample();
  }
  consecutive_failures_ = sample_.failed ? consecutive_failures_ + 1 : 0;
  ++samples_;
  sample_.solve_us = stopwatch.elapsed_us();
  sample_.compile_ms = stopwatch.compile_ms();
  sample_.cpu_us = platform::thread_cpu_us() - cpu_start_us;
  return u0_;
}

void MpcController::solve_rti(const Eigen::VectorXd& x0) {
  if (rti_restart_) {  // after an integration failure: from the plan, one sample on
    nlp_.shift(plan_);
    rti_->initialize(plan_);
    rti_restart_ = false;
  }
  rti_->prepare();
  u0_ = rti_->feedback(x0);
  const RtiSample& s = rti_->last_sample();
  sample_.status = s.status;
  sample_.message = s.message;
  sample_.iterations = rti_->options().iterations_per_sample;
  sample_.qp_iterations = s.qp_iterations;
  sample_.preparation_us = s.preparation_us;
  sample_.feedback_us = s.feedback_us;
  sample_.failed = s.status != SolveStatus::Solved;  // the RTI applied its shifted plan
  plan_ = rti_->plan();
}

void MpcController::solve_nlp() {
  // The starting point, one sample on: the last solution with its multipliers, or (before the
  // first success) the last plan.
  if (have_warm_) {
    nlp_.shift(warm_.w);
    nlp_.shift_multipliers(warm_.lambda);
    nlp_.shift_bound_multipliers(warm_.z_lower);
    nlp_.shift_bound_multipliers(warm_.z_upper);
    plan_ = warm_.w;
  } else {
    if (samples_ > 0) nlp_.shift(plan_);
    nlp_.set_initial_guess(plan_);
  }
  NlpResult r;
  if (ipopt_) {
    ipopt_->set_options(have_warm_ ? warm_options(options_.ipopt) : options_.ipopt);
    r = have_warm_ ? ipopt_->solve(nlp_, &warm_) : ipopt_->solve(nlp_);
  } else {
    r = have_warm_ ? sqp_->solve(&warm_) : sqp_->solve();
  }
  sample_.status = r.status;
  sample_.message = r.message;
  sample_.iterations = r.iterations;
  const bool limit_by_design = sqp_ && options_.iterations > 0 && r.status == SolveStatus::IterationLimit;
  if (!succeeded(r.status) && !limit_by_design) {
    fail_sample();
    return;
  }
  warm_ = {r.w, r.lambda, r.z_lower, r.z_upper};
  have_warm_ = true;
  plan_ = r.w;
  u0_ = plan_.segment(nlp_.u_offset(0), nlp_.dims().nu);
}

// The previous plan, already one sample on in plan_, supplies the control.
void MpcController::fail_sample() {
  sample_.failed = true;
  if (sample_.message.empty()) sample_.message = std::string(solvers::to_string(sample_.status));
  u0_ = plan_.segment(nlp_.u_offset(0), nlp_.dims().nu);
}

}  // namespace stride::solvers

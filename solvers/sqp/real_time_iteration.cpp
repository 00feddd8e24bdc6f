#include <stride/solvers/sqp/real_time_iteration.hpp>

#include <stdexcept>
#include <string>

#include <stride/platform/stopwatch.hpp>

namespace stride::solvers {

RealTimeIteration::RealTimeIteration(transcription::MultipleShooting& nlp, RtiOptions options)
    : nlp_(nlp), options_(options), step_(nlp, options.step) {
  if (options_.iterations_per_sample < 1)
    throw std::invalid_argument("RTI options: iterations_per_sample = " + std::to_string(options_.iterations_per_sample) +
                                ", needs >= 1");
  w_.setZero(nlp_.n_variables());
  nlp_.initial_guess(w_.data());
  lambda_.setZero(nlp_.n_constraints());
  nu_.setZero(nlp_.n_variables());
  u0_.setZero(nlp_.dims().nu);
  du0_.setZero(nlp_.dims().nu);
}

void RealTimeIteration::initialize(const Eigen::VectorXd& w) {
  if (w.size() != nlp_.n_variables())
    throw std::invalid_argument(nlp_.name() + ": RTI initial trajectory has " + std::to_string(w.size()) +
                                " entries, needs " + std::to_string(nlp_.n_variables()));
  w_ = w;
  lambda_.setZero();
  nu_.setZero();
  prepared_ = pending_step_ = fed_back_ = false;
}

void RealTimeIteration::apply_step() {
  step_.expand();
  w_ += step_.step();
  lambda_ = step_.qp_lambda();
  nu_ = step_.qp_nu();
  pending_step_ = false;
}

const Eigen::VectorXd& RealTimeIteration::plan() {
  if (pending_step_) apply_step();
  return w_;
}

void RealTimeIteration::prepare() {
  const platform::Stopwatch stopwatch;
  if (pending_step_) apply_step();  // the full expansion of the last feedback's QP
  shifted_ = false;
  if (fed_back_ && options_.shift) {
    nlp_.shift(w_);
    nlp_.shift_multipliers(lambda_);
    nlp_.shift_bound_multipliers(nu_);
    shifted_ = true;
  }
  step_.linearize(w_, lambda_);
  prepared_ = true;
  fed_back_ = false;
  sample_.preparation_us = stopwatch.elapsed_us();
}

const Eigen::VectorXd& RealTimeIteration::feedback(const Eigen::VectorXd& x0) {
  nlp_.set_initial_state(x0);  // rejects NaN before any solve
  if (!prepared_) throw std::logic_error(nlp_.name() + ": RTI feedback() without prepare()");
  const platform::Stopwatch stopwatch;
  sample_.status = SolveStatus::Solved;
  sample_.message.clear();
  sample_.qp_iterations = 0;
  prepared_ = false;
  fed_back_ = true;
  const int nu = nlp_.dims().nu, u0_offset = nlp_.u_offset(0);
  for (int iteration = 0; iteration < options_.iterations_per_sample; ++iteration) {
    if (iteration > 0) step_.linearize(w_, lambda_);
    const qp::QpResult& qp = step_.solve_qp(w_, iteration == 0 && shifted_);
    sample_.qp_iterations += qp.iterations;
    sample_.softened = step_.softened();
    sample_.max_violation = step_.max_violation();
    if (qp.status == qp::QpStatus::Inaccurate) {
      // A step all the same (RTI takes one per sample anyway), but not a "solved" sample.
      sample_.status = SolveStatus::SolvedAcceptable;
      sample_.message = "RTI: the QP is inaccurate: " + qp.message;
    } else if (qp.status != qp::QpStatus::Solved) {
      sample_.status = qp.status == qp::QpStatus::Infeasible ? SolveStatus::Infeasible : SolveStatus::NumericalFailure;
      sample_.message = "RTI: the QP is " + std::string(qp::to_string(qp.status)) + ": " + qp.message;
      u0_ = w_.segment(u0_offset, nu);  // the previous plan, shifted
      pending_step_ = false;
      break;
    }
    if (iteration + 1 == options_.iterations_per_sample) {
      step_.first_control(du0_);  // u_0 now; the rest of the expansion waits for prepare()
      u0_ = w_.segment(u0_offset, nu) + du0_;
      pending_step_ = true;
    } else {
      apply_step();
    }
  }
  sample_.feedback_us = stopwatch.elapsed_us();
  return u0_;
}

}  // namespace stride::solvers

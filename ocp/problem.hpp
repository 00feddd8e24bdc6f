#pragma once
// ocp::Problem: one optimal control problem on a model — horizon, sample durations, stage
// parameters, cost weights, initial state and per-stage bounds. Stages are k = 0..N: controls,
// stage costs and path constraints live on k = 0..N−1, states and parameters on k = 0..N
// (column N of the parameters is what the terminal residual sees).
//
// Setters check dimensions at once; values (NaN, negative weights, crossed bounds, …) are
// checked together by validate(), so that a problem can be filled in any order. Every error
// is an ocp::ProblemError whose message names the model, the field, the stage and the index.
#include <stdexcept>
#include <string>
#include <string_view>

#include <Eigen/Core>

#include <stride/ocp/model.hpp>
#include <stride/ocp/ocp_functions.hpp>

namespace stride::ocp {

/// A problem was given data of the wrong size or an invalid value.
class ProblemError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

namespace detail {

/// The non-template checks behind Problem; every failure throws a ProblemError prefixed
/// "ocp::Problem(<model name>): ". `stage` < 0 means the field has no stage.
class ProblemChecks {
 public:
  explicit ProblemChecks(std::string_view model_name) : model_name_(model_name) {}

  [[noreturn]] void fail(const std::string& message) const;
  void horizon(int n) const;
  /// `what` has `given` entries where `needs` (e.g. "np") = `expected` are needed.
  void size(std::string_view what, int stage, Eigen::Index given, std::string_view needs,
            Eigen::Index expected, std::string_view unit = "entries") const;
  void stage_index(std::string_view what, int stage, int last_stage) const;
  void finite(std::string_view what, int stage, const Eigen::Ref<const Eigen::VectorXd>& v) const;
  void weights(std::string_view what, int stage, const Eigen::Ref<const Eigen::VectorXd>& w) const;
  void durations(const Eigen::Ref<const Eigen::VectorXd>& durations) const;
  /// NaN is rejected, ±inf allowed, but a lower bound of +inf or an upper bound of −inf is not.
  void bounds(std::string_view what, int stage, const Eigen::Ref<const Eigen::VectorXd>& lower,
              const Eigen::Ref<const Eigen::VectorXd>& upper) const;

 private:
  std::string_view model_name_;
};

}  // namespace detail

/// A Problem's data without its model type: what the transcription reads. Same layout and
/// meaning as the Problem accessors.
struct ProblemData {
  std::string model_name;
  OcpDimensions dims;
  int horizon = 0;
  Eigen::VectorXd durations, x0, terminal_weights;
  Eigen::MatrixXd parameters, stage_weights;
  Eigen::MatrixXd x_lower, x_upper, u_lower, u_upper, h_lower, h_upper;
};

template <Model M>
class Problem {
 public:
  static constexpr int nx = M::nx, nu = M::nu, np = M::np, nr = M::nr, nr_terminal = M::nr_terminal,
                       nh = M::nh;

  /// A problem of horizon N with uniform sample duration; parameters zero, x0 zero, weights
  /// and bounds from the model's defaults.
  Problem(const M& model, int horizon, double sample_duration) : model_(model) {
    checks().horizon(horizon);
    horizon_ = horizon;
    durations_ = Eigen::VectorXd::Constant(horizon, sample_duration);
    parameters_ = Eigen::MatrixXd::Zero(np, horizon + 1);
    x0_ = Eigen::VectorXd::Zero(nx);
    const auto w = model_.stage_weights();
    const auto wt = model_.terminal_weights();
    stage_weights_ = Eigen::VectorXd::Map(w.data(), nr).replicate(1, horizon);
    terminal_weights_ = Eigen::VectorXd::Map(wt.data(), nr_terminal);
    const Bounds<nx, nu, nh> b = model_.bounds();
    x_lower_ = Eigen::VectorXd::Map(b.x_lower.data(), nx).replicate(1, horizon + 1);
    x_upper_ = Eigen::VectorXd::Map(b.x_upper.data(), nx).replicate(1, horizon + 1);
    u_lower_ = Eigen::VectorXd::Map(b.u_lower.data(), nu).replicate(1, horizon);
    u_upper_ = Eigen::VectorXd::Map(b.u_upper.data(), nu).replicate(1, horizon);
    h_lower_ = Eigen::VectorXd::Map(b.h_lower.data(), nh).replicate(1, horizon);
    h_upper_ = Eigen::VectorXd::Map(b.h_upper.data(), nh).replicate(1, horizon);
  }

  const M& model() const { return model_; }
  int horizon() const { return horizon_; }

  // Sample durations T_k of stages k = 0..N−1 [N].
  const Eigen::VectorXd& durations() const { return durations_; }
  double duration(int stage) const { return durations_(stage); }
  void set_durations(const Eigen::Ref<const Eigen::VectorXd>& durations) {
    checks().size("durations", -1, durations.size(), "the horizon needs N", horizon_);
    durations_ = durations;
  }
  void set_uniform_durations(double sample_duration) { durations_.setConstant(sample_duration); }

  // Initial state x0 [nx].
  const Eigen::VectorXd& initial_state() const { return x0_; }
  void set_initial_state(const Eigen::Ref<const Eigen::VectorXd>& x0) {
    checks().size("x0", -1, x0.size(), "the model needs nx", nx);
    x0_ = x0;
  }

  // Stage parameters [np × (N+1)], column k for stage k.
  const Eigen::MatrixXd& parameters() const { return parameters_; }
  auto parameters(int stage) const { return parameters_.col(stage); }
  void set_parameters(int stage, const Eigen::Ref<const Eigen::VectorXd>& p) {
    set_column(parameters_, "parameters", stage, horizon_, p, "np", np);
  }
  /// The same parameters at every stage 0..N.
  void fill_parameters(const Eigen::Ref<const Eigen::VectorXd>& p) {
    checks().size("parameters", -1, p.size(), "the model needs np", np);
    parameters_.colwise() = p;
  }
  void set_parameters(const Eigen::Ref<const Eigen::MatrixXd>& all) {
    checks().size("parameters", -1, all.rows(), "the model needs np", np, "rows");
    checks().size("parameters", -1, all.cols(), "the horizon needs N + 1", horizon_ + 1, "columns");
    parameters_ = all;
  }

  // Weights of the stage cost ½ Σ w r² [nr × N] and of the terminal cost [nr_terminal].
  const Eigen::MatrixXd& stage_weights() const { return stage_weights_; }
  auto stage_weights(int stage) const { return stage_weights_.col(stage); }
  void set_stage_weights(int stage, const Eigen::Ref<const Eigen::VectorXd>& w) {
    set_column(stage_weights_, "stage weights", stage, horizon_ - 1, w, "nr", nr);
  }
  const Eigen::VectorXd& terminal_weights() const { return terminal_weights_; }
  void set_terminal_weights(const Eigen::Ref<const Eigen::VectorXd>& w) {
    checks().size("terminal weights", -1, w.size(), "the model needs nr_terminal", nr_terminal);
    terminal_weights_ = w;
  }

  // Bounds: states [nx × (N+1)], controls [nu × N], path constraints h [nh × N].
  const Eigen::MatrixXd& x_lower() const { return x_lower_; }
  const Eigen::MatrixXd& x_upper() const { return x_upper_; }
  const Eigen::MatrixXd& u_lower() const { return u_lower_; }
  const Eigen::MatrixXd& u_upper() const { return u_upper_; }
  const Eigen::MatrixXd& h_lower() const { return h_lower_; }
  const Eigen::MatrixXd& h_upper() const { return h_upper_; }
  void set_state_bounds(int stage, const Eigen::Ref<const Eigen::VectorXd>& lower,
                        const Eigen::Ref<const Eigen::VectorXd>& upper) {
    set_bounds(x_lower_, x_upper_, "x bounds", stage, horizon_, lower, upper, "nx", nx);
  }
  void set_control_bounds(int stage, const Eigen::Ref<const Eigen::VectorXd>& lower,
                          const Eigen::Ref<const Eigen::VectorXd>& upper) {
    set_bounds(u_lower_, u_upper_, "u bounds", stage, horizon_ - 1, lower, upper, "nu", nu);
  }
  void set_constraint_bounds(int stage, const Eigen::Ref<const Eigen::VectorXd>& lower,
                             const Eigen::Ref<const Eigen::VectorXd>& upper) {
    set_bounds(h_lower_, h_upper_, "h bounds", stage, horizon_ - 1, lower, upper, "nh", nh);
  }

  /// The data, validated, for the transcription.
  ProblemData data() const {
    validate();
    return {std::string(M::name), {nx, nu, np, nr, nr_terminal, nh}, horizon_, durations_, x0_,
            terminal_weights_, parameters_, stage_weights_, x_lower_, x_upper_, u_lower_, u_upper_,
            h_lower_, h_upper_};
  }

  /// Checks every value; throws ProblemError naming the first bad one.
  void validate() const {
    const detail::ProblemChecks c = checks();
    c.horizon(horizon_);
    c.durations(durations_);
    c.finite("x0", -1, x0_);
    for (int k = 0; k <= horizon_; ++k) c.finite("parameters", k, parameters_.col(k));
    for (int k = 0; k < horizon_; ++k) c.weights("stage weights", k, stage_weights_.col(k));
    c.weights("terminal weights", -1, terminal_weights_);
    for (int k = 0; k <= horizon_; ++k) c.bounds("x bounds", k, x_lower_.col(k), x_upper_.col(k));
    for (int k = 0; k < horizon_; ++k) {
      c.bounds("u bounds", k, u_lower_.col(k), u_upper_.col(k));
      c.bounds("h bounds", k, h_lower_.col(k), h_upper_.col(k));
    }
  }

 private:
  detail::ProblemChecks checks() const { return detail::ProblemChecks(M::name); }

  // Checks the stage and the size, then writes column `stage` of `target`.
  void set_column(Eigen::MatrixXd& target, std::string_view what, int stage, int last_stage,
                  const Eigen::Ref<const Eigen::VectorXd>& value, std::string_view dimension,
                  int expected) {
    check_column(what, stage, last_stage, value.size(), dimension, expected);
    target.col(stage) = value;
  }
  void set_bounds(Eigen::MatrixXd& lower_target, Eigen::MatrixXd& upper_target,
                  std::string_view what, int stage, int last_stage,
                  const Eigen::Ref<const Eigen::VectorXd>& lower,
                  const Eigen::Ref<const Eigen::VectorXd>& upper, std::string_view dimension,
                  int expected) {
    const std::string name(what);
    check_column(name + " (lower)", stage, last_stage, lower.size(), dimension, expected);
    check_column(name + " (upper)", stage, last_stage, upper.size(), dimension, expected);
    lower_target.col(stage) = lower;
    upper_target.col(stage) = upper;
  }
  void check_column(std::string_view what, int stage, int last_stage, Eigen::Index size,
                    std::string_view dimension, int expected) const {
    const detail::ProblemChecks c = checks();
    c.stage_index(what, stage, last_stage);
    c.size(what, stage, size, "the model needs " + std::string(dimension), expected);
  }

  M model_;
  int horizon_ = 0;
  Eigen::VectorXd durations_;          // [N]
  Eigen::VectorXd x0_;                 // [nx]
  Eigen::MatrixXd parameters_;         // [np × (N+1)]
  Eigen::MatrixXd stage_weights_;      // [nr × N]
  Eigen::VectorXd terminal_weights_;   // [nr_terminal]
  Eigen::MatrixXd x_lower_, x_upper_;  // [nx × (N+1)]
  Eigen::MatrixXd u_lower_, u_upper_;  // [nu × N]
  Eigen::MatrixXd h_lower_, h_upper_;  // [nh × N]
};

}  // namespace stride::ocp

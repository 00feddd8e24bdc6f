#pragma once
// The velocity-reference walking MPC of chapter 2 (§2.2–2.5, appendix A) as a linear special
// case of the generic OCP path: models/lipm_walking.hpp transcribed by multiple shooting with
// the exact LTI discretisation, linearised once per sample (exact: the model is linear),
// condensed with the step displacements that the gait schedule fixes eliminated — what remains
// is the QP (2.52)–(2.63) — and solved by stride's dense QP solver, warm-started from the
// previous sample's working set shifted by one sample (§2.5.2).
#include <cmath>
#include <optional>
#include <memory>
#include <span>
#include <vector>

#include <Eigen/Core>

#include <stride/models/lipm_walking.hpp>
#include <stride/robot/reachable_set.hpp>
#include <stride/transcription/multiple_shooting.hpp>
#include <stride/ocp/ocp_qp.hpp>
#include <stride/solvers/condensing/condenser.hpp>
#include <stride/solvers/qp/dense_qp.hpp>
#include <stride/solvers/qp/soft_constraints.hpp>
#include <stride/walking/gait_schedule.hpp>
#include <stride/walking/scenario.hpp>
#include <stride/walking/three_mass_preview.hpp>

namespace stride::walking {

/// v turned by `yaw` (a frame attached to the trunk or a foot → the world frame).
Eigen::Vector2d rotate(double yaw, const Eigen::Vector2d& v);

struct FootPose {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  double yaw = 0.0;
};

/// What the controller measures at a sample.
struct MpcMeasurement {
  Eigen::Matrix<double, 6, 1> com = Eigen::Matrix<double, 6, 1>::Zero();  // (c, ċ, c̈) per axis
  FootPose left, right;  // on the ground; the foot in the air: where it lifted off
  Eigen::Vector2d foot_in_air = Eigen::Vector2d::Zero();         // its position now, for (2.25)
  // Its velocity and acceleration now: read with the scenario's `three_mass` section, whose
  // swing leg follows the foot's quintic from this state (walking/three_mass_preview.hpp).
  Eigen::Vector2d foot_in_air_velocity = Eigen::Vector2d::Zero(), foot_in_air_acceleration = Eigen::Vector2d::Zero();
  Eigen::Vector2d velocity_reference = Eigen::Vector2d::Zero();  // trunk frame [m/s]
  double yaw_rate_reference = 0.0;  // [rad/s]; the gait keeps stepping while it is non-zero
  // The yaw plan (orientation.hpp) over the preview, per stage k = 0..N−1: the trunk's and the
  // support foot's yaw at sample k + 1. Empty: no turning (the trunk and the feet keep the yaws
  // they have now).
  Eigen::VectorXd trunk_yaw, support_yaw;
  // CoM positions (x, y) of the past samples −s..−1 (column q: sample q − s), s the samples of
  // two steps, for windows of the two-step mean velocity (2.29) that start before now.
  Eigen::Matrix2Xd com_history;
  // A predefined CoM height c^z(t) (§3.1) over the preview, per stage k = 0..N−1: c^z and c̈^z
  // at sample k + 1. Read only by a controller built with varying_height; empty there means the
  // robot's constant com_height.
  Eigen::VectorXd com_height, com_height_acceleration;
  // c^z and c̈^z now (sample 0), read with com_height above; NaN: the scenario's own height.
  double com_height_now = std::nan(""), com_height_acceleration_now = 0.0;
};

struct MpcSolution {
  Eigen::Vector2d jerk = Eigen::Vector2d::Zero();     // applied over the next sample
  bool has_landing = false;                           // the gait previews a landing of a swing foot
  Support landing_foot = Support::Double;             // which foot lands there
  Eigen::Vector2d landing = Eigen::Vector2d::Zero();  // its planned landing position
  bool infeasible = false;          // the hard QP was infeasible (softened or previous plan used)
  bool used_previous_plan = false;  // the softened QP failed too: the shifted previous plan
  bool inaccurate = false;          // the QP used passed only approximately (QpStatus::Inaccurate)
  solvers::qp::QpStatus status = solvers::qp::QpStatus::Solved;
  int qp_iterations = 0;
  int qp_variables = 0, qp_constraints = 0;
  double build_us = 0.0, solve_us = 0.0;  // QP assembly (linearise + condense) and solve, thread CPU time
};

class WalkingMpc {
 public:
  /// `varying_height` (or the scenario's `vertical` section): the CoP constraints and cost take
  /// c^z, c̈^z per stage (§3.1, LTV) from the measurement, else from the scenario's predefined
  /// height (vertical_motion.hpp); otherwise chapter 2's constant height (LTI).
  explicit WalkingMpc(const Scenario& scenario, bool varying_height = false);

  /// One sample: the QP for the gait's preview and the measurement, solved.
  const MpcSolution& step(const GaitSchedule& gait, const MpcMeasurement& measurement);

  /// What prepare() needs of each sample ahead: its reference (vx, vy, ωz, as step() will see
  /// it) and whether the next sample's reference is zero (what the gait advances with).
  struct SampleAhead {
    Eigen::Vector3d reference = Eigen::Vector3d::Zero();
    bool next_reference_is_zero = true;
  };
  /// Before a walk: builds what each gait phase's QP needs on first use — its condensed rows
  /// and matrices, a QP solver with its workspace, H factorised — for the phases `gait` goes
  /// through over `samples` with the feet and yaws of `measurement`. Nothing is solved, and
  /// the plan is untouched; the warm start is dropped (the next step starts cold, as the first
  /// does). The walk then computes what it would without preparation, up to rounding (a
  /// layout's first condense computes its bounds by another path than later ones), but no
  /// sample pays for a phase's first use (allocations, page faults, the first factorisation),
  /// as a real-time loop allocates before it starts. The softened solver, which only an
  /// infeasible sample needs, is still built on first use. A sample whose QP cannot be built
  /// ends the preparation (the walk reports it when it gets there). Returns the solvers built.
  int prepare(GaitSchedule gait, MpcMeasurement measurement, std::span<const SampleAhead> samples);
  /// QP solvers step() had to build (phases prepare() did not foresee).
  int solvers_built_in_steps() const { return solvers_built_in_steps_; }

  const models::LipmWalking& model() const { return model_; }
  int horizon() const { return N_; }
  /// The last QP (after step): the condensed problem and its structured source, for tests.
  const solvers::Condenser& condenser() const { return condenser_; }
  const ocp::OcpQp& structured_qp() const { return qp_; }
  const std::vector<PreviewStage>& preview() const { return preview_; }
  /// The CoM polygons the scheme reads (scenario.reachability), or null for chapter 2's scheme.
  const robot::ReachableSet* reachable_set() const { return reachable_ ? &*reachable_ : nullptr; }
  /// The toe joint's distance ahead of the sole centre and the CoP's largest z⁺ beyond it (3.12) [m].
  double toe_joint() const { return toe_joint_; }
  double max_cop_beyond_toe() const { return max_cop_beyond_toe_; }
  /// With the scenario's `three_mass` section: the legs' CoP terms of the last QP's stages.
  const std::vector<LegCopTerms>& leg_cop_terms() const { return leg_terms_; }
  /// The parameters of the last QP's stages [np × N].
  const Eigen::MatrixXd& stage_parameters() const { return stage_parameters_; }
  /// The planned trajectory of the last solve, multiple-shooting layout [N(nx+nu)+nx].
  const Eigen::VectorXd& plan() const { return plan_; }

 private:
  // QP solvers per layout of the condensed QP (Condenser::layout_id; −1: one per size for
  // layouts beyond the condenser's count): the gait cycles through a few layouts, and with the
  // same matrices as one cycle earlier a layout's solver finds H factorised and its inner
  // products cached. The softened solver, rarely needed, is made on first use.
  struct SizedSolver {
    int layout, n, m;
    std::unique_ptr<solvers::qp::DenseQpSolver> hard;
    std::unique_ptr<solvers::qp::SoftConstraintQpSolver> soft;
  };
  SizedSolver& solver_for(int layout, int n, int m);
  // The sample's QP in condenser_.qp() (stage data, linearisation, condensing, the added terms),
  // and its layout's solver.
  SizedSolver& build_qp(const GaitSchedule& gait, const MpcMeasurement& measurement);
  int solvers_built_in_steps_ = 0;
  solvers::qp::SoftConstraintQpSolver* soft_solver(SizedSolver& s);
  void set_stage_data(const GaitSchedule& gait, const MpcMeasurement& measurement);
  // λ, σ and the couplings of the three-mass CoP (3.34) per stage (three_mass_preview.hpp).
  void set_leg_terms(const GaitSchedule& gait, const MpcMeasurement& measurement, const Eigen::Vector2d& f0);
  // The CoM rows (3.8), (3.9), (3.17) of stage k, which lands `landing` after `rear` supported
  // (the touchdown rows only if `touchdown_rows`).
  void set_com_rows(int k, Support rear, Support landing, bool touchdown_rows);
  // Each face's tightest offset over the bands covering the CoM heights [low, high] (throws if the
  // set does not cover them), into com_offsets_.
  void tightest_offsets(Support side, bool on_toe, double low, double high);

  Scenario scenario_;
  models::LipmWalking model_;
  int N_;
  std::unique_ptr<transcription::MultipleShooting> transcription_;
  ocp::OcpQp qp_;
  solvers::Condenser condenser_;
  std::vector<SizedSolver> solvers_;
  std::vector<PreviewStage> preview_;
  solvers::qp::WorkingSet working_set_, shifted_set_;
  bool have_working_set_ = false;
  solvers::qp::QpResult soft_view_;
  Eigen::VectorXd w_, x0_, plan_, previous_plan_;
  Eigen::VectorXd parameters_, u_lower_, u_upper_, h_lower_, h_upper_;
  std::optional<robot::ReachableSet> reachable_;  // the CoM polygons (§3.2), if the scheme uses them
  std::array<bool, models::LipmWalking::max_polygon_edges> inner_edge_{};  // edges facing the support
  double toe_joint_ = 0.0, max_cop_beyond_toe_ = 0.0;
  // c^z, c̈^z at samples 0..N+1 of the preview (0: now; N+1: c^z as at N, for the rows of k + 2)
  Eigen::VectorXd sample_height_, sample_acceleration_;
  std::array<double, models::LipmWalking::max_com_faces> com_offsets_{}, flat_offsets_{};
  Eigen::VectorXd height_, height_acceleration_;  // c^z, c̈^z at samples k + 1 (vertical_motion.hpp)
  int previous_plan_age_ = 0;
  std::vector<solvers::Condenser::StateTerm> mean_velocity_terms_;  // (2.29), if γ > 0
  Eigen::VectorXd mean_velocity_target_;
  int mean_velocity_lag_ = 0;
  double two_steps_ = 0.0;            // 2 τ_step [s]
  Eigen::Matrix2Xd stage_reference_;  // ċ_ref of stage k in the world frame [2 × N]
  Eigen::MatrixXd stage_parameters_;  // p of stage k [np × N]
  // The three-mass CoP (appendix C): the steps the gait fixes and which are free, per stage; the
  // legs' terms; their couplings to free steps as terms of the dense QP's CoP rows (3.50).
  std::vector<Eigen::Vector2d> steps_;
  std::vector<char> step_free_;
  std::vector<LegCopTerms> leg_terms_;
  LegCopTerms leg_terms_now_;  // of sample 0
  std::vector<double> support_yaw_;  // of sample k + 1's support
  std::vector<solvers::Condenser::ControlTerm> leg_couplings_;
  MpcSolution solution_;
};

}  // namespace stride::walking

#pragma once
// The biped of chapter 3 (issue 16) on MuJoCo's rigid-body engine: an MJCF model
// (data/biped/hrp2_like.xml by default), its forward kinematics and centre of mass from MuJoCo,
// and the analytic inverse kinematics of its legs (waist pose + ankle pose → the six joint
// angles, within their limits, or why not).
//
// Leg structure the IK needs, checked when a model is loaded: hip yaw (z), roll (x) and pitch (y)
// axes meeting at the hip point; thigh and shank straight down along −z at q = 0; knee pitch (y);
// ankle pitch (y) and roll (x) meeting at the ankle point; a toe pitch joint (−y: + lifts the
// heel) in the sole; box geoms `<side>_heel` and `<side>_toe` whose undersides are the sole.
#include <array>
#include <filesystem>
#include <string>
#include <string_view>
#include <utility>

#include <Eigen/Core>

struct mjModel_;
struct mjData_;

namespace stride::robot {

enum class Side { Left, Right };
std::string_view to_string(Side side);

/// A leg's joint angles [rad]: hip yaw, hip roll, hip pitch, knee, ankle pitch, ankle roll.
using LegAngles = Eigen::Matrix<double, 6, 1>;
inline constexpr std::array<std::string_view, 6> kLegJointNames = {"hip_yaw", "hip_roll", "hip_pitch",
                                                                    "knee", "ankle_pitch", "ankle_roll"};

/// A frame in the world: origin and orientation (columns: the frame's axes in world coordinates).
struct Pose {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
};

struct BipedConfiguration {
  Pose waist;  // the waist body's frame (the hips hang from it)
  LegAngles left = LegAngles::Zero(), right = LegAngles::Zero();
  double left_toe = 0.0, right_toe = 0.0;  // [rad], + lifts the heel part about the toe joint
};

/// Rates (or their derivatives) of a configuration: the waist's linear and angular velocity in
/// the world frame, the joint rates.
struct BipedRates {
  Eigen::Vector3d waist_linear = Eigen::Vector3d::Zero(), waist_angular = Eigen::Vector3d::Zero();
  LegAngles left = LegAngles::Zero(), right = LegAngles::Zero();
  double left_toe = 0.0, right_toe = 0.0;
};

/// A rectangle of the sole in a foot frame: x in [x_min, x_max], y in [y_min, y_max] [m].
struct SoleRectangle {
  double x_min = 0.0, x_max = 0.0, y_min = 0.0, y_max = 0.0;
};

/// What the model says about one leg, read from the MJCF at load time.
struct LegGeometry {
  Eigen::Vector3d hip_offset;   // the hip point in the waist frame
  double thigh = 0.0;           // hip point → knee axis [m]
  double shank = 0.0;           // knee axis → ankle point [m]
  Eigen::Vector3d sole_offset;  // the sole's centre in the foot (ankle) frame
  Eigen::Vector3d toe_offset;   // the toe joint in the foot frame
  SoleRectangle sole;           // the whole sole (heel part and toe), about the sole's centre, foot frame
  SoleRectangle toe;            // the toe segment's underside, about the toe joint, toe frame
  std::array<std::pair<double, double>, 6> limits;  // each joint's range [rad]
  std::pair<double, double> toe_limits;
};

/// The ankle frame of a foot whose sole, were it flat, would have its centre at `sole_centre`
/// turned by `yaw`; with `toe_angle` > 0 the foot is turned heel up about its toe joint, which
/// stays where the flat foot has it (the toe segment flat on the ground, §3.3).
Pose foot_ankle_pose(const LegGeometry& leg, const Eigen::Vector3d& sole_centre, double yaw, double toe_angle = 0.0);

enum class IkStatus { Solved, Unreachable, OutsideJointLimits };
std::string_view to_string(IkStatus status);

struct LegIk {
  IkStatus status = IkStatus::Unreachable;
  LegAngles q = LegAngles::Zero();  // the solution (also when outside the limits; zero if unreachable)
  double limit_violation = 0.0;     // the largest excess of an angle over its range [rad]
  std::string message;              // why, for any status but Solved
};

class Biped {
 public:
  /// Loads an MJCF file; throws std::runtime_error naming the file and MuJoCo's message, or
  /// what of the structure above the model lacks.
  explicit Biped(const std::filesystem::path& mjcf = default_model());
  ~Biped();
  Biped(Biped&& other) noexcept;
  Biped& operator=(Biped&& other) noexcept;
  Biped(const Biped&) = delete;
  Biped& operator=(const Biped&) = delete;

  /// data/biped/hrp2_like.xml among stride's resources (platform/resources.hpp).
  static std::filesystem::path default_model();

  const LegGeometry& leg(Side side) const { return legs_[index(side)]; }
  double total_mass() const { return total_mass_; }
  double leg_mass(Side side) const { return leg_mass_[index(side)]; }

  /// Sets MuJoCo's configuration and runs its forward kinematics and centre-of-mass pass.
  void set_configuration(const BipedConfiguration& configuration);
  /// Sets the configuration with its velocities and accelerations (MuJoCo's qpos, qvel, qacc)
  /// and runs the kinematics, as the inverse dynamics (robot/inverse_dynamics.hpp) need them.
  void set_motion(const BipedConfiguration& configuration, const BipedRates& velocity, const BipedRates& acceleration);
  /// Frames after set_configuration: the ankle point with the foot's orientation, the sole's
  /// centre, the waist; the whole robot's centre of mass.
  Pose ankle(Side side) const;
  Pose sole(Side side) const;
  Pose waist() const;
  Eigen::Vector3d com() const;
  /// The centre of mass of a leg (its subtree from the hip yaw link down) after set_configuration.
  Eigen::Vector3d leg_com(Side side) const;
  /// The rigid bodies, 1 ≤ b < body_count() (0 is the world): mass, principal moments of
  /// inertia, and after set_configuration the inertial frame (the body's CoM, principal axes).
  int body_count() const;
  double body_mass(int body) const;
  Eigen::Vector3d body_inertia(int body) const;
  Pose body_inertial_frame(int body) const;

  /// The leg's joint angles that put its ankle frame at `ankle` with the waist at `waist`
  /// (knee flexed forward, the only branch within the knee's range).
  LegIk leg_ik(Side side, const Pose& waist, const Pose& ankle) const;

  const mjModel_* model() const { return model_; }
  mjData_* data() { return data_; }
  const mjData_* data() const { return data_; }
  /// MuJoCo's ids: the foot and toe bodies of a leg, the dof of each leg joint and of the toe.
  int foot_body(Side side) const;
  int toe_body(Side side) const;
  int joint_dof(Side side, int joint) const { return dof_[index(side)][joint]; }
  int toe_dof(Side side) const { return toe_dof_[index(side)]; }

 private:
  static int index(Side side) { return side == Side::Left ? 0 : 1; }
  Pose site_pose(int site) const;
  void swap(Biped& other) noexcept;
  void check_structure(const std::string& file);

  mjModel_* model_ = nullptr;
  mjData_* data_ = nullptr;
  std::array<LegGeometry, 2> legs_;
  std::array<std::array<int, 6>, 2> qpos_ = {};  // qpos address of each leg joint
  std::array<std::array<int, 6>, 2> dof_ = {};   // dof address of each leg joint
  std::array<int, 2> leg_body_ = {};  // the hip yaw link: the top of each leg's subtree
  std::array<int, 2> toe_qpos_ = {}, toe_dof_ = {}, ankle_site_ = {}, sole_site_ = {};
  int waist_body_ = -1;
  double total_mass_ = 0.0;
  std::array<double, 2> leg_mass_ = {};
};

}  // namespace stride::robot

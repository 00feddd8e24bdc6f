#include <stride/robot/biped.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>

#include <Eigen/Geometry>
#include <mujoco/mujoco.h>

#include <stride/platform/resources.hpp>

namespace stride::robot {

namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

constexpr double kStructureTolerance = 1e-9;  // [m], [-]: axes and points of the MJCF
constexpr double kLimitTolerance = 1e-12;     // [rad]: an angle this far past a range is on it

double degrees(double radians) { return radians * 180.0 / std::numbers::pi; }

Matrix3d rot_x(double a) { return Eigen::AngleAxisd(a, Vector3d::UnitX()).toRotationMatrix(); }
Matrix3d rot_y(double a) { return Eigen::AngleAxisd(a, Vector3d::UnitY()).toRotationMatrix(); }

Vector3d vec(const mjtNum* p) { return Vector3d(p[0], p[1], p[2]); }

Matrix3d mat(const mjtNum* m) {  // MuJoCo's 3 × 3 matrices are row-major
  Matrix3d r;
  r << m[0], m[1], m[2], m[3], m[4], m[5], m[6], m[7], m[8];
  return r;
}

std::string prefix(Side side) { return side == Side::Left ? "left_" : "right_"; }

}  // namespace

std::string_view to_string(Side side) { return side == Side::Left ? "left" : "right"; }

std::string_view to_string(IkStatus status) {
  switch (status) {
    case IkStatus::Solved: return "solved";
    case IkStatus::Unreachable: return "unreachable";
    case IkStatus::OutsideJointLimits: return "outside_joint_limits";
  }
  return "unknown";
}

Pose foot_ankle_pose(const LegGeometry& leg, const Vector3d& sole_centre, double yaw, double toe_angle) {
  const Matrix3d turn = Eigen::AngleAxisd(yaw, Vector3d::UnitZ()).toRotationMatrix();
  // Heel up is a rotation about the foot's +y axis: its forward axis tilts down.
  const Matrix3d foot = turn * rot_y(toe_angle);
  const Vector3d toe_joint = sole_centre + turn * (leg.toe_offset - leg.sole_offset);
  Pose ankle;
  ankle.rotation = foot;
  ankle.position = toe_joint - foot * leg.toe_offset;
  return ankle;
}

std::filesystem::path Biped::default_model() { return platform::resource_folder("data") / "biped" / "hrp2_like.xml"; }

Biped::Biped(const std::filesystem::path& mjcf) {
  char error[1000] = "";
  model_ = mj_loadXML(mjcf.c_str(), nullptr, error, sizeof error);
  if (!model_) throw std::runtime_error("cannot load the biped model " + mjcf.string() + ": " + error);
  // The biped is never simulated forward: its joint ranges bound the IK (leg_ik), they exert no
  // force. Without this, mj_inverse would count a range's constraint force past its edge.
  model_->opt.disableflags |= mjDSBL_CONSTRAINT;
  data_ = mj_makeData(model_);
  if (!data_) {
    mj_deleteModel(model_);
    throw std::runtime_error("MuJoCo could not allocate the data of " + mjcf.string());
  }
  try {
    check_structure(mjcf.string());
  } catch (...) {
    mj_deleteData(data_);
    mj_deleteModel(model_);
    throw;
  }
}

Biped::~Biped() {
  if (data_) mj_deleteData(data_);
  if (model_) mj_deleteModel(model_);
}

Biped::Biped(Biped&& other) noexcept { swap(other); }

Biped& Biped::operator=(Biped&& other) noexcept {
  swap(other);  // `other` frees what this held
  return *this;
}

void Biped::swap(Biped& other) noexcept {
  std::swap(model_, other.model_);
  std::swap(data_, other.data_);
  std::swap(legs_, other.legs_);
  std::swap(qpos_, other.qpos_);
  std::swap(dof_, other.dof_);
  std::swap(toe_qpos_, other.toe_qpos_);
  std::swap(toe_dof_, other.toe_dof_);
  std::swap(ankle_site_, other.ankle_site_);
  std::swap(sole_site_, other.sole_site_);
  std::swap(waist_body_, other.waist_body_);
  std::swap(total_mass_, other.total_mass_);
  std::swap(leg_mass_, other.leg_mass_);
  std::swap(leg_body_, other.leg_body_);
}

// Finds the named joints, sites and bodies and checks, at q = 0 with the waist at the origin,
// that the legs have the structure the analytic IK assumes; reads their geometry.
void Biped::check_structure(const std::string& file) {
  const auto id = [&](int type, const std::string& name, const char* what) {
    const int i = mj_name2id(model_, type, name.c_str());
    if (i < 0) throw std::runtime_error(file + ": the biped model has no " + what + " '" + name + "'");
    return i;
  };
  const auto hinge = [&](const std::string& name) {
    const int j = id(mjOBJ_JOINT, name, "joint");
    if (model_->jnt_type[j] != mjJNT_HINGE) throw std::runtime_error(file + ": joint '" + name + "' is not a hinge");
    if (!model_->jnt_limited[j]) throw std::runtime_error(file + ": joint '" + name + "' has no range");
    return j;
  };
  const int root = id(mjOBJ_JOINT, "root", "joint");
  if (model_->jnt_type[root] != mjJNT_FREE) throw std::runtime_error(file + ": joint 'root' is not a free joint");
  waist_body_ = id(mjOBJ_BODY, "waist", "body");
  if (model_->jnt_bodyid[root] != waist_body_) throw std::runtime_error(file + ": the free joint 'root' is not the waist's");

  BipedConfiguration zero;
  std::array<std::array<int, 6>, 2> joints{};
  std::array<int, 2> toes{};
  for (Side side : {Side::Left, Side::Right}) {
    const int s = index(side);
    for (int k = 0; k < 6; ++k) {
      joints[s][k] = hinge(prefix(side) + std::string(kLegJointNames[k]));
      qpos_[s][k] = model_->jnt_qposadr[joints[s][k]];
      dof_[s][k] = model_->jnt_dofadr[joints[s][k]];
      legs_[s].limits[k] = {model_->jnt_range[2 * joints[s][k]], model_->jnt_range[2 * joints[s][k] + 1]};
    }
    toes[s] = hinge(prefix(side) + "toe");
    toe_qpos_[s] = model_->jnt_qposadr[toes[s]];
    toe_dof_[s] = model_->jnt_dofadr[toes[s]];
    legs_[s].toe_limits = {model_->jnt_range[2 * toes[s]], model_->jnt_range[2 * toes[s] + 1]};
    ankle_site_[s] = id(mjOBJ_SITE, prefix(side) + "ankle", "site");
    sole_site_[s] = id(mjOBJ_SITE, prefix(side) + "sole", "site");
  }
  set_configuration(zero);

  const Vector3d axes[6] = {Vector3d::UnitZ(), Vector3d::UnitX(), Vector3d::UnitY(),
                            Vector3d::UnitY(), Vector3d::UnitY(), Vector3d::UnitX()};
  for (Side side : {Side::Left, Side::Right}) {
    const int s = index(side);
    const auto fail = [&](const std::string& what) {
      throw std::runtime_error(file + ": the " + std::string(to_string(side)) + " leg " + what +
                               " (the analytic leg IK needs the structure of robot/biped.hpp)");
    };
    const auto anchor = [&](int k) { return vec(data_->xanchor + 3 * joints[s][k]); };
    for (int k = 0; k < 6; ++k)
      if ((vec(data_->xaxis + 3 * joints[s][k]) - axes[k]).norm() > kStructureTolerance)
        fail("joint " + std::string(kLegJointNames[k]) + " does not turn about the expected axis at q = 0");
    if ((vec(data_->xaxis + 3 * toes[s]) + Vector3d::UnitY()).norm() > kStructureTolerance)
      fail("toe joint does not turn about -y at q = 0 (+ lifts the heel)");
    const Vector3d hip = anchor(0), knee = anchor(3), ankle = anchor(4);
    if ((anchor(1) - hip).norm() > kStructureTolerance || (anchor(2) - hip).norm() > kStructureTolerance)
      fail("hip's yaw, roll and pitch axes do not meet in one point");
    if ((anchor(5) - ankle).norm() > kStructureTolerance) fail("ankle's pitch and roll axes do not meet in one point");
    if ((knee - hip).head<2>().norm() > kStructureTolerance || (ankle - knee).head<2>().norm() > kStructureTolerance)
      fail("thigh and shank do not hang straight down at q = 0");
    const Pose foot = this->ankle(side);
    if ((foot.position - ankle).norm() > kStructureTolerance) fail("site " + prefix(side) + "ankle is not at the ankle point");
    LegGeometry& g = legs_[s];
    g.hip_offset = hip;  // the waist is at the origin, unrotated
    g.thigh = hip.z() - knee.z();
    g.shank = knee.z() - ankle.z();
    if (g.thigh <= 0.0 || g.shank <= 0.0) fail("has a thigh or shank of non-positive length");
    g.sole_offset = foot.rotation.transpose() * (vec(data_->site_xpos + 3 * sole_site_[s]) - ankle);
    g.toe_offset = foot.rotation.transpose() * (vec(data_->xanchor + 3 * toes[s]) - ankle);
    // The sole: the undersides of the heel and toe boxes, which must lie in the sole's plane.
    const auto underside = [&](const std::string& name, const Vector3d& origin) {
      const int geom = id(mjOBJ_GEOM, prefix(side) + name, "geom");
      if (model_->geom_type[geom] != mjGEOM_BOX) fail("geom " + prefix(side) + name + " is not a box");
      const Vector3d centre = vec(data_->geom_xpos + 3 * geom) - origin, half = vec(model_->geom_size + 3 * geom);
      if ((mat(data_->geom_xmat + 9 * geom) - Matrix3d::Identity()).norm() > kStructureTolerance)
        fail("geom " + prefix(side) + name + " is turned at q = 0");
      if (std::abs(centre.z() - half.z() - (g.sole_offset.z() - (origin - ankle).z())) > kStructureTolerance)
        fail("geom " + prefix(side) + name + " does not rest on the sole's plane");
      return SoleRectangle{centre.x() - half.x(), centre.x() + half.x(), centre.y() - half.y(), centre.y() + half.y()};
    };
    const Vector3d sole_centre = ankle + g.sole_offset, toe_joint = ankle + g.toe_offset;
    const SoleRectangle heel = underside("heel", sole_centre);
    g.toe = underside("toe", toe_joint);
    if (std::abs(g.toe_offset.z() - g.sole_offset.z()) > kStructureTolerance)
      fail("toe joint does not lie in the sole's plane");
    const Vector3d toe_shift = g.toe_offset - g.sole_offset;
    g.sole = {std::min(heel.x_min, g.toe.x_min + toe_shift.x()), std::max(heel.x_max, g.toe.x_max + toe_shift.x()),
              std::min(heel.y_min, g.toe.y_min + toe_shift.y()), std::max(heel.y_max, g.toe.y_max + toe_shift.y())};
  }

  // Masses: the whole robot, and each leg's subtree (from the hip yaw link down).
  total_mass_ = 0.0;
  for (int b = 1; b < model_->nbody; ++b) total_mass_ += model_->body_mass[b];
  for (Side side : {Side::Left, Side::Right}) {
    const int top = model_->jnt_bodyid[joints[index(side)][0]];
    double mass = 0.0;
    for (int b = 1; b < model_->nbody; ++b) {
      int a = b;
      while (a > 0 && a != top) a = model_->body_parentid[a];
      if (a == top) mass += model_->body_mass[b];
    }
    leg_mass_[index(side)] = mass;
    leg_body_[index(side)] = top;
  }
}

void Biped::set_configuration(const BipedConfiguration& c) {
  const int root = model_->jnt_qposadr[model_->body_jntadr[waist_body_]];
  const Eigen::Quaterniond q(c.waist.rotation);
  mjtNum* qpos = data_->qpos;
  for (int i = 0; i < 3; ++i) qpos[root + i] = c.waist.position(i);
  qpos[root + 3] = q.w();
  qpos[root + 4] = q.x();
  qpos[root + 5] = q.y();
  qpos[root + 6] = q.z();
  for (int k = 0; k < 6; ++k) {
    qpos[qpos_[0][k]] = c.left(k);
    qpos[qpos_[1][k]] = c.right(k);
  }
  qpos[toe_qpos_[0]] = c.left_toe;
  qpos[toe_qpos_[1]] = c.right_toe;
  mj_kinematics(model_, data_);
  mj_comPos(model_, data_);
}

void Biped::set_motion(const BipedConfiguration& c, const BipedRates& v, const BipedRates& a) {
  // The free joint's rates: the waist origin's linear velocity in the world frame, its angular
  // velocity in the waist frame; d/dt (Rᵀω) = Rᵀω̇ (the term −Rᵀ(ω × ω) vanishes).
  const int root = model_->jnt_dofadr[model_->body_jntadr[waist_body_]];
  const auto fill = [&](mjtNum* out, const BipedRates& r) {
    const Vector3d local = c.waist.rotation.transpose() * r.waist_angular;
    for (int i = 0; i < 3; ++i) out[root + i] = r.waist_linear(i), out[root + 3 + i] = local(i);
    for (int k = 0; k < 6; ++k) {
      out[dof_[0][k]] = r.left(k);
      out[dof_[1][k]] = r.right(k);
    }
    out[toe_dof_[0]] = r.left_toe;
    out[toe_dof_[1]] = r.right_toe;
  };
  fill(data_->qvel, v);
  fill(data_->qacc, a);
  set_configuration(c);
}

int Biped::body_count() const { return model_->nbody; }
double Biped::body_mass(int body) const { return model_->body_mass[body]; }
Eigen::Vector3d Biped::body_inertia(int body) const { return vec(model_->body_inertia + 3 * body); }
Pose Biped::body_inertial_frame(int body) const { return {vec(data_->xipos + 3 * body), mat(data_->ximat + 9 * body)}; }

int Biped::foot_body(Side side) const { return model_->jnt_bodyid[model_->dof_jntid[dof_[index(side)][5]]]; }
int Biped::toe_body(Side side) const { return model_->jnt_bodyid[model_->dof_jntid[toe_dof_[index(side)]]]; }

Pose Biped::site_pose(int site) const { return {vec(data_->site_xpos + 3 * site), mat(data_->site_xmat + 9 * site)}; }
Pose Biped::ankle(Side side) const { return site_pose(ankle_site_[index(side)]); }
Pose Biped::sole(Side side) const { return site_pose(sole_site_[index(side)]); }
Pose Biped::waist() const { return {vec(data_->xpos + 3 * waist_body_), mat(data_->xmat + 9 * waist_body_)}; }
Eigen::Vector3d Biped::com() const { return vec(data_->subtree_com); }  // body 0: the world, i.e. everything
Eigen::Vector3d Biped::leg_com(Side side) const { return vec(data_->subtree_com + 3 * leg_body_[index(side)]); }

// The closed form for a leg of this structure. With r = R_fᵀ(p_hip − p_ankle), the hip seen from
// the ankle in the foot frame, R_f = R_w Rz(q1) Rx(q2) Ry(q3) Ry(q4) Ry(q5) Rx(q6) and
// r = Rx(q6)ᵀ Ry(q5)ᵀ (Ry(q4)ᵀ (0, 0, A) + (0, 0, B)), A the thigh and B the shank:
//   |r|² = A² + B² + 2AB cos q4                       (knee)
//   Rx(q6) r has no y component: q6 = atan(r_y / r_z)  (ankle roll)
//   q5 = atan2(−A sin q4, A cos q4 + B) − atan2(r_x, (Rx(q6) r)_z)   (ankle pitch)
//   Rz(q1) Rx(q2) Ry(q3) = R_wᵀ R_f Rx(q6)ᵀ Ry(q4 + q5)ᵀ = M:
//   q1 = atan2(−M01, M11), q2 = atan2(M21, −M01 sin q1 + M11 cos q1), q3 = atan2(−M20, M22).
LegIk Biped::leg_ik(Side side, const Pose& waist, const Pose& ankle) const {
  const LegGeometry& g = leg(side);
  const double A = g.thigh, B = g.shank;
  LegIk result;
  const Vector3d hip = waist.position + waist.rotation * g.hip_offset;
  const Vector3d r = ankle.rotation.transpose() * (hip - ankle.position);
  const double C = r.norm();
  if (!std::isfinite(C)) {
    result.message = "the waist or ankle pose is not finite";
    return result;
  }
  if (C > A + B || C < std::abs(A - B)) {
    char text[200];
    std::snprintf(text, sizeof text, "the ankle is %.4f m from the hip; the %s leg reaches %.4f to %.4f m", C,
                  std::string(to_string(side)).c_str(), std::abs(A - B), A + B);
    result.message = text;
    return result;
  }
  LegAngles& q = result.q;
  q(3) = std::acos(std::clamp((C * C - A * A - B * B) / (2.0 * A * B), -1.0, 1.0));
  // Of the two ankle rolls that zero the y component, the one within (−90°, 90°) (the other is
  // never within an ankle's range); `along` is then the z component of Rx(q6) r.
  q(5) = r.z() >= 0.0 ? std::atan2(r.y(), r.z()) : std::atan2(-r.y(), -r.z());
  const double along = std::sin(q(5)) * r.y() + std::cos(q(5)) * r.z();
  q(4) = std::atan2(-A * std::sin(q(3)), A * std::cos(q(3)) + B) - std::atan2(r.x(), along);
  const Matrix3d M = waist.rotation.transpose() * ankle.rotation * rot_x(-q(5)) * rot_y(-q(3) - q(4));
  q(0) = std::atan2(-M(0, 1), M(1, 1));
  q(1) = std::atan2(M(2, 1), -M(0, 1) * std::sin(q(0)) + M(1, 1) * std::cos(q(0)));
  q(2) = std::atan2(-M(2, 0), M(2, 2));

  int worst = -1;
  for (int k = 0; k < 6; ++k) {
    const auto [lo, hi] = g.limits[k];
    const double excess = std::max({lo - q(k), q(k) - hi, 0.0});
    if (excess > result.limit_violation) result.limit_violation = excess, worst = k;
  }
  if (worst >= 0 && result.limit_violation > kLimitTolerance) {
    char text[200];
    std::snprintf(text, sizeof text, "%s %s at %.2f deg is outside its range [%.1f, %.1f] deg by %.2f deg",
                  std::string(to_string(side)).c_str(), std::string(kLegJointNames[worst]).c_str(), degrees(q(worst)),
                  degrees(g.limits[worst].first), degrees(g.limits[worst].second), degrees(result.limit_violation));
    result.status = IkStatus::OutsideJointLimits;
    result.message = text;
    return result;
  }
  result.limit_violation = 0.0;
  result.status = IkStatus::Solved;
  return result;
}

}  // namespace stride::robot

#include <stride/robot/inverse_dynamics.hpp>

#include <cmath>
#include <stdexcept>

#include <Eigen/Geometry>

#include <mujoco/mujoco.h>

namespace stride::robot {

namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

Vector3d vec(const mjtNum* p) { return Vector3d(p[0], p[1], p[2]); }

Matrix3d mat(const mjtNum* m) {  // row-major
  Matrix3d r;
  r << m[0], m[1], m[2], m[3], m[4], m[5], m[6], m[7], m[8];
  return r;
}

}  // namespace

ContactPatch InverseDynamics::patch(const Biped& biped, Side side, FootContact contact) {
  const mjData* d = biped.data();
  ContactPatch p;
  if (contact == FootContact::Toe) {  // the toe joint is the toe body's origin
    const int toe = biped.toe_body(side);
    p.origin = vec(d->xpos + 3 * toe);
    p.rotation = mat(d->xmat + 9 * toe);
    p.rectangle = biped.leg(side).toe;
  } else {
    const Pose sole = biped.sole(side);
    p.origin = sole.position;
    p.rotation = sole.rotation;
    p.rectangle = biped.leg(side).sole;
  }
  return p;
}

const InverseDynamicsResult& InverseDynamics::compute(Biped& biped, const std::array<FootContact, 2>& contacts) {
  const mjModel* m = biped.model();
  mjData* d = biped.data();
  InverseDynamicsResult& r = result_;
  const int nv = m->nv;
  if (jacp_.cols() != nv) jacp_.resize(3, nv), jacr_.resize(3, nv), generalised_.resize(nv);
  mj_inverse(m, d);

  // The free joint's rows: the force (world frame) and the moment about the waist's origin in
  // the waist's frame; about the world origin M_O = R M_w + x_w × F.
  const Pose waist = biped.waist();
  r.force = vec(d->qfrc_inverse);
  r.moment = waist.rotation * vec(d->qfrc_inverse + 3) + waist.position.cross(r.force);

  std::array<const ContactPatch*, 2> loaded = {nullptr, nullptr};
  std::array<int, 2> foot_of = {-1, -1};
  int count = 0;
  for (int foot = 0; foot < 2; ++foot) {
    ContactState& c = r.feet[foot];
    c = ContactState{};
    c.contact = contacts[foot];
    if (c.contact == FootContact::None) continue;
    c.patch = patch(biped, foot == 0 ? Side::Left : Side::Right, c.contact);
    loaded[count] = &c.patch;
    foot_of[count++] = foot;
  }
  if (count == 0) throw std::invalid_argument("inverse dynamics: no foot touches the ground");

  // The ground plane through the first contact: M about (0, 0, h) is M_O − (0, 0, h) × F.
  const Vector3d ground(0.0, 0.0, loaded[0]->origin.z());
  const Vector3d moment_on_ground = r.moment - ground.cross(r.force);
  r.cop = Eigen::Vector2d(-moment_on_ground.y(), moment_on_ground.x()) / r.force.z();

  const WrenchSplit::Result& s = split_.split(r.force, r.moment, *loaded[0], loaded[1]);
  r.supported = s.supported;
  // What the generalised forces need beyond the feet's wrenches (J_footᵀ w on the body that
  // touches: the foot, or the toe segment): the joint torques, and ~0 in the free joint's rows.
  generalised_ = Eigen::Map<const Eigen::VectorXd>(d->qfrc_inverse, nv);
  for (int i = 0; i < count; ++i) {
    ContactState& c = r.feet[foot_of[i]];
    c.wrench = s.feet[i];
    c.cop = patch_cop(c.patch, c.wrench);
    c.margin = std::isfinite(c.cop.x()) ? rectangle_margin(c.patch.rectangle, c.cop) : std::nan("");
    const Side side = foot_of[i] == 0 ? Side::Left : Side::Right;
    const LegGeometry& leg = biped.leg(side);
    const bool on_toe_segment = c.contact == FootContact::Toe ||
                                (std::isfinite(c.cop.x()) && c.cop.x() > leg.toe_offset.x() - leg.sole_offset.x());
    const int body = on_toe_segment ? biped.toe_body(side) : biped.foot_body(side);
    mj_jac(m, d, jacp_.data(), jacr_.data(), c.patch.origin.data(), body);
    generalised_.noalias() -= jacp_.transpose() * c.wrench.force + jacr_.transpose() * c.wrench.moment;
  }
  r.root_residual = generalised_.head<6>().cwiseAbs().maxCoeff();
  for (Side leg : {Side::Left, Side::Right}) {
    const int offset = leg == Side::Left ? 0 : 6;
    for (int k = 0; k < 6; ++k) {
      r.torques(offset + k) = generalised_(biped.joint_dof(leg, k));
      r.rates(offset + k) = d->qvel[biped.joint_dof(leg, k)];
    }
    r.torques(12 + offset / 6) = generalised_(biped.toe_dof(leg));
    r.rates(12 + offset / 6) = d->qvel[biped.toe_dof(leg)];
  }
  return r;
}

}  // namespace stride::robot

#pragma once
// The cost residuals the 3D point-mass models of chapter 4 share, for the CoM c = x[0..2] and
// the support foot's centre `foot` [3] (on its surface):
//   leg length (4.35):          ‖c − foot‖ − l0
//   terminal CoM above the foot (4.37): c − foot − (0, 0, l0)
//   terminal rest, when the horizon ends standing: at_rest · ċ (at_rest ∈ {0, 1})
#include <stride/ocp/scalar_math.hpp>

namespace stride::models {

template <class T>
T leg_length_residual(const T* x, const T* foot, double leg_length) {
  const T dx = x[0] - foot[0], dy = x[1] - foot[1], dz = x[2] - foot[2];
  return sqrt(dx * dx + dy * dy + dz * dz) - leg_length;
}

template <class T>
void com_above_foot_residual(const T* x, const T* foot, double leg_length, T* r) {
  r[0] = x[0] - foot[0];
  r[1] = x[1] - foot[1];
  r[2] = x[2] - foot[2] - leg_length;
}

// Not in the thesis: (4.37) only places the CoM, and a horizon of one step then leaves the
// vertical bounce of the SLIP term (4.43) free to grow while the robot stands (stairs_slip
// fell after 38 s standing on its last footstep). When the horizon ends standing, its last
// state is also asked to be at rest. at_rest is a stage parameter: 1 standing, 0 walking.
template <class T>
void rest_residual(const T* x, const T& at_rest, T* r) {
  for (int i = 0; i < 3; ++i) r[i] = at_rest * x[3 + i];
}

}  // namespace stride::models

#pragma once
// The cost residuals the 3D point-mass models of chapter 4 share, for the CoM c = x[0..2] and
// the support foot's centre `foot` [3] (on its surface):
//   leg length (4.35):          ‖c − foot‖ − l0
//   terminal CoM above the foot (4.37): c − foot − (0, 0, l0)
#include "ocp/scalar_math.hpp"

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

}  // namespace stride::models

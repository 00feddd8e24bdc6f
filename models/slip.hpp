#pragma once
// The SLIP compliance term (4.42)–(4.43) of §4.3.2: a least-squares residual that pulls the CoM
// acceleration towards that of a spring-loaded inverted pendulum of stiffness k and rest length
// l0 between the CoM c and the foot p,
//
//   m c̈ = k (l0 / ‖c − p‖ − 1) (c − p) + m g⃗                                   (4.42)
//   r = c̈ − (k/m) (l0 / ‖c − p‖ − 1) (c − p) − g⃗            as printed in (4.43)
//   r = c̈ − (k/m) (l0 / ‖c − p‖ − 1) (c − p)                 gravity-compensated
//
// with g⃗ = (0, 0, −g), g > 0 (DESIGN.md). As printed, the spring must carry the weight: with
// k/m = 40 s⁻² it does so only when compressed by m g / k ≈ 0.25 m, so a dominant β term lets
// the CoM sink below l0 (DESIGN.md, "Known slips"). The gravity-compensated target keeps only
// the spring's acceleration pattern. Which one reproduces figure 4.4 is a scenario's choice.
#include <cstdint>

#include <stride/ocp/scalar_math.hpp>

namespace stride::models {

enum class SlipTarget : std::int8_t {
  AsPrinted,           // (4.43): the target includes g⃗
  GravityCompensated,  // the spring's acceleration alone
};

struct SlipTerm {
  double stiffness = 2000.0;  // k [kg/s² = N/m], §4.3.2
  double weight = 0.0;        // β of ½ β ‖r‖² (4.43); 0 switches the term off (§4.3.2: 4e-2)
  SlipTarget target = SlipTarget::AsPrinted;

  /// r [3] for the CoM position c [3], its acceleration c̈ [3] and the foot p [3].
  template <class T>
  void residual(const T* c, const T* acceleration, const T* foot, double mass, double gravity,
                double rest_length, T* r) const {
    const T d[3] = {c[0] - foot[0], c[1] - foot[1], c[2] - foot[2]};
    const T length = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    const T spring = (stiffness / mass) * (rest_length / length - 1.0);  // (4.42) per unit mass
    for (int i = 0; i < 3; ++i) r[i] = acceleration[i] - spring * d[i];
    if (target == SlipTarget::AsPrinted) r[2] = r[2] + gravity;  // − g⃗ = + g e_z
  }
};

}  // namespace stride::models

#pragma once
// The predefined CoM height of §3.1 on the gait's sample grid (VerticalMotion in scenario.hpp).
// A support of P samples spans D = (P − 1)T from lift-off (sample 0) to touchdown (P − 1); the
// double support between them is the redirection. Over each support c^z is the quintic from
// (H, v₀, 0) to (H, v₁, 0), H = robot.com_height, v₀ = +V after a redirection (0 into the first
// step), v₁ = −V before one (0 out of the last step); standing, (H, 0, 0). The samples sit at
// the redirection instants and inside single supports, so the double support's own quintic
// (−V to +V at H) never reaches the QP.
#include <Eigen/Core>

#include <stride/walking/gait_schedule.hpp>
#include <stride/walking/scenario.hpp>

namespace stride::walking {

struct HeightState {
  double position = 0.0, velocity = 0.0, acceleration = 0.0;  // c^z, ċ^z, c̈^z
};

/// c^z at the gait's current sample (its state), for a sample time T.
HeightState com_height_at(const GaitSchedule& gait, const VerticalMotion& vertical, double com_height, double T);

/// c^z and c̈^z at samples k + 1, k = 0..N−1, as the gait advances with the reference held
/// (`height` and `acceleration` must have size N; nothing is allocated).
void preview_com_height(const GaitSchedule& gait, bool reference_is_zero, const VerticalMotion& vertical,
                        double com_height, double T, Eigen::Ref<Eigen::VectorXd> height,
                        Eigen::Ref<Eigen::VectorXd> acceleration);

}  // namespace stride::walking

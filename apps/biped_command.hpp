#pragma once
// stride biped reachable-set: computes the CoM polygons (3.4) of §3.2 for a biped's MJCF model and
// stores them with it (robot/reachable_set.hpp), e.g. data/biped/hrp2_like_reachable.txt.
#include <string>

namespace stride::apps {

struct ReachableSetCommand {
  std::string model;               // MJCF file (default: the shipped biped)
  std::string out;                 // the set's file (default: next to the model, *_reachable.txt)
  double stance_height = 0.814;    // the CoM height of the stance that fixes the CoM offset [m]
  double feet_distance = 0.2;      // its feet distance [m]
  double low = 0.70, high = 0.92;  // CoM heights covered [m]
  double band = 0.005;             // band width [m]
  double toe_angle_deg = 45.0;     // the on-toe polygons' toe angle (§3.3)
  double resolution = 0.002;       // [m]
};

int run_reachable_set(const ReachableSetCommand& command);

}  // namespace stride::apps

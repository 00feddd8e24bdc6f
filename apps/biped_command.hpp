#pragma once
// stride biped reachable-set: computes the CoM polygons (3.4) of §3.2 for a biped's MJCF model and
// stores them with it (robot/reachable_set.hpp), e.g. data/biped/hrp2_like_reachable.txt.
// stride biped identify: fits the three masses of appendix C to the biped's true CoP over walks
// at some speeds and compares the CoP predictions of the point mass and of the three masses on
// those and on held-out speeds (walking/three_mass.hpp), then walks each speed again with the
// three-mass MPC and compares the true CoP margins on the biped: identification.md and .json.
#include <string>
#include <vector>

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

struct IdentifyCommand {
  std::string scenario;                             // default: scenarios/walk_com_polyhedron.yaml
  std::vector<double> fit = {0.2, 0.4};             // forward references of the fitted walks [m/s]
  std::vector<double> held_out = {0.1, 0.3, 0.5, 0.6, 0.7, 0.8};  // and of the held-out ones
  double duration = 10.0;                           // of each walk [s]
  std::string out = "results/identification";
};

int run_identify(const IdentifyCommand& command);

}  // namespace stride::apps

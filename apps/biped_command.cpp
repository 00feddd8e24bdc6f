#include <stride/apps/biped_command.hpp>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <numbers>
#include <stdexcept>

#include <stride/apps/progress.hpp>
#include <stride/robot/reachable_set.hpp>
#include <stride/walking/realisability.hpp>

namespace stride::apps {

int run_reachable_set(const ReachableSetCommand& c) {
  const std::filesystem::path model = c.model.empty() ? robot::Biped::default_model() : std::filesystem::path(c.model);
  std::filesystem::path out = c.out;
  if (out.empty()) out = model.parent_path() / (model.stem().string() + "_reachable.txt");
  if (!(c.band > 0.0) || !(c.high > c.low) || !(c.resolution > 0.0))
    throw std::invalid_argument("biped reachable-set: needs --low < --high, a positive --band and --resolution");
  // The thesis' assumption (§3.2): the CoM keeps a fixed offset from the waist, here the one of
  // the standing stance at --stance-height.
  walking::Robot stance;
  stance.com_height = c.stance_height;
  stance.feet_distance = c.feet_distance;
  const walking::RealisabilityCheck check(robot::Biped(model), stance);
  if (!check.stance_problem().empty()) throw std::runtime_error(check.stance_problem());
  robot::ReachableSetOptions options;
  options.resolution = c.resolution;
  const robot::Biped biped(model);
  Progress progress("stride biped reachable-set", (c.high - c.low) / c.band, " bands");
  const robot::ReachableSet set =
      robot::compute_reachable_set(biped, model.filename().string(), check.com_offset(), c.low, c.high, c.band,
                                   c.toe_angle_deg * std::numbers::pi / 180.0, options,
                                   [&](int done, int) { progress.update(done); });
  progress.finish();
  save_reachable_set(set, out);
  std::printf("wrote %s: %zu bands, CoM heights %.3f to %.3f m, CoM offset (%.4f, %.4f, %.4f) m\n", out.c_str(),
              set.bands.size(), set.lowest(), set.highest(), set.com_offset.x(), set.com_offset.y(),
              set.com_offset.z());
  return 0;
}

}  // namespace stride::apps

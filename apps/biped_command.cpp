#include <stride/apps/biped_command.hpp>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <numbers>
#include <stdexcept>

#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include <stride/apps/progress.hpp>
#include <stride/platform/build_record.hpp>
#include <stride/platform/resources.hpp>
#include <stride/robot/reachable_set.hpp>
#include <stride/walking/closed_loop.hpp>
#include <stride/walking/multibody_truth.hpp>
#include <stride/walking/realisability.hpp>
#include <stride/walking/scenario.hpp>
#include <stride/walking/scenario_error.hpp>
#include <stride/walking/three_mass.hpp>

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

namespace {

struct IdentificationRun {
  double speed = 0.0;
  bool fitted = false;
  walking::WalkResult walk;
  walking::MultibodyTruth truth;
  double mean_vx = 0.0;
};

std::string format(const char* pattern, double a, double b = 0.0, double c = 0.0, double d = 0.0) {
  char text[200];
  std::snprintf(text, sizeof text, pattern, a, b, c, d);
  return text;
}

}  // namespace

int run_identify(const IdentifyCommand& c) {
  const std::filesystem::path file =
      c.scenario.empty() ? platform::resource_folder("scenarios") / "walk_com_polyhedron.yaml" : std::filesystem::path(c.scenario);
  if (c.fit.empty()) throw std::invalid_argument("biped identify: --fit needs at least one speed");
  std::vector<IdentificationRun> runs;
  for (const auto& [speeds, fitted] : {std::pair{&c.fit, true}, std::pair{&c.held_out, false}})
    for (double v : *speeds) runs.push_back({v, fitted, {}, {}, 0.0});
  const std::vector<walking::ScenarioOverride> base = {{"duration", format("%.6g", c.duration)}};
  Progress progress("stride biped identify", static_cast<double>(runs.size()), " walks");
  walking::Scenario scenario;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    IdentificationRun& r = runs[i];
    std::vector<walking::ScenarioOverride> overrides = base;
    overrides.push_back({"references[1].vx", format("%.6g", r.speed)});
    try {
      scenario = walking::load_scenario(file, overrides);
    } catch (const walking::ScenarioError& e) {
      std::cerr << "stride biped identify: " << e.what() << '\n';
      return 2;
    }
    r.walk = walking::simulate_walk(scenario);
    if (r.walk.metrics.fell)
      throw std::runtime_error("biped identify: the walk at " + format("%.3g", r.speed) + " m/s fell at t = " +
                               format("%.3g", r.walk.metrics.fall_time) + " s");
    r.truth = walking::multibody_truth(r.walk, scenario);
    r.mean_vx = r.walk.metrics.segments.empty() ? 0.0 : r.walk.metrics.segments.back().mean_velocity.x();
    progress.update(static_cast<double>(i + 1));
  }
  progress.finish();

  // The leg particles at the height of a leg's CoM above the sole in the standing stance.
  const walking::RealisabilityCheck stance(robot::Biped(), scenario.robot);
  if (!stance.stance_problem().empty()) throw std::runtime_error(stance.stance_problem());
  robot::Biped biped;
  biped.set_configuration(stance.stance());
  const double leg_height = biped.leg_com(robot::Side::Left).z();
  std::vector<walking::RecordedWalk> fitted;
  for (const IdentificationRun& r : runs)
    if (r.fitted) fitted.push_back({&r.walk, &r.truth, scenario.horizon.sample_time});
  const walking::MassIdentification id = walking::identify_masses(fitted, leg_height, scenario.robot.gravity);

  std::ostringstream md;
  md << "Appendix C's three masses fitted to the biped's true CoP (3.35)–(3.38), scenario " << file.filename().string()
     << ", " << c.duration << " s walks.\n\n"
     << "| mass | fitted [kg] | the biped's [kg] |\n|---|---|---|\n"
     << format("| waist (at the CoM offset) | %.3f | %.1f (all but the legs) |\n", id.model.waist_mass,
               biped.total_mass() - biped.leg_mass(robot::Side::Left) - biped.leg_mass(robot::Side::Right))
     << format("| left leg (%.3f m above the sole) | %.3f | %.1f |\n", leg_height, id.model.left_mass,
               biped.leg_mass(robot::Side::Left))
     << format("| right leg | %.3f | %.1f |\n", id.model.right_mass, biped.leg_mass(robot::Side::Right))
     << format("\nFit residual (rms of (3.35)): %.4g N m over %.0f rows.\n\n", id.rms_residual, id.rows)
     << "| reference [m/s] | realised [m/s] | walk | point mass: mean, max CoP error [mm] | three masses: mean, max [mm] |\n"
     << "|---|---|---|---|---|\n";
  nlohmann::json walks = nlohmann::json::array();
  for (const IdentificationRun& r : runs) {
    const walking::CopPredictionError e =
        walking::cop_prediction_error(id.model, {&r.walk, &r.truth, scenario.horizon.sample_time}, scenario.robot.gravity);
    md << format("| %.2f | %.3f | ", r.speed, r.mean_vx) << (r.fitted ? "fitted" : "held out")
       << format(" | %.1f, %.1f | %.1f, %.1f |\n", 1e3 * e.one_mass_mean, 1e3 * e.one_mass_max, 1e3 * e.three_mass_mean,
                 1e3 * e.three_mass_max);
    walks.push_back({{"reference_vx", r.speed},
                     {"realised_vx", r.mean_vx},
                     {"fitted", r.fitted},
                     {"samples", e.samples},
                     {"one_mass_cop_error_mean_m", e.one_mass_mean},
                     {"one_mass_cop_error_max_m", e.one_mass_max},
                     {"three_mass_cop_error_mean_m", e.three_mass_mean},
                     {"three_mass_cop_error_max_m", e.three_mass_max}});
  }
  // Closed loop with the identified model (§3.6.4): each walk again with the three-mass MPC
  // (the legs' mean mass), both replayed on the biped.
  md << "\nClosed loop with the identified model (the legs' mean mass), each walk replayed on the biped: the true "
        "CoP's least margin inside the feet (negative: outside) and the truth samples whose wrench no split of the "
        "support can carry.\n\n"
     << "| reference [m/s] | one mass: true CoP margin [mm], unsupported | three masses: true CoP margin [mm], "
        "unsupported |\n|---|---|---|\n";
  nlohmann::json closed_loop = nlohmann::json::array();
  Progress loop_progress("stride biped identify: three-mass closed loops", static_cast<double>(runs.size()), " walks");
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const IdentificationRun& r = runs[i];
    std::vector<walking::ScenarioOverride> overrides = base;
    overrides.push_back({"references[1].vx", format("%.6g", r.speed)});
    walking::Scenario three = walking::load_scenario(file, overrides);
    three.three_mass = {true, id.model.waist_mass, 0.5 * (id.model.left_mass + id.model.right_mass), leg_height};
    const walking::WalkResult walk = walking::simulate_walk(three);
    const walking::TruthSummary& one_mass = r.truth.summary;
    md << format("| %.2f | %.1f, %.0f | ", r.speed, 1e3 * one_mass.min_margin, one_mass.unsupported_samples);
    nlohmann::json row = {{"reference_vx", r.speed},
                          {"one_mass_true_cop_margin_m", one_mass.min_margin},
                          {"one_mass_unsupported_samples", one_mass.unsupported_samples}};
    if (walk.metrics.fell) {
      md << format("fell at t = %.2f s |\n", walk.metrics.fall_time);
      row["three_mass_fell_at_s"] = walk.metrics.fall_time;
    } else {
      const walking::TruthSummary three_mass = walking::multibody_truth(walk, three).summary;
      md << format("%.1f, %.0f |\n", 1e3 * three_mass.min_margin, three_mass.unsupported_samples);
      row["three_mass_true_cop_margin_m"] = three_mass.min_margin;
      row["three_mass_unsupported_samples"] = three_mass.unsupported_samples;
    }
    closed_loop.push_back(row);
    loop_progress.update(static_cast<double>(i + 1));
  }
  loop_progress.finish();
  nlohmann::json json = {{"scenario", file.string()},
                         {"duration_s", c.duration},
                         {"leg_height_m", leg_height},
                         {"masses_kg", {{"waist", id.model.waist_mass}, {"left", id.model.left_mass}, {"right", id.model.right_mass}}},
                         {"rows", id.rows},
                         {"rms_residual_nm", id.rms_residual},
                         {"walks", walks},
                         {"closed_loop", closed_loop}};
  platform::record_build(json);
  const std::filesystem::path dir = c.out;
  std::filesystem::create_directories(dir);
  for (const auto& [name, text] : {std::pair{"identification.md", md.str()}, std::pair{"identification.json", json.dump(2) + "\n"}}) {
    std::ofstream out(dir / name);
    out << text;
    if (!out) throw std::runtime_error("cannot write " + (dir / name).string());
  }
  std::cout << md.str() << "wrote " << (dir / "identification.md").string() << ", "
            << (dir / "identification.json").string() << '\n';
  return 0;
}

}  // namespace stride::apps

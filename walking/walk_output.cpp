#include <stride/walking/walk_output.hpp>

#include <cmath>
#include <fstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include <stride/platform/build_record.hpp>
#include <stride/walking/json_number.hpp>
#include <stride/walking/truth_output.hpp>

namespace stride::walking {

namespace {

std::ofstream open(const std::filesystem::path& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path.string());
  out.precision(9);
  return out;
}


}  // namespace

CsvFile open_trajectory(const std::filesystem::path& file) {
  return CsvFile(file,
                 "t,support,com_x,com_y,com_z,com_vx,com_vy,com_ax,com_ay,cop_x,cop_y,"
                 "foot_l_x,foot_l_y,foot_l_z,foot_l_yaw,foot_r_x,foot_r_y,foot_r_z,foot_r_yaw,"
                 "ref_vx,ref_vy,ref_wz,trunk_yaw,landing_x,landing_y,qp_iterations,qp_variables,"
                 "qp_constraints,qp_us,solve_us,infeasible,realisable,limit_violation,toe_l,toe_r",
                 9);
}

void write_row(CsvFile& trajectory, const WalkSample& s) {
  std::ostream& out = trajectory.row();
  out << s.t << ',' << to_string(s.support) << ',' << s.com(0) << ',' << s.com(3) << ','
      << s.com_height << ',' << s.com(1) << ',' << s.com(4) << ',' << s.com(2) << ',' << s.com(5)
      << ',' << s.cop(0) << ',' << s.cop(1);
  for (const FootState* f : {&s.left, &s.right})
    out << ',' << f->position(0) << ',' << f->position(1) << ',' << f->position(2) << ','
        << f->yaw;
  const Eigen::Vector2d reference = world_reference(s);  // plotted against world velocities
  out << ',' << reference(0) << ',' << reference(1) << ',' << s.reference(2) << ',' << s.trunk_yaw
      << ',' << s.planned_landing(0) << ',' << s.planned_landing(1) << ',' << s.qp_iterations
      << ',' << s.qp_variables << ',' << s.qp_constraints << ',' << s.qp_us << ',' << s.solve_us
      << ',' << (s.infeasible ? 1 : 0) << ',' << (s.realisable ? 1 : 0) << ',' << s.limit_violation << ','
      << s.left.toe_angle << ',' << s.right.toe_angle;
  trajectory.end_row();
}

void write_walk_summary(const std::filesystem::path& dir, const Scenario& scenario,
                        const WalkResult& result, const PushEnvelope* envelope, const TruthSummary* truth) {
  const std::filesystem::path path = dir / "summary.json";
  const WalkMetrics& m = result.metrics;
  const Robot& r = scenario.robot;
  nlohmann::json polygon = nlohmann::json::array();
  for (const Eigen::Vector2d& v : r.foot_polygon) polygon.push_back({v.x(), v.y()});
  nlohmann::json segments = nlohmann::json::array();
  for (const SegmentMetrics& s : m.segments)
    segments.push_back({{"start", s.start},
                        {"end", s.end},
                        {"ref_vx", s.reference.x()},
                        {"ref_vy", s.reference.y()},
                        {"mean_vx", json_number(s.mean_velocity.x())},
                        {"mean_vy", json_number(s.mean_velocity.y())},
                        {"error", json_number(s.error)},
                        {"samples", s.samples}});
  nlohmann::json footprints = nlohmann::json::array();
  for (const FootPose& f : result.footprints)
    footprints.push_back({f.position.x(), f.position.y(), f.yaw});
  nlohmann::json summary = {
      {"scenario", scenario.name},
      {"source", scenario.source.string()},
      {"robot",
       {{"com_height", r.com_height},
        {"sole_length", r.sole_length},
        {"sole_width", r.sole_width},
        {"cop_margin", r.cop_margin},
        {"feet_distance", r.feet_distance},
        {"foot_polygon", polygon},
        {"max_foot_speed", r.max_foot_speed}}},
      {"sample_time", scenario.horizon.sample_time},
      {"horizon_samples", scenario.horizon.samples},
      {"step_period", scenario.gait.single_support + scenario.gait.double_support},
      {"duration", scenario.duration},
      {"samples", result.samples.size()},
      {"steps", m.steps},
      {"min_cop_margin_m", json_number(m.min_cop_margin)},
      {"min_cop_margin_double_support_m", json_number(m.min_cop_margin_double_support)},
      {"mean_velocity_error_mps", segments},
      {"solve_us",
       {{"median", m.solve_us_median}, {"p95", m.solve_us_p95}, {"p99", m.solve_us_p99}, {"p99_9", m.solve_us_p99_9},
        {"max", m.solve_us_max}}},
      {"prepare_phases",
       {{"solvers_prepared", result.solvers_prepared},
        {"solvers_built_in_loop", result.solvers_built_in_loop},
        {"prepare_ms", result.prepare_ms}}},
      {"qp_iterations", {{"mean", m.qp_iterations_mean}, {"max", m.qp_iterations_max}}},
      {"infeasible_samples", m.infeasible_samples},
      {"inaccurate_samples", m.inaccurate_samples},
      {"realisability",
       {{"model", "biped/hrp2_like.xml"},
        {"constraints", to_string(scenario.reachability.constraints)},
        {"unrealisable_samples", m.unrealisable_samples},
        {"unreachable_samples", m.unreachable_samples},
        {"worst_limit_violation_rad", m.worst_limit_violation},
        {"first_unrealisable_time", json_number(m.first_unrealisable_time)},
        {"first_unrealisable_reason", m.first_unrealisable_reason}}},
      {"fell", m.fell},
      {"falling_at_end", m.falling_at_end},
      {"final_capture_margin_m", json_number(m.final_capture_margin)},
      {"fall_time", json_number(m.fall_time)},
      {"footprints", footprints},
      {"warnings", scenario.warnings}};
  if (envelope)
    summary["push_envelope"] = {{"survived_mps", envelope->survived},
                                {"failed_mps", envelope->failed},
                                {"direction", {envelope->direction.x(), envelope->direction.y()}},
                                {"runs", envelope->runs},
                                {"plotted_push_mps", envelope->survived}};
  if (truth) summary["multibody"] = truth_summary_json(*truth);
  platform::record_build(summary);
  std::ofstream out = open(path);
  out << summary.dump(2) << '\n';
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

}  // namespace stride::walking

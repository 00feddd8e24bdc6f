#include <stride/walking3d/output.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include <stride/platform/build_record.hpp>
#include <stride/walking/percentile.hpp>
#include <stride/walking/truth_output.hpp>

namespace stride::walking3d {

namespace {

double mean_height_of_support(const RunResult3d& r, int support) {
  double sum = 0.0;
  int n = 0;
  for (const TrajectoryRow& row : r.rows)
    if (row.support == support) sum += row.com.z(), ++n;
  return n > 0 ? sum / n : 0.0;
}

std::ofstream open(const std::filesystem::path& file) {
  std::ofstream out(file);
  if (!out) throw std::runtime_error("cannot write " + file.string());
  out.precision(10);
  return out;
}

}  // namespace

RunStatistics statistics(const RunResult3d& r) {
  RunStatistics s;
  s.min_contact_force = r.rows.empty() ? 0.0 : INFINITY;
  for (const TrajectoryRow& row : r.rows) {
    s.max_grf_z = std::max(s.max_grf_z, row.grf.z());
    s.min_contact_force = std::min(s.min_contact_force, row.min_contact_force);
  }
  s.solve_us_median = walking::percentile(r.solve_us, 0.5);
  s.solve_us_p95 = walking::percentile(r.solve_us, 0.95);
  s.solve_us_p99 = walking::percentile(r.solve_us, 0.99);
  s.solve_us_p99_9 = walking::percentile(r.solve_us, 0.999);
  s.solve_us_max = walking::percentile(r.solve_us, 1.0);
  if (!r.rows.empty())
    s.com_rise = mean_height_of_support(r, r.rows.back().support) - mean_height_of_support(r, r.rows.front().support);
  return s;
}

walking::CsvFile open_trajectory(const std::filesystem::path& file) {
  return walking::CsvFile(file,
                          "t,support,com_x,com_y,com_z,com_vx,com_vy,com_vz,com_ax,com_ay,com_az,grf_x,grf_y,grf_z,"
                          "cop_x,cop_y,foot_x,foot_y,foot_z,leg_length,min_contact_force,f0_z,f1_z,f2_z,f3_z,"
                          "solve_us,sqp_iterations",
                          10);
}

void write_row(walking::CsvFile& trajectory, const TrajectoryRow& row) {
  std::ostream& out = trajectory.row();
  out << row.t << ',' << row.support;
  for (const Eigen::Vector3d* v : {&row.com, &row.velocity, &row.acceleration, &row.grf})
    out << ',' << v->x() << ',' << v->y() << ',' << v->z();
  out << ',' << row.cop.x() << ',' << row.cop.y() << ',' << row.foot.x() << ',' << row.foot.y() << ','
      << row.foot.z() << ',' << row.leg_length << ',' << row.min_contact_force;
  for (const double f : row.corner_normal_forces) out << ',' << f;
  out << ',' << row.solve_us << ',' << row.iterations;
  trajectory.end_row();
}

void write_summary(const std::filesystem::path& dir, const Scenario3d& s, const RunResult3d& r,
                   const Truth3dSummary* truth) {
  const RunStatistics st = statistics(r);
  nlohmann::json heights = nlohmann::json::array();
  for (int i = 0; i < s.gait.steps; ++i) heights.push_back(s.footstep(i).z());
  nlohmann::json summary = {
      {"scenario", s.name},
      {"source", s.source.string()},
      {"model", std::string(model_name(s.model))},
      {"solver", std::string(solvers::to_string(s.solver.solver))},
      {"sqp_iterations", s.solver.iterations},
      {"integrator", s.solver.integrator},
      {"mass_kg", s.robot.mass},
      {"gravity", s.robot.gravity},
      {"leg_length_m", s.robot.leg_length},
      {"foot_size_m", {s.robot.foot_length, s.robot.foot_width}},
      {"sample_time_s", s.sample_time},
      {"horizon", s.horizon},
      {"slip", {{"weight", s.weights.slip},
                {"stiffness", s.slip.stiffness},
                {"target", s.slip.target == models::SlipTarget::AsPrinted ? "as_printed" : "gravity_compensated"}}},
      {"footstep_heights_m", heights},
      {"status", r.end_status},
      {"message", r.message},
      {"end_time_s", r.end_time},
      {"samples", r.samples},
      {"failed_samples", r.failed_samples},
      {"first_failure", r.failed_samples > 0 ? nlohmann::json{{"t_s", r.first_failure_time}, {"message", r.first_failure}}
                                             : nlohmann::json(nullptr)},
      {"solver_status_counts", r.status_counts},
      {"max_grf_z_N", st.max_grf_z},
      {"min_contact_force_N", st.min_contact_force},
      {"com_rise_m", st.com_rise},
      {"solve_us", {{"median", st.solve_us_median}, {"p95", st.solve_us_p95}, {"p99", st.solve_us_p99},
                    {"p99_9", st.solve_us_p99_9}, {"max", st.solve_us_max}}}};
  if (truth) {
    nlohmann::json t = walking::truth_summary_json(truth->truth);
    t["compared_samples"] = truth->compared;
    t["force_error_mean_N"] = truth->force_error_mean;
    t["force_error_max_N"] = truth->force_error_max;
    t["model_cop_error_mean_m"] = truth->cop_error_mean;
    t["model_cop_error_max_m"] = truth->cop_error_max;
    summary["multibody"] = t;
  }
  platform::record_build(summary);
  std::ofstream out = open(dir / "summary.json");
  out << summary.dump(2) << '\n';
  if (!out) throw std::runtime_error("cannot write " + (dir / "summary.json").string());
}

}  // namespace stride::walking3d

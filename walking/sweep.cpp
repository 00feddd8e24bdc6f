#include <stride/walking/sweep.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <optional>

#include <nlohmann/json.hpp>

#include <stride/platform/build_record.hpp>
#include <stride/walking/json_number.hpp>
#include <stride/walking/closed_loop.hpp>
#include <stride/walking/multibody_truth.hpp>
#include <stride/walking/percentile.hpp>
#include <stride/walking/walk_output.hpp>
#include <stride/walking/yaml_reader.hpp>

namespace stride::walking {

namespace {

// A grid value as YAML text: scalars as written, others in YAML's flow style.
std::string yaml_text(const YAML::Node& node) {
  if (node.IsScalar()) return node.Scalar();
  YAML::Emitter out;
  out << YAML::Flow << node;
  return out.c_str();
}

// Two values of an axis are the same if their texts are, or both are the same number (0.8 = 0.80).
bool same_value(const std::string& a, const std::string& b) {
  if (a == b) return true;
  char* end_a = nullptr;
  char* end_b = nullptr;
  const double x = std::strtod(a.c_str(), &end_a), y = std::strtod(b.c_str(), &end_b);
  return end_a != a.c_str() && *end_a == '\0' && end_b != b.c_str() && *end_b == '\0' && x == y;
}

std::string number(double v) {
  if (std::isnan(v)) return "nan";
  char text[40];
  std::snprintf(text, sizeof text, "%.17g", v);
  return text;
}


std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c == '\n' ? ' ' : c);
  return quoted + "\"";
}

std::vector<std::string> csv_fields(const std::string& line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        fields.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        fields.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.emplace_back();
    } else {
      fields.back() += c;
    }
  }
  return fields;
}

constexpr const char* kMetricColumns =
    "status,message,mean_vx,mean_vy,min_cop_margin,unrealisable_samples,unreachable_samples,worst_limit_violation,"
    "infeasible_samples,steps,falling_at_end,fall_time,mean_foot_lead,max_toe_angle,max_com_height,samples,"
    "torque_squared,joint_work,true_cop_margin,cop_error_mean,cop_error_max,unsupported_samples";
constexpr const char* kTimingColumns = "solve_us_median,solve_us_p95,solve_us_max,wall_s";
constexpr int kMetricCount = 22, kTimingCount = 4;

}  // namespace

int SweepSpec::run_count() const {
  int n = 1;
  for (const SweepAxis& axis : grid) n *= static_cast<int>(axis.values.size());
  return grid.empty() ? 0 : n;
}

std::vector<ScenarioOverride> SweepSpec::run(int index) const {
  std::vector<ScenarioOverride> overrides(grid.size());
  for (std::size_t a = grid.size(); a-- > 0;) {  // the last axis varies fastest
    const int n = static_cast<int>(grid[a].values.size());
    overrides[a] = {grid[a].key, grid[a].values[static_cast<std::size_t>(index % n)]};
    index /= n;
  }
  return overrides;
}

SweepSpec load_sweep(const std::filesystem::path& file) {
  const YAML::Node root = yaml::load_document(file);
  SweepSpec spec;
  spec.source = file;
  spec.name = file.stem().string();
  yaml::KeyLocations at(file);
  at.record("", root.Mark());
  yaml::Reader r(at);
  if (!root.IsMap()) r.fail("", "expected a map with keys name, scenario, grid, figures, got " + yaml::describe(root));
  bool have_scenario = false;
  r.map(root, "",
        {{"name", [&](const YAML::Node& v, const std::string& k) { spec.name = r.text(v, k); }},
         {"scenario",
          [&](const YAML::Node& v, const std::string& k) {
            spec.scenario = r.text(v, k);
            if (spec.scenario.is_relative()) spec.scenario = file.parent_path() / spec.scenario;
            if (!std::filesystem::is_regular_file(spec.scenario))
              r.fail(k, "no scenario file " + spec.scenario.string());
            have_scenario = true;
          }},
         {"grid",
          [&](const YAML::Node& v, const std::string& k) {
            if (!v.IsMap() || v.size() == 0) r.fail(k, "expected a map of scenario keys to lists of values");
            for (auto entry = v.begin(); entry != v.end(); ++entry) {
              const YAML::Node name = entry->first, values = entry->second;
              const std::string key = name.Scalar(), path = k + "." + key;
              at.record(path, name.Mark());
              if (!values.IsSequence() || values.size() == 0) r.fail(path, "expected a non-empty list of values");
              SweepAxis axis{key, {}};
              for (const YAML::Node& value : values) axis.values.push_back(yaml_text(value));
              for (const SweepAxis& other : spec.grid)
                if (other.key == key) r.fail(path, "the axis is given twice");
              spec.grid.push_back(std::move(axis));
            }
          }},
         {"multibody", [&](const YAML::Node& v, const std::string& k) { spec.multibody = r.boolean(v, k); }},
         {"figures", [&](const YAML::Node& v, const std::string& k) {
            r.map(v, k,
                  {{"energy",
                    [&](const YAML::Node& f, const std::string& fk) {
                      r.map(f, fk,
                            {{"series", [&](const YAML::Node& x, const std::string& xk) { spec.energy_series = r.text(x, xk); }},
                             {"baseline", [&](const YAML::Node& x, const std::string& xk) {
                                spec.energy_baseline = r.text(x, xk);
                              }}});
                    }},
                   {"velocity",
                    [&](const YAML::Node& f, const std::string& fk) {
                      r.map(f, fk,
                            {{"x", [&](const YAML::Node& x, const std::string& xk) { spec.velocity_x = r.text(x, xk); }},
                             {"series", [&](const YAML::Node& x, const std::string& xk) {
                                spec.velocity_series = r.text(x, xk);
                              }}});
                    }},
                   {"trajectories", [&](const YAML::Node& f, const std::string& fk) {
                      r.map(f, fk,
                            {{"series",
                              [&](const YAML::Node& x, const std::string& xk) { spec.trajectories_series = r.text(x, xk); }},
                             {"at", [&](const YAML::Node& x, const std::string& xk) {
                                if (!x.IsMap()) r.fail(xk, "expected a map of grid keys to values");
                                for (auto e = x.begin(); e != x.end(); ++e)
                                  spec.trajectories_at.push_back({e->first.Scalar(), yaml_text(e->second)});
                              }}});
                    }}});
          }}});
  if (!have_scenario) r.fail("", "missing key 'scenario' (the base scenario file)");
  if (spec.grid.empty()) r.fail("", "missing key 'grid' (scenario keys and their values)");
  const auto is_axis = [&](const std::string& key) {
    return std::any_of(spec.grid.begin(), spec.grid.end(), [&](const SweepAxis& a) { return a.key == key; });
  };
  if (!spec.velocity_x.empty() && !is_axis(spec.velocity_x)) r.fail("figures.velocity.x", "'" + spec.velocity_x + "' is not a grid axis");
  if (!spec.energy_series.empty() && !is_axis(spec.energy_series))
    r.fail("figures.energy.series", "'" + spec.energy_series + "' is not a grid axis");
  if (!spec.energy_series.empty() && !spec.multibody)
    r.fail("figures.energy", "the energy figure needs the multibody truth: add 'multibody: true'");
  if (!spec.energy_baseline.empty() && spec.energy_series.empty())
    r.fail("figures.energy.baseline", "a baseline needs figures.energy.series");
  if (!spec.energy_baseline.empty()) {
    const auto axis = std::find_if(spec.grid.begin(), spec.grid.end(),
                                   [&](const SweepAxis& a) { return a.key == spec.energy_series; });
    if (axis == spec.grid.end() || std::none_of(axis->values.begin(), axis->values.end(), [&](const std::string& v) {
          return same_value(v, spec.energy_baseline);
        }))
      r.fail("figures.energy.baseline", "'" + spec.energy_baseline + "' is not a value of figures.energy.series");
  }
  if (!spec.velocity_series.empty() && !is_axis(spec.velocity_series))
    r.fail("figures.velocity.series", "'" + spec.velocity_series + "' is not a grid axis");
  if (!spec.trajectories_series.empty() && !is_axis(spec.trajectories_series))
    r.fail("figures.trajectories.series", "'" + spec.trajectories_series + "' is not a grid axis");
  for (const ScenarioOverride& o : spec.trajectories_at) {
    const auto axis = std::find_if(spec.grid.begin(), spec.grid.end(), [&](const SweepAxis& a) { return a.key == o.key; });
    if (axis == spec.grid.end()) r.fail("figures.trajectories.at." + o.key, "not a grid axis");
    if (std::none_of(axis->values.begin(), axis->values.end(), [&](const std::string& v) { return same_value(v, o.value); }))
      r.fail("figures.trajectories.at." + o.key, "'" + o.value + "' is not one of the axis' values");
  }
  // Every run's scenario must load: a bad key or value is named before anything runs.
  for (int i = 0; i < spec.run_count(); ++i) {
    const std::vector<ScenarioOverride> overrides = spec.run(i);
    try {
      (void)load_scenario(spec.scenario, overrides);
    } catch (const ScenarioError& e) {
      std::string point;
      for (const ScenarioOverride& o : overrides) point += (point.empty() ? "" : ", ") + o.key + "=" + o.value;
      // Located at the axis the message names, if one does.
      std::string where = "grid";
      for (const SweepAxis& axis : spec.grid)
        if (std::string(e.what()).find(axis.key) != std::string::npos) where = "grid." + axis.key;
      throw ScenarioError(at.prefix(where) + "grid: run " + std::to_string(i) + " (" + point + "): " + e.what());
    }
  }
  return spec;
}

SweepRow run_sweep_point(const SweepSpec& spec, int index, const std::filesystem::path& trajectory_file) {
  SweepRow row;
  row.index = index;
  const std::vector<ScenarioOverride> overrides = spec.run(index);
  for (const ScenarioOverride& o : overrides) row.values.push_back(o.value);
  row.fall_time = std::nan("");
  const auto start = std::chrono::steady_clock::now();
  try {
    const Scenario scenario = load_scenario(spec.scenario, overrides);
    std::optional<CsvFile> trajectory;
    if (!trajectory_file.empty()) trajectory.emplace(open_trajectory(trajectory_file));
    const WalkResult r = simulate_walk(scenario, [&](const WalkSample& s) {
      if (trajectory) write_row(*trajectory, s);
    });
    const WalkMetrics& m = r.metrics;
    row.status = m.fell ? "fell" : "ok";
    if (!m.segments.empty()) {
      row.mean_vx = m.segments.back().mean_velocity.x();
      row.mean_vy = m.segments.back().mean_velocity.y();
    }
    row.min_cop_margin = m.min_cop_margin;
    row.unrealisable_samples = m.unrealisable_samples;
    row.unreachable_samples = m.unreachable_samples;
    row.worst_limit_violation = m.worst_limit_violation;
    row.infeasible_samples = m.infeasible_samples;
    row.steps = m.steps;
    row.falling_at_end = m.falling_at_end;
    row.fall_time = m.fall_time;
    row.solve_us_median = m.solve_us_median;
    row.solve_us_p95 = m.solve_us_p95;
    row.solve_us_max = m.solve_us_max;
    row.samples = static_cast<int>(r.samples.size());
    double lead = 0.0;
    int touchdowns = 0;
    for (std::size_t i = 1; i < r.samples.size(); ++i) {
      const WalkSample& now = r.samples[i];
      const WalkSample& touchdown = r.samples[i - 1];
      row.max_toe_angle = std::max({row.max_toe_angle, now.left.toe_angle, now.right.toe_angle});
      row.max_com_height = std::max(row.max_com_height, now.com_height);
      if (now.support == Support::Double || touchdown.support == Support::Double || now.support == touchdown.support)
        continue;
      const FootState& landed = now.support == Support::Left ? now.left : now.right;
      const Eigen::Vector2d forward(std::cos(touchdown.trunk_yaw), std::sin(touchdown.trunk_yaw));
      lead += forward.dot(landed.position.head<2>() - Eigen::Vector2d(touchdown.com(0), touchdown.com(3)));
      ++touchdowns;
    }
    row.mean_foot_lead = touchdowns > 0 ? lead / touchdowns : std::nan("");
    if (spec.multibody && r.samples.size() >= 2) {
      const TruthSummary truth = multibody_truth(r, scenario).summary;
      row.torque_squared = truth.torque_squared;
      row.joint_work = truth.joint_work;
      row.true_cop_margin = truth.min_margin;
      row.cop_error_mean = truth.cop_error_mean;
      row.cop_error_max = truth.cop_error_max;
      row.unsupported_samples = truth.unsupported_samples;
    }
  } catch (const std::exception& e) {
    row.status = "error";
    row.message = e.what();
  }
  row.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return row;
}

std::string sweep_csv_header(const SweepSpec& spec, bool with_timing) {
  std::string header = "run";
  for (const SweepAxis& axis : spec.grid) header.append(",").append(csv_field(axis.key));
  header.append(",").append(kMetricColumns);
  if (with_timing) header.append(",").append(kTimingColumns);
  return header;
}

std::string sweep_csv_line(const SweepRow& r, bool with_timing) {
  std::string line = std::to_string(r.index);
  for (const std::string& v : r.values) line.append(",").append(csv_field(v));
  for (const std::string& f :
       {r.status, csv_field(r.message), number(r.mean_vx), number(r.mean_vy), number(r.min_cop_margin),
        std::to_string(r.unrealisable_samples), std::to_string(r.unreachable_samples), number(r.worst_limit_violation),
        std::to_string(r.infeasible_samples), std::to_string(r.steps), std::string(r.falling_at_end ? "1" : "0"),
        number(r.fall_time), number(r.mean_foot_lead), number(r.max_toe_angle), number(r.max_com_height),
        std::to_string(r.samples), number(r.torque_squared), number(r.joint_work), number(r.true_cop_margin),
        number(r.cop_error_mean), number(r.cop_error_max), std::to_string(r.unsupported_samples)})
    line.append(",").append(f);
  if (with_timing)
    for (double v : {r.solve_us_median, r.solve_us_p95, r.solve_us_max, r.wall_s}) line.append(",").append(number(v));
  return line;
}

SweepRow parse_sweep_csv_line(const std::string& line, int axes) {
  const std::vector<std::string> f = csv_fields(line);
  if (static_cast<int>(f.size()) != 1 + axes + kMetricCount + kTimingCount)
    throw std::runtime_error("a sweep row with " + std::to_string(f.size()) + " fields, expected " +
                             std::to_string(1 + axes + kMetricCount + kTimingCount));
  // strtod, not stod: stod throws on the subnormal numbers %.17g prints.
  const auto real = [](const std::string& s) {
    char* end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    if (s.empty() || *end != '\0') throw std::runtime_error("a sweep row with a malformed number '" + s + "'");
    return v;
  };
  SweepRow r;
  std::size_t i = 0;
  r.index = std::stoi(f[i++]);
  for (int a = 0; a < axes; ++a) r.values.push_back(f[i++]);
  r.status = f[i++];
  r.message = f[i++];
  r.mean_vx = real(f[i++]);
  r.mean_vy = real(f[i++]);
  r.min_cop_margin = real(f[i++]);
  r.unrealisable_samples = std::stoi(f[i++]);
  r.unreachable_samples = std::stoi(f[i++]);
  r.worst_limit_violation = real(f[i++]);
  r.infeasible_samples = std::stoi(f[i++]);
  r.steps = std::stoi(f[i++]);
  r.falling_at_end = f[i++] == "1";
  r.fall_time = real(f[i++]);
  r.mean_foot_lead = real(f[i++]);
  r.max_toe_angle = real(f[i++]);
  r.max_com_height = real(f[i++]);
  r.samples = std::stoi(f[i++]);
  r.torque_squared = real(f[i++]);
  r.joint_work = real(f[i++]);
  r.true_cop_margin = real(f[i++]);
  r.cop_error_mean = real(f[i++]);
  r.cop_error_max = real(f[i++]);
  r.unsupported_samples = std::stoi(f[i++]);
  r.solve_us_median = real(f[i++]);
  r.solve_us_p95 = real(f[i++]);
  r.solve_us_max = real(f[i++]);
  r.wall_s = real(f[i++]);
  return r;
}

void write_sweep_results(const std::filesystem::path& dir, const SweepSpec& spec, const std::vector<SweepRow>& rows) {
  {
    const std::filesystem::path path = dir / "results.csv";
    std::ofstream csv(path);
    if (!csv) throw std::runtime_error("cannot write " + path.string());
    csv << sweep_csv_header(spec) << '\n';
    for (const SweepRow& r : rows) csv << sweep_csv_line(r) << '\n';
    if (!csv) throw std::runtime_error("cannot write " + path.string());
  }
  nlohmann::json grid = nlohmann::json::array();
  for (const SweepAxis& a : spec.grid) grid.push_back({{"key", a.key}, {"values", a.values}});
  nlohmann::json runs = nlohmann::json::array();
  for (const SweepRow& r : rows) {
    nlohmann::json parameters;
    for (std::size_t a = 0; a < spec.grid.size(); ++a) parameters[spec.grid[a].key] = r.values[a];
    runs.push_back({{"run", r.index},
                    {"parameters", parameters},
                    {"status", r.status},
                    {"message", r.message},
                    {"mean_vx", json_number(r.mean_vx)},
                    {"mean_vy", json_number(r.mean_vy)},
                    {"min_cop_margin_m", json_number(r.min_cop_margin)},
                    {"unrealisable_samples", r.unrealisable_samples},
                    {"unreachable_samples", r.unreachable_samples},
                    {"worst_limit_violation_rad", json_number(r.worst_limit_violation)},
                    {"infeasible_samples", r.infeasible_samples},
                    {"steps", r.steps},
                    {"falling_at_end", r.falling_at_end},
                    {"fall_time", json_number(r.fall_time)},
                    {"mean_foot_lead_m", json_number(r.mean_foot_lead)},
                    {"max_toe_angle_rad", json_number(r.max_toe_angle)},
                    {"max_com_height_m", json_number(r.max_com_height)},
                    {"samples", r.samples},
                    {"torque_squared", json_number(r.torque_squared)},
                    {"joint_work_j", json_number(r.joint_work)},
                    {"true_cop_margin_m", json_number(r.true_cop_margin)},
                    {"cop_error_mean_m", json_number(r.cop_error_mean)},
                    {"cop_error_max_m", json_number(r.cop_error_max)},
                    {"unsupported_samples", r.unsupported_samples},
                    {"solve_us_median", json_number(r.solve_us_median)},
                    {"solve_us_p95", json_number(r.solve_us_p95)},
                    {"solve_us_max", json_number(r.solve_us_max)},
                    {"wall_s", json_number(r.wall_s)}});
  }
  nlohmann::json at = nlohmann::json::object();
  for (const ScenarioOverride& o : spec.trajectories_at) at[o.key] = o.value;
  nlohmann::json results = {{"sweep", spec.name},
                            {"source", spec.source.string()},
                            {"scenario", spec.scenario.string()},
                            {"grid", grid},
                            {"multibody", spec.multibody},
                            {"figures",
                             {{"energy", {{"series", spec.energy_series}, {"baseline", spec.energy_baseline}}},
                              {"velocity", {{"x", spec.velocity_x}, {"series", spec.velocity_series}}},
                              {"trajectories", {{"series", spec.trajectories_series}, {"at", at}}}}},
                            {"runs", runs}};
  platform::record_build(results);
  const std::filesystem::path path = dir / "results.json";
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path.string());
  out << results.dump(2) << '\n';
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

}  // namespace stride::walking

#include <stride/bench/results.hpp>

#include <sys/utsname.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <tuple>

#include <stride/platform/build_info.hpp>

namespace stride::bench {

namespace {

using nlohmann::json;

constexpr const char* kFormat = "stride-bench-results";
constexpr int kVersion = 1;

json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json to_json(const TimeSummary& t) {
  return {{"median", t.median}, {"p10", t.p10},     {"p90", t.p90},    {"p99", t.p99},
          {"p99_9", t.p99_9},   {"max", t.max},     {"count", t.count}};
}

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line))
    if (line.starts_with("model name")) {
      const std::size_t colon = line.find(':');
      if (colon != std::string::npos) return line.substr(line.find_first_not_of(' ', colon + 1));
    }
  return "unknown";
}

json cell_json(const Cell& c) {
  json j = {{"id", c.id()},
            {"suite", c.suite},
            {"problem", c.problem},
            {"solver", c.solver},
            {"integrator", c.integrator},
            {"variant", c.variant},
            {"timed", c.timed},
            {"size", c.size},
            {"sweep", c.sweep},
            {"baseline", c.baseline},
            {"status", c.status},
            {"message", c.message},
            {"repeats", c.repeats},
            {"iterations", number(c.iterations)},
            {"objective", number(c.objective)},
            {"kkt", {{"stationarity", number(c.stationarity)},
                     {"primal_infeasibility", number(c.primal_infeasibility)},
                     {"complementarity", number(c.complementarity)}}},
            {"time_us", to_json(c.time_us)},
            {"preparation_us", to_json(c.preparation_us)},
            {"feedback_us", to_json(c.feedback_us)},
            {"allocations", c.allocations ? json(*c.allocations) : json(nullptr)},
            {"setup_ms", c.setup_ms},
            {"compile_ms", c.compile_ms},
            {"ratio", number(c.ratio)}};
  return j;
}

// Reading: every field checked, its path named.
class Reader {
 public:
  explicit Reader(std::string where) : where_(std::move(where)) {}
  const json& at(const json& object, const std::string& key, const std::string& path) const {
    if (!object.is_object() || !object.contains(key)) fail(path + key + " is missing");
    return object.at(key);
  }
  std::string text(const json& object, const std::string& key, const std::string& path) const {
    const json& v = at(object, key, path);
    if (!v.is_string()) fail(path + key + " is not a string");
    return v.get<std::string>();
  }
  double real(const json& object, const std::string& key, const std::string& path) const {
    const json& v = at(object, key, path);
    if (v.is_null()) return kNotMeasured;
    if (!v.is_number()) fail(path + key + " is not a number or null");
    return v.get<double>();
  }
  int integer(const json& object, const std::string& key, const std::string& path) const {
    const json& v = at(object, key, path);
    if (!v.is_number_integer() || v.get<long long>() < 0 || v.get<long long>() > 1'000'000'000)
      fail(path + key + " is not a count (an integer from 0 to 1e9)");
    return static_cast<int>(v.get<long long>());
  }
  TimeSummary times(const json& object, const std::string& key, const std::string& path) const {
    const json& t = at(object, key, path);
    const std::string p = path + key + ".";
    TimeSummary s{real(t, "median", p), real(t, "p10", p), real(t, "p90", p), real(t, "max", p),
                  integer(t, "count", p), real(t, "p99", p), real(t, "p99_9", p)};
    if (s.count > 0 && !(s.p10 <= s.median && s.median <= s.p90 && s.p90 <= s.p99 && s.p99 <= s.p99_9 && s.p99_9 <= s.max))
      fail(path + key + " is not ordered p10 <= median <= p90 <= p99 <= p99_9 <= max");
    return s;
  }
  [[noreturn]] void fail(const std::string& what) const { throw std::runtime_error(where_ + ": " + what); }

 private:
  std::string where_;
};

std::string format_number(double v, int digits = 3) {
  if (!std::isfinite(v)) return "–";
  char text[32];
  std::snprintf(text, sizeof text, "%.*g", digits, v);
  return text;
}

std::string format_time(const TimeSummary& t) {
  if (t.count == 0) return "–";
  char text[32];
  std::snprintf(text, sizeof text, t.median >= 100 ? "%.0f" : t.median >= 1 ? "%.2f" : "%.3g", t.median);
  return text;
}

}  // namespace

std::vector<ScalingFit> fit_scaling(const std::vector<Cell>& cells) {
  std::map<std::tuple<std::string, std::string, std::string, std::string, std::string>, std::vector<const Cell*>> groups;
  for (const Cell& c : cells)
    if (!c.sweep.empty() && c.status == "solved" && c.time_us.count > 0 && c.size.count(c.sweep))
      groups[{c.suite, c.solver, c.integrator, c.variant, c.sweep}].push_back(&c);
  std::vector<ScalingFit> fits;
  for (auto& [key, members] : groups) {
    if (members.size() < 3) continue;
    std::sort(members.begin(), members.end(),
              [&](const Cell* a, const Cell* b) { return a->size.at(a->sweep) < b->size.at(b->sweep); });
    ScalingFit f{std::get<0>(key), std::get<1>(key), std::get<2>(key), std::get<3>(key), std::get<4>(key), {}, {}, {}};
    for (const Cell* c : members) {
      f.cells.push_back(c->id());
      f.size.push_back(c->size.at(c->sweep));
      f.median_us.push_back(c->time_us.median);
    }
    f.slope = loglog_slope(f.size, f.median_us);
    fits.push_back(std::move(f));
  }
  return fits;
}

json this_environment(const std::vector<std::string>& command, const SuiteOptions& options) {
  char host[256] = "unknown";
  gethostname(host, sizeof host - 1);
  utsname os{};
  uname(&os);
  const platform::BuildInfo& b = platform::build_info();
  return {{"machine", {{"host", host},
                       {"cpu", cpu_model()},
                       {"cores", std::thread::hardware_concurrency()},
                       {"os", std::string(os.sysname) + " " + os.release + " " + os.machine}}},
          {"compiler", b.compiler},
          {"flags", b.flags},
          {"stride", {{"version", b.version}, {"commit", b.commit}, {"build_type", b.build_type}}},
          {"date", platform::utc_timestamp()},
          {"command", command},
          {"options", {{"quick", options.quick}, {"repeat", options.repeat}}},
          {"timing", "thread CPU time per timed sample [us]; JIT compiles done before timing, reported as compile_ms"}};
}

json to_json(const Results& r) {
  json cells = json::array(), scaling = json::array();
  for (const Cell& c : r.cells) cells.push_back(cell_json(c));
  for (const ScalingFit& f : r.scaling)
    scaling.push_back({{"suite", f.suite}, {"solver", f.solver}, {"integrator", f.integrator}, {"variant", f.variant},
                       {"sweep", f.sweep}, {"cells", f.cells}, {"size", f.size}, {"median_us", f.median_us},
                       {"slope", number(f.slope)}});
  return {{"format", kFormat}, {"version", kVersion}, {"environment", r.environment}, {"cells", cells}, {"scaling", scaling}};
}

Results results_from_json(const json& d, const std::string& where) {
  const Reader read(where);
  if (!d.is_object()) read.fail("not a JSON object");
  if (read.text(d, "format", "") != kFormat) read.fail("format is not \"" + std::string(kFormat) + "\"");
  if (read.real(d, "version", "") != kVersion) read.fail("version is not " + std::to_string(kVersion));
  Results r;
  r.environment = read.at(d, "environment", "");
  if (!r.environment.is_object()) read.fail("environment is not an object");
  const json& cells = read.at(d, "cells", "");
  if (!cells.is_array()) read.fail("cells is not an array");
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const json& j = cells[i];
    const std::string p = "cells[" + std::to_string(i) + "].";
    Cell c;
    c.suite = read.text(j, "suite", p);
    c.problem = read.text(j, "problem", p);
    c.solver = read.text(j, "solver", p);
    c.integrator = read.text(j, "integrator", p);
    c.variant = read.text(j, "variant", p);
    c.timed = read.text(j, "timed", p);
    const json& size = read.at(j, "size", p);
    if (!size.is_object()) read.fail(p + "size is not an object");
    for (const auto& [key, value] : size.items()) c.size[key] = read.real(size, key, p + "size.");
    c.sweep = read.text(j, "sweep", p);
    c.baseline = read.text(j, "baseline", p);
    c.status = read.text(j, "status", p);
    c.message = read.text(j, "message", p);
    c.repeats = read.integer(j, "repeats", p);
    c.iterations = read.real(j, "iterations", p);
    c.objective = read.real(j, "objective", p);
    const json& kkt = read.at(j, "kkt", p);
    c.stationarity = read.real(kkt, "stationarity", p + "kkt.");
    c.primal_infeasibility = read.real(kkt, "primal_infeasibility", p + "kkt.");
    c.complementarity = read.real(kkt, "complementarity", p + "kkt.");
    c.time_us = read.times(j, "time_us", p);
    c.preparation_us = read.times(j, "preparation_us", p);
    c.feedback_us = read.times(j, "feedback_us", p);
    if (const double a = read.real(j, "allocations", p); std::isfinite(a)) c.allocations = a;
    c.setup_ms = read.real(j, "setup_ms", p);
    c.compile_ms = read.real(j, "compile_ms", p);
    c.ratio = read.real(j, "ratio", p);
    if (read.text(j, "id", p) != c.id()) read.fail(p + "id is not suite/problem/solver/integrator/variant");
    r.cells.push_back(std::move(c));
  }
  const json& scaling = read.at(d, "scaling", "");
  if (!scaling.is_array()) read.fail("scaling is not an array");
  for (std::size_t i = 0; i < scaling.size(); ++i) {
    const json& j = scaling[i];
    const std::string p = "scaling[" + std::to_string(i) + "].";
    ScalingFit f{read.text(j, "suite", p), read.text(j, "solver", p), read.text(j, "integrator", p),
                 read.text(j, "variant", p), read.text(j, "sweep", p), {}, {}, {}};
    try {
      f.cells = read.at(j, "cells", p).get<std::vector<std::string>>();
      f.size = read.at(j, "size", p).get<std::vector<double>>();
      f.median_us = read.at(j, "median_us", p).get<std::vector<double>>();
    } catch (const json::exception&) {
      read.fail(p + "cells, size or median_us is not an array of the right type");
    }
    if (f.size.size() != f.cells.size() || f.median_us.size() != f.cells.size()) read.fail(p + "arrays differ in length");
    f.slope = read.real(j, "slope", p);
    r.scaling.push_back(std::move(f));
  }
  return r;
}

Results read_results(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw std::runtime_error("cannot read " + path + ": not a file");
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  json d;
  try {
    d = json::parse(in);
  } catch (const json::parse_error& e) {
    throw std::runtime_error(path + ": not JSON: " + e.what());
  }
  return results_from_json(d, path);
}

std::string results_markdown(const Results& r) {
  std::ostringstream md;
  const json& e = r.environment;
  const auto field = [&](const json& o, const char* key) {
    return o.is_object() && o.contains(key) ? (o.at(key).is_string() ? o.at(key).get<std::string>() : o.at(key).dump())
                                            : std::string("?");
  };
  const json machine = e.value("machine", json::object()), stride = e.value("stride", json::object());
  md << "# stride bench\n\n"
     << "- machine: " << field(machine, "cpu") << ", " << field(machine, "cores") << " cores, " << field(machine, "os")
     << " (" << field(machine, "host") << ")\n"
     << "- stride " << field(stride, "version") << ", commit " << field(stride, "commit") << ", "
     << field(stride, "build_type") << "; " << field(e, "compiler") << ", flags `" << field(e, "flags") << "`\n"
     << "- date: " << field(e, "date") << "\n"
     << "- times: median [p10, p90] of thread CPU time per timed sample, µs (prep. / feedback: the solvers' own "
        "phase timers; RTI's are wall time without compiles); ratio: the median over the suite's baseline cell's "
        "(marked ★), measured in the same run\n";
  std::string suite;
  for (const Cell& c : r.cells) {
    if (c.suite != suite) {
      suite = c.suite;
      md << "\n## " << suite << "\n\n"
         << "| problem | solver | integrator | variant | status | iter. | objective | KKT (stat. / primal) | "
            "time µs | p10–p90 | p99.9 | max | prep. / feedback µs | allocs | ratio |\n"
         << "|---|---|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
    }
    const bool baseline = c.id() == c.baseline;
    md << "| " << c.problem << " | " << c.solver << " | " << c.integrator << " | " << c.variant << " | " << c.status
       << " | " << format_number(c.iterations) << " | " << format_number(c.objective, 8) << " | "
       << format_number(c.stationarity, 2) << " / " << format_number(c.primal_infeasibility, 2) << " | "
       << format_time(c.time_us) << " | "
       << (c.time_us.count ? format_number(c.time_us.p10) + "–" + format_number(c.time_us.p90) : "–") << " | "
       << (c.time_us.count ? format_number(c.time_us.p99_9) : "–") << " | "
       << (c.time_us.count ? format_number(c.time_us.max) : "–") << " | "
       << (c.preparation_us.count ? format_time(c.preparation_us) + " / " + format_time(c.feedback_us) : "–") << " | "
       << (c.allocations ? format_number(*c.allocations) : "–") << " | " << format_number(c.ratio) << (baseline ? " ★" : "")
       << " |\n";
  }
  std::vector<const Cell*> notes;
  for (const Cell& c : r.cells)
    if (!c.message.empty()) notes.push_back(&c);
  if (!notes.empty()) {
    md << "\n## Notes\n\n";
    for (const Cell* c : notes) md << "- `" << c->id() << "`: " << c->message << "\n";
  }
  if (!r.scaling.empty()) {
    md << "\n## Scaling\n\nLeast-squares slope of log(median time) over log(size): time ∝ size^slope.\n\n"
       << "| suite | solver | integrator | variant | size | sizes | medians µs | slope |\n|---|---|---|---|---|---|---|---:|\n";
    for (const ScalingFit& f : r.scaling) {
      std::string sizes, medians;
      for (std::size_t i = 0; i < f.size.size(); ++i) {
        if (i > 0) {
          sizes += ", ";
          medians += ", ";
        }
        sizes += format_number(f.size[i]);
        medians += format_number(f.median_us[i]);
      }
      md << "| " << f.suite << " | " << f.solver << " | " << f.integrator << " | " << f.variant << " | " << f.sweep << " | "
         << sizes << " | " << medians << " | " << format_number(f.slope) << " |\n";
    }
  }
  return md.str();
}

}  // namespace stride::bench

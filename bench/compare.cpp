#include <stride/bench/compare.hpp>

#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

namespace stride::bench {

namespace {

std::string fmt(double v, const char* format = "%.3g") {
  if (!std::isfinite(v)) return "–";
  char text[32];
  std::snprintf(text, sizeof text, format, v);
  return text;
}

std::string describe(const nlohmann::json& e) {
  const auto get = [](const nlohmann::json& o, const char* key) {
    return o.is_object() && o.contains(key) && o.at(key).is_string() ? o.at(key).get<std::string>() : std::string("?");
  };
  const nlohmann::json stride = e.value("stride", nlohmann::json::object());
  const nlohmann::json machine = e.value("machine", nlohmann::json::object());
  return "commit " + get(stride, "commit") + ", " + get(machine, "cpu") + ", " + get(e, "date");
}

std::string cpu_of(const Results& r) {
  const nlohmann::json machine = r.environment.value("machine", nlohmann::json::object());
  return machine.is_object() && machine.contains("cpu") && machine.at("cpu").is_string() ? machine.at("cpu").get<std::string>()
                                                                                         : "";
}

}  // namespace

std::vector<CellChange> compare_results(const Results& a, const Results& b) {
  // On other machines a cell's median means nothing next to the other's; its ratio to its own
  // baseline, measured in the same run, does. The spread is scaled with it.
  const std::string cpu = cpu_of(a);
  const bool same_machine = !cpu.empty() && cpu != "unknown" && cpu == cpu_of(b);
  std::map<std::string, double> baseline_a, baseline_b;
  for (const Cell& c : a.cells)
    if (c.time_us.count) baseline_a[c.id()] = c.time_us.median;
  for (const Cell& c : b.cells)
    if (c.time_us.count) baseline_b[c.id()] = c.time_us.median;
  const auto scale = [&](const Cell& c, const std::map<std::string, double>& baselines) {
    if (same_machine) return 1.0;
    const auto it = baselines.find(c.baseline);
    return it != baselines.end() && it->second > 0 ? 1.0 / it->second : kNotMeasured;
  };
  std::map<std::string, const Cell*> in_b;
  for (const Cell& c : b.cells) in_b[c.id()] = &c;
  std::vector<CellChange> changes;
  std::map<std::string, bool> seen;
  for (const Cell& ca : a.cells) {
    CellChange ch;
    ch.id = ca.id();
    ch.a_status = ca.status;
    ch.a_median = ca.time_us.count ? ca.time_us.median : kNotMeasured;
    ch.a_ratio = ca.ratio;
    const auto it = in_b.find(ch.id);
    if (it == in_b.end()) {
      ch.verdict = "only in A";
      changes.push_back(ch);
      continue;
    }
    seen[ch.id] = true;
    const Cell& cb = *it->second;
    ch.b_status = cb.status;
    ch.b_median = cb.time_us.count ? cb.time_us.median : kNotMeasured;
    ch.b_ratio = cb.ratio;
    if (ca.status != cb.status) {
      ch.verdict = "status changed";
    } else if (!same_machine && ca.baseline != cb.baseline) {
      ch.verdict = "baseline changed";  // the ratios are to different cells
    } else if (const double sa = scale(ca, baseline_a), sb = scale(cb, baseline_b);
               ca.time_us.count == 0 || cb.time_us.count == 0 || !(ca.time_us.median > 0) || !std::isfinite(sa) ||
               !std::isfinite(sb)) {
      ch.verdict = "not timed";
    } else {
      ch.ratio = (sb * cb.time_us.median) / (sa * ca.time_us.median);
      if (ca.time_us.count < kMinSamplesForVerdict || cb.time_us.count < kMinSamplesForVerdict)
        ch.verdict = "too few samples";
      else
        ch.verdict = sb * cb.time_us.p10 > sa * ca.time_us.p90   ? "slower"
                     : sb * cb.time_us.p90 < sa * ca.time_us.p10 ? "faster"
                                                                 : "within spread";
    }
    changes.push_back(ch);
  }
  for (const Cell& cb : b.cells)
    if (!seen.count(cb.id())) {
      CellChange ch;
      ch.id = cb.id();
      ch.verdict = "only in B";
      ch.b_status = cb.status;
      ch.b_median = cb.time_us.count ? cb.time_us.median : kNotMeasured;
      ch.b_ratio = cb.ratio;
      changes.push_back(ch);
    }
  return changes;
}

std::string comparison_markdown(const Results& a, const Results& b, const std::vector<CellChange>& changes) {
  std::ostringstream md;
  int slower = 0, faster = 0, status = 0;
  for (const CellChange& c : changes) {
    slower += c.verdict == "slower";
    faster += c.verdict == "faster";
    status += c.verdict == "status changed";
  }
  md << "A: " << describe(a.environment) << "\nB: " << describe(b.environment) << "\n"
     << (cpu_of(a) == cpu_of(b) && !cpu_of(a).empty() && cpu_of(a) != "unknown"
             ? "same CPU model: B/A compares the medians\n\n"
             : "other (or unknown) CPU models: B/A compares each cell's ratio to its baseline\n\n")
     << slower << " slower, " << faster << " faster, " << status << " with another status, beyond the runs' spread "
     << "(B's p10–p90 clear of A's, " << kMinSamplesForVerdict << " samples or more in each)\n\n"
     << "| cell | A µs | B µs | B/A | A to baseline | B to baseline | verdict |\n|---|---:|---:|---:|---:|---:|---|\n";
  for (const CellChange& c : changes) {
    const bool flagged = c.verdict == "slower" || c.verdict == "faster" || c.verdict == "status changed";
    md << "| " << c.id << " | " << fmt(c.a_median) << " | " << fmt(c.b_median) << " | " << fmt(c.ratio, "%.2f") << " | "
       << fmt(c.a_ratio) << " | " << fmt(c.b_ratio) << " | " << (flagged ? "**" + c.verdict + "**" : c.verdict)
       << (c.verdict == "status changed" ? " (" + c.a_status + " → " + c.b_status + ")" : "") << " |\n";
  }
  return md.str();
}

}  // namespace stride::bench

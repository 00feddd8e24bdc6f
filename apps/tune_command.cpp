#include <stride/apps/tune_command.hpp>

#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include <stride/apps/csv_field.hpp>
#include <stride/apps/plot_script.hpp>
#include <stride/apps/progress.hpp>
#include <stride/platform/build_record.hpp>
#include <stride/platform/output_folder.hpp>
#include <stride/walking/json_number.hpp>
#include <stride/walking/scenario_error.hpp>
#include <stride/walking/tuning.hpp>

namespace stride::apps {

namespace {

namespace fs = std::filesystem;

walking::TuningParameter parse_parameter(const std::string& text) {
  const auto bad = [&](const std::string& why) {
    return std::invalid_argument("--param '" + text + "': " + why + " (expected NAME=LO:HI or NAME=LO:HI:log)");
  };
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0) throw bad("no NAME=");
  walking::TuningParameter p;
  p.key = text.substr(0, eq);
  std::string range = text.substr(eq + 1);
  if (range.size() > 4 && range.compare(range.size() - 4, 4, ":log") == 0) {
    p.log = true;
    range.resize(range.size() - 4);
  }
  const std::size_t colon = range.find(':');
  if (colon == std::string::npos) throw bad("no LO:HI");
  const auto number = [&](const std::string& field, const char* what) {
    char* end = nullptr;
    const double v = std::strtod(field.c_str(), &end);
    if (field.empty() || end != field.c_str() + field.size()) throw bad(std::string(what) + " is not a number");
    return v;
  };
  p.low = number(range.substr(0, colon), "LO");
  p.high = number(range.substr(colon + 1), "HI");
  return p;
}

walking::ScenarioOverride parse_fixed(const std::string& text) {
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size())
    throw std::invalid_argument("--set '" + text + "': expected NAME=VALUE");
  return {text.substr(0, eq), text.substr(eq + 1)};
}


}  // namespace

int run_tune(const TuneCommand& c) {
  std::vector<walking::TuningParameter> parameters;
  std::vector<walking::ScenarioOverride> fixed;
  walking::TuningMetric metric;
  walking::TuningOptions options;
  try {
    for (const std::string& p : c.parameters) parameters.push_back(parse_parameter(p));
    for (const std::string& f : c.fixed) fixed.push_back(parse_fixed(f));
    metric = walking::parse_tuning_metric(c.metric);
    options.algorithm = c.algorithm;
    options.budget = c.budget;
  } catch (const std::invalid_argument& e) {
    std::cerr << "stride tune: " << e.what() << '\n';
    return 2;
  }
  const fs::path scenario(c.scenario);
  const fs::path dir = c.out.empty() ? fs::path("results") / ("tune_" + scenario.stem().string()) : fs::path(c.out);
  walking::TuningResult result;
  try {
    platform::prepare_output_folder(dir);
    Progress progress("stride tune: " + scenario.stem().string(), static_cast<double>(c.budget), " walks");
    result = walking::tune(scenario, fixed, parameters, metric, options,
                           [&](int i, const walking::TuningEvaluation&) { progress.update(static_cast<double>(i + 1)); });
    progress.finish();
  } catch (const walking::ScenarioError& e) {
    std::cerr << "stride tune: " << e.what() << '\n';
    return 2;
  } catch (const std::invalid_argument& e) {
    std::cerr << "stride tune: " << e.what() << '\n';
    return 2;
  } catch (const std::runtime_error& e) {  // NLopt failed, the output folder cannot be made
    std::cerr << e.what() << '\n';
    return 1;
  }

  // tuning.csv, tuning.json, best.yaml.
  std::ofstream csv(dir / "tuning.csv");
  csv << "evaluation";
  for (const walking::TuningParameter& p : parameters) csv << ',' << csv_field(p.key);
  csv << ",score,failure\n";
  for (std::size_t i = 0; i < result.evaluations.size(); ++i) {
    const walking::TuningEvaluation& e = result.evaluations[i];
    csv << i;
    for (double v : e.values) csv << ',' << (std::isnan(v) ? std::string() : walking::json_number(v).dump());
    csv << ',' << walking::json_number(e.score).dump() << ',' << csv_field(e.failure) << '\n';
  }
  const walking::TuningEvaluation& best = result.evaluations[static_cast<std::size_t>(result.best)];
  const walking::TuningEvaluation& baseline = result.evaluations.front();
  const std::vector<walking::ScenarioOverride> best_overrides =
      result.best == 0 ? fixed : walking::tuning_overrides(fixed, parameters, best.values);
  nlohmann::json values = nlohmann::json::object();
  for (std::size_t i = 0; i < parameters.size(); ++i)
    values[parameters[i].key] = result.best == 0 ? nlohmann::json(nullptr) : walking::json_number(best.values[i]);
  nlohmann::json summary = {{"scenario", scenario.string()},
                            {"metric", std::string(walking::to_string(metric))},
                            {"algorithm", options.algorithm},
                            {"budget", options.budget},
                            {"evaluations", result.evaluations.size()},
                            {"stop", result.stop},
                            {"baseline_score", walking::json_number(baseline.score)},
                            {"best_score", walking::json_number(best.score)},
                            {"best_evaluation", result.best},
                            {"best_values", values}};
  platform::record_build(summary);
  std::ofstream json(dir / "tuning.json");
  json << summary.dump(2) << '\n';
  std::ofstream yaml(dir / "best.yaml");
  yaml << "# " << scenario.filename().string() << " tuned by stride tune for " << walking::to_string(metric) << ": "
       << walking::json_number(best.score).dump() << " (the file as given: " << walking::json_number(baseline.score).dump()
       << ")\n"
       << walking::scenario_yaml(scenario, best_overrides);
  csv.close(), json.close(), yaml.close();
  if (!csv || !json || !yaml) {
    std::cerr << "stride tune: cannot write into " << dir.string() << '\n';
    return 1;
  }
  std::printf("stride tune: %s, %s by %s: %.6g as given, best %.6g (evaluation %d of %zu, %s)\n",
              scenario.stem().c_str(), std::string(walking::to_string(metric)).c_str(), options.algorithm.c_str(),
              baseline.score, best.score, result.best, result.evaluations.size(), result.stop.c_str());
  for (std::size_t i = 0; i < parameters.size() && result.best > 0; ++i)
    std::printf("  %s = %.6g\n", parameters[i].key.c_str(), best.values[i]);
  std::printf("  wrote %s, %s, %s\n", (dir / "tuning.csv").c_str(), (dir / "tuning.json").c_str(), (dir / "best.yaml").c_str());
  if (c.plots && !plot_with_script("stride tune", "plot_tune.py", dir, {"convergence.png"})) return 1;
  return 0;
}

}  // namespace stride::apps

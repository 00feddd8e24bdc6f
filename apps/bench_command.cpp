#include <stride/apps/bench_command.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <iostream>
#include <set>

#include <stride/apps/plot_script.hpp>
#include <stride/apps/progress.hpp>
#include <stride/bench/compare.hpp>
#include <stride/bench/results.hpp>
#include <stride/bench/runner.hpp>
#include <stride/platform/output_folder.hpp>

namespace stride::apps {

namespace {

namespace fs = std::filesystem;

void write_file(const fs::path& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

}  // namespace

int run_bench(const BenchCommand& c) {
  if (c.repeat < 0) throw std::invalid_argument("--repeat must be >= 0");
  const auto selects = [&](const std::string& suite) {
    return c.suites.empty() || std::find(c.suites.begin(), c.suites.end(), suite) != c.suites.end() ||
           std::find(c.suites.begin(), c.suites.end(), "all") != c.suites.end();
  };
  if (!c.qp_files.empty() && !selects("qp")) throw std::invalid_argument("--qp: the files are for the qp suite; add --suite qp");
  bench::SuiteOptions options;
  options.quick = c.quick;
  options.repeat = c.repeat;
  options.qp_files = c.qp_files;
  std::vector<bench::CellPlan> plans = bench::plan_cells({c.suites, c.problems, c.solvers}, options);
  if (c.list) {
    for (const bench::CellPlan& p : plans) std::cout << p.cell.id() << '\n';
    return 0;
  }
  const fs::path out = c.out.empty() ? fs::path("results") / "bench" : fs::path(c.out);
  platform::prepare_output_folder(out);

  bench::Results results;
  results.environment = bench::this_environment(c.command, options);
  {
    Progress progress("stride bench: cell", static_cast<double>(plans.size()), "");
    results.cells = bench::run_cells(plans, [&](int done, int, const bench::Cell&) { progress.update(done); });
  }
  results.scaling = bench::fit_scaling(results.cells);
  std::ofstream json_file(out / "results.json");
  json_file << bench::to_json(results).dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << '\n';
  if (!json_file) throw std::runtime_error("cannot write " + (out / "results.json").string());
  json_file.close();
  write_file(out / "results.md", bench::results_markdown(results));

  int errors = 0, failed = 0;
  std::set<std::string> suites;
  for (const bench::Cell& cell : results.cells) {
    suites.insert(cell.suite);
    if (cell.status == "error") {
      ++errors;
      std::cerr << "stride bench: " << cell.id() << ": " << cell.message << '\n';
    }
    failed += cell.status == "failed";
  }
  std::cout << "stride bench: " << results.cells.size() << " cells (" << failed << " failed, " << errors
            << " could not be measured); wrote " << (out / "results.json").string() << " and results.md\n";
  bool plotted = true;
  if (c.plots) {
    std::vector<std::string> plots;
    for (const std::string& s : suites) plots.push_back(s + ".png");
    if (!results.scaling.empty()) plots.push_back("scaling.png");
    plotted = plot_with_script("stride bench", "plot_bench.py", out, plots);
  }
  return errors == 0 && plotted ? 0 : 1;
}

int run_bench_compare(const BenchCompareCommand& c) {
  const bench::Results a = bench::read_results(c.a), b = bench::read_results(c.b);
  const std::string table = bench::comparison_markdown(a, b, bench::compare_results(a, b));
  std::cout << table;
  if (!c.out.empty()) write_file(c.out, table);
  return 0;
}

}  // namespace stride::apps

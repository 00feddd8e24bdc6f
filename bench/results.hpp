#pragma once
// A benchmark run's results: where it ran (machine, CPU model, compiler, flags, stride's version
// and commit, date, command), its cells and the scaling sweeps' log–log fits; as results.json
// (format "stride-bench-results", version 1) and as results.md, tables to paste.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <stride/bench/cell.hpp>

namespace stride::bench {

/// A sweep's cells (one suite, solver, integrator and variant, the size key `sweep` varied): the
/// slope of log median time over log size.
struct ScalingFit {
  std::string suite, solver, integrator, variant, sweep;
  std::vector<std::string> cells;  // ids, by increasing size
  std::vector<double> size, median_us;
  double slope = kNotMeasured;
};

/// The fits of every sweep with at least three solved cells.
std::vector<ScalingFit> fit_scaling(const std::vector<Cell>& cells);

struct Results {
  nlohmann::json environment;  // machine, compiler, flags, stride, date, command, options
  std::vector<Cell> cells;
  std::vector<ScalingFit> scaling;
};

/// The environment of this process: host name, CPU model and count, OS, compiler and flags,
/// stride's version, commit and build type, the date, the command and the suite options.
nlohmann::json this_environment(const std::vector<std::string>& command, const SuiteOptions& options);

nlohmann::json to_json(const Results& results);
/// Reads a results.json document; std::runtime_error naming the field (and `where`) if malformed.
Results results_from_json(const nlohmann::json& document, const std::string& where);
/// Reads and parses a results.json file (std::runtime_error naming the file and the fault).
Results read_results(const std::string& path);

/// results.md: the environment, one table per suite, the scaling fits.
std::string results_markdown(const Results& results);

}  // namespace stride::bench

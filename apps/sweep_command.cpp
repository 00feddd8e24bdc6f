#include <stride/apps/sweep_command.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>
#include <vector>

#include <stride/apps/mpi_ranks.hpp>
#include <stride/apps/plot_script.hpp>
#include <stride/apps/progress.hpp>
#include <stride/platform/output_folder.hpp>
#include <stride/walking/sweep.hpp>

namespace stride::apps {

namespace {

namespace fs = std::filesystem;

fs::path run_file(const fs::path& dir, int index) {
  char name[32];
  std::snprintf(name, sizeof name, "run_%04d.csv", index);
  return dir / "runs" / name;
}

}  // namespace

int run_sweep(const SweepCommand& command) {
  const MpiRanks ranks;
  walking::SweepSpec spec;
  try {
    spec = walking::load_sweep(command.sweep);
  } catch (const walking::ScenarioError& e) {  // every rank reads the same file: rank 0 tells
    if (ranks.root()) std::cerr << "stride sweep: " << e.what() << '\n';
    return 2;
  }
  const fs::path dir = command.out.empty() ? fs::path("results") / spec.name : fs::path(command.out);
  // Rank 0 checks the folder before anything runs; the others follow its verdict.
  std::string folder_problem;
  if (ranks.root()) {
    try {
      platform::prepare_output_folder(dir);
      platform::prepare_output_folder(dir / "runs");
    } catch (const std::runtime_error& e) {
      folder_problem = e.what();
    }
  }
  if (!ranks.broadcast(folder_problem.empty())) {
    if (ranks.root()) std::cerr << "stride sweep: " << folder_problem << '\n';
    return 1;
  }

  std::vector<int> mine;  // this rank's runs
  for (int i = ranks.rank(); i < spec.run_count(); i += ranks.size()) mine.push_back(i);
  const int jobs = std::max(1, command.jobs > 0           ? command.jobs
                               : ranks.size() > 1         ? 1
                                                          : static_cast<int>(std::thread::hardware_concurrency()));
  if (ranks.root())
    std::cout << "stride sweep: " << spec.name << ", " << spec.run_count() << " runs of " << spec.scenario.string()
              << " on " << ranks.size() << (ranks.size() == 1 ? " rank" : " ranks") << " x " << jobs
              << (jobs == 1 ? " thread" : " threads") << '\n';

  const auto start = std::chrono::steady_clock::now();
  std::vector<walking::SweepRow> rows(mine.size());
  std::atomic<std::size_t> next{0};
  std::atomic<int> done{0};
  std::mutex progress_mutex;
  Progress progress("stride sweep: " + spec.name + (ranks.size() > 1 ? " (rank 0)" : ""), static_cast<double>(mine.size()),
                    " runs");
  const auto work = [&] {
    for (std::size_t k = next++; k < mine.size(); k = next++) {
      rows[k] = walking::run_sweep_point(spec, mine[k], run_file(dir, mine[k]));
      const int finished = ++done;
      if (ranks.root()) {
        const std::lock_guard<std::mutex> lock(progress_mutex);
        progress.update(finished);
      }
    }
  };
  std::vector<std::thread> threads;
  for (int t = 1; t < jobs; ++t) threads.emplace_back(work);
  work();
  for (std::thread& t : threads) t.join();
  progress.finish();

  std::string text;
  for (const walking::SweepRow& row : rows) text += walking::sweep_csv_line(row) + '\n';
  const std::vector<std::string> texts = ranks.gather(text);
  if (!ranks.root()) return 0;

  std::vector<walking::SweepRow> all(static_cast<std::size_t>(spec.run_count()));
  std::vector<bool> have(all.size(), false);
  for (const std::string& t : texts) {
    std::istringstream lines(t);
    for (std::string line; std::getline(lines, line);) {
      walking::SweepRow row = walking::parse_sweep_csv_line(line, static_cast<int>(spec.grid.size()));
      have[static_cast<std::size_t>(row.index)] = true;
      all[static_cast<std::size_t>(row.index)] = std::move(row);
    }
  }
  if (std::find(have.begin(), have.end(), false) != have.end()) {
    std::cerr << "stride sweep: a rank's rows are missing\n";
    return 1;
  }
  walking::write_sweep_results(dir, spec, all);
  std::map<std::string, int> statuses;
  int unrealisable_runs = 0;
  for (const walking::SweepRow& r : all) {
    ++statuses[r.status];
    unrealisable_runs += r.unrealisable_samples > 0 ? 1 : 0;
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cout << "  " << all.size() << " runs in " << seconds << " s:";
  for (const auto& [status, count] : statuses) std::cout << ' ' << count << ' ' << status;
  std::cout << "; " << unrealisable_runs << " with samples the biped cannot take\n"
            << "  wrote " << (dir / "results.csv").string() << ", " << (dir / "results.json").string() << ", "
            << (dir / "runs").string() << "/\n";
  std::vector<std::string> plots = {"velocity.png", "trajectories.png"};
  if (!spec.energy_series.empty()) plots.insert(plots.end(), {"energy.png", "energy.md"});
  if (command.plots && !plot_with_script("stride sweep", "plot_sweep.py", dir, plots)) return 1;
  return 0;
}

}  // namespace stride::apps

#include <stride/apps/qp_command.hpp>

#include <stride/apps/csv_field.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>

#include <stride/solvers/qp/dense_qp.hpp>
#include <stride/solvers/qp/qp_file.hpp>

namespace stride::apps {

int run_qp_solve(const std::vector<std::string>& files, bool warm_sequence, const std::string& out_dir) {
  using namespace solvers::qp;
  std::ofstream file;
  std::ostream* out = &std::cout;
  if (!out_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(out_dir, ec);
    const std::string path = out_dir + "/qp_results.csv";
    file.open(path);
    if (ec || !file) {
      std::cerr << "stride: cannot write " << path << (ec ? ": " + ec.message() : "") << '\n';
      return 1;
    }
    out = &file;
  }
  *out << "name,status,objective,iterations,primal_residual,dual_residual,complementarity,kkt_relative,solve_us\n";
  std::unique_ptr<DenseQpSolver> solver;
  std::optional<WorkingSet> previous;  // the last solved working set, for --warm-sequence
  int unreadable = 0;
  for (const std::string& path : files) {
    NamedQp qp;
    try {
      qp = read_qp_file(path);
      const int n = qp.problem.n(), m = static_cast<int>(qp.problem.A.rows());
      if (!solver || solver->n() != n || solver->m() != m) {
        solver.reset();
        solver = std::make_unique<DenseQpSolver>(n, m);
        previous.reset();
      }
    } catch (const std::exception& e) {  // a row of its own; the other files are still solved
      std::cerr << "stride: " << e.what() << '\n';
      *out << csv_field(std::filesystem::path(path).stem().string()) << ",unreadable,,,,,,,\n";
      ++unreadable;
      continue;
    }
    const WorkingSet* warm = warm_sequence && previous ? &*previous : nullptr;
    // The median of kRepeats identical solves (same problem, same warm start): a first solve
    // alone mostly measures cold caches.
    constexpr int kRepeats = 5;
    double times[kRepeats];
    for (double& t : times) {
      const auto start = std::chrono::steady_clock::now();
      solver->solve(qp.problem, warm);
      t = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
    }
    std::nth_element(times, times + kRepeats / 2, times + kRepeats);
    const double us = times[kRepeats / 2];
    const QpResult& r = solver->solve(qp.problem, warm);
    if (r.status == QpStatus::Solved) previous = r.working_set;
    if (r.status != QpStatus::Solved) std::cerr << "stride: " << qp.name << ": " << to_string(r.status) << ": " << r.message << '\n';
    char numbers[256];  // fixed width: at most 8 numbers of ≤ 25 characters
    std::snprintf(numbers, sizeof numbers, ",%s,%.17g,%d,%.3e,%.3e,%.3e,%.3e,%.3f\n", to_string(r.status), r.objective,
                  r.iterations, r.kkt.primal_infeasibility, std::max(r.kkt.stationarity, r.kkt.dual_sign_violation),
                  r.kkt.complementarity, r.kkt.max_scaled(), us);
    *out << csv_field(qp.name) << numbers;
  }
  if (!out_dir.empty()) {
    file.close();
    if (!file) {
      std::cerr << "stride: cannot write " << out_dir << "/qp_results.csv\n";
      return 1;
    }
    std::cout << "wrote " << out_dir << "/qp_results.csv (" << files.size() - unreadable << " QPs solved, "
              << unreadable << " unreadable)\n";
  }
  if (unreadable > 0) {
    std::cerr << "stride: " << unreadable << " of " << files.size() << " QP files could not be read\n";
    return 1;
  }
  return 0;
}

}  // namespace stride::apps

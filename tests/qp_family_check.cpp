// The dense QP solver on the generated families of qp_families.hpp, each answer checked
// independently: a table of families × outcomes, the wrong answers listed (each written as a QP
// file with --write-wrong DIR, to become a reproducer), exit status 1 if there is any.
//   qp_family_check [--per-family N] [--seed S] [--write-wrong DIR] [--verbose]
// (--verbose: every status but solved, with its message).
// The suite runs N = 40 (320 QPs); the long run, N = 1500 (12 000 QPs), is
//   build/tests/qp_family_check --per-family 1500
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "qp_families.hpp"
#include <stride/solvers/qp/qp_file.hpp>

namespace {

using namespace stride;
using namespace stride::testing;

int usage(const char* message) {
  std::cerr << "qp_family_check: " << message << "\nusage: qp_family_check [--per-family N] [--seed S] [--write-wrong DIR] [--verbose]\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  long per_family = 40;
  unsigned long seed = 20261216;
  std::string write_wrong;
  bool verbose = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--verbose") {
      verbose = true;
      continue;
    }
    if (arg == "--help" || arg == "-h") {
      std::cout << "usage: qp_family_check [--per-family N] [--seed S] [--write-wrong DIR] [--verbose]\n";
      return 0;
    }
    if (i + 1 >= argc) return usage(("missing value after " + arg).c_str());
    char* end = nullptr;
    if (arg == "--per-family") {
      per_family = std::strtol(argv[++i], &end, 10);
      if (*end != '\0' || per_family < 1 || per_family > 1000000) return usage("--per-family needs an integer in [1, 1e6]");
    } else if (arg == "--seed") {
      seed = std::strtoul(argv[++i], &end, 10);
      if (*end != '\0') return usage("--seed needs an unsigned integer");
    } else if (arg == "--write-wrong") {
      write_wrong = argv[++i];
    } else {
      return usage(("unknown option " + arg).c_str());
    }
  }
  std::map<std::string, std::vector<long>> table;  // family -> count per outcome
  long wrong = 0, total = 0;
  for (std::size_t f = 0; f < kFamilies.size(); ++f) {
    const std::string family = kFamilies[f];
    std::mt19937 rng(static_cast<std::mt19937::result_type>(seed + 7919 * f));
    auto& counts = table[family];
    counts.assign(kOutcomes.size(), 0);
    for (long k = 0; k < per_family; ++k) {
      const GeneratedQp qp = generate_qp(family, rng);
      solvers::qp::DenseQpSolver solver(qp.problem.n(), qp.problem.m());
      const QpResult& r = solver.solve(qp.problem);
      const Judgement j = judge(qp, r);
      ++counts[static_cast<std::size_t>(j.outcome)];
      ++total;
      if (verbose && r.status != QpStatus::Solved)
        std::cout << family << "_" << k << ": " << to_string(r.status) << ": " << r.message << '\n';
      if (!j.wrong) continue;
      ++wrong;
      const std::string name = family + "_" + std::to_string(k);
      std::cout << "WRONG " << name << " (n = " << qp.problem.n() << ", m = " << qp.problem.m() << "): " << j.why << '\n';
      if (!write_wrong.empty()) {
        std::filesystem::create_directories(write_wrong);
        solvers::qp::write_qp_file(std::filesystem::path(write_wrong) / (name + ".json"), qp.problem, name);
      }
    }
  }
  std::printf("%-16s", "family");
  for (const char* o : kOutcomes) std::printf(" %15s", o);
  std::printf("\n");
  for (const char* family : kFamilies) {
    std::printf("%-16s", family);
    for (long c : table[family]) std::printf(" %15ld", c);
    std::printf("\n");
  }
  std::printf("%ld QPs, %ld wrong\n", total, wrong);
  return wrong == 0 ? 0 : 1;
}

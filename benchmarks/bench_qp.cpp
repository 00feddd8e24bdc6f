// The dense QP solver on MPC-like QPs: the velocity-tracking walking QPs of chapter 2 along a
// receding-horizon run (bench/walking_qp_sequence.hpp; N = 18 gives 36 x 80, the target
// size, N = 32 gives 64 x 136), solved cold and warm (from the previous sample's working set,
// shifted by one sample). `stride bench --suite qp` times the same sequences.
// The same sequences through SoftConstraintQpSolver (every row soft, ρ = 1e4 above all
// multipliers, so the solutions are the hard ones), and with two coupling rows made to
// contradict (x₀ + y₀ ≤ −1 and ≥ 1) in every sample: infeasible, solved softened.
//   build/benchmarks/bench_qp [--benchmark_repetitions=N]
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <limits>
#include <map>
#include <vector>

#include <stride/bench/walking_qp_sequence.hpp>
#include "median_reporter.hpp"
#include <stride/solvers/qp/dense_qp.hpp>
#include <stride/solvers/qp/soft_constraints.hpp>

namespace {

using namespace stride;
using solvers::qp::ActiveSide;
using solvers::qp::DenseQpSolver;
using solvers::qp::QpProblem;
using solvers::qp::SoftConstraintQpSolver;
using solvers::qp::SoftWorkingSet;
using solvers::qp::WorkingSet;

struct Sequence {
  std::vector<QpProblem> qps;
  std::vector<WorkingSet> warm;  // warm[i]: the solution of qps[i − 1], shifted by one sample
  double mean_cold_iterations = 0, mean_warm_iterations = 0;
  int refined = 0;  // solves (cold or warm) that needed iterative refinement before their final check
  std::vector<QpProblem> infeasible;        // qps with contradicting coupling rows
  std::vector<SoftWorkingSet> soft_warm;    // as warm, of the softened solves of `infeasible`
  double mean_soft_warm_iterations = 0;
};

template <class T>
std::vector<T> shifted(const std::vector<T>& sides, int N) {
  std::vector<T> out;
  bench::shift_by_one_sample(sides, N, out);
  return out;
}

constexpr double kSoftPenalty = 1e4;

// Coupling rows 0 and 1 on the first jerks contradict: x₀ + y₀ ≤ −1 and x₀ + y₀ ≥ 1 (their
// violations add up to 2 wherever x₀ + y₀ lies in [−1, 1], so the rest of the trajectory stays
// close to the hard solution).
QpProblem with_contradiction(QpProblem qp, int N) {
  qp.A.row(4 * N + 1) = qp.A.row(4 * N);
  qp.lbA(4 * N) = -std::numeric_limits<double>::infinity();
  qp.ubA(4 * N) = -1.0;
  qp.lbA(4 * N + 1) = 1.0;
  qp.ubA(4 * N + 1) = std::numeric_limits<double>::infinity();
  return qp;
}

// The sequence of bench/walking_qp_sequence.hpp, solved cold, warm and softened.
Sequence receding_horizon(int N, int samples) {
  Sequence seq;
  DenseQpSolver cold(2 * N, 4 * N + 8), warm(2 * N, 4 * N + 8);
  solvers::qp::SoftConstraintSettings soft_settings;
  soft_settings.penalty = kSoftPenalty;
  SoftConstraintQpSolver soft(2 * N, 4 * N + 8, soft_settings);
  WorkingSet previous;
  SoftWorkingSet soft_previous;
  const std::vector<QpProblem> qps = bench::walking_qp_sequence(N, samples);
  for (int i = 0; i < samples; ++i) {
    const QpProblem& qp = qps[static_cast<std::size_t>(i)];
    const auto& c = cold.solve(qp);
    if (c.status != solvers::qp::QpStatus::Solved) {
      std::fprintf(stderr, "bench_qp: sample %d: %s: %s\n", i, solvers::qp::to_string(c.status), c.message.c_str());
      std::exit(1);
    }
    seq.mean_cold_iterations += c.iterations;
    WorkingSet start;
    if (i > 0) start = {shifted(previous.bounds, N), shifted(previous.constraints, N)};
    const auto& w = warm.solve(qp, i > 0 ? &start : nullptr);
    seq.mean_warm_iterations += w.iterations;
    seq.refined += (c.refinements > 0) + (w.refinements > 0);
    previous = w.working_set;
    seq.warm.push_back(start);
    seq.qps.push_back(qp);
    seq.infeasible.push_back(with_contradiction(qp, N));
    SoftWorkingSet soft_start;
    if (i > 0)
      soft_start = {{shifted(soft_previous.active.bounds, N), shifted(soft_previous.active.constraints, N)},
                    shifted(soft_previous.softened, N)};
    const auto& s = soft.solve(seq.infeasible.back(), i > 0 ? &soft_start : nullptr);
    if (s.status != solvers::qp::QpStatus::Solved || !s.softened) {
      std::fprintf(stderr, "bench_qp: softened sample %d: %s: %s\n", i, solvers::qp::to_string(s.status), s.message.c_str());
      std::exit(1);
    }
    seq.mean_soft_warm_iterations += s.iterations;
    soft_previous = s.working_set;
    seq.soft_warm.push_back(soft_start);
  }
  seq.mean_cold_iterations /= samples;
  seq.mean_warm_iterations /= samples;
  seq.mean_soft_warm_iterations /= samples;
  return seq;
}

const Sequence& sequence(int N) {
  static std::map<int, Sequence> cache;
  auto it = cache.find(N);
  if (it == cache.end()) it = cache.emplace(N, receding_horizon(N, 120)).first;
  return it->second;
}

// same_matrices: solve_same_matrices, H and A neither compared nor read (they are those of the
// previous solve in this sequence: the LTI case).
void Solve(benchmark::State& state, int N, bool warm_start, bool same_matrices) {
  const Sequence& seq = sequence(N);
  DenseQpSolver solver(2 * N, 4 * N + 8);
  std::size_t i = 1;
  for (auto _ : state) {
    const WorkingSet* warm = warm_start ? &seq.warm[i] : nullptr;
    const auto& r = same_matrices ? solver.solve_same_matrices(seq.qps[i], warm) : solver.solve(seq.qps[i], warm);
    benchmark::DoNotOptimize(r.x.data());
    if (++i == seq.qps.size()) i = 1;
  }
}

// Softened: the feasible sequence (warm from the hard sets) or the contradicting one (warm from
// the softened sets).
void SolveSoft(benchmark::State& state, int N, bool infeasible, bool warm_start) {
  const Sequence& seq = sequence(N);
  solvers::qp::SoftConstraintSettings settings;
  settings.penalty = kSoftPenalty;
  SoftConstraintQpSolver solver(2 * N, 4 * N + 8, settings);
  std::size_t i = 1;
  for (auto _ : state) {
    const auto& r = infeasible ? solver.solve(seq.infeasible[i], warm_start ? &seq.soft_warm[i] : nullptr)
                               : solver.solve(seq.qps[i], warm_start ? &seq.warm[i] : nullptr);
    benchmark::DoNotOptimize(r.x.data());
    if (++i == seq.qps.size()) i = 1;
  }
}

}  // namespace

int main(int argc, char** argv) {
  for (int N : {18, 32}) {
    const std::string size = std::to_string(2 * N) + "x" + std::to_string(4 * N + 8);
    benchmark::RegisterBenchmark(("walking_qp_" + size + "/cold").c_str(), Solve, N, false, false)->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark(("walking_qp_" + size + "/warm").c_str(), Solve, N, true, false)->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark(("walking_qp_" + size + "/warm_same_matrices").c_str(), Solve, N, true, true)
        ->Unit(benchmark::kMicrosecond);
  }
  for (int N : {18, 32}) {
    const std::string size = std::to_string(2 * N) + "x" + std::to_string(4 * N + 8);
    for (const bool infeasible : {false, true})
      for (const bool warm : {false, true})
        benchmark::RegisterBenchmark(("walking_qp_" + size + (infeasible ? "/soft_infeasible/" : "/soft/") +
                                      (warm ? "warm" : "cold")).c_str(),
                                     SolveSoft, N, infeasible, warm)
            ->Unit(benchmark::kMicrosecond);
  }
  bench::MedianCollector reporter;
  bench::run_benchmarks(argc, argv, reporter);
  std::printf("\nreceding-horizon walking QPs, median µs per solve over the sequence (warm_same: solve_same_matrices)\n"
              "%-22s %10s %10s %8s %10s %14s\n",
              "size (n x m)", "cold", "warm", "warm/cold", "warm_same", "iterations c/w");
  for (int N : {18, 32}) {
    const std::string size = std::to_string(2 * N) + "x" + std::to_string(4 * N + 8);
    const double c = reporter.median("walking_qp_" + size + "/cold"), w = reporter.median("walking_qp_" + size + "/warm");
    const double ws = reporter.median("walking_qp_" + size + "/warm_same_matrices");
    if (c <= 0) continue;
    std::printf("%-22s %10.2f %10.2f %8.2f %10.2f %7.1f/%-6.1f\n", size.c_str(), c, w, w / c, ws,
                sequence(N).mean_cold_iterations, sequence(N).mean_warm_iterations);
    std::printf("%-22s solves refined before their final check: %d of %zu\n", "", sequence(N).refined,
                2 * sequence(N).qps.size());
  }
  std::printf("\nsoftened (SoftConstraintQpSolver, rho = %g), median µs per solve\n%-22s %10s %10s %12s %12s %8s\n",
              kSoftPenalty, "size (n x m)", "cold", "warm", "infeas. cold", "infeas. warm", "it. warm");
  for (int N : {18, 32}) {
    const std::string size = std::to_string(2 * N) + "x" + std::to_string(4 * N + 8);
    const std::string prefix = "walking_qp_" + size;
    const double c = reporter.median(prefix + "/soft/cold"), w = reporter.median(prefix + "/soft/warm");
    const double ic = reporter.median(prefix + "/soft_infeasible/cold"), iw = reporter.median(prefix + "/soft_infeasible/warm");
    if (c <= 0) continue;
    std::printf("%-22s %10.2f %10.2f %12.2f %12.2f %8.1f\n", size.c_str(), c, w, ic, iw, sequence(N).mean_soft_warm_iterations);
  }
  benchmark::Shutdown();
  return 0;
}

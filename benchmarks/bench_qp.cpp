// The dense QP solver on MPC-like QPs: the velocity-tracking walking QP of chapter 2 (jerk
// controls of both axes over N samples, CoP kept within a box around the previewed foot
// positions, speed bounded), generated along a receding-horizon run, solved cold and warm
// (from the previous sample's working set, shifted by one sample).
//   n = 2N variables, m = 4N + 8 constraints: N = 18 gives 36 x 80 (the target size),
//   N = 32 gives 64 x 136.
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

#include <stride/integrators/exact_lti.hpp>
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

constexpr double kT = 0.1, kHeightOverG = 0.814 / 9.81;

struct Sequence {
  std::vector<QpProblem> qps;
  std::vector<WorkingSet> warm;  // warm[i]: the solution of qps[i − 1], shifted by one sample
  double mean_cold_iterations = 0, mean_warm_iterations = 0;
  int refined = 0;  // solves (cold or warm) that needed iterative refinement before their final check
  std::vector<QpProblem> infeasible;        // qps with contradicting coupling rows
  std::vector<SoftWorkingSet> soft_warm;    // as warm, of the softened solves of `infeasible`
  double mean_soft_warm_iterations = 0;
};

// The shift of a working set by one sample: per block of N rows, row k takes row k + 1.
template <class T>
std::vector<T> shifted(const std::vector<T>& sides, int N) {
  std::vector<T> out(sides.size(), T{});
  for (std::size_t block = 0; block + N <= sides.size(); block += static_cast<std::size_t>(N))
    for (int k = 0; k + 1 < N; ++k) out[block + static_cast<std::size_t>(k)] = sides[block + static_cast<std::size_t>(k) + 1];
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

Sequence receding_horizon(int N, int samples) {
  // One axis: state (c, ċ, c̈), control the jerk; exact (2.38) and the predictions (2.40)–(2.46).
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  A(0, 1) = A(1, 2) = 1.0;
  const integrators::ZeroOrderHold zoh = integrators::zero_order_hold(A, Eigen::Vector3d(0, 0, 1), kT);
  const auto cop = integrators::lti_prediction(zoh, Eigen::RowVector3d(1, 0, -kHeightOverG), N);
  const auto vel = integrators::lti_prediction(zoh, Eigen::RowVector3d(0, 1, 0), N);
  const double alpha = 1e-6, beta = 1e-2;  // jerk and CoP-centring weights
  Eigen::MatrixXd Hc = alpha * Eigen::MatrixXd::Identity(N, N) + beta * cop.U.transpose() * cop.U + vel.U.transpose() * vel.U;

  Sequence seq;
  Eigen::Vector3d state[2] = {Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, 0)};
  DenseQpSolver cold(2 * N, 4 * N + 8), warm(2 * N, 4 * N + 8);
  solvers::qp::SoftConstraintSettings soft_settings;
  soft_settings.penalty = kSoftPenalty;
  SoftConstraintQpSolver soft(2 * N, 4 * N + 8, soft_settings);
  WorkingSet previous;
  SoftWorkingSet soft_previous;
  for (int i = 0; i < samples; ++i) {
    QpProblem qp;
    const int n = 2 * N, m = 4 * N + 8;
    qp.H = Eigen::MatrixXd::Zero(n, n);
    qp.g = Eigen::VectorXd::Zero(n);
    qp.A = Eigen::MatrixXd::Zero(m, n);
    qp.lbA.resize(m);
    qp.ubA.resize(m);
    qp.lb = Eigen::VectorXd::Constant(n, -50.0);  // jerk bounds [m/s³]
    qp.ub = Eigen::VectorXd::Constant(n, 50.0);
    for (int axis = 0; axis < 2; ++axis) {
      const Eigen::VectorXd v_ref = Eigen::VectorXd::Constant(N, axis == 0 ? 0.3 : 0.0);
      // CoP reference: centred for the first 8 samples, then steps of 8 samples (0.8 s) of
      // 0.24 m forward (0.3 m/s), alternating ±0.1 m laterally.
      Eigen::VectorXd foot(N);
      for (int k = 0; k < N; ++k) {
        const int step = (i + k + 1) / 8;
        foot(k) = axis == 0 ? 0.24 * step : (step == 0 ? 0.0 : (step % 2 ? 0.1 : -0.1));
      }
      const Eigen::VectorXd z_free = cop.S * state[axis], v_free = vel.S * state[axis];
      qp.H.block(axis * N, axis * N, N, N) = Hc;
      qp.g.segment(axis * N, N) = beta * cop.U.transpose() * (z_free - foot) + vel.U.transpose() * (v_free - v_ref);
      // CoP within ±(0.07, 0.04) of the foot; |velocity| <= 0.5.
      const double half = axis == 0 ? 0.07 : 0.04;
      qp.A.block(axis * 2 * N, axis * N, N, N) = cop.U;
      qp.lbA.segment(axis * 2 * N, N) = foot - z_free - Eigen::VectorXd::Constant(N, half);
      qp.ubA.segment(axis * 2 * N, N) = foot - z_free + Eigen::VectorXd::Constant(N, half);
      qp.A.block(axis * 2 * N + N, axis * N, N, N) = vel.U;
      qp.lbA.segment(axis * 2 * N + N, N) = -Eigen::VectorXd::Constant(N, 0.5) - v_free;
      qp.ubA.segment(axis * 2 * N + N, N) = Eigen::VectorXd::Constant(N, 0.5) - v_free;
    }
    for (int r = 0; r < 8; ++r) {  // a few coupling rows: |jerk_x + jerk_y| bounded early on
      qp.A(4 * N + r, r) = qp.A(4 * N + r, N + r) = 1.0;
      qp.lbA(4 * N + r) = -60.0;
      qp.ubA(4 * N + r) = 60.0;
    }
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
    // Apply the first jerk of each axis to the exact plant.
    for (int axis = 0; axis < 2; ++axis) state[axis] = zoh.A * state[axis] + zoh.B * c.x(axis * N);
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

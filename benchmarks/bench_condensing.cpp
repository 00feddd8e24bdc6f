// Condensing alone (solvers/condensing/condenser.hpp): the full condense of a Gauss–Newton
// linearisation of acados' hanging chain (NMF = 1…8, N = 15, RK4 × 2) — the preparation phase's
// largest part — and the feedback phase's embed of Δx_0. Two linearisation points alternate, so
// that every condense recomputes its matrices (the condenser reuses them when A … R repeat).
//   build/benchmarks/bench_condensing [--benchmark_filter=chain/3]
#include <benchmark/benchmark.h>

#include <memory>
#include <string>

#include <stride/catalogue/standard_problems.hpp>
#include <stride/solvers/condensing/condenser.hpp>
#include "median_reporter.hpp"

namespace {

using namespace stride;
using Eigen::VectorXd;

struct ChainQps {
  ocp::OcpQp first, second;
};

const ChainQps& chain_qps(int masses) {
  static std::unique_ptr<ChainQps> cache[9];
  std::unique_ptr<ChainQps>& qps = cache[masses];
  if (!qps) {
    catalogue::StandardProblem p = catalogue::make_standard_problem("hanging_chain_" + std::to_string(masses));
    transcription::MultipleShooting& nlp = *p.nlp;
    const auto d = nlp.dims();
    qps = std::make_unique<ChainQps>(ChainQps{ocp::OcpQp(nlp.horizon(), d.nx, d.nu, d.nh),
                                              ocp::OcpQp(nlp.horizon(), d.nx, d.nu, d.nh)});
    VectorXd w(nlp.n_variables()), lambda = VectorXd::Zero(nlp.n_constraints());
    nlp.initial_guess(w.data());
    nlp.linearize(w, ocp::HessianKind::GaussNewton, &lambda, qps->first);
    w += VectorXd::LinSpaced(w.size(), 0.0, 1e-2);
    nlp.linearize(w, ocp::HessianKind::GaussNewton, &lambda, qps->second);
  }
  return *qps;
}

void condense(benchmark::State& state) {
  const ChainQps& qps = chain_qps(static_cast<int>(state.range(0)));
  solvers::Condenser condenser(qps.first.horizon, qps.first.nx, qps.first.nu, qps.first.nh);
  int i = 0;
  for (auto _ : state) {
    condenser.condense(i++ % 2 ? qps.second : qps.first);
    benchmark::DoNotOptimize(condenser.qp().H.data());
  }
  state.counters["nx"] = qps.first.nx;
  state.counters["n_free"] = condenser.n_free();
  state.counters["rows"] = condenser.n_rows();
}
BENCHMARK(condense)->Name("condense/hanging_chain")->DenseRange(1, 8)->Unit(benchmark::kMicrosecond);

void embed(benchmark::State& state) {
  const ChainQps& qps = chain_qps(static_cast<int>(state.range(0)));
  solvers::Condenser condenser(qps.first.horizon, qps.first.nx, qps.first.nu, qps.first.nh);
  condenser.condense(qps.first);
  const VectorXd dx0 = VectorXd::Constant(qps.first.nx, 1e-3);
  for (auto _ : state) {
    condenser.embed(dx0);
    benchmark::DoNotOptimize(condenser.qp().g.data());
  }
}
BENCHMARK(embed)->Name("embed/hanging_chain")->DenseRange(1, 8)->Unit(benchmark::kMicrosecond);

}  // namespace

int main(int argc, char** argv) {
  stride::bench::MedianCollector reporter;
  stride::bench::run_benchmarks(argc, argv, reporter);
  return 0;
}

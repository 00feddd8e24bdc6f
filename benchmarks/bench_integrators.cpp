// Cost of one stage x⁺ = F(x, u, p; h) *with* sensitivities A, B, P, per integrator:
// ERK4 with 2 substeps (traced map, JIT-compiled), CVODES (BDF, rtol = atol = 1e-8, generated
// Jacobians) and, for the LTI jerk model, the exact discretisation. Medians over repetitions,
// and ratios against ERK4 measured in the same process.
//   build/benchmarks/bench_integrators [--benchmark_repetitions=N]
#include <benchmark/benchmark.h>

#include "median_reporter.hpp"
#include <stride/bench/sample_point.hpp>

#include <cstdio>
#include <map>
#include <random>
#include <string>
#include <vector>

#include <stride/integrators/factory.hpp>
#include <stride/models/cart_pole.hpp>
#include <stride/models/hanging_chain.hpp>
#include <stride/models/jerk_point_mass.hpp>
#include <stride/models/point_mass_3d.hpp>

namespace {

using namespace stride;

constexpr double kStage = 0.1;  // h [s]


template <class M>
void Stage(benchmark::State& state, const char* method) {
  const M model;
  const bench::SamplePoint<M> pt;
  integrators::IntegratorOptions options;
  options.erk.substeps = 2;
  options.cvodes.relative_tolerance = options.cvodes.absolute_tolerance = 1e-8;
  auto integrator = integrators::make_integrator(method, model, options);
  std::vector<double> next(M::nx), A(M::nx * M::nx), B(M::nx * M::nu), P(M::nx * M::np);
  const integrators::Sensitivities s{A.data(), B.data(), P.data()};
  for (auto _ : state) {
    integrator->integrate(0, kStage, pt.x.data(), pt.u.data(), pt.p.data(), next.data(), &s);
    benchmark::DoNotOptimize(A.data());
    benchmark::ClobberMemory();
  }
}

void register_stages() {
  auto add = [](const std::string& model, void (*fn)(benchmark::State&, const char*), const char* method) {
    benchmark::RegisterBenchmark((model + "/" + method).c_str(), fn, method)->Unit(benchmark::kMicrosecond);
  };
  for (const char* method : {"erk", "cvodes"}) {
    add("point_mass_3d", Stage<models::PointMass3d>, method);
    add("hanging_chain_3", Stage<models::HangingChain<3>>, method);
    add("hanging_chain_5", Stage<models::HangingChain<5>>, method);
  }
  for (const char* method : {"erk", "cvodes", "exact-lti"}) add("jerk_point_mass", Stage<models::JerkPointMass>, method);
}

}  // namespace

int main(int argc, char** argv) {
  register_stages();
  bench::MedianCollector reporter;
  bench::run_benchmarks(argc, argv, reporter);
  std::printf("\none stage with sensitivities, median µs (ratio to erk4 x2)\n%-18s %16s %16s %16s\n",
              "model", "erk4 x2", "cvodes", "exact-lti");
  for (const char* model : {"point_mass_3d", "hanging_chain_3", "hanging_chain_5", "jerk_point_mass"}) {
    auto t = [&](const char* method) {
      return reporter.median(std::string(model) + "/" + method);
    };
    const double erk = t("erk");
    if (erk <= 0) continue;
    std::printf("%-18s %16.3f %9.3f (%4.0fx)", model, erk, t("cvodes"), t("cvodes") / erk);
    if (t("exact-lti") > 0) std::printf(" %9.3f (%4.2fx)", t("exact-lti"), t("exact-lti") / erk);
    std::printf("\n");
  }
  benchmark::Shutdown();
  return 0;
}

// The velocity-reference walking MPC of chapter 2 on the herdt2010 scenario (20 s, 200 samples):
//   walking/herdt2010/warm   one iteration = the whole closed loop, warm-started QPs (§2.5.2)
//   walking/herdt2010/cold   the same with cold QPs, the baseline of the warm-start ratio
//   walking/toes             herdt2010's walk with chapter 3's LTV MPC (issue 16): N = 16, the CoM
//                            height predefined (redirection speed 0.05 m/s), CoM polyhedra, toes;
//                            each iteration also walks it with chapter 2's MPC, for ratio_to_lti
//   walking/three_mass       walk_com_polyhedron (LTV, 10 s at 0.6 m/s) with appendix C's three-mass
//                            MPC (issue 17); each iteration also walks it with the one-mass LTV
//                            MPC, for ratio_to_one_mass (target ≤ 1.5)
// Counters: sample_us = median over the samples of one controller step (QP assembly + solve,
// thread CPU time),
// qp_us = median QP solve alone, qp_iterations = mean. At the end: the warm/cold ratios of the
// QP time and of the whole step, from the same process.
//   build/benchmarks/bench_walking [--benchmark_repetitions=N]
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "median_reporter.hpp"
#include <stride/walking/closed_loop.hpp>

namespace {

using namespace stride::walking;

double median_of(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

struct Medians {
  double sample_us = 0.0, qp_us = 0.0, iterations = 0.0;
};
Medians measured[3];  // [cold, warm] of herdt2010, [2] chapter 3 with toes, of the last run

// The samples of walks: controller step and QP times, QP iterations.
struct Samples {
  std::vector<double> step_us, qp_us;
  double iterations = 0.0;
  void add(const WalkResult& r) {
    benchmark::DoNotOptimize(r.samples.data());
    for (const WalkSample& w : r.samples) {
      step_us.push_back(w.solve_us);
      qp_us.push_back(w.qp_us);
      iterations += w.qp_iterations;
    }
  }
  Medians medians() const {
    return {median_of(step_us), median_of(qp_us), iterations / static_cast<double>(qp_us.size())};
  }
};

Medians walk(benchmark::State& state, const Scenario& s) {
  Samples samples;
  for (auto _ : state) samples.add(simulate_walk(s));
  const Medians m = samples.medians();
  state.counters["sample_us"] = m.sample_us;
  state.counters["qp_us"] = m.qp_us;
  state.counters["qp_iterations"] = m.iterations;
  return m;
}

void herdt2010(benchmark::State& state) {
  Scenario s = load_scenario(std::string(STRIDE_SOURCE_DIR) + "/scenarios/herdt2010.yaml");
  s.controller.warm_start = state.range(0) != 0;
  measured[state.range(0) != 0] = walk(state, s);
}
BENCHMARK(herdt2010)->Name("walking/herdt2010")->ArgName("warm")->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);

// Each iteration walks herdt2010 with chapter 2's MPC and then with chapter 3's, so that the
// ratio of their medians compares samples measured side by side (the machine's drift cancels).
double ltv_ratio = 0.0;
void toes(benchmark::State& state) {
  const Scenario lti = load_scenario(std::string(STRIDE_SOURCE_DIR) + "/scenarios/herdt2010.yaml");
  Scenario ltv = lti;
  ltv.vertical.enabled = true;
  ltv.vertical.redirection_speed = 0.05;
  ltv.reachability.constraints = FeasibilityScheme::ComPolyhedronToes;
  Samples baseline, samples;
  for (auto _ : state) {
    baseline.add(simulate_walk(lti));
    samples.add(simulate_walk(ltv));
  }
  measured[2] = samples.medians();
  ltv_ratio = measured[2].sample_us / baseline.medians().sample_us;
  state.counters["sample_us"] = measured[2].sample_us;
  state.counters["qp_us"] = measured[2].qp_us;
  state.counters["qp_iterations"] = measured[2].iterations;
  state.counters["ratio_to_lti"] = ltv_ratio;
}
BENCHMARK(toes)->Name("walking/toes")->Unit(benchmark::kMillisecond);

double three_mass_ratio = 0.0;
Medians three_mass_medians[2];  // one mass, three masses
void three_mass(benchmark::State& state) {
  const Scenario one = load_scenario(std::string(STRIDE_SOURCE_DIR) + "/scenarios/walk_com_polyhedron.yaml");
  Scenario three = one;
  three.three_mass.enabled = true;
  Samples baseline, samples;
  for (auto _ : state) {
    baseline.add(simulate_walk(one));
    samples.add(simulate_walk(three));
  }
  three_mass_medians[0] = baseline.medians();
  three_mass_medians[1] = samples.medians();
  three_mass_ratio = three_mass_medians[1].sample_us / three_mass_medians[0].sample_us;
  state.counters["sample_us"] = three_mass_medians[1].sample_us;
  state.counters["qp_us"] = three_mass_medians[1].qp_us;
  state.counters["qp_iterations"] = three_mass_medians[1].iterations;
  state.counters["ratio_to_one_mass"] = three_mass_ratio;
}
BENCHMARK(three_mass)->Name("walking/three_mass")->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  stride::bench::MedianCollector reporter;
  stride::bench::run_benchmarks(argc, argv, reporter);
  const double scenario_warm = reporter.median("walking/herdt2010/warm:1");
  if (measured[0].qp_us > 0 && measured[1].qp_us > 0)
    std::printf(
        "\nherdt2010, medians per sample: warm QP %.1f us vs cold %.1f us (%.2fx), QP iterations %.2f vs %.2f;\n"
        "controller step %.1f us vs %.1f us (%.2fx); whole 20 s scenario warm %.1f ms\n",
        measured[1].qp_us, measured[0].qp_us, measured[1].qp_us / measured[0].qp_us, measured[1].iterations,
        measured[0].iterations, measured[1].sample_us, measured[0].sample_us,
        measured[1].sample_us / measured[0].sample_us, scenario_warm);
  if (measured[1].sample_us > 0 && measured[2].sample_us > 0)
    std::printf(
        "chapter 3 (LTV, CoM polyhedra, toes) vs herdt2010 (LTI), warm, medians per sample: controller step %.1f us vs "
        "%.1f us, QP %.1f us vs %.1f us; measured side by side: %.2fx\n",
        measured[2].sample_us, measured[1].sample_us, measured[2].qp_us, measured[1].qp_us, ltv_ratio);
  if (three_mass_ratio > 0)
    std::printf(
        "three masses (appendix C) vs one mass, LTV, walk_com_polyhedron, medians per sample: controller step %.1f us vs "
        "%.1f us, QP %.1f us vs %.1f us, QP iterations %.2f vs %.2f; measured side by side: %.2fx (target <= 1.5)\n",
        three_mass_medians[1].sample_us, three_mass_medians[0].sample_us, three_mass_medians[1].qp_us,
        three_mass_medians[0].qp_us, three_mass_medians[1].iterations, three_mass_medians[0].iterations, three_mass_ratio);
  return 0;
}

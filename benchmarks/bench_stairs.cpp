// Time per MPC sample of the stair climb of §4.3 (scenarios/stairs.yaml, N = 10, 70 samples) in
// closed loop, per solver and integrator:
//   ipopt — full Ipopt, warm-started from the previous solution shifted;
//   sqp2  — two Gauss-Newton SQP iterations per sample (the thesis' setting: 30 ms on a 2.25 GHz
//           Core 2 Duo), warm-started likewise;
//   rti   — one real-time iteration per sample (preparation + feedback);
// each with the scenario's RK4 (erk) and with CVODES. Each benchmark iteration is the whole run;
// the counters are the medians and 95th percentiles over its samples, and the table at the end
// gives each median as a ratio to ipopt/erk's, measured in the same process. `stairs_models`
// times the RTI sample (erk) of each contact model, the multi-particle model of §4.2.1 as a
// ratio to the 3D point mass's (issue 17: at most 2×).
//   build/benchmarks/bench_stairs [--benchmark_filter=erk] [--benchmark_repetitions=N]
#include <benchmark/benchmark.h>

#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "median_reporter.hpp"
#include <stride/walking/percentile.hpp>
#include <stride/walking3d/closed_loop.hpp>
#include <stride/walking3d/scenario.hpp>

namespace {

using namespace stride;

struct Variant {
  const char* name;
  solvers::MpcSolver solver;
  int iterations;
};
const Variant kVariants[] = {
    {"ipopt", solvers::MpcSolver::Ipopt, 0}, {"sqp2", solvers::MpcSolver::Sqp, 2}, {"rti", solvers::MpcSolver::Rti, 1}};
const char* const kIntegrators[] = {"erk", "cvodes"};

std::map<std::string, double> sample_medians;  // "rti/erk" → median µs per sample

// One closed-loop run per benchmark iteration: every sample's solve time; `failed` counts failed
// samples and runs that did not complete.
std::vector<double> run_samples(benchmark::State& state, const walking3d::Scenario3d& s, int& failed) {
  std::vector<double> samples;
  for (auto _ : state) {
    const walking3d::RunResult3d r = walking3d::simulate_3d(s);
    samples.insert(samples.end(), r.solve_us.begin(), r.solve_us.end());
    failed += r.failed_samples + (r.end_status != "completed");
  }
  return samples;
}

void stairs(benchmark::State& state) {
  const Variant& v = kVariants[state.range(0)];
  const std::string integrator = kIntegrators[state.range(1)];
  walking3d::Scenario3d s = walking3d::load_scenario3d(std::string(STRIDE_SOURCE_DIR) + "/scenarios/stairs.yaml");
  s.solver.solver = v.solver;
  s.solver.iterations = v.iterations;
  s.solver.integrator = integrator;
  int failed = 0;
  const std::vector<double> samples = run_samples(state, s, failed);
  const double median = walking::percentile(samples, 0.5);
  sample_medians[std::string(v.name) + "/" + integrator] = median;
  state.counters["sample_us"] = median;
  state.counters["p95_us"] = walking::percentile(samples, 0.95);
  state.counters["failed"] = failed;
  state.SetLabel(std::string(v.name) + "/" + integrator);
}
BENCHMARK(stairs)
    ->Name("stairs")
    ->ArgNames({"solver", "integrator"})
    ->ArgsProduct({{0, 1, 2}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

std::map<std::string, double> model_medians;  // contact model → median µs per RTI sample

void stairs_models(benchmark::State& state) {
  constexpr walking3d::ContactModel kModels[] = {walking3d::ContactModel::VerticalForces,
                                                 walking3d::ContactModel::ForceEdges,
                                                 walking3d::ContactModel::MultiParticle};
  walking3d::Scenario3d s = walking3d::load_scenario3d(std::string(STRIDE_SOURCE_DIR) + "/scenarios/stairs.yaml");
  s.model = kModels[state.range(0)];
  s.solver.solver = solvers::MpcSolver::Rti;
  s.solver.iterations = 1;
  int failed = 0;
  const std::vector<double> samples = run_samples(state, s, failed);
  const std::string name(walking3d::model_name(s.model));
  model_medians[name] = walking::percentile(samples, 0.5);
  state.counters["sample_us"] = model_medians[name];
  state.counters["failed"] = failed;
  state.SetLabel(name + " rti/erk");
}
BENCHMARK(stairs_models)->Name("stairs_models")->ArgName("model")->DenseRange(0, 2)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

int main(int argc, char** argv) {
  stride::bench::MedianCollector reporter;
  stride::bench::run_benchmarks(argc, argv, reporter);
  const double baseline = sample_medians.count("ipopt/erk") ? sample_medians["ipopt/erk"] : 0.0;
  std::printf("\nstairs, median time per MPC sample (last repetition), ratio to ipopt/erk:\n");
  for (const auto& [name, median] : sample_medians)
    std::printf("  %-14s %10.1f us  %s\n", name.c_str(), median,
                baseline > 0 ? (std::to_string(median / baseline).substr(0, 5) + "x").c_str() : "");
  std::printf("targets: sqp2/erk <= 500 us, rti/erk <= 250 us\n");
  if (model_medians.count("point_mass_3d") && model_medians.count("multi_particle"))
    std::printf("\nRTI sample per contact model (erk), ratio to point_mass_3d: contact_force_edges %.2fx, "
                "multi_particle %.2fx (target <= 2x); multi_particle to contact_force_edges %.2fx\n",
                model_medians["contact_force_edges"] / model_medians["point_mass_3d"],
                model_medians["multi_particle"] / model_medians["point_mass_3d"],
                model_medians["multi_particle"] / model_medians["contact_force_edges"]);
  return 0;
}

// Real-time iteration per MPC sample, split into its preparation phase (shift, linearise,
// condense) and its feedback phase (embed x0, solve the dense QP, return u0), in closed loop:
//   - the hanging chain of acados (NMF = 1…8, N = 15, RK4 × 2, Gauss-Newton), from x_init
//     towards x_ref with the wall active on the way, restarted every 60 samples;
//   - the 3D point mass of §4.3 balancing on one foot, N = 10, T = 0.1 s.
// Each benchmark iteration is one sample; the counters are the medians of the RTI's own phase
// timers over the run (the benchmark's time also includes the plant simulation).
//   build/benchmarks/bench_rti [--benchmark_filter=chain_3] [--benchmark_repetitions=N]
// STRIDE_BENCH_BACKEND=interpreter evaluates the functions by the interpreter instead of JIT
// C (gcc needs minutes for the chain's RK4 × 2 Jacobian from NMF = 6 on).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <memory>
#include <vector>

#include <stride/integrators/erk.hpp>
#include "median_reporter.hpp"
#include <stride/models/point_mass_3d.hpp>
#include <stride/catalogue/standard_problems.hpp>
#include <stride/solvers/sqp/real_time_iteration.hpp>

namespace {

using namespace stride;
using Eigen::VectorXd;

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

// One closed loop: the OCP, its RTI, the plant and the restart state.
struct Loop {
  std::unique_ptr<transcription::MultipleShooting> nlp;
  std::unique_ptr<integrators::Integrator> plant;
  std::unique_ptr<solvers::RealTimeIteration> rti;
  VectorXd x_start, x, next, parameters, w_start;
  double sample_time = 0.0;
  int restart_every = 60;

  void finish_setup() {
    rti = std::make_unique<solvers::RealTimeIteration>(*nlp);
    w_start = rti->trajectory();
    x = x_start;
    next = x;
    parameters = nlp->problem().parameters.col(0);
  }
};

void run_loop(benchmark::State& state, Loop& loop) {
  std::vector<double> preparation, feedback;
  int sample = 0, failures = 0;
  for (auto _ : state) {
    if (sample % loop.restart_every == 0) {
      loop.rti->initialize(loop.w_start);
      loop.x = loop.x_start;
    }
    loop.rti->prepare();
    const VectorXd& u = loop.rti->feedback(loop.x);
    const solvers::RtiSample& s = loop.rti->last_sample();
    failures += s.status != solvers::SolveStatus::Solved;
    preparation.push_back(s.preparation_us);
    feedback.push_back(s.feedback_us);
    loop.plant->integrate(sample, loop.sample_time, loop.x.data(), u.data(), loop.parameters.data(), loop.next.data());
    loop.x = loop.next;
    ++sample;
  }
  state.counters["prep_us"] = median(preparation);
  state.counters["feedback_us"] = median(feedback);
  state.counters["total_us"] = median(preparation) + median(feedback);
  state.counters["failed"] = failures;
}

void chain(benchmark::State& state) {
  static std::unique_ptr<Loop> loops[9];
  const int masses = static_cast<int>(state.range(0));
  std::unique_ptr<Loop>& loop = loops[masses];
  if (!loop) {
    catalogue::StandardProblemOptions options;
    const char* backend = std::getenv("STRIDE_BENCH_BACKEND");
    if (backend && std::string(backend) == "interpreter") options.backend = codegen::Backend::Interpreter;
    catalogue::StandardProblem p =
        catalogue::make_standard_problem("hanging_chain_" + std::to_string(masses), options);
    loop = std::make_unique<Loop>();
    loop->nlp = std::move(p.nlp);
    loop->plant = std::move(p.plant);
    loop->x_start = loop->nlp->initial_state();
    loop->sample_time = p.sample_time;
    loop->finish_setup();
  }
  run_loop(state, *loop);
}
BENCHMARK(chain)->Name("rti/hanging_chain")->DenseRange(1, 8)->Unit(benchmark::kMicrosecond);

// The point mass of §4.3 standing on a foot at the origin, pushed sideways at the start.
void point_mass(benchmark::State& state) {
  static std::unique_ptr<Loop> loop;
  if (!loop) {
    const models::PointMass3d model;
    constexpr int N = 10;
    ocp::Problem<models::PointMass3d> problem(model, N, 0.1);
    const double weight_per_corner = model.mass * model.gravity / 4;
    problem.fill_parameters((VectorXd(8) << 0, 0, 0, 0, weight_per_corner, weight_per_corner, weight_per_corner, weight_per_corner).finished());
    loop = std::make_unique<Loop>();
    loop->x_start = (VectorXd(6) << 0.02, -0.01, 1.0, 0.1, 0.05, 0.0).finished();
    problem.set_initial_state(loop->x_start);
    integrators::ErkOptions erk;
    erk.substeps = 2;
    loop->nlp = transcription::make_multiple_shooting(problem, std::shared_ptr<integrators::Integrator>(integrators::make_erk(model, erk)));
    erk.substeps = 10;
    loop->plant = integrators::make_erk(model, erk);
    loop->nlp->set_initial_guess(loop->nlp->constant_guess(loop->x_start, VectorXd::Constant(4, weight_per_corner)));
    loop->sample_time = 0.1;
    loop->restart_every = 30;
    loop->finish_setup();
  }
  run_loop(state, *loop);
}
BENCHMARK(point_mass)->Name("rti/point_mass_3d_N10")->Unit(benchmark::kMicrosecond);

}  // namespace

int main(int argc, char** argv) {
  stride::bench::MedianCollector reporter;
  stride::bench::run_benchmarks(argc, argv, reporter);
  return 0;
}

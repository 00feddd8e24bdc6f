// Cost of "dynamics + Jacobian" for the 3D point mass and the hanging chain, four ways:
// generated C (build time), the interpreter (Tape), dual numbers (Dual<nx+nu>) over the same
// templated function, and forward finite differences (nx+nu+1 double evaluations).
// Each is reported as a median over repetitions; the table at the end gives, per model, the
// ratios against generated code, all measured in this process.
//   build/benchmarks/bench_codegen [--benchmark_repetitions=N]
#include <benchmark/benchmark.h>

#include "median_reporter.hpp"
#include <stride/bench/sample_point.hpp>

#include <cstdio>
#include <map>
#include <random>
#include <string>
#include <vector>

#include <stride/codegen/dual.hpp>
#include <stride/codegen/evaluator.hpp>
#include <stride/catalogue/generated.hpp>
#include <stride/catalogue/registry.hpp>
#include <stride/ocp/model_functions.hpp>

namespace {

using namespace stride;


template <class M>
codegen::Function dynamics_jacobian() {
  for (auto& f : ocp::model_functions(M{}))
    if (f.name() == "dynamics_jacobian") return f;
  throw std::logic_error("no dynamics_jacobian");
}

// Dynamics + Jacobian through a codegen evaluator: the build-time generated C or the interpreter.
template <class M>
void Evaluated(benchmark::State& state, bool generated) {
  const bench::SamplePoint<M> pt;
  const codegen::Evaluator f = generated
                                   ? codegen::Evaluator(catalogue::generated_function(M::name, "dynamics_jacobian"))
                                   : codegen::Evaluator(codegen::Tape(dynamics_jacobian<M>()));
  std::vector<double> xdot(M::nx), jac(static_cast<std::size_t>(f.output_sparsity()[1].nnz()));
  std::vector<double> work(static_cast<std::size_t>(f.work_size()));
  const double* arg[] = {pt.x.data(), pt.u.data(), pt.p.data()};
  double* res[] = {xdot.data(), jac.data()};
  for (auto _ : state) {
    f.eval(arg, res, work.data());
    benchmark::DoNotOptimize(jac.data());
    benchmark::ClobberMemory();
  }
}
template <class M>
void Generated(benchmark::State& state) { Evaluated<M>(state, true); }
template <class M>
void Interpreter(benchmark::State& state) { Evaluated<M>(state, false); }

template <class M>
void DualNumbers(benchmark::State& state) {
  constexpr int n = M::nx + M::nu;
  using D = codegen::Dual<n>;
  const bench::SamplePoint<M> pt;
  const M model;
  std::vector<D> x(M::nx), u(M::nu), p(pt.p.begin(), pt.p.end()), xdot(M::nx);
  std::vector<double> jac(static_cast<std::size_t>(M::nx * n));
  for (auto _ : state) {
    for (int i = 0; i < M::nx; ++i) x[static_cast<std::size_t>(i)] = D::variable(pt.x[static_cast<std::size_t>(i)], i);
    for (int i = 0; i < M::nu; ++i) u[static_cast<std::size_t>(i)] = D::variable(pt.u[static_cast<std::size_t>(i)], M::nx + i);
    model.dynamics(x.data(), u.data(), p.data(), xdot.data());
    for (int i = 0; i < M::nx; ++i)
      for (int j = 0; j < n; ++j) jac[static_cast<std::size_t>(i * n + j)] = xdot[static_cast<std::size_t>(i)].d[static_cast<std::size_t>(j)];
    benchmark::DoNotOptimize(jac.data());
    benchmark::ClobberMemory();
  }
}

template <class M>
void FiniteDifferences(benchmark::State& state) {
  constexpr int n = M::nx + M::nu;
  const bench::SamplePoint<M> pt;
  const M model;
  std::vector<double> z(pt.x), xdot(M::nx), shifted(M::nx), jac(static_cast<std::size_t>(M::nx * n));
  z.insert(z.end(), pt.u.begin(), pt.u.end());
  const double h = 1e-7;
  for (auto _ : state) {
    model.dynamics(z.data(), z.data() + M::nx, pt.p.data(), xdot.data());
    for (int j = 0; j < n; ++j) {
      const double saved = z[static_cast<std::size_t>(j)];
      z[static_cast<std::size_t>(j)] += h;
      model.dynamics(z.data(), z.data() + M::nx, pt.p.data(), shifted.data());
      z[static_cast<std::size_t>(j)] = saved;
      for (int i = 0; i < M::nx; ++i) jac[static_cast<std::size_t>(i * n + j)] = (shifted[static_cast<std::size_t>(i)] - xdot[static_cast<std::size_t>(i)]) / h;
    }
    benchmark::DoNotOptimize(jac.data());
    benchmark::ClobberMemory();
  }
}

#define STRIDE_CODEGEN_BENCHMARKS(M, label)                              \
  BENCHMARK(Generated<M>)->Name(label "/generated");                     \
  BENCHMARK(Interpreter<M>)->Name(label "/interpreter");                 \
  BENCHMARK(DualNumbers<M>)->Name(label "/dual");                        \
  BENCHMARK(FiniteDifferences<M>)->Name(label "/finite_differences");

STRIDE_CODEGEN_BENCHMARKS(models::PointMass3d, "point_mass_3d")
STRIDE_CODEGEN_BENCHMARKS(models::HangingChain<3>, "hanging_chain_3")
STRIDE_CODEGEN_BENCHMARKS(models::HangingChain<8>, "hanging_chain_8")

}  // namespace

int main(int argc, char** argv) {
  bench::MedianCollector reporter;
  bench::run_benchmarks(argc, argv, reporter);
  std::printf("\n%-18s %14s %14s %14s %14s   %s\n", "model (ns)", "generated", "interpreter", "dual",
              "finite diff", "dual/generated  interpreter/generated");
  for (const char* model : {"point_mass_3d", "hanging_chain_3", "hanging_chain_8"}) {
    auto t = [&](const char* how) {
      return reporter.median(std::string(model) + "/" + how);
    };
    const double g = t("generated");
    if (g <= 0) continue;
    std::printf("%-18s %14.1f %14.1f %14.1f %14.1f   %8.1fx %16.1fx\n", model, g, t("interpreter"),
                t("dual"), t("finite_differences"), t("dual") / g, t("interpreter") / g);
  }
  benchmark::Shutdown();
  return 0;
}

// The codegen suite: "dynamics + Jacobian" of shipped models at their sample points
// (sample_point.hpp), five ways (and, variant "hessian", the Hessian ∇²_(x,u) λᵀf of the
// dynamics the first three ways):
//   generated           the C stride generated at build time (catalogue/generated.hpp);
//   jit                 the same C emitted and compiled at run time (its compile: compile_ms);
//   interpreter         the expression graph evaluated by the tape interpreter;
//   dual                dual numbers Dual<nx+nu> through the templated model;
//   finite_differences  nx + nu + 1 double evaluations, forward differences.
// Each timed sample is a batch of evaluations.
#include <stdexcept>
#include <string>
#include <vector>

#include <stride/bench/sample_point.hpp>
#include <stride/bench/sampler.hpp>
#include <stride/bench/suites.hpp>
#include <stride/catalogue/generated.hpp>
#include <stride/codegen/dual.hpp>
#include <stride/codegen/evaluator.hpp>
#include <stride/models/hanging_chain.hpp>
#include <stride/models/point_mass_3d.hpp>
#include <stride/ocp/model_functions.hpp>

namespace stride::bench {

namespace {

template <class M>
codegen::Function model_function(const std::string& name) {
  for (auto& f : ocp::model_functions(M{}))
    if (f.name() == name) return f;
  throw std::logic_error(std::string(M::name) + " has no " + name);
}

// `name`: dynamics_jacobian (x, u, p → f, ∂f/∂(x, u)) or dynamics_hessian (x, u, p, λ → H).
template <class M>
void measure_evaluator(Cell& cell, const std::string& how, const std::string& name, int batches, int per_batch) {
  const SamplePoint<M> pt;
  const platform::Stopwatch setup;
  const codegen::Evaluator f =
      how == "generated" ? codegen::Evaluator(catalogue::generated_function(M::name, name))
      : how == "jit"     ? codegen::Evaluator::make({model_function<M>(name)}, codegen::Backend::Jit).front()
                         : codegen::Evaluator(codegen::Tape(model_function<M>(name)));
  cell.setup_ms = setup.elapsed_ms();
  cell.compile_ms = setup.compile_ms();
  std::vector<std::vector<double>> outputs;
  for (const auto& sparsity : f.output_sparsity()) outputs.emplace_back(static_cast<std::size_t>(sparsity.nnz()));
  std::vector<double> work(static_cast<std::size_t>(f.work_size())), lambda(M::nx, 0.5);
  const double* arg[] = {pt.x.data(), pt.u.data(), pt.p.data(), lambda.data()};
  std::vector<double*> res;
  for (auto& out : outputs) res.push_back(out.data());
  time_batches(cell, batches, per_batch, outputs.back(), name == "dynamics_hessian" ? "Hessian" : "Jacobian",
               [&] { f.eval(arg, res.data(), work.data()); });
}

template <class M>
void measure_dual(Cell& cell, int batches, int per_batch) {
  constexpr int n = M::nx + M::nu;
  using D = codegen::Dual<n>;
  const SamplePoint<M> pt;
  const M model;
  std::vector<D> x(M::nx), u(M::nu), p(pt.p.begin(), pt.p.end()), xdot(M::nx);
  std::vector<double> jac(static_cast<std::size_t>(M::nx * n));
  time_batches(cell, batches, per_batch, jac, "Jacobian", [&] {
    for (int i = 0; i < M::nx; ++i) x[static_cast<std::size_t>(i)] = D::variable(pt.x[static_cast<std::size_t>(i)], i);
    for (int i = 0; i < M::nu; ++i) u[static_cast<std::size_t>(i)] = D::variable(pt.u[static_cast<std::size_t>(i)], M::nx + i);
    model.dynamics(x.data(), u.data(), p.data(), xdot.data());
    for (int i = 0; i < M::nx; ++i)
      for (int j = 0; j < n; ++j) jac[static_cast<std::size_t>(i * n + j)] = xdot[static_cast<std::size_t>(i)].d[static_cast<std::size_t>(j)];
  });
}

template <class M>
void measure_finite_differences(Cell& cell, int batches, int per_batch) {
  constexpr int n = M::nx + M::nu;
  const SamplePoint<M> pt;
  const M model;
  std::vector<double> z(pt.x), xdot(M::nx), shifted(M::nx), jac(static_cast<std::size_t>(M::nx * n));
  z.insert(z.end(), pt.u.begin(), pt.u.end());
  const double h = 1e-7;
  time_batches(cell, batches, per_batch, jac, "Jacobian", [&] {
    model.dynamics(z.data(), z.data() + M::nx, pt.p.data(), xdot.data());
    for (int j = 0; j < n; ++j) {
      const double saved = z[static_cast<std::size_t>(j)];
      z[static_cast<std::size_t>(j)] += h;
      model.dynamics(z.data(), z.data() + M::nx, pt.p.data(), shifted.data());
      z[static_cast<std::size_t>(j)] = saved;
      for (int i = 0; i < M::nx; ++i)
        jac[static_cast<std::size_t>(i * n + j)] = (shifted[static_cast<std::size_t>(i)] - xdot[static_cast<std::size_t>(i)]) / h;
    }
  });
}

template <class M>
void add(std::vector<CellPlan>& plans, const SuiteOptions& o) {
  const int batches = o.repeats(50, 5), per_batch = 1000;
  for (const std::string how : {"generated", "jit", "interpreter", "dual", "finite_differences"}) {
    Cell c;
    c.suite = "codegen";
    c.problem = M::name;
    c.solver = how;
    c.timed = "evaluation";
    c.size = {{"nx", M::nx}, {"nu", M::nu}};
    c.baseline = "codegen/point_mass_3d/generated/-/-";
    plans.push_back({c, [=](Cell& cell) {
                       if (how == "dual") measure_dual<M>(cell, batches, per_batch);
                       else if (how == "finite_differences") measure_finite_differences<M>(cell, batches, per_batch);
                       else measure_evaluator<M>(cell, how, "dynamics_jacobian", batches, per_batch);
                     }});
    if (how == "dual" || how == "finite_differences") continue;
    c.variant = "hessian";
    plans.push_back({c, [=](Cell& cell) { measure_evaluator<M>(cell, how, "dynamics_hessian", batches, per_batch); }});
  }
}

}  // namespace

std::vector<CellPlan> plan_codegen_suite(const SuiteOptions& options) {
  std::vector<CellPlan> plans;
  add<models::PointMass3d>(plans, options);
  add<models::HangingChain<3>>(plans, options);
  if (!options.quick) add<models::HangingChain<8>>(plans, options);
  return plans;
}

}  // namespace stride::bench

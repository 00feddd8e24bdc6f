// The integrators suite: one stage x⁺ = F(x, u, p; h = 0.1 s) with its sensitivities A, B, P, at
// the models' sample points (sample_point.hpp), by ERK4 with 2 substeps (traced, JIT-compiled),
// CVODES (BDF, rtol = atol = 1e-8, generated Jacobians) and, for the LTI jerk model, the exact
// discretisation. Each timed sample is a batch of stages; the JIT compile happens when the
// integrator is built, before timing.
#include <string>
#include <vector>

#include <stride/bench/sample_point.hpp>
#include <stride/bench/sampler.hpp>
#include <stride/bench/suites.hpp>
#include <stride/integrators/factory.hpp>
#include <stride/models/hanging_chain.hpp>
#include <stride/models/jerk_point_mass.hpp>
#include <stride/models/point_mass_3d.hpp>

namespace stride::bench {

namespace {

constexpr double kStage = 0.1;  // h [s]

template <class M>
void measure_stage(Cell& cell, const std::string& method, int batches, int per_batch) {
  const M model;
  const SamplePoint<M> pt;
  integrators::IntegratorOptions options;
  options.erk.substeps = 2;
  options.cvodes.relative_tolerance = options.cvodes.absolute_tolerance = 1e-8;
  const platform::Stopwatch setup;
  auto integrator = integrators::make_integrator(method, model, options);
  std::vector<double> next(M::nx), A(M::nx * M::nx), B(M::nx * M::nu), P(M::nx * M::np);
  const integrators::Sensitivities s{A.data(), B.data(), P.data()};
  cell.setup_ms = setup.elapsed_ms();
  cell.compile_ms = setup.compile_ms();
  time_batches(cell, batches, per_batch, A, "sensitivities", [&] {
    integrator->integrate(0, kStage, pt.x.data(), pt.u.data(), pt.p.data(), next.data(), &s);
  });
}

template <class M>
void add(std::vector<CellPlan>& plans, const std::string& model, const std::string& method, const SuiteOptions& o) {
  Cell c;
  c.suite = "integrators";
  c.problem = model;
  c.solver = "stage";
  c.integrator = method;
  c.timed = "stage";
  c.size = {{"nx", M::nx}, {"nu", M::nu}};
  c.baseline = "integrators/point_mass_3d/stage/erk/-";
  const int batches = o.repeats(50, 5), per_batch = method == "cvodes" ? 20 : 200;
  plans.push_back({c, [=](Cell& cell) { measure_stage<M>(cell, method, batches, per_batch); }});
}

}  // namespace

std::vector<CellPlan> plan_integrators_suite(const SuiteOptions& options) {
  std::vector<CellPlan> plans;
  for (const char* method : {"erk", "cvodes"}) {
    add<models::PointMass3d>(plans, "point_mass_3d", method, options);
    add<models::HangingChain<3>>(plans, "hanging_chain_3", method, options);
    if (!options.quick) add<models::HangingChain<5>>(plans, "hanging_chain_5", method, options);
  }
  for (const char* method : {"erk", "cvodes", "exact-lti"}) add<models::JerkPointMass>(plans, "jerk_point_mass", method, options);
  return plans;
}

}  // namespace stride::bench

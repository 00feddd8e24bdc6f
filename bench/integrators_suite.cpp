// The integrators suite: one stage x⁺ = F(x, u, p; h = 0.1 s) with the sensitivities A, B that
// multiple shooting asks for (∂F/∂p is never needed by an OCP; CVODES skips its directions), at
// the models' sample points (sample_point.hpp), by ERK4 with 2 substeps (traced, JIT-compiled),
// CVODES (BDF, rtol = atol = 1e-8, generated Jacobians; variant "tol 1e-6": about ERK4×2's
// accuracy on the point mass) and, for the LTI jerk model, the exact discretisation. Each timed
// sample is a batch of stages; the JIT compile happens when the integrator is built, before
// timing. Each cell's note gives the errors reached, against CVODES at 1e-12.
#include <algorithm>
#include <cmath>
#include <cstdio>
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

constexpr double kStage = 0.1;              // h [s]
constexpr double kReferenceTolerance = 1e-12;  // of the CVODES run the errors are measured against

// x⁺ and [A B] (column-major, one after the other) of one stage at the sample point.
template <class M>
std::vector<double> stage(integrators::Integrator& integrator, const SamplePoint<M>& pt) {
  std::vector<double> out(M::nx * (1 + M::nx + M::nu));
  double* sensitivities = out.data() + M::nx;
  const integrators::Sensitivities s{sensitivities, sensitivities + M::nx * M::nx, nullptr};
  integrator.integrate(0, kStage, pt.x.data(), pt.u.data(), pt.p.data(), out.data(), &s);
  return out;
}

// "x⁺ error 3.0e-07, sensitivities 3.9e-06": max |a − b| / max(1, |b|) over x⁺ and over A, B.
template <class M>
std::string errors(const std::vector<double>& computed, const std::vector<double>& reference) {
  auto worst = [&](std::size_t first, std::size_t last) {
    double e = 0;
    for (std::size_t i = first; i < last; ++i)
      e = std::max(e, std::fabs(computed[i] - reference[i]) / std::max(1.0, std::fabs(reference[i])));
    return e;
  };
  char text[96];
  std::snprintf(text, sizeof text, "x⁺ error %.1e, sensitivities %.1e (against CVODES at %.0e)",
                worst(0, M::nx), worst(M::nx, computed.size()), kReferenceTolerance);
  return text;
}

template <class M>
void measure_stage(Cell& cell, const std::string& method, double cvodes_tolerance, int batches, int per_batch) {
  const M model;
  const SamplePoint<M> pt;
  integrators::IntegratorOptions options;
  options.erk.substeps = 2;
  options.cvodes.relative_tolerance = options.cvodes.absolute_tolerance = cvodes_tolerance;
  const platform::Stopwatch setup;
  auto integrator = integrators::make_integrator(method, model, options);
  std::vector<double> next(M::nx), A(M::nx * M::nx), B(M::nx * M::nu);
  const integrators::Sensitivities s{A.data(), B.data(), nullptr};
  cell.setup_ms = setup.elapsed_ms();
  cell.compile_ms = setup.compile_ms();
  time_batches(cell, batches, per_batch, A, "sensitivities", [&] {
    integrator->integrate(0, kStage, pt.x.data(), pt.u.data(), pt.p.data(), next.data(), &s);
  });
  integrators::IntegratorOptions reference_options;
  reference_options.cvodes.relative_tolerance = reference_options.cvodes.absolute_tolerance = kReferenceTolerance;
  reference_options.cvodes.max_steps = 100000;
  auto reference = integrators::make_integrator("cvodes", model, reference_options);
  cell.message = errors<M>(stage(*integrator, pt), stage(*reference, pt));
}

template <class M>
void add(std::vector<CellPlan>& plans, const std::string& model, const std::string& method, const SuiteOptions& o,
         double cvodes_tolerance = 1e-8) {
  Cell c;
  c.suite = "integrators";
  c.problem = model;
  c.solver = "stage";
  c.integrator = method;
  if (cvodes_tolerance != 1e-8) {
    char variant[32];
    std::snprintf(variant, sizeof variant, "tol %.0e", cvodes_tolerance);
    c.variant = variant;
  }
  c.timed = "stage";
  c.size = {{"nx", M::nx}, {"nu", M::nu}};
  c.baseline = "integrators/point_mass_3d/stage/erk/-";
  const int batches = o.repeats(50, 5), per_batch = method == "cvodes" ? 20 : 200;
  plans.push_back({c, [=](Cell& cell) { measure_stage<M>(cell, method, cvodes_tolerance, batches, per_batch); }});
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
  add<models::PointMass3d>(plans, "point_mass_3d", "cvodes", options, 1e-6);
  if (!options.quick) add<models::HangingChain<3>>(plans, "hanging_chain_3", "cvodes", options, 1e-6);
  return plans;
}

}  // namespace stride::bench

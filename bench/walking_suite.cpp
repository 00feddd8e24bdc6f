// The walking suite: the linear walking MPCs in closed loop (walking/closed_loop.hpp), every
// controller step timed (thread CPU time): QP assembly is the preparation, the QP solve the
// feedback.
//   herdt2010                  chapter 2's velocity-reference MPC (2.50)–(2.59), warm-started
//                              QPs (§2.5.2) and cold ones;
//   herdt2010_toes             the same walk by chapter 3's LTV MPC: the CoM height predefined
//                              (redirection speed 0.05 m/s), CoM polyhedra, toes;
//   walk_com_polyhedron[_toes], walk_foot_polygon, lateral_mean_velocity, turning: the shipped
//                              scenarios as written;
//   walk_com_polyhedron_three_mass  appendix C's three-mass MPC (3.39)–(3.50).
// A walk is one repeat; its samples after the first kWarmUp (the first QPs size the workspaces)
// are the cell's timed samples.
#include <algorithm>
#include <string>
#include <vector>

#include <stride/bench/sampler.hpp>
#include <stride/bench/suites.hpp>
#include <stride/platform/resources.hpp>
#include <stride/walking/closed_loop.hpp>
#include <stride/walking/scenario.hpp>

namespace stride::bench {

namespace {

constexpr std::size_t kWarmUp = 3;

walking::Scenario load(const std::string& file) {
  return walking::load_scenario((platform::resource_folder("scenarios") / file).string());
}

void measure_walk(Cell& cell, const walking::Scenario& scenario, int repeats) {
  std::vector<double> step, assembly, qp;
  double iterations = 0;
  int infeasible = 0, samples = 0, variables = 0, constraints = 0;
  for (int r = 0; r < repeats; ++r) {
    const walking::WalkResult result = walking::simulate_walk(scenario);
    for (std::size_t k = std::min(kWarmUp, result.samples.size()); k < result.samples.size(); ++k) {
      const walking::WalkSample& s = result.samples[k];
      step.push_back(s.solve_us);
      assembly.push_back(s.solve_us - s.qp_us);
      qp.push_back(s.qp_us);
      iterations += s.qp_iterations;
      infeasible += s.infeasible;
      variables = std::max(variables, s.qp_variables);
      constraints = std::max(constraints, s.qp_constraints);
      ++samples;
    }
  }
  cell.time_us = summarize(step);
  cell.preparation_us = summarize(assembly);
  cell.feedback_us = summarize(qp);
  cell.iterations = samples ? iterations / samples : 0.0;
  cell.repeats = repeats;
  cell.size["n"] = variables;
  cell.size["m"] = constraints;
  cell.size["N"] = scenario.horizon.samples;
  cell.status = infeasible == 0 && samples > 0 ? "solved" : "failed";
  if (infeasible) cell.message = std::to_string(infeasible) + " infeasible QPs";
}

}  // namespace

std::vector<CellPlan> plan_walking_suite(const SuiteOptions& options) {
  const int repeats = options.repeats(5, 1);
  struct Walk {
    std::string problem, variant;
    std::function<walking::Scenario()> scenario;
  };
  std::vector<Walk> walks = {
      {"herdt2010", "warm", [] { return load("herdt2010.yaml"); }},
      {"herdt2010", "cold",
       [] {
         walking::Scenario s = load("herdt2010.yaml");
         s.controller.warm_start = false;
         return s;
       }},
      {"herdt2010_toes", "warm",
       [] {
         walking::Scenario s = load("herdt2010.yaml");
         s.vertical.enabled = true;
         s.vertical.redirection_speed = 0.05;
         s.reachability.constraints = walking::FeasibilityScheme::ComPolyhedronToes;
         return s;
       }},
      {"walk_com_polyhedron", "warm", [] { return load("walk_com_polyhedron.yaml"); }},
      {"walk_com_polyhedron_three_mass", "warm",
       [] {
         walking::Scenario s = load("walk_com_polyhedron.yaml");
         s.three_mass.enabled = true;
         return s;
       }},
  };
  if (!options.quick)
    for (const char* name : {"walk_com_polyhedron_toes", "walk_foot_polygon", "lateral_mean_velocity", "turning"})
      walks.push_back({name, "warm", [name] { return load(std::string(name) + ".yaml"); }});
  std::vector<CellPlan> plans;
  for (const Walk& walk : walks) {
    Cell c;
    c.suite = "walking";
    c.problem = walk.problem;
    c.solver = "dense_qp";
    c.integrator = "exact-lti";
    c.variant = walk.variant;
    c.timed = "sample";
    c.baseline = "walking/herdt2010/dense_qp/exact-lti/warm";
    plans.push_back({c, [walk, repeats](Cell& cell) { measure_walk(cell, walk.scenario(), repeats); }});
  }
  return plans;
}

}  // namespace stride::bench

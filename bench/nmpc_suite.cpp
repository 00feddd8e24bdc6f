// The nmpc suite: closed-loop MPC samples (solvers/mpc_controller.hpp), each timed from the
// measured state to u₀ (thread CPU time), with the RTI's preparation/feedback split and the heap
// allocations per sample:
//   - the standard problems (cart-pole from its swing-up start; the chain NMF 1–8 from x_init
//     towards x_ref, the wall active on the way) on their plants (RK4, 10 steps per interval), by
//     rti (K = 1 and K = 2 iterations per sample), sqp (to convergence, warm-started) and ipopt
//     (warm-started); the chain cells form a sweep over the state size nx;
//   - the 3D point mass of §4.3 balancing on one foot after a push, rti, N = 5, 10, 20, 30: a
//     sweep over the horizon (from N = 40 the condensed Hessian is numerically singular);
//   - the stair climb of §4.3 (scenarios/stairs.yaml) by ipopt, sqp (2 iterations, the thesis'
//     setting) and rti, erk and cvodes; its SLIP variant (stairs_slip.yaml); the multi-particle
//     model of §4.2.1 on the stairs. Their samples are timed by the controller (its thread CPU).
// Each cell runs `repeat` closed loops; the first kWarmUp samples of each loop are untimed (the
// first QPs size the solvers' workspaces).
#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include <stride/bench/problem_cache.hpp>
#include <stride/bench/sampler.hpp>
#include <stride/bench/suites.hpp>
#include <stride/integrators/erk.hpp>
#include <stride/models/point_mass_3d.hpp>
#include <stride/platform/resources.hpp>
#include <stride/solvers/mpc_controller.hpp>
#include <stride/walking3d/closed_loop.hpp>
#include <stride/walking3d/scenario.hpp>

namespace stride::bench {

namespace {

using Eigen::VectorXd;

constexpr int kWarmUp = 3;

struct Variant {
  std::string name;  // the cell's solver
  solvers::MpcSolver solver;
  int iterations;    // per sample (0: sqp to convergence; ignored by ipopt)
  std::string label;  // the cell's variant
};

const Variant kRti{"rti", solvers::MpcSolver::Rti, 1, "K=1"};
const Variant kRti2{"rti", solvers::MpcSolver::Rti, 2, "K=2"};
const Variant kSqp{"sqp", solvers::MpcSolver::Sqp, 0, "converged"};
const Variant kSqp2{"sqp", solvers::MpcSolver::Sqp, 2, "K=2"};
const Variant kIpopt{"ipopt", solvers::MpcSolver::Ipopt, 0, "converged"};

// One closed loop of `samples` samples per repeat on the plant, from x_start.
// x_start by value: the NLP's own initial state is each sample's measured state.
void measure_loop(Cell& cell, transcription::MultipleShooting& nlp, integrators::Integrator& plant, double sample_time,
                  const VectorXd x_start, const Variant& v, int samples, int repeats) {
  cell.size["nx"] = nlp.dims().nx;
  cell.size["N"] = nlp.horizon();
  cell.size["n_variables"] = nlp.n_variables();
  VectorXd w_start(nlp.n_variables());
  nlp.initial_guess(w_start.data());
  const VectorXd parameters = nlp.problem().parameters.col(0);
  Sampler sampler(samples * repeats);
  int failed = 0;
  double iterations = 0;
  std::string first_failure;
  VectorXd x = x_start, next(x_start.size());
  for (int r = 0; r < repeats; ++r) {
    nlp.set_initial_guess(w_start);
    nlp.set_initial_state(x_start);
    solvers::MpcControllerOptions options;
    options.solver = v.solver;
    options.iterations = v.iterations;
    solvers::MpcController controller(nlp, options);
    x = x_start;
    for (int k = 0; k < samples; ++k) {
      const bool timed = k >= kWarmUp;
      if (timed) sampler.begin();
      const VectorXd& u = controller.sample(x);
      const bool kept = timed && sampler.end();  // a sample with a JIT compile is dropped
      const solvers::MpcSample& s = controller.last_sample();
      if (kept) {
        if (v.solver == solvers::MpcSolver::Rti) sampler.phases(s.preparation_us, s.feedback_us);
        iterations += v.solver == solvers::MpcSolver::Rti ? s.qp_iterations : s.iterations;
      }
      if (!timed) cell.compile_ms += s.compile_ms;  // a timed sample's: the sampler's
      if (s.failed && failed++ == 0) first_failure = "sample " + std::to_string(k) + ": " + s.message;
      plant.integrate(k, sample_time, x.data(), u.data(), parameters.data(), next.data());
      x = next;
    }
  }
  nlp.set_initial_guess(w_start);  // as found, for the next cell on this problem
  nlp.set_initial_state(x_start);
  cell.repeats = repeats;
  cell.iterations = iterations / std::max(1, sampler.samples());
  cell.status = failed == 0 ? "solved" : "failed";
  if (failed) cell.message = std::to_string(failed) + " failed samples; first: " + first_failure;
  sampler.finish(cell);  // after: its note on dropped samples joins the message
}

void measure_standard(Cell& cell, SharedProblem& shared, const Variant& v, int samples, int repeats) {
  catalogue::StandardProblem& p = shared.get(cell);
  measure_loop(cell, *p.nlp, *p.plant, p.sample_time, p.nlp->initial_state(), v, samples, repeats);
}

// The point mass of §4.3 on a foot at the origin (corner forces near a quarter of its weight),
// pushed sideways: N stages of 0.1 s, RK4 with 2 steps per stage, the plant with 10.
void measure_point_mass(Cell& cell, int N, int samples, int repeats) {
  const platform::Stopwatch setup;
  const models::PointMass3d model;
  ocp::Problem<models::PointMass3d> problem(model, N, 0.1);
  const double corner = model.mass * model.gravity / 4;
  problem.fill_parameters((VectorXd(8) << 0, 0, 0, 0, corner, corner, corner, corner).finished());
  const VectorXd x_start = (VectorXd(6) << 0.02, -0.01, 1.0, 0.1, 0.05, 0.0).finished();
  problem.set_initial_state(x_start);
  integrators::ErkOptions erk;
  erk.substeps = 2;
  auto nlp = transcription::make_multiple_shooting(problem, std::shared_ptr<integrators::Integrator>(integrators::make_erk(model, erk)));
  erk.substeps = 10;
  auto plant = integrators::make_erk(model, erk);
  nlp->set_initial_guess(nlp->constant_guess(x_start, VectorXd::Constant(4, corner)));
  cell.setup_ms = setup.elapsed_ms();
  cell.compile_ms = setup.compile_ms();
  measure_loop(cell, *nlp, *plant, 0.1, x_start, kRti, samples, repeats);
}

// A 3D walking scenario in closed loop, `repeats` runs; the samples' controller CPU times.
void measure_scenario(Cell& cell, const std::string& file, const Variant& v, const std::string& integrator,
                      walking3d::ContactModel model, int repeats) {
  walking3d::Scenario3d s = walking3d::load_scenario3d((platform::resource_folder("scenarios") / file).string());
  s.model = model;
  s.solver.solver = v.solver;
  s.solver.iterations = v.iterations;
  s.solver.integrator = integrator;
  std::vector<double> times;
  int failed = 0;
  std::string end;
  for (int r = 0; r < repeats; ++r) {
    const walking3d::RunResult3d result = walking3d::simulate_3d(s);
    const std::size_t warm_up = std::min<std::size_t>(kWarmUp, result.solve_cpu_us.size());
    times.insert(times.end(), result.solve_cpu_us.begin() + static_cast<long>(warm_up), result.solve_cpu_us.end());
    failed += result.failed_samples;
    if (result.end_status != "completed") end = result.end_status + ": " + result.message;
    cell.size["samples"] = result.samples;
  }
  cell.time_us = summarize(times);
  cell.repeats = repeats;
  cell.size["N"] = s.horizon;
  cell.status = failed == 0 && end.empty() ? "solved" : "failed";
  if (cell.status == "failed") cell.message = std::to_string(failed) + " failed samples" + (end.empty() ? "" : "; " + end);
}

Cell nmpc_cell(const std::string& problem, const Variant& v, const std::string& integrator) {
  Cell c;
  c.suite = "nmpc";
  c.problem = problem;
  c.solver = v.name;
  c.integrator = integrator;
  c.variant = v.label;
  c.timed = "sample";
  c.baseline = "nmpc/hanging_chain_3/rti/erk/K=1";
  return c;
}

}  // namespace

std::vector<CellPlan> plan_nmpc_suite(const SuiteOptions& options) {
  std::vector<CellPlan> plans;
  const int samples = options.quick ? 15 : 60, repeats = options.repeats(3, 1);
  for (const catalogue::StandardProblemInfo& info : catalogue::standard_problems()) {
    const int masses = shipped_chain_masses(info.name);
    const bool chain = masses > 0;
    if (options.quick && masses > 3) continue;
    for (const std::string integrator : {"erk", "cvodes"}) {
      if (integrator == "cvodes" && info.name != "cart_pole" && (options.quick || info.name != "hanging_chain_3")) continue;
      auto shared = std::make_shared<SharedProblem>(info.name, integrator);
      for (const Variant& v : {kRti, kRti2, kSqp, kIpopt}) {
        if (integrator == "cvodes" && v.solver != solvers::MpcSolver::Rti) continue;
        Cell c = nmpc_cell(info.name, v, integrator);
        if (chain) c.sweep = "nx";
        plans.push_back({c, [=](Cell& cell) { measure_standard(cell, *shared, v, samples, repeats); }});
      }
    }
  }
  for (const int N : options.quick ? std::vector<int>{10, 20, 30} : std::vector<int>{5, 10, 20, 30}) {
    Cell c = nmpc_cell("point_mass_3d_balance", kRti, "erk");
    c.problem += "_N" + std::to_string(N);
    c.size["N"] = N;
    c.sweep = "N";
    plans.push_back({c, [=](Cell& cell) { measure_point_mass(cell, N, samples, repeats); }});
  }
  const int runs = options.repeats(2, 1);
  using walking3d::ContactModel;
  struct Run {
    std::string file, problem;
    Variant variant;
    std::string integrator;
    ContactModel model;
    bool quick;
  };
  const std::vector<Run> runs_3d = {
      {"stairs.yaml", "stairs", kRti, "erk", ContactModel::VerticalForces, true},
      {"stairs.yaml", "stairs", kSqp2, "erk", ContactModel::VerticalForces, true},
      {"stairs.yaml", "stairs", kIpopt, "erk", ContactModel::VerticalForces, false},
      {"stairs.yaml", "stairs", kRti, "cvodes", ContactModel::VerticalForces, false},
      {"stairs.yaml", "stairs", kSqp2, "cvodes", ContactModel::VerticalForces, false},
      {"stairs.yaml", "stairs", kIpopt, "cvodes", ContactModel::VerticalForces, false},
      {"stairs_slip.yaml", "stairs_slip", kRti, "erk", ContactModel::VerticalForces, true},
      {"stairs_slip.yaml", "stairs_slip", kSqp2, "erk", ContactModel::VerticalForces, false},
      {"stairs.yaml", "stairs_multi_particle", kRti, "erk", ContactModel::MultiParticle, false},
  };
  for (const Run& run : runs_3d) {
    if (options.quick && !run.quick) continue;
    plans.push_back({nmpc_cell(run.problem, run.variant, run.integrator), [=](Cell& cell) {
                       measure_scenario(cell, run.file, run.variant, run.integrator, run.model, runs);
                     }});
  }
  return plans;
}

}  // namespace stride::bench

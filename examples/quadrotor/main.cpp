// stride's worked example (examples/README.md): a model of the user's own, outside stride,
// taken through everything stride does for its shipped models.
//   quadrotor [OUT_DIR] [--no-plot]
// 1. checks that the model computes the same with doubles as traced;
// 2. solves the point-to-point OCP (quadrotor_problem.hpp) with Ipopt and with SQP and checks
//    they agree;
// 3. flies it in closed loop with RTI on the plant, writes OUT_DIR/closed_loop.csv and, from it,
//    OUT_DIR/closed_loop.png;
// 4. evaluates the model's C, generated at build time by stride_add_model_codegen, and checks
//    it against the model.
// Exit status 0 iff every check holds; each failure is named on standard error.
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include <stride/codegen/compiled_function.hpp>
#include <stride/ocp/model_check.hpp>
#include <stride/platform/process.hpp>
#include <stride/solvers/ipopt/ipopt_solver.hpp>
#include <stride/solvers/mpc_controller.hpp>
#include <stride/solvers/sqp/sqp_solver.hpp>

#include "quadrotor.h"  // generated: stride_quadrotor_functions[], one C function per derivative
#include "quadrotor_problem.hpp"

namespace {

using namespace stride;
using Eigen::VectorXd;

int failures = 0;
void check(bool ok, const std::string& what) {
  std::printf("%s %s\n", ok ? "ok  " : "FAIL", what.c_str());
  if (!ok) ++failures;
}

std::string format(const char* f, double a, double b = 0.0) {
  char s[200];
  std::snprintf(s, sizeof s, f, a, b);
  return s;
}

// The open-loop plan's final distance to the target.
double final_miss(const transcription::MultipleShooting& nlp, const VectorXd& w) {
  const int end = nlp.x_offset(nlp.horizon());
  return std::hypot(w(end) - example::kTarget(0), w(end + 1) - example::kTarget(1));
}

void open_loop() {
  catalogue::StandardProblem by_ipopt = example::make_quadrotor_problem({});
  const solvers::NlpResult ipopt = solvers::IpoptSolver().solve(*by_ipopt.nlp);
  check(solvers::succeeded(ipopt.status), "Ipopt solves the OCP: " + std::string(solvers::to_string(ipopt.status)) +
                                              format(", objective %.9g in %.0f iterations", ipopt.objective, ipopt.iterations));
  catalogue::StandardProblem by_sqp = example::make_quadrotor_problem({});
  const solvers::NlpResult sqp = solvers::SqpSolver(*by_sqp.nlp).solve();
  check(solvers::succeeded(sqp.status), "SQP (Gauss-Newton) solves the OCP: " + std::string(solvers::to_string(sqp.status)) +
                                            format(", objective %.9g in %.0f iterations", sqp.objective, sqp.iterations));
  const double difference = std::abs(ipopt.objective - sqp.objective) / std::max(1.0, std::abs(ipopt.objective));
  check(difference < 1e-6, format("Ipopt and SQP reach the same objective (relative difference %.2g)", difference));
  const double gap = (ipopt.w - sqp.w).lpNorm<Eigen::Infinity>();
  check(gap < 1e-4, format("and the same trajectory (max difference %.2g)", gap));
  const double miss = final_miss(*by_sqp.nlp, sqp.w);
  check(miss < 0.05, format("the plan ends %.3f m from the target", miss));
}

void closed_loop(const std::filesystem::path& out, bool plot) {
  catalogue::StandardProblem p = example::make_quadrotor_problem({});
  solvers::MpcControllerOptions options;
  options.solver = solvers::MpcSolver::Rti;  // one SQP iteration per sample
  solvers::MpcController mpc(*p.nlp, options);
  const VectorXd target = p.nlp->problem().parameters.col(0);
  VectorXd x = p.nlp->initial_state(), next(x.size());
  std::ofstream csv(out / "closed_loop.csv");
  csv << "t,y,z,theta,u1,u2,distance\n";
  const int samples = 100;
  int failed = 0;
  double max_tilt = 0.0;
  for (int k = 0; k < samples; ++k) {
    const VectorXd u = mpc.sample(x);
    if (mpc.last_sample().failed) ++failed;
    const double distance = std::hypot(x(0) - target(0), x(1) - target(1));
    csv << k * p.sample_time << ',' << x(0) << ',' << x(1) << ',' << x(2) << ',' << u(0) << ',' << u(1) << ','
        << distance << '\n';
    max_tilt = std::max(max_tilt, std::abs(x(2)));
    p.plant->integrate(k, p.sample_time, x.data(), u.data(), target.data(), next.data());
    x = next;
  }
  csv.close();
  check(csv.good(), "wrote " + (out / "closed_loop.csv").string());
  check(failed == 0, format("RTI: %.0f of %.0f samples failed", failed, samples));
  const double distance = std::hypot(x(0) - target(0), x(1) - target(1));
  check(distance < 0.01, format("after %.1f s in closed loop the quadrotor is %.2g m from the target", samples * p.sample_time, distance));
  check(max_tilt <= example::Quadrotor{}.max_tilt + 1e-6, format("it never tilts beyond its bound (max |theta| %.3f rad)", max_tilt));
  if (!plot) return;
  const std::vector<std::string> argv = {"/usr/bin/python3", QUADROTOR_PLOT_SCRIPT, (out / "closed_loop.csv").string(),
                                         (out / "closed_loop.png").string()};
  const platform::ProcessResult r = platform::run_process(argv);
  check(r.succeeded(), "plotted " + (out / "closed_loop.png").string() + (r.succeeded() ? "" : ": " + r.output));
}

void generated_code() {
  const std::vector<codegen::CompiledFunction> functions =
      codegen::compiled_functions(stride_quadrotor_functions, stride_quadrotor_functions_count);
  const codegen::CompiledFunction* dynamics = nullptr;
  for (const codegen::CompiledFunction& f : functions)
    if (f.name() == "quadrotor/dynamics") dynamics = &f;
  check(dynamics != nullptr, "the generated table has quadrotor/dynamics");
  if (!dynamics) return;
  const example::Quadrotor model;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  double error = 0.0;
  for (int point = 0; point < 20; ++point) {
    std::vector<double> x(6), u(2), p(2), xdot(6);
    for (double* v : {x.data(), u.data(), p.data()})
      for (int i = 0; i < (v == x.data() ? 6 : 2); ++i) v[i] = uniform(rng);
    model.dynamics(x.data(), u.data(), p.data(), xdot.data());
    const std::vector<double> c = (*dynamics)({x, u, p})[0];  // the nonzeros; xdot is dense
    for (int i = 0; i < 6; ++i) error = std::max(error, std::abs(c[static_cast<std::size_t>(i)] - xdot[static_cast<std::size_t>(i)]));
  }
  check(error < 1e-12, format("the generated C computes the model's dynamics (max difference %.2g)", error));
}

}  // namespace

int main(int argc, char** argv) {
  std::filesystem::path out = "quadrotor_results";
  bool plot = true;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--no-plot") plot = false;
    else if (a.starts_with("-")) {
      std::fprintf(stderr, "usage: quadrotor [OUT_DIR] [--no-plot]\n");
      return 2;
    } else out = a;
  }
  try {
    std::filesystem::create_directories(out);
    ocp::check_traced_matches_double(example::Quadrotor{});  // throws naming the function that disagrees
    check(true, "doubles and tracing agree");
    open_loop();
    closed_loop(out, plot);
    generated_code();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "quadrotor: %s\n", e.what());
    return 1;
  }
  if (failures) std::fprintf(stderr, "quadrotor: %d check(s) failed\n", failures);
  return failures ? 1 : 0;
}

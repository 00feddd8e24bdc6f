#include <stride/apps/solve_command.hpp>

#include <algorithm>
#include <chrono>
#include <map>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <vector>

#include <nlohmann/json.hpp>

#include <stride/apps/progress.hpp>
#include <stride/platform/stopwatch.hpp>
#include <stride/catalogue/standard_problems.hpp>
#include <stride/platform/build_record.hpp>
#include <stride/platform/output_folder.hpp>
#include <stride/solvers/ipopt/ipopt_options_file.hpp>
#include <stride/solvers/ipopt/ipopt_solver.hpp>
#include <stride/solvers/nlopt/nlopt_solver.hpp>
#include <stride/solvers/mpc_controller.hpp>
#include <stride/solvers/qp/qp_file.hpp>
#include <stride/solvers/sqp/real_time_iteration.hpp>
#include <stride/solvers/sqp/sqp_solver.hpp>

namespace stride::apps {

namespace {

using Eigen::VectorXd;
using nlohmann::json;
namespace fs = std::filesystem;

struct Percentiles {
  double median = 0.0, p95 = 0.0, max = 0.0;
};

Percentiles percentiles(std::vector<double> v) {
  if (v.empty()) return {};
  std::sort(v.begin(), v.end());
  const auto at = [&](double q) { return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5)]; };
  return {at(0.5), at(0.95), v.back()};
}

json to_json(const Percentiles& p) { return {{"median", p.median}, {"p95", p.p95}, {"max", p.max}}; }

void check_choice(const std::string& what, const std::string& value, const std::vector<std::string>& allowed) {
  if (std::find(allowed.begin(), allowed.end(), value) != allowed.end()) return;
  std::string list;
  for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
  throw std::invalid_argument(what + " '" + value + "' is not one of: " + list);
}

std::ofstream open_output(const fs::path& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path.string());
  out << std::setprecision(17);
  return out;
}

void write_solution(const fs::path& path, const transcription::MultipleShooting& nlp, const VectorXd& w) {
  std::ofstream out = open_output(path);
  const int nx = nlp.dims().nx, nu = nlp.dims().nu;
  out << "stage,t";
  for (int i = 0; i < nx; ++i) out << ",x" << i;
  for (int i = 0; i < nu; ++i) out << ",u" << i;
  out << '\n';
  double t = 0.0;
  for (int k = 0; k <= nlp.horizon(); ++k) {
    out << k << ',' << t;
    for (int i = 0; i < nx; ++i) out << ',' << w(nlp.x_offset(k) + i);
    for (int i = 0; i < nu; ++i) {
      out << ',';
      if (k < nlp.horizon()) out << w(nlp.u_offset(k) + i);
    }
    out << '\n';
    if (k < nlp.horizon()) t += nlp.problem().durations(k);
  }
}

// NAME=VALUE: an int if the value is an integer literal, a double if a number, else a string.
void set_ipopt_option(solvers::IpoptOptions& options, const std::string& option) {
  const std::size_t eq = option.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == option.size())
    throw std::invalid_argument("--ipopt '" + option + "': expected NAME=VALUE");
  const std::string name = option.substr(0, eq), value = option.substr(eq + 1);
  std::size_t used = 0;
  try {
    const long integer = std::stol(value, &used);
    if (used == value.size()) {
      options.set(name, static_cast<int>(integer));
      return;
    }
    const double real = std::stod(value, &used);
    if (used == value.size()) {
      options.set(name, real);
      return;
    }
  } catch (const std::logic_error&) {  // not a number
  }
  options.set(name, value);
}

// The Ipopt options of the command line, checked (as usage errors) before anything is built.
solvers::IpoptOptions ipopt_options(const SolveCommand& c) {
  solvers::IpoptOptions ipopt;
  if (c.max_iterations >= 0) ipopt.set("max_iter", c.max_iterations);
  if (c.verbose) ipopt.set("print_level", 5);
  if (!c.ipopt_file.empty()) solvers::read_ipopt_options(c.ipopt_file, ipopt);
  for (const std::string& option : c.ipopt_options) set_ipopt_option(ipopt, option);
  if (c.solver == "ipopt")  // erk gives Ipopt an exact Hessian, cvodes does not
    if (const std::string why = solvers::IpoptSolver::check_options(ipopt, c.integrator != "cvodes"); !why.empty())
      throw std::invalid_argument(why);
  return ipopt;
}

// The NLopt options of the command line (usage errors before anything is built).
solvers::NloptOptions nlopt_options(const SolveCommand& c) {
  solvers::NloptOptions nlopt;
  if (c.max_iterations >= 0) nlopt.max_evaluations = c.max_iterations;
  for (const std::string& option : c.nlopt_options) {
    const std::size_t eq = option.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == option.size())
      throw std::invalid_argument("--nlopt '" + option + "': expected NAME=VALUE");
    nlopt.set(option.substr(0, eq), std::string_view(option).substr(eq + 1));
  }
  return nlopt;
}

// One solver behind a common face: an open-loop solve, or the closed loop's MPC controller.
class Runner {
 public:
  Runner(const SolveCommand& c, transcription::MultipleShooting& nlp, const solvers::IpoptOptions& ipopt,
         const solvers::NloptOptions& nlopt)
      : c_(c), nlp_(nlp) {
    const ocp::HessianKind hessian = c.hessian == "exact" ? ocp::HessianKind::Exact : ocp::HessianKind::GaussNewton;
    solvers::SqpOptions sqp;
    sqp.step.hessian = hessian;
    sqp.verbose = c.verbose;
    if (c.max_iterations >= 0) sqp.max_iterations = c.max_iterations;
    if (c.closed_loop > 0) {
      solvers::MpcControllerOptions o;
      o.solver = *solvers::parse_mpc_solver(c.solver);
      // rti: iterations per sample; sqp: --max-iterations is the per-sample budget, its iterate used.
      o.iterations = c.solver == "rti" ? c.rti_iterations : std::max(c.max_iterations, 0);
      o.sqp = sqp;
      o.ipopt = ipopt;
      mpc_.emplace(nlp, o);
      if (solvers::SqpStep* step = mpc_->step()) observe(*step);
    } else if (c.solver == "ipopt") {
      // Ipopt has no Gauss-Newton mode: its exact Hessian when the integrator provides second
      // derivatives (erk), else limited memory (cvodes).
      ipopt_ = std::make_unique<solvers::IpoptSolver>(ipopt);
    } else if (c.solver == "nlopt") {
      nlopt_ = std::make_unique<solvers::NloptSolver>(nlopt);
    } else if (c.solver == "sqp") {
      sqp_ = std::make_unique<solvers::SqpSolver>(nlp, sqp);
      observe(sqp_->step());
    } else {
      solvers::RtiOptions o;
      o.step.hessian = hessian;
      rti_ = std::make_unique<solvers::RealTimeIteration>(nlp, o);
      observe(rti_->step());
    }
  }

  // Open loop: one solve.
  solvers::NlpResult solve_open_loop() {
    if (ipopt_) return ipopt_->solve(nlp_);
    if (nlopt_) return nlopt_->solve(nlp_);
    if (sqp_) return sqp_->solve();
    return rti_open_loop();
  }

  // Closed loop: the sample's control for the measured x0, and how the sample went.
  const solvers::MpcSample& sample(const VectorXd& x0, int sample_index, VectorXd& u) {
    sample_ = sample_index;
    iteration_ = 0;
    u = mpc_->sample(x0);
    return mpc_->last_sample();
  }

  std::vector<double> preparation_us, feedback_us;  // rti open loop

 private:
  void observe(solvers::SqpStep& step) {
    if (c_.dump_qps.empty()) return;
    fs::create_directories(c_.dump_qps);
    step.qp_observer = [this](const solvers::qp::QpProblem& qp) {
      char name[64];
      std::snprintf(name, sizeof name, "sample_%05d_iteration_%03d", sample_, iteration_++);
      solvers::qp::write_qp_file(fs::path(c_.dump_qps) / (std::string(name) + ".json"), qp, name);
    };
  }

  // RTI iterations at the fixed x0 until the KKT tolerance (no shift).
  solvers::NlpResult rti_open_loop() {
    solvers::RtiOptions o = rti_->options();
    o.shift = false;
    o.iterations_per_sample = 1;
    solvers::RealTimeIteration rti(nlp_, o);
    observe(rti.step());
    const int max_iterations = c_.max_iterations >= 0 ? c_.max_iterations : 100;
    const double tolerance = 1e-8;
    solvers::NlpResult r;
    r.solver_status = "rti";
    const platform::Stopwatch stopwatch;
    for (int it = 0;; ++it) {
      rti.prepare();
      preparation_us.push_back(rti.last_sample().preparation_us);
      const solvers::KktMeasures kkt = rti.step().kkt(rti.trajectory(), rti.multipliers(), rti.bound_multipliers());
      r.iterations = it;
      r.primal_infeasibility = kkt.feasibility;
      r.dual_infeasibility = kkt.stationarity;
      r.kkt_inf = kkt.max();
      if (kkt.scaled_max() <= tolerance) {
        r.status = solvers::SolveStatus::Solved;
        break;
      }
      if (it == max_iterations) {
        r.status = solvers::SolveStatus::IterationLimit;
        r.message = "rti: " + std::to_string(it) + " iterations without reaching the KKT tolerance";
        break;
      }
      iteration_ = it;
      rti.feedback(nlp_.initial_state());
      feedback_us.push_back(rti.last_sample().feedback_us);
      if (rti.last_sample().status != solvers::SolveStatus::Solved) {
        r.status = rti.last_sample().status;
        r.message = rti.last_sample().message;
        break;
      }
    }
    preparation_us.pop_back();  // the last preparation only measured the KKT conditions
    r.time_ms = stopwatch.elapsed_ms();
    r.compile_ms = stopwatch.compile_ms();
    r.w = rti.trajectory();
    r.lambda = rti.multipliers();
    r.z_lower = rti.bound_multipliers().cwiseMax(0.0);
    r.z_upper = (-rti.bound_multipliers()).cwiseMax(0.0);
    r.objective = nlp_.objective(r.w.data());
    return r;
  }

  const SolveCommand& c_;
  transcription::MultipleShooting& nlp_;
  std::unique_ptr<solvers::IpoptSolver> ipopt_;
  std::unique_ptr<solvers::NloptSolver> nlopt_;
  std::unique_ptr<solvers::SqpSolver> sqp_;
  std::unique_ptr<solvers::RealTimeIteration> rti_;
  std::optional<solvers::MpcController> mpc_;
  int sample_ = 0, iteration_ = 0;
};

json result_json(const solvers::NlpResult& r) {
  return {{"status", std::string(solvers::to_string(r.status))},
          {"solver_status", r.solver_status},
          {"message", r.message},
          {"objective", r.objective},
          {"iterations", r.iterations},
          {"kkt_inf", r.kkt_inf},
          {"primal_infeasibility", r.primal_infeasibility},
          {"dual_infeasibility", r.dual_infeasibility},
          {"time_ms", r.time_ms},
          {"compile_ms", r.compile_ms}};
}

}  // namespace

int run_solve(const SolveCommand& c) {
  if (c.list) {
    for (const catalogue::StandardProblemInfo& p : catalogue::standard_problems())
      std::cout << std::left << std::setw(18) << p.name << "  " << p.description << '\n';
    return 0;
  }
  if (c.problem.empty()) throw std::invalid_argument("solve: give a PROBLEM (see stride solve --list)");
  check_choice("--solver", c.solver, {"ipopt", "sqp", "rti", "nlopt"});
  check_choice("--integrator", c.integrator, {"erk", "cvodes"});
  check_choice("--hessian", c.hessian, {"gauss-newton", "exact"});
  check_choice("--backend", c.backend, {"jit", "interpreter"});
  if (c.closed_loop < 0) throw std::invalid_argument("--closed-loop must be >= 0");
  if (c.rti_iterations < 1) throw std::invalid_argument("--rti-iterations must be >= 1");
  // Options that do not apply are refused, not ignored.
  if (c.rti_iterations_given && !(c.solver == "rti" && c.closed_loop > 0))
    throw std::invalid_argument("--rti-iterations: applies to --solver rti with --closed-loop N only");
  if (c.hessian_given && c.solver == "ipopt")
    throw std::invalid_argument("--hessian: applies to sqp and rti; ipopt uses the exact Hessian (erk) or "
                                "limited memory (cvodes)");
  if ((!c.ipopt_options.empty() || !c.ipopt_file.empty()) && c.solver != "ipopt")
    throw std::invalid_argument("--ipopt and --ipopt-file options need --solver ipopt");
  if (!c.dump_qps.empty() && (c.solver == "ipopt" || c.solver == "nlopt"))
    throw std::invalid_argument("--dump-qps: " + c.solver + " solves no QPs of stride's; use --solver sqp or rti");
  if (c.solver == "nlopt" && c.closed_loop > 0)
    throw std::invalid_argument("--closed-loop: nlopt solves open loop only (its dense SLSQP is a reference for small "
                                "problems); use ipopt, sqp or rti");
  if (c.hessian_given && c.solver == "nlopt")
    throw std::invalid_argument("--hessian: applies to sqp and rti; nlopt's SLSQP builds its own BFGS Hessian");
  if (!c.nlopt_options.empty() && c.solver != "nlopt")
    throw std::invalid_argument("--nlopt options need --solver nlopt");

  catalogue::StandardProblemOptions po;
  po.integrator = c.integrator;
  po.backend = c.backend == "jit" ? codegen::Backend::Jit : codegen::Backend::Interpreter;
  // Usage errors before anything is created or compiled.
  const std::vector<catalogue::StandardProblemInfo>& known = catalogue::standard_problems();
  if (std::none_of(known.begin(), known.end(), [&](const auto& info) { return info.name == c.problem; }))
    (void)catalogue::make_standard_problem(c.problem, po);  // throws, naming the known problems
  const solvers::IpoptOptions ipopt = ipopt_options(c);
  const solvers::NloptOptions nlopt = nlopt_options(c);
  const fs::path out = c.out.empty() ? fs::path("results") / ("solve_" + c.problem) : fs::path(c.out);
  platform::prepare_output_folder(out);

  const platform::Stopwatch setup;  // the problem's functions: traced, JIT-compiled or loaded
  catalogue::StandardProblem p = catalogue::make_standard_problem(c.problem, po);
  transcription::MultipleShooting& nlp = *p.nlp;
  Runner runner(c, nlp, ipopt, nlopt);
  json summary = {{"problem", p.name}, {"description", p.description}, {"solver", c.solver},
                  {"integrator", c.integrator}, {"hessian", c.hessian},
                  {"n_variables", nlp.n_variables()}, {"n_constraints", nlp.n_constraints()},
                  {"setup_compile_ms", setup.compile_ms()}};
  platform::record_build(summary);
  int exit_status = 0;
  if (c.closed_loop == 0) {
    const solvers::NlpResult r = runner.solve_open_loop();
    summary.update(result_json(r));
    if (c.solver == "rti") {
      summary["preparation_us"] = to_json(percentiles(runner.preparation_us));
      summary["feedback_us"] = to_json(percentiles(runner.feedback_us));
    }
    write_solution(out / "solution.csv", nlp, r.w);
    std::cout << p.name << " by " << c.solver << ": " << solvers::to_string(r.status) << ", objective "
              << r.objective << ", " << r.iterations << " iterations, kkt_inf " << r.kkt_inf << ", "
              << r.time_ms << " ms";
    if (r.compile_ms > 0) std::cout << " (and " << r.compile_ms << " ms of JIT compilation)";
    std::cout << '\n';
    if (!solvers::succeeded(r.status)) {
      std::cerr << "stride solve: " << p.name << ": " << solvers::to_string(r.status) << ": " << r.message << '\n';
      exit_status = 1;
    }
  } else {
    std::ofstream csv = open_output(out / "closed_loop.csv");
    const int nx = nlp.dims().nx, nu = nlp.dims().nu;
    csv << "sample,t";
    for (int i = 0; i < nx; ++i) csv << ",x" << i;
    for (int i = 0; i < nu; ++i) csv << ",u" << i;
    csv << ",status,iterations,preparation_us,feedback_us" << (p.x_ref.size() ? ",distance_to_ref" : "") << '\n';
    VectorXd x = nlp.initial_state(), next(nx);
    const VectorXd parameters = nlp.problem().parameters.col(0);
    std::vector<double> preparation, feedback;
    std::map<std::string, int> statuses;
    int failed = 0;
    double compile_ms = 0.0;
    Progress progress("closed loop: sample", c.closed_loop, "");
    VectorXd u(nu);
    for (int k = 0; k < c.closed_loop; ++k) {
      const solvers::MpcSample& s = runner.sample(x, k, u);
      const solvers::SolveStatus status = s.status;
      const int iterations = c.solver == "rti" ? s.qp_iterations : s.iterations;  // rti: QP iterations
      // Ipopt and SQP: the whole solve counts as feedback.
      const double prep = s.preparation_us, fb = c.solver == "rti" ? s.feedback_us : s.solve_us;
      ++statuses[std::string(solvers::to_string(status))];
      if (s.failed) {
        ++failed;
        std::cerr << "stride solve: sample " << k << ": " << solvers::to_string(status) << ": " << s.message << '\n';
      }
      compile_ms += s.compile_ms;
      preparation.push_back(prep);
      feedback.push_back(fb);
      csv << k << ',' << k * p.sample_time;
      for (int i = 0; i < nx; ++i) csv << ',' << x(i);
      for (int i = 0; i < nu; ++i) csv << ',' << u(i);
      csv << ',' << solvers::to_string(status) << ',' << iterations << ',' << prep << ',' << fb;
      if (p.x_ref.size()) csv << ',' << (x - p.x_ref).norm();
      csv << '\n';
      p.plant->integrate(k, p.sample_time, x.data(), u.data(), parameters.data(), next.data());
      x = next;
      progress.update(k + 1);
    }
    progress.finish();
    json loop = {{"samples", c.closed_loop}, {"status_counts", statuses}, {"failed_samples", failed},
                 {"compile_ms", compile_ms},
                 {"preparation_us", to_json(percentiles(preparation))}, {"feedback_us", to_json(percentiles(feedback))}};
    if (p.x_ref.size()) {
      loop["initial_distance_to_ref"] = (nlp.problem().x0 - p.x_ref).norm();
      loop["final_distance_to_ref"] = (x - p.x_ref).norm();
    }
    summary["closed_loop"] = loop;
    summary["status"] = failed == 0 ? "solved" : "failed_samples";
    std::cout << p.name << " closed loop by " << c.solver << ": " << c.closed_loop << " samples, " << failed
              << " failed, feedback median " << percentiles(feedback).median << " us\n";
    exit_status = failed == 0 ? 0 : 1;
  }
  open_output(out / "summary.json") << summary.dump(2) << '\n';
  std::cout << "wrote " << (out / "summary.json").string() << '\n';
  return exit_status;
}

}  // namespace stride::apps

#pragma once
// `stride solve`: the standard problems (catalogue/standard_problems.hpp) by any solver.
//
//   stride solve --list
//   stride solve PROBLEM [--solver ipopt|sqp|rti] [--integrator erk|cvodes] [--hessian gauss-newton|exact]
//                [--max-iterations N] [--closed-loop SAMPLES] [--dump-qps DIR] [--ipopt NAME=VALUE]...
//                [--out DIR]
//
// Open loop: one solve from the problem's initial guess; DIR/solution.csv (stage, t, x…, u…) and
// DIR/summary.json (status, objective, iterations, kkt_inf, time_ms, …). `--solver rti` iterates
// real-time iterations at the fixed x0 until the KKT tolerance, timing preparation and feedback.
// Closed loop (--closed-loop N): N samples on the problem's plant (the same ODE, RK4 with 10
// steps per interval), each sample warm-started from the shifted previous solution;
// DIR/closed_loop.csv and a closed_loop section in summary.json. --dump-qps writes every
// condensed QP (sqp, rti) in stride's QP exchange format.
#include <string>
#include <vector>

namespace stride::apps {

/// --closed-loop accepts at most this many samples.
inline constexpr int kMaxClosedLoopSamples = 1'000'000;

struct SolveCommand {
  bool list = false;
  std::string problem;
  std::string solver = "sqp";
  std::string integrator = "erk";
  std::string hessian = "gauss-newton";
  std::string backend = "jit";
  int max_iterations = -1;  // -1: the solver's default
  int rti_iterations = 1;   // SQP iterations per closed-loop sample for rti
  bool hessian_given = false, rti_iterations_given = false;  // on the command line (else: defaults)
  int closed_loop = 0;      // samples; 0: open loop
  std::string dump_qps;
  std::string ipopt_file;                  // YAML NAME: VALUE (ipopt_options_file.hpp), read first
  std::vector<std::string> ipopt_options;  // NAME=VALUE, e.g. mu_strategy=adaptive; after the file
  std::vector<std::string> nlopt_options;  // NAME=VALUE of solvers/nlopt/nlopt_solver.hpp, e.g. ftol_rel=1e-10
  std::string out;
  bool verbose = false;
};

/// Exit status: 0 solved (every sample, in closed loop), 1 a solver failure or an unwritable
/// output (message on stderr; summary.json still written when possible). Throws
/// std::invalid_argument for a bad option, problem name or Ipopt option (checked before any
/// solve). time_ms and the per-sample times leave JIT compiles out; compile_ms counts them.
int run_solve(const SolveCommand& command);

}  // namespace stride::apps

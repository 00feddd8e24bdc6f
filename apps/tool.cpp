// The stride command-line tool, as a library (apps/tool.hpp); stride.cpp is its main.
//   stride codegen --list
//   stride codegen --model NAME [--model NAME...] --out DIR [--erk TABLE] [--substeps M]
//   stride codegen --all --out DIR
//   stride qp solve FILE... [--warm-sequence] [--out DIR]
//   stride solve --list | PROBLEM [--solver ipopt|sqp|rti|nlopt] [--integrator erk|cvodes] [...]
//   stride run SCENARIO.yaml [--out DIR] [--no-plots] [--push-envelope] [--multibody]
//   stride run 3D_SCENARIO.yaml [--solver ipopt|sqp|rti] [--sqp-iterations K] [--integrator erk|cvodes]
//   stride biped reachable-set [--model MJCF] [--out FILE] [...]
//   stride biped identify [--scenario FILE] [--fit V,...] [--held-out V,...] [--duration S] [--out DIR]
//   stride sweep SWEEP.yaml [--out DIR] [--jobs J] [--no-plots]   (also under mpirun -n K)
//   stride bench [--suite S]... [--problems P,...] [--solvers S,...] [--repeat K] [--quick] [--out DIR] [--list]
//   stride bench compare A/results.json B/results.json [--out FILE]
#include <stride/apps/tool.hpp>

#include <CLI/CLI.hpp>

#include <iomanip>
#include <iostream>

#include <stride/apps/bench_command.hpp>
#include <stride/apps/biped_command.hpp>
#include <stride/apps/qp_command.hpp>
#include <stride/apps/run_command.hpp>
#include <stride/apps/solve_command.hpp>
#include <stride/apps/sweep_command.hpp>
#include <stride/apps/tune_command.hpp>
#include <stride/catalogue/registry.hpp>
#include <stride/platform/build_info.hpp>
#include <stride/platform/resources.hpp>

namespace {

int run_codegen(bool list, bool all, const std::vector<std::string>& names, const std::string& out,
                const stride::catalogue::ErkCode* erk) {
  using namespace stride::catalogue;
  if (list) {
    for (const ModelEntry* m : all_models())
      std::cout << std::left << std::setw(18) << m->name << " nx=" << m->nx << " nu=" << m->nu
                << " np=" << m->np << " nr=" << m->nr << " nh=" << m->nh << "  " << m->description << '\n';
    return 0;
  }
  std::vector<const ModelEntry*> selected;
  if (all) selected = all_models();
  for (const std::string& name : names) selected.push_back(&find_model(name));
  if (selected.empty()) throw CLI::ValidationError("codegen", "give --list, --all or --model NAME");
  if (out.empty()) throw CLI::ValidationError("codegen", "--out DIR is required to write code");
  for (const ModelEntry* m : selected) {
    write_generated_code(*m, out, false, erk);
    std::cout << "wrote " << out << "/" << m->name << ".c and .h"
              << (erk ? " (with erk_step, erk_step_jacobian, erk_step_adjoint: " + erk->table + " × " +
                            std::to_string(erk->substeps) + ")"
                      : "")
              << "\n";
  }
  return 0;
}

}  // namespace

namespace stride::apps {

int run_tool(int argc, char** argv) {
  CLI::App app{"stride: nonlinear MPC for legged locomotion"};
  app.require_subcommand(1);
  app.set_version_flag("--version",
                       stride::platform::version_line() + "\nresources: " + stride::platform::resource_root().string(),
                       "print the version, commit and where the plot scripts and data are, then exit");
  app.footer(
      "Exit status: 0 done; 1 the run or solve failed (solver failure, fall, unwritable output, plot failure); "
      "2 a usage error (unknown option or name, bad value, malformed scenario or options file).");

  auto* codegen = app.add_subcommand("codegen", "emit the C code of models' functions and derivatives (shipped and registered)");
  bool list = false, all = false;
  std::vector<std::string> models;
  std::string out;
  codegen->add_flag("--list", list, "list the models");
  codegen->add_flag("--all", all, "generate every model");
  codegen->add_option("--model", models, "model to generate (repeatable)");
  codegen->add_option("--out", out, "output folder (created if missing)");
  stride::catalogue::ErkCode erk;
  auto* erk_table = codegen->add_option("--erk", erk.table,
                                        "also emit the ERK integrator's step map, its Jacobian and its adjoint "
                                        "(erk_step, erk_step_jacobian, erk_step_adjoint) for this Butcher table")
                        ->check(CLI::IsMember({"euler", "midpoint", "heun", "rk4"}));
  auto* erk_substeps = codegen->add_option("--substeps", erk.substeps, "substeps M of the ERK map (default 1; implies --erk rk4)")
                           ->check(CLI::PositiveNumber);

  auto* qp = app.add_subcommand("qp", "dense QPs in stride's exchange format (solvers/qp/qp_file.hpp)");
  qp->require_subcommand(1);
  auto* qp_solve = qp->add_subcommand("solve", "solve QP files, one CSV row per QP");
  std::vector<std::string> qp_files;
  bool warm_sequence = false;
  std::string qp_out;
  qp_solve->add_option("files", qp_files, "QP files (JSON)")->required()->check(CLI::ExistingFile);
  qp_solve->add_flag("--warm-sequence", warm_sequence,
                     "warm-start each QP from the previous one's working set (same sizes)");
  qp_solve->add_option("--out", qp_out, "write DIR/qp_results.csv instead of standard output");

  auto* solve = app.add_subcommand("solve", "solve a standard or registered problem (cart-pole, hanging chain, ...) by Ipopt, SQP or RTI");
  stride::apps::SolveCommand sc;
  solve->add_flag("--list", sc.list, "list the standard problems");
  solve->add_option("problem", sc.problem, "problem name (see --list)");
  solve->add_option("--solver", sc.solver, "ipopt, sqp, rti or nlopt (open loop)")->capture_default_str();
  solve->add_option("--integrator", sc.integrator, "erk (the problem's RK4) or cvodes")->capture_default_str();
  auto* hessian = solve->add_option("--hessian", sc.hessian, "sqp/rti: gauss-newton or exact")->capture_default_str();
  solve->add_option("--backend", sc.backend, "jit (compiled C) or interpreter")->capture_default_str();
  solve->add_option("--max-iterations", sc.max_iterations, "iteration limit (default: the solver's)")
      ->check(CLI::NonNegativeNumber);
  solve->add_option("--closed-loop", sc.closed_loop, "run SAMPLES closed-loop samples on the plant instead of one solve")
      ->check(CLI::Range(0, stride::apps::kMaxClosedLoopSamples));
  auto* rti_iterations = solve->add_option("--rti-iterations", sc.rti_iterations, "rti: SQP iterations per closed-loop sample")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  solve->add_option("--dump-qps", sc.dump_qps, "write every condensed QP to DIR (stride-dense-qp JSON)");
  solve->add_option("--ipopt-file", sc.ipopt_file, "Ipopt options from a YAML file of NAME: VALUE lines (before --ipopt)");
  solve->add_option("--ipopt", sc.ipopt_options, "an Ipopt option NAME=VALUE (repeatable), e.g. mu_strategy=adaptive")
      ->allow_extra_args(false);
  solve->add_option("--nlopt", sc.nlopt_options,
                    "an NLopt option NAME=VALUE (repeatable): algorithm, ftol_rel, xtol_rel, constraint_tolerance, ...")
      ->allow_extra_args(false);
  solve->add_option("--out", sc.out, "output folder (default results/solve_PROBLEM)");
  solve->add_flag("--verbose", sc.verbose, "print the solver's iterations");

  auto* run = app.add_subcommand("run", "run a closed-loop walking scenario (scenarios/*.yaml)");
  stride::apps::RunCommand rc;
  run->add_option("scenario", rc.scenario, "scenario file (YAML, see scenarios/README.md)")->required();
  run->add_option("--out", rc.out, "output folder (default results/<scenario name>)");
  bool no_plots = false;
  run->add_flag("--no-plots", no_plots, "skip the plots");
  run->add_flag("--push-envelope", rc.push_envelope,
                "find the largest first push survived (bisection), then run with it");
  run->add_flag("--multibody", rc.multibody,
                "also replay the walk on the MuJoCo biped (multibody.csv: true CoP, wrench, torques; summary.json: "
                "multibody); 3D: a biped-sized scenario such as stairs_biped.yaml");
  run->add_option("--model", rc.model,
                  "3D scenarios: point_mass_3d, contact_force_edges, point_mass_acceleration_3d or multi_particle "
                  "(default: the scenario's)");
  run->add_option("--solver", rc.solver, "3D scenarios: ipopt, sqp or rti (default: the scenario's)");
  run->add_option("--sqp-iterations", rc.sqp_iterations,
                  "3D scenarios: SQP iterations per sample (sqp: 0 = to convergence; rti: >= 1)")
      ->check(CLI::NonNegativeNumber);
  run->add_option("--integrator", rc.integrator, "3D scenarios: erk or cvodes (default: the scenario's)");

  auto* sweep = app.add_subcommand("sweep", "run a grid of walking scenarios (sweeps/*.yaml), on threads and MPI ranks");
  stride::apps::SweepCommand wc;
  sweep->add_option("sweep", wc.sweep, "sweep file (YAML, see sweeps/README.md)")->required()->check(CLI::ExistingFile);
  sweep->add_option("--out", wc.out, "output folder (default results/<sweep name>)");
  sweep->add_option("--jobs", wc.jobs, "threads per rank (default: the machine's cores; 1 per rank under mpirun)")
      ->check(CLI::NonNegativeNumber);
  bool sweep_no_plots = false;
  sweep->add_flag("--no-plots", sweep_no_plots, "skip the figures");

  auto* tune = app.add_subcommand("tune", "tune a walking scenario's numbers against a closed-loop metric (NLopt's "
                                          "BOBYQA, COBYLA or Sbplx; one walk per evaluation)");
  stride::apps::TuneCommand tc;
  tune->add_option("scenario", tc.scenario, "walking scenario (YAML)")->required()->check(CLI::ExistingFile);
  tune->add_option("--param", tc.parameters, "NAME=LO:HI or NAME=LO:HI:log, a scenario key to tune (repeatable)")
      ->required()
      ->allow_extra_args(false);
  tune->add_option("--set", tc.fixed, "NAME=VALUE put into the scenario first (repeatable)")->allow_extra_args(false);
  tune->add_option("--metric", tc.metric, "velocity_error, lateral_velocity_error, cop_margin or solve_time")
      ->capture_default_str();
  tune->add_option("--algorithm", tc.algorithm, "bobyqa (two or more parameters), cobyla or sbplx")->capture_default_str();
  tune->add_option("--budget", tc.budget, "walks, the scenario as given included")->capture_default_str();
  tune->add_option("--out", tc.out, "output folder (default results/tune_<scenario>)");
  bool tune_no_plots = false;
  tune->add_flag("--no-plots", tune_no_plots, "skip convergence.png");

  auto* bench = app.add_subcommand("bench", "benchmark suites comparing solvers: results.json, results.md and plots "
                                            "(see benchmarks/README.md); exits 0 when every cell ran, failed cells "
                                            "included, 1 when one could not be measured");
  bench->require_subcommand(0, 1);
  stride::apps::BenchCommand bc;
  bench->add_option("--suite", bc.suites, "qp, integrators, ocp, nmpc, walking, codegen or all (repeatable; default all)")
      ->delimiter(',');
  bench->add_option("--problems", bc.problems, "only these problems (names or patterns with *, comma-separated)")
      ->delimiter(',');
  bench->add_option("--solvers", bc.solvers, "only these solvers (names or patterns with *, comma-separated)")
      ->delimiter(',');
  bench->add_option("--repeat", bc.repeat, "timed repeats per cell (default: each suite's)")->check(CLI::Range(0, 10000));
  bench->add_flag("--quick", bc.quick, "the smoke-test sizes: fewer problems, repeats and samples");
  bench->add_flag("--list", bc.list, "print the cells that would run, run nothing");
  bench->add_option("--qp", bc.qp_files, "QP files (stride's format, e.g. from tools/npz_to_qp.py) the qp suite solves too")
      ->check(CLI::ExistingFile);
  bench->add_option("--out", bc.out, "output folder (default results/bench)");
  bool bench_no_plots = false;
  bench->add_flag("--no-plots", bench_no_plots, "skip the figures");
  auto* bench_compare = bench->add_subcommand("compare", "two runs' results.json cell by cell: ratios, changes beyond "
                                                         "the runs' spread");
  stride::apps::BenchCompareCommand bcc;
  bench_compare->add_option("a", bcc.a, "the reference run's results.json")->required();
  bench_compare->add_option("b", bcc.b, "the run to compare with it")->required();
  bench_compare->add_option("--out", bcc.out, "also write the table to FILE");

  auto* biped = app.add_subcommand("biped", "the multibody biped of chapter 3 (robot/biped.hpp)");
  biped->require_subcommand(1);
  auto* reachable = biped->add_subcommand(
      "reachable-set", "compute the CoM polygons (3.4) per height band, flat and on the toe, and store them with the model");
  stride::apps::ReachableSetCommand rs;
  reachable->add_option("--model", rs.model, "MJCF file (default: the shipped data/biped/hrp2_like.xml)");
  reachable->add_option("--out", rs.out, "output file (default: MODEL's folder, <stem>_reachable.txt)");
  reachable->add_option("--stance-height", rs.stance_height, "CoM height of the stance fixing the CoM offset [m]")
      ->capture_default_str();
  reachable->add_option("--feet-distance", rs.feet_distance, "that stance's feet distance [m]")->capture_default_str();
  reachable->add_option("--low", rs.low, "lowest CoM height [m]")->capture_default_str();
  reachable->add_option("--high", rs.high, "highest CoM height [m] (bands the legs do not reach are left out)")
      ->capture_default_str();
  reachable->add_option("--band", rs.band, "band width [m]")->capture_default_str();
  reachable->add_option("--toe-angle", rs.toe_angle_deg, "toe angle of the on-toe polygons [deg]")->capture_default_str();
  reachable->add_option("--resolution", rs.resolution, "grid resolution [m]")->capture_default_str();

  auto* identify = biped->add_subcommand(
      "identify", "fit appendix C's three masses to the biped's true CoP and compare the CoP predictions (3.35)-(3.38)");
  stride::apps::IdentifyCommand ic;
  identify->add_option("--scenario", ic.scenario, "walking scenario with a references[1] (default: scenarios/walk_com_polyhedron.yaml)")
      ->check(CLI::ExistingFile);
  identify->add_option("--fit", ic.fit, "forward references of the walks fitted to [m/s]")->delimiter(',')->capture_default_str();
  identify->add_option("--held-out", ic.held_out, "forward references of the held-out walks [m/s]")
      ->delimiter(',')
      ->capture_default_str();
  identify->add_option("--duration", ic.duration, "each walk's duration [s]")->check(CLI::PositiveNumber)->capture_default_str();
  identify->add_option("--out", ic.out, "output folder")->capture_default_str();

  // CLI11's own exit codes (104–106, …) become the documented 2; --help and --version exit 0.
  const auto usage_error = [&](const CLI::ParseError& e) { return app.exit(e) == 0 ? 0 : 2; };
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return usage_error(e);
  }
  try {
    if (*codegen) return run_codegen(list, all, models, out, *erk_table || *erk_substeps ? &erk : nullptr);
    if (*reachable) return stride::apps::run_reachable_set(rs);
    if (*identify) return stride::apps::run_identify(ic);
    if (*tune) {
      tc.plots = !tune_no_plots;
      return stride::apps::run_tune(tc);
    }
    if (*bench_compare) return stride::apps::run_bench_compare(bcc);
    if (*bench) {
      bc.plots = !bench_no_plots;
      bc.command.assign(argv, argv + argc);
      return stride::apps::run_bench(bc);
    }
    if (*sweep) {
      wc.plots = !sweep_no_plots;
      return stride::apps::run_sweep(wc);
    }
    if (*qp_solve) return stride::apps::run_qp_solve(qp_files, warm_sequence, qp_out);
    if (*solve) {
      sc.hessian_given = hessian->count() > 0;
      sc.rti_iterations_given = rti_iterations->count() > 0;
      return stride::apps::run_solve(sc);
    }
    if (*run) {
      rc.plots = !no_plots;
      return stride::apps::run_walk(rc);
    }
  } catch (const CLI::ParseError& e) {
    return usage_error(e);
  } catch (const std::invalid_argument& e) {
    std::cerr << "stride: " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "stride: " << e.what() << '\n';
    return 1;
  }
  return 0;
}

}  // namespace stride::apps

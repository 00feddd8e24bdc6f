#pragma once
// `stride run`: a closed-loop walking scenario (scenarios/README.md): chapter 2's linear MPC
// (issue 5) or, for a file with a `model:` key, chapter 4's 3D NMPC (issue 6).
//
//   stride run SCENARIO.yaml [--out DIR] [--no-plots] [--push-envelope]
//   stride run 3D_SCENARIO.yaml [--out DIR] [--no-plots] [--solver ipopt|sqp|rti]
//                               [--sqp-iterations K] [--integrator erk|cvodes] [--model NAME]
//                               [--multibody]
//
// 3D: the options override the scenario's solver section and model; writes DIR/trajectory.csv,
// DIR/summary.json and DIR/com_height.png, DIR/grf.png (tools/plot_stairs.py; grf.png overlays
// the runs with and without compliance found in DIR's parent).
//
// --push-envelope: the largest size of the scenario's first push (its direction kept) that the
// controller survives (no fall, no infeasible sample), by bisection to 5 mm/s; the files are
// those of the run with the push at that size, summary.json with a push_envelope section.
// Writes DIR/trajectory.csv, DIR/summary.json and (unless --no-plots) DIR/top_view.png and
// DIR/velocity.png via tools/plot_walk.py. DIR defaults to results/<scenario name>.
#include <string>

namespace stride::apps {

struct RunCommand {
  std::string scenario;
  std::string out;
  bool plots = true;
  bool push_envelope = false;  // bisection on the first push, then the run just below it
  bool multibody = false;      // also the walk's multibody truth (multibody.csv, summary)
  // 3D scenarios only; empty / negative: the scenario's value.
  std::string solver, integrator, model;
  int sqp_iterations = -1;
};

/// Exit status: 0 done, 1 a run or plot failure (message on stderr), 2 a bad scenario file
/// (the message names file, line and key).
int run_walk(const RunCommand& command);

}  // namespace stride::apps

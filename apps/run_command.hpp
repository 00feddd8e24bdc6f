#pragma once
// `stride run`: a closed-loop walking scenario (issue 5, scenarios/README.md).
//
//   stride run SCENARIO.yaml [--out DIR] [--no-plots] [--push-envelope]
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
};

/// Exit status: 0 done, 1 a run or plot failure (message on stderr), 2 a bad scenario file
/// (the message names file, line and key).
int run_walk(const RunCommand& command);

}  // namespace stride::apps

#pragma once
// `stride run`: a closed-loop walking scenario (issue 5, scenarios/README.md).
//
//   stride run SCENARIO.yaml [--out DIR] [--no-plots]
//
// Writes DIR/trajectory.csv, DIR/summary.json and (unless --no-plots) DIR/top_view.png and
// DIR/velocity.png via tools/plot_walk.py. DIR defaults to results/<scenario name>.
#include <string>

namespace stride::apps {

struct RunCommand {
  std::string scenario;
  std::string out;
  bool plots = true;
};

/// Exit status: 0 done, 1 a run or plot failure (message on stderr), 2 a bad scenario file
/// (the message names file, line and key).
int run_walk(const RunCommand& command);

}  // namespace stride::apps

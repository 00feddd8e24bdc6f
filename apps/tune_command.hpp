#pragma once
// `stride tune SCENARIO --param NAME=LO:HI[:log]... [--metric M] [--algorithm A] [--budget K]
// [--set NAME=VALUE]... [--out DIR] [--no-plots]`: derivative-free tuning of a walking
// scenario's numbers against a closed-loop metric (walking/tuning.hpp), one walk per
// evaluation. Writes DIR/tuning.csv (one row per walk: the values, the score, why a walk
// failed), DIR/tuning.json (the best values and score against the baseline's, the stop reason),
// DIR/best.yaml (the scenario with the best values put in) and DIR/convergence.png
// (tools/plot_tune.py). DIR defaults to results/tune_<scenario name>.
#include <string>
#include <vector>

namespace stride::apps {

struct TuneCommand {
  std::string scenario;
  std::vector<std::string> parameters;  // NAME=LO:HI or NAME=LO:HI:log
  std::vector<std::string> fixed;       // NAME=VALUE, put in before the parameters
  std::string metric = "velocity_error";
  std::string algorithm = "bobyqa";
  int budget = 30;
  std::string out;
  bool plots = true;
};

/// Exit status: 0 done (the best found written), 2 a usage error or a scenario that cannot be
/// read, 1 an unwritable output or a failed plot.
int run_tune(const TuneCommand& command);

}  // namespace stride::apps

#pragma once
// stride sweep SWEEP.yaml [--out DIR] [--jobs J] [--no-plots]: the grid of walking runs of a
// sweep file (walking/sweep.hpp) on J threads, and under `mpirun -n K` spread over K ranks (run i
// on rank i mod K; rank 0 gathers the rows and writes the results). Writes DIR/results.csv,
// DIR/results.json, DIR/runs/run_NNNN.csv (each run's trajectory, written by the rank that ran
// it: on several machines DIR must be shared) and the figures of tools/plot_sweep.py.
#include <string>

namespace stride::apps {

struct SweepCommand {
  std::string sweep;  // the sweep file
  std::string out;    // default results/<sweep name>
  int jobs = 0;       // threads per rank; 0: the machine's cores, 1 per rank under MPI
  bool plots = true;
};

int run_sweep(const SweepCommand& command);

}  // namespace stride::apps

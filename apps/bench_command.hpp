#pragma once
// `stride bench`: the benchmark suites (bench/), one command with output a paper can use.
//
//   stride bench [--suite qp|integrators|ocp|nmpc|walking|codegen|all]... [--problems P,...]
//                [--solvers S,...] [--repeat K] [--quick] [--out DIR] [--no-plots] [--list]
//   stride bench compare A/results.json B/results.json [--out FILE]
//
// Writes DIR/results.json (bench/results.hpp), DIR/results.md (tables to paste) and, unless
// --no-plots, DIR/<suite>.png per suite and DIR/scaling.png (tools/plot_bench.py). DIR defaults
// to results/bench. A progress line with an estimate of the time left goes to standard error.
#include <string>
#include <vector>

namespace stride::apps {

struct BenchCommand {
  std::vector<std::string> suites;    // empty: all
  std::vector<std::string> problems;  // patterns with '*'
  std::vector<std::string> solvers;
  int repeat = 0;                     // 0: each suite's default
  std::vector<std::string> qp_files;  // QP files the qp suite solves too
  bool quick = false;
  bool list = false;                  // print the planned cells, run nothing
  std::string out;
  bool plots = true;
  std::vector<std::string> command;   // the command line, recorded in results.json
};

/// Exit status: 0 every cell ran (solved, skipped or failed as measured; the table says which);
/// 1 a cell could not be measured (status error) or the output or a plot could not be written.
/// Throws std::invalid_argument for a usage error (unknown suite, a pattern matching nothing).
int run_bench(const BenchCommand& command);

struct BenchCompareCommand {
  std::string a, b;  // results.json files
  std::string out;   // write the table here as well as to standard output
};

/// Exit status: 0 compared (changes are reported, not failures); 1 a file missing or malformed.
int run_bench_compare(const BenchCompareCommand& command);

}  // namespace stride::apps

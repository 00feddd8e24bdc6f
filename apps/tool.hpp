#pragma once
// The stride command-line tool as a library (stride::tool), so that a program can register its
// own models and problems (catalogue/registry.hpp, catalogue/standard_problems.hpp) and offer
// every subcommand on them. A complete tool for a user's problem:
//
//   #include <stride/apps/tool.hpp>
//   int main(int argc, char** argv) {
//     stride::catalogue::register_problem({"my_problem", "what it is"}, make_my_problem);
//     return stride::apps::run_tool(argc, argv);
//   }

namespace stride::apps {

/// Parses the command line as `stride` does and runs the subcommand; returns the exit status
/// (0 done, 1 the run or solve failed, 2 a usage error). Never throws.
int run_tool(int argc, char** argv);

}  // namespace stride::apps

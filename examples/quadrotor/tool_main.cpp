// The stride tool with the quadrotor in it: `quadrotor_tool solve quadrotor --solver rti
// --closed-loop 100`, `quadrotor_tool codegen --model quadrotor --out gen`, and every shipped
// problem and subcommand as in `stride`.
#include <stride/apps/tool.hpp>
#include <stride/catalogue/registry.hpp>

#include "quadrotor_problem.hpp"

int main(int argc, char** argv) {
  stride::catalogue::register_problem({"quadrotor", "planar quadrotor from hover at 0 to (1, 1) m, N = 40, Ts = 0.05 s"},
                                      example::make_quadrotor_problem);
  stride::catalogue::register_model(stride::catalogue::model_entry<example::Quadrotor>("planar quadrotor (examples/quadrotor)"));
  return stride::apps::run_tool(argc, argv);
}

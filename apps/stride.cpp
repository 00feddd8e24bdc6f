// The stride command-line tool (apps/tool.hpp): the shipped models and problems only.
#include <stride/apps/tool.hpp>

int main(int argc, char** argv) { return stride::apps::run_tool(argc, argv); }

// The stride command-line tool.
//   stride codegen --list
//   stride codegen --model NAME [--model NAME...] --out DIR
//   stride codegen --all --out DIR
//   stride qp solve FILE... [--warm-sequence] [--out DIR]
#include <CLI/CLI.hpp>

#include <iomanip>
#include <iostream>

#include "apps/qp_command.hpp"
#include "models/registry.hpp"

namespace {

int run_codegen(bool list, bool all, const std::vector<std::string>& names, const std::string& out) {
  using namespace stride::models;
  if (list) {
    for (const ShippedModel& m : shipped_models())
      std::cout << std::left << std::setw(18) << m.name << " nx=" << m.nx << " nu=" << m.nu
                << " np=" << m.np << " nr=" << m.nr << " nh=" << m.nh << "  " << m.description << '\n';
    return 0;
  }
  std::vector<const ShippedModel*> selected;
  if (all)
    for (const ShippedModel& m : shipped_models()) selected.push_back(&m);
  for (const std::string& name : names) selected.push_back(&find_shipped_model(name));
  if (selected.empty()) throw CLI::ValidationError("codegen", "give --list, --all or --model NAME");
  if (out.empty()) throw CLI::ValidationError("codegen", "--out DIR is required to write code");
  for (const ShippedModel* m : selected) {
    write_generated_code(*m, out);
    std::cout << "wrote " << out << "/" << m->name << ".c and .h\n";
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"stride: nonlinear MPC for legged locomotion"};
  app.require_subcommand(1);

  auto* codegen = app.add_subcommand("codegen", "emit the C code of shipped models' functions and derivatives");
  bool list = false, all = false;
  std::vector<std::string> models;
  std::string out;
  codegen->add_flag("--list", list, "list the shipped models");
  codegen->add_flag("--all", all, "generate every shipped model");
  codegen->add_option("--model", models, "model to generate (repeatable)");
  codegen->add_option("--out", out, "output folder (created if missing)");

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

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    if (*codegen) return run_codegen(list, all, models, out);
    if (*qp_solve) return stride::apps::run_qp_solve(qp_files, warm_sequence, qp_out);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::invalid_argument& e) {
    std::cerr << "stride: " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "stride: " << e.what() << '\n';
    return 1;
  }
  return 0;
}

// Ipopt options from YAML (solvers/ipopt/ipopt_options_file.hpp): the value types, replacing
// earlier values, and messages that name the file, line, column and option.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <variant>

#include <stride/solvers/ipopt/ipopt_options_file.hpp>

namespace stride::solvers {
namespace {

template <class T>
T value_of(const IpoptOptions& options, const char* name) {
  const IpoptOptions::Value* v = options.find(name);
  EXPECT_NE(v, nullptr) << name;
  EXPECT_TRUE(v && std::holds_alternative<T>(*v)) << name;
  return v && std::holds_alternative<T>(*v) ? std::get<T>(*v) : T{};
}

std::string message_of(const std::string& yaml) {
  IpoptOptions options;
  try {
    parse_ipopt_options(yaml, "opts.yaml", options);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no error";
}

TEST(IpoptOptionsFile, ValuesTakeTheirTypeFromTheScalar) {
  IpoptOptions options;
  const double default_tol = value_of<double>(options, "tol");
  parse_ipopt_options("max_iter: 200\ntol: 1.0e-10\nacceptable_tol: 1\nmu_strategy: adaptive\n"
                      "output_file: '42'\nbound_push: -0.5\n",
                      "opts.yaml", options);
  EXPECT_EQ(value_of<int>(options, "max_iter"), 200);
  EXPECT_EQ(value_of<double>(options, "tol"), 1e-10);
  EXPECT_NE(default_tol, 1e-10);  // the file replaced the default
  EXPECT_EQ(value_of<int>(options, "acceptable_tol"), 1);  // an int; IpoptSolver converts it for a real option
  EXPECT_EQ(value_of<std::string>(options, "mu_strategy"), "adaptive");
  EXPECT_EQ(value_of<std::string>(options, "output_file"), "42");  // quoted: a string
  EXPECT_EQ(value_of<double>(options, "bound_push"), -0.5);
  IpoptOptions unchanged;
  parse_ipopt_options("# nothing but a comment\n", "empty.yaml", unchanged);
  EXPECT_EQ(unchanged.entries.size(), IpoptOptions().entries.size());
}

TEST(IpoptOptionsFile, BadInputNamesFileLineAndOption) {
  EXPECT_EQ(message_of("tol: 1e-8\nlinear_solver:\n  - mumps\n"),
            "opts.yaml:2:1: linear_solver: needs a single value (a number or a word), not a list or mapping");
  EXPECT_EQ(message_of("tol: 1e-8\nmax_iter:\n"), "opts.yaml:2:1: max_iter: has no value");
  EXPECT_EQ(message_of("tol: 1e-8\ntol: 1e-9\n"), "opts.yaml:2:1: tol: given twice");
  EXPECT_EQ(message_of("max_iter: 99999999999\n"),
            "opts.yaml:1:1: max_iter: 99999999999 is out of the range of an integer option");
  EXPECT_NE(message_of("- tol\n- 1e-8\n").find("opts.yaml:1:1: Ipopt options must be a mapping"), std::string::npos);
  EXPECT_NE(message_of("tol: [1e-8\n").find("opts.yaml:"), std::string::npos);
  EXPECT_NE(message_of("tol: [1e-8\n").find("cannot parse the Ipopt options"), std::string::npos);
  IpoptOptions options;
  const std::filesystem::path missing = std::filesystem::temp_directory_path() / "stride-no-such-options.yaml";
  try {
    read_ipopt_options(missing, options);
    ADD_FAILURE() << "a missing file was read";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), missing.string() + ": cannot read the Ipopt options: no such file");
  }
}

TEST(IpoptOptionsFile, ReadsAFile) {
  IpoptOptions options;
  read_ipopt_options(std::filesystem::path(STRIDE_SOURCE_DIR) / "tests/data/ipopt/three_iterations.yaml", options);
  EXPECT_EQ(value_of<int>(options, "max_iter"), 3);
  EXPECT_EQ(value_of<std::string>(options, "mu_strategy"), "adaptive");
  EXPECT_EQ(value_of<double>(options, "tol"), 1e-9);
}

}  // namespace
}  // namespace stride::solvers

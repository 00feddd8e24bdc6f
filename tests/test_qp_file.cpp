// The QP exchange format: a written QP reads back bit-identical (infinite bounds included), and
// every malformed file is an error naming the file and the field.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <unistd.h>

#include <stride/solvers/qp/qp_file.hpp>
#include "test_support.hpp"

namespace stride::solvers::qp {
namespace {

namespace fs = std::filesystem;
constexpr double kInf = std::numeric_limits<double>::infinity();

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("stride-qp-file-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir / name;
}

fs::path write_text(const std::string& name, const std::string& text) {
  const fs::path path = scratch(name);
  std::ofstream(path) << text;
  return path;
}

TEST(QpFile, RoundTripIsBitIdentical) {
  std::mt19937 rng(17);
  std::normal_distribution<double> normal;
  QpProblem p;
  const int n = 5, m = 3;
  p.H = Eigen::MatrixXd::NullaryExpr(n, n, [&] { return normal(rng); });
  p.H = p.H.transpose() * p.H;
  p.g = Eigen::VectorXd::NullaryExpr(n, [&] { return normal(rng) * 1e-7; });
  p.A = Eigen::MatrixXd::NullaryExpr(m, n, [&] { return normal(rng) * 1e5; });
  p.lb = Eigen::VectorXd::Constant(n, -kInf);
  p.ub = Eigen::VectorXd::NullaryExpr(n, [&] { return normal(rng); });
  p.ub(2) = kInf;
  p.lbA = Eigen::VectorXd::NullaryExpr(m, [&] { return normal(rng) / 3.0; });
  p.ubA = Eigen::VectorXd::Constant(m, kInf);
  const fs::path path = scratch("round_trip.json");
  write_qp_file(path, p, "round trip");
  const NamedQp back = read_qp_file(path);
  EXPECT_EQ(back.name, "round trip");
  EXPECT_EQ(back.problem.H, p.H);
  EXPECT_EQ(back.problem.g, p.g);
  EXPECT_EQ(back.problem.A, p.A);
  EXPECT_EQ(back.problem.lb, p.lb);
  EXPECT_EQ(back.problem.ub, p.ub);
  EXPECT_EQ(back.problem.lbA, p.lbA);
  EXPECT_EQ(back.problem.ubA, p.ubA);
}

TEST(QpFile, OptionalFieldsDefaultToUnbounded) {
  const NamedQp qp = read_qp_file(write_text("minimal.json", R"({"format": "stride-dense-qp", "version": 1,
      "H": [[1, 0], [0, 1]], "g": [1, 2]})"));
  EXPECT_EQ(qp.name, "minimal");  // the file name when no "name" is given
  EXPECT_EQ(qp.problem.A.rows(), 0);
  EXPECT_EQ(qp.problem.A.cols(), 2);
  EXPECT_TRUE((qp.problem.lb.array() == -kInf).all());
  EXPECT_TRUE((qp.problem.ub.array() == kInf).all());
}

// Files converted from other collections lack format and version: n comes from H.
TEST(QpFile, FormatAndVersionMayBeLeftOut) {
  const NamedQp qp = read_qp_file(write_text("bare.json", R"({"H": [[2, 0], [0, 2]], "g": [1, -1]})"));
  EXPECT_EQ(qp.name, "bare");
  EXPECT_EQ(qp.problem.n(), 2);
  EXPECT_EQ(qp.problem.g, Eigen::Vector2d(1, -1));
  EXPECT_EQ(qp.problem.A.rows(), 0);
}

TEST(QpFile, MalformedFilesNameTheFileAndTheField) {
  const std::string head = R"({"format": "stride-dense-qp", "version": 1, )";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"not json {", "not valid JSON"},
      {R"({"format": "other", "version": 1, "H": [[1]], "g": [0]})", "\"format\" must be \"stride-dense-qp\""},
      {head + R"("g": [0]})", "missing field \"H\""},
      {head + R"("H": [], "g": []})", "\"H\" is empty: a QP needs at least one variable"},
      {head + R"("H": [[1]]})", "missing field \"g\""},
      {head + R"("H": [[1]], "g": [0], "lbx": [0]})", "unknown field \"lbx\" (known: format, version, name, H, g, A"},
      {head + R"("H": [[1, 0], [0, 1]], "g": [0]})", "\"g\" has 1 entries, expected 2 (n, the size of H)"},
      {head + R"("H": [[1, 0], [0, 1]], "g": [0, 0], "A": [[1, 1, 1]]})", "\"A\" row 0 must have 2 entries (n, the size of H)"},
      {R"({"version": 2, "H": [[1]], "g": [0]})", "unsupported \"version\""},
      {head + R"("name": 3, "H": [[1]], "g": [0]})", "\"name\" must be a string"},
      {head + R"("H": [[1, 0], [0]], "g": [0, 0]})", "\"H\" row 1 must have 2 entries"},
      {head + R"("H": [[1, 0]], "g": [0, 0]})", "\"H\" row 0 must have 1 entries (H is square)"},
      {head + R"("H": [[1]], "g": ["x"]})", "g[0] must be a number"},
      {head + R"("H": [[1]], "g": [0], "lb": ["nan"]})", "lb[0] must be a number, null, \"inf\" or \"-inf\""},
      {head + R"("H": [[1]], "g": [0], "ub": [1, 2]})", "\"ub\" has 2 entries, expected 1"},
      {head + R"("H": [[1]], "g": [0], "A": [[1]], "lbA": []})", "\"lbA\" has 0 entries, expected 1"},
  };
  int k = 0;
  for (const auto& [text, expected] : cases) {
    const fs::path path = write_text("bad" + std::to_string(k++) + ".json", text);
    const std::string m = testing::message_of([&] { (void)read_qp_file(path); });
    EXPECT_NE(m.find(path.string()), std::string::npos) << m;
    EXPECT_NE(m.find(expected), std::string::npos) << m;
  }
  EXPECT_NE(testing::message_of([] { (void)read_qp_file("/nonexistent/qp.json"); }).find("/nonexistent/qp.json: cannot open"), std::string::npos);
}

}  // namespace
}  // namespace stride::solvers::qp

#include <stride/solvers/qp/qp_file.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>

#include <nlohmann/json.hpp>

namespace stride::solvers::qp {

namespace {

using nlohmann::json;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr const char* kKeys[] = {"format", "version", "name", "H", "g", "A", "lb", "ub", "lbA", "ubA"};

class Reader {
 public:
  Reader(const std::filesystem::path& path, const json& doc) : path_(path), doc_(doc) {}

  [[noreturn]] void fail(const std::string& what) const {
    throw QpFileError(path_.string() + ": " + what);
  }

  double number(const json& v, const std::string& where, bool bound, double infinite_default) const {
    if (v.is_number()) {
      const double d = v.get<double>();
      if (!std::isfinite(d)) fail(where + " is not finite");
      return d;
    }
    if (bound && v.is_null()) return infinite_default;
    if (bound && v.is_string()) {
      const std::string s = v.get<std::string>();
      if (s == "inf" || s == "+inf") return kInf;
      if (s == "-inf") return -kInf;
    }
    fail(where + (bound ? " must be a number, null, \"inf\" or \"-inf\"" : " must be a number"));
  }

  Eigen::VectorXd vector(const char* field, int size, bool bound, double infinite_default, bool required) const {
    if (!doc_.contains(field)) {
      if (required) fail(std::string("missing field \"") + field + "\"");
      return Eigen::VectorXd::Constant(size, infinite_default);
    }
    const json& v = doc_.at(field);
    if (!v.is_array()) fail(std::string("\"") + field + "\" must be an array");
    if (static_cast<int>(v.size()) != size)
      fail(std::string("\"") + field + "\" has " + std::to_string(v.size()) + " entries, expected " + std::to_string(size) +
           (std::string(field).ends_with("A") ? " (the rows of A)" : " (n, the size of H)"));
    Eigen::VectorXd out(size);
    for (int i = 0; i < size; ++i)
      out(i) = number(v[static_cast<std::size_t>(i)], std::string(field) + "[" + std::to_string(i) + "]", bound, infinite_default);
    return out;
  }

  Eigen::MatrixXd matrix(const char* field, int cols) const {
    const json& v = doc_.at(field);
    if (!v.is_array()) fail(std::string("\"") + field + "\" must be an array of rows");
    Eigen::MatrixXd out(static_cast<Eigen::Index>(v.size()), cols);
    for (std::size_t i = 0; i < v.size(); ++i) {
      const json& row = v[i];
      if (!row.is_array() || static_cast<int>(row.size()) != cols)
        fail(std::string("\"") + field + "\" row " + std::to_string(i) + " must have " + std::to_string(cols) +
             " entries" + (std::string(field) == "H" ? " (H is square)" : " (n, the size of H)"));
      for (int j = 0; j < cols; ++j)
        out(static_cast<Eigen::Index>(i), j) =
            number(row[static_cast<std::size_t>(j)], std::string(field) + "[" + std::to_string(i) + "][" + std::to_string(j) + "]", false, 0);
    }
    return out;
  }

 private:
  const std::filesystem::path& path_;
  const json& doc_;
};

json bound_array(const Eigen::VectorXd& v) {
  json a = json::array();
  for (double d : v) a.push_back(std::isinf(d) ? json(d > 0 ? "inf" : "-inf") : json(d));
  return a;
}

json matrix_rows(const Eigen::MatrixXd& m) {
  json rows = json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    json row = json::array();
    for (Eigen::Index j = 0; j < m.cols(); ++j) row.push_back(m(i, j));
    rows.push_back(std::move(row));
  }
  return rows;
}

NamedQp read_qp(const std::filesystem::path& path, const json& doc) {
  const Reader r(path, doc);
  if (!doc.is_object()) r.fail("the top level must be an object");
  for (const auto& [key, value] : doc.items())
    if (std::find(std::begin(kKeys), std::end(kKeys), key) == std::end(kKeys))
      r.fail("unknown field \"" + key + "\" (known: format, version, name, H, g, A, lb, ub, lbA, ubA)");
  // format and version may be left out (files converted from other collections lack them).
  if (doc.contains("format") && doc.at("format") != "stride-dense-qp") r.fail("\"format\" must be \"stride-dense-qp\"");
  if (doc.contains("version") && doc.at("version") != 1) r.fail("unsupported \"version\" (this reader knows 1)");
  if (doc.contains("name") && !doc.at("name").is_string()) r.fail("\"name\" must be a string");
  for (const char* field : {"H", "g"})
    if (!doc.contains(field)) r.fail(std::string("missing field \"") + field + "\"");
  // n is H's size; every other field is checked against it.
  if (!doc.at("H").is_array()) r.fail("\"H\" must be an array of rows");
  const int n = static_cast<int>(doc.at("H").size());
  if (n == 0) r.fail("\"H\" is empty: a QP needs at least one variable");
  NamedQp qp;
  qp.name = doc.contains("name") ? doc.at("name").get<std::string>() : path.stem().string();
  QpProblem& p = qp.problem;
  p.H = r.matrix("H", n);
  p.g = r.vector("g", n, false, 0, true);
  p.A = doc.contains("A") ? r.matrix("A", n) : Eigen::MatrixXd(0, n);
  const int m = static_cast<int>(p.A.rows());
  p.lb = r.vector("lb", n, true, -kInf, false);
  p.ub = r.vector("ub", n, true, kInf, false);
  p.lbA = r.vector("lbA", m, true, -kInf, false);
  p.ubA = r.vector("ubA", m, true, kInf, false);
  return qp;
}


}  // namespace

NamedQp read_qp_file(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw QpFileError(path.string() + ": cannot open");
  json doc;
  try {
    doc = json::parse(in);
  } catch (const json::exception& e) {  // syntax, and numbers out of double's range
    throw QpFileError(path.string() + ": not valid JSON: " + e.what());
  }
  try {
    return read_qp(path, doc);
  } catch (const json::exception& e) {  // a type the checks below did not foresee
    throw QpFileError(path.string() + ": " + e.what());
  }
}


void write_qp_file(const std::filesystem::path& path, const QpProblem& p, const std::string& name) {
  json doc = {{"format", "stride-dense-qp"}, {"version", 1}, {"name", name},
              {"H", matrix_rows(p.H)}, {"g", json(std::vector<double>(p.g.data(), p.g.data() + p.g.size()))},
              {"A", matrix_rows(p.A)}, {"lb", bound_array(p.lb)}, {"ub", bound_array(p.ub)},
              {"lbA", bound_array(p.lbA)}, {"ubA", bound_array(p.ubA)}};
  std::ofstream out(path);
  if (out) out << doc.dump(1) << '\n';
  if (!out) throw QpFileError(path.string() + ": cannot write");
}

}  // namespace stride::solvers::qp

#pragma once
// The exchange format for one dense QP per file, so that stride's QPs can be fed to other
// solvers and other people's QPs to stride's. JSON, self-describing:
//
//   {
//     "format": "stride-dense-qp", "version": 1, (optional; if given, exactly these)
//     "name": "walking_sample_0042",            (optional; default: the file name)
//     "H":   [[...], ...],                       n rows of n numbers (row-major)
//     "g":   [...],                              n numbers
//     "A":   [[...], ...],                       m rows of n numbers (optional: m = 0)
//     "lb":  [...], "ub":  [...],                n entries (optional: unbounded)
//     "lbA": [...], "ubA": [...]                 m entries (optional: unbounded)
//   }
//
// A bound entry is a number, or null / "-inf" / "inf" for no bound on that side. n is the size
// of H. Reading checks every field against it, rejects unknown fields, and names the file and
// the field in its error; writing prints doubles exactly
// (shortest round-trip form), so a written QP reads back bit-identical.
#include <filesystem>
#include <stdexcept>
#include <string>

#include <stride/solvers/qp/problem.hpp>

namespace stride::solvers::qp {

class QpFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct NamedQp {
  std::string name;
  QpProblem problem;
};

/// Reads a QP file; throws QpFileError naming the file and what is wrong.
NamedQp read_qp_file(const std::filesystem::path& path);

/// Writes `problem` as `name`; throws QpFileError if the file cannot be written.
void write_qp_file(const std::filesystem::path& path, const QpProblem& problem, const std::string& name);

}  // namespace stride::solvers::qp

#pragma once
// A CSV file written as a run goes (trajectory.csv): the header when it is opened, then one
// row at a time, each flushed when it ends, so that an interrupted run keeps the rows it computed
// and never leaves half a row.
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

namespace stride::walking {

class CsvFile {
 public:
  /// Opens (truncates) `file` and writes `header`; throws std::runtime_error naming the file if
  /// it cannot be written. Numbers are written with `precision` significant digits.
  CsvFile(const std::filesystem::path& file, const std::string& header, int precision) : file_(file), out_(file) {
    if (!out_) throw std::runtime_error("cannot write " + file_.string());
    out_.precision(precision);
    out_ << header << std::endl;
  }
  /// The stream to write the fields of one row to; end_row() ends it.
  std::ostream& row() { return out_; }
  void end_row() { out_ << std::endl; }
  /// Throws std::runtime_error if any write failed (a full disk).
  void close() {
    out_.close();
    if (!out_) throw std::runtime_error("cannot write " + file_.string());
  }

 private:
  std::filesystem::path file_;
  std::ofstream out_;
};

}  // namespace stride::walking

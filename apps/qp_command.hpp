#pragma once
// `stride qp solve FILE... [--warm-sequence] [--out DIR]`: solves QP files (solvers/qp/qp_file.hpp)
// with stride's dense QP solver and writes one CSV row per QP.
#include <string>
#include <vector>

namespace stride::apps {

/// Returns the exit status: 0 when every file was read (whatever the QP statuses), 1 when a
/// file could not be read (its row says "unreadable", the message names the file and field;
/// the other files are still solved) or the output could not be written.
int run_qp_solve(const std::vector<std::string>& files, bool warm_sequence, const std::string& out_dir);

}  // namespace stride::apps

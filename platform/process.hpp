#pragma once
// Starting another program (the C compiler of the JIT, the plot scripts) without a shell: the
// program and its arguments are an argument vector handed to posix_spawnp, so no character of a
// path or a file name is ever interpreted (quotes, spaces, `;`, `$` are just characters).
#include <cstddef>
#include <string>
#include <vector>

namespace stride::platform {

struct ProcessResult {
  int exit_status = -1;  // the program's exit status; -1 if it was killed by a signal
  int signal = 0;        // the signal that ended it, if any
  std::string output;    // standard output and standard error, interleaved as written (the
                         // first kMaxOutput bytes; the rest is read and dropped)
  bool succeeded() const { return exit_status == 0; }
};

inline constexpr std::size_t kMaxOutput = 1 << 20;

/// Runs argv[0] (looked up on PATH if it has no '/') with the arguments argv[1…], standard
/// input /dev/null, waits for it and returns its exit status and combined output. Throws
/// std::runtime_error naming the program if it cannot be started (not found, not executable)
/// or if argv is empty; the child is always waited for, even if reading its output throws.
ProcessResult run_process(const std::vector<std::string>& argv);

/// The command as a person would type it, for messages: arguments with spaces or quotes are
/// shown in single quotes. Never executed.
std::string command_line(const std::vector<std::string>& argv);

}  // namespace stride::platform

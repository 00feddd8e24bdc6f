#include <stride/platform/process.hpp>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>
#include <stdexcept>

extern char** environ;

namespace stride::platform {

namespace {

// Closes a file descriptor when it goes out of scope.
struct Descriptor {
  int fd = -1;
  ~Descriptor() { reset(); }
  void reset() {
    if (fd >= 0) ::close(fd);
    fd = -1;
  }
};

[[noreturn]] void fail(const std::vector<std::string>& argv, const char* what, int error) {
  throw std::runtime_error("cannot start " + command_line(argv) + ": " + what + ": " + std::strerror(error));
}

// A started child, waited for exactly once: by wait(), or when it goes out of scope.
class Child {
 public:
  explicit Child(pid_t pid) : pid_(pid) {}
  ~Child() {
    if (pid_ > 0) (void)wait();
  }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;
  /// The wait status, or -1 with errno set.
  int wait() {
    int status = 0;
    pid_t done;
    while ((done = ::waitpid(pid_, &status, 0)) < 0 && errno == EINTR) {
    }
    pid_ = 0;
    return done < 0 ? -1 : status;
  }

 private:
  pid_t pid_;
};

}  // namespace

ProcessResult run_process(const std::vector<std::string>& argv) {
  if (argv.empty() || argv.front().empty()) throw std::runtime_error("run_process: no program given");
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);

  int ends[2];
  if (::pipe2(ends, O_CLOEXEC) != 0) fail(argv, "pipe", errno);
  Descriptor read_end{ends[0]}, write_end{ends[1]};

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, write_end.fd, STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions, write_end.fd, STDERR_FILENO);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  pid_t pid = 0;
  const int spawned = ::posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  // glibc (2.24 on) reports a failed exec here, as the errno of the exec.
  if (spawned != 0) fail(argv, "posix_spawnp", spawned);
  Child child(pid);
  write_end.reset();  // the child holds the only write end now: EOF when it exits

  ProcessResult result;
  std::array<char, 4096> buffer;
  std::size_t dropped = 0;
  for (;;) {
    const ssize_t n = ::read(read_end.fd, buffer.data(), buffer.size());
    if (n > 0) {
      const std::size_t keep = std::min(static_cast<std::size_t>(n), kMaxOutput - result.output.size());
      result.output.append(buffer.data(), keep);
      dropped += static_cast<std::size_t>(n) - keep;
    } else if (n == 0 || errno != EINTR) {
      break;
    }
  }
  if (dropped > 0) result.output += "\n[" + std::to_string(dropped) + " more bytes of output dropped]\n";
  const int status = child.wait();
  if (status < 0)
    throw std::runtime_error("waiting for " + command_line(argv) + " failed: " + std::strerror(errno));
  if (WIFEXITED(status)) {
    result.exit_status = WEXITSTATUS(status);
  } else if (WIFSIGNALED(status)) {
    result.signal = WTERMSIG(status);
  }
  return result;
}

std::string command_line(const std::vector<std::string>& argv) {
  std::string line;
  for (const std::string& a : argv) {
    if (!line.empty()) line += ' ';
    if (!a.empty() && a.find_first_of(" \t\n'\"\\$`;&|<>()*?[]#~") == std::string::npos) {
      line += a;
      continue;
    }
    line += '\'';
    for (char c : a) line += c == '\'' ? std::string("'\\''") : std::string(1, c);
    line += '\'';
  }
  return line;
}

}  // namespace stride::platform

#include <stride/apps/progress.hpp>

#include <unistd.h>

#include <cstdio>

namespace stride::apps {

namespace {

std::string number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", v);
  return text;
}

}  // namespace

Progress::Progress(std::string label, double total, std::string unit, std::ostream& out)
    : label_(std::move(label)), unit_(std::move(unit)), total_(total), out_(out),
      terminal_(&out == &std::cerr && ::isatty(STDERR_FILENO) == 1), start_(Clock::now()), last_shown_(start_) {}

void Progress::update(double done) {
  if (terminal_) {
    const Clock::time_point now = Clock::now();
    if (now - start_ < std::chrono::seconds(1) || now - last_shown_ < std::chrono::milliseconds(500)) return;
    last_shown_ = now;
    out_ << '\r';
    print(done);
    out_ << std::flush;
    line_open_ = true;
    return;
  }
  if (!(total_ > 0) || next_tenth_ > 10 || done < total_ * next_tenth_ / 10.0 - 1e-9) return;
  while (next_tenth_ <= 10 && done >= total_ * next_tenth_ / 10.0 - 1e-9) ++next_tenth_;
  print(done);
  out_ << std::endl;
}

void Progress::finish() {
  if (line_open_) out_ << '\n' << std::flush;
  line_open_ = false;
}

void Progress::print(double done) {
  out_ << label_ << ' ' << number(done) << " / " << number(total_) << unit_;
  // The time left at the pace so far.
  const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
  if (done > 0 && done < total_ && elapsed >= 1.0) {
    char text[48];
    std::snprintf(text, sizeof text, ", %.0f s elapsed, about %.0f s left", elapsed, elapsed * (total_ - done) / done);
    out_ << text;
  }
}

}  // namespace stride::apps

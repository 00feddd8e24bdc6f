#pragma once
// Progress of a long run on standard error. On a terminal, one line rewritten in place ('\r'),
// at most twice a second and only once the run has taken a second. In a log (not a terminal),
// a line of its own at each tenth of the run, so the log shows how far it got and never a '\r'.
// Once a second has passed, each line also tells the time elapsed and an estimate of the time left.
#include <chrono>
#include <iostream>
#include <string>

namespace stride::apps {

class Progress {
 public:
  /// `label` starts every line ("stride run: stairs"); `total` and `unit` describe the end
  /// ("20", " s" gives "t = 2 / 20 s").
  Progress(std::string label, double total, std::string unit, std::ostream& out = std::cerr);
  ~Progress() { finish(); }
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  /// How far the run is, in the unit of `total`.
  void update(double done);
  /// Ends a line rewritten in place (called by the destructor).
  void finish();

 private:
  void print(double done);

  using Clock = std::chrono::steady_clock;
  std::string label_, unit_;
  double total_;
  std::ostream& out_;
  bool terminal_;
  Clock::time_point start_, last_shown_;
  bool line_open_ = false;   // a '\r' line is on the terminal
  int next_tenth_ = 1;       // log: the next tenth of the run to report
};

}  // namespace stride::apps

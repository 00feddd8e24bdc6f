#pragma once
// The files of a walking run (`stride run`): DIR/trajectory.csv (one row per control sample)
// and DIR/summary.json (the robot's dimensions and the metrics of closed_loop.hpp). Columns
// and keys are documented in scenarios/README.md.
#include <filesystem>
#include <fstream>

#include "walking/closed_loop.hpp"
#include "walking/push_envelope.hpp"
#include "walking/scenario.hpp"

namespace stride::walking {

/// trajectory.csv written as the run goes (simulate_walk's on_sample): the header when opened,
/// each sample's row flushed as it comes, so that an interrupted run keeps what it computed.
class TrajectoryWriter {
 public:
  /// Opens (truncates) `file`; throws std::runtime_error naming it if it cannot be written.
  explicit TrajectoryWriter(const std::filesystem::path& file);
  void write(const WalkSample& sample);
  /// Throws std::runtime_error if any write failed (a full disk).
  void close();

 private:
  std::filesystem::path file_;
  std::ofstream out_;
};

/// Writes DIR/summary.json (DIR must exist; with a `push_envelope` section when `envelope` is
/// given); throws std::runtime_error naming the path on failure.
void write_walk_summary(const std::filesystem::path& dir, const Scenario& scenario,
                        const WalkResult& result, const PushEnvelope* envelope = nullptr);

}  // namespace stride::walking

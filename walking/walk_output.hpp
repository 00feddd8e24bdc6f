#pragma once
// The files of a walking run (`stride run`): DIR/trajectory.csv (one row per control sample)
// and DIR/summary.json (the robot's dimensions and the metrics of closed_loop.hpp). Columns
// and keys are documented in scenarios/README.md.
#include <filesystem>

#include <stride/walking/csv_file.hpp>

#include <stride/walking/closed_loop.hpp>
#include <stride/walking/multibody_truth.hpp>
#include <stride/walking/push_envelope.hpp>
#include <stride/walking/scenario.hpp>

namespace stride::walking {

/// trajectory.csv, written as the run goes (simulate_walk's on_sample): opened with its header,
/// then write_row per sample.
CsvFile open_trajectory(const std::filesystem::path& file);
void write_row(CsvFile& trajectory, const WalkSample& sample);

/// Writes DIR/summary.json (DIR must exist; with a `push_envelope` section when `envelope` is
/// given, a `multibody` one when `truth` is); throws std::runtime_error naming the path on failure.
void write_walk_summary(const std::filesystem::path& dir, const Scenario& scenario,
                        const WalkResult& result, const PushEnvelope* envelope = nullptr,
                        const TruthSummary* truth = nullptr);

}  // namespace stride::walking

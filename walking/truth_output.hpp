#pragma once
// The multibody truth of a walking run as files (`stride run --multibody`, issue 17):
// DIR/multibody.csv, one row per truth sample (multibody_truth.hpp), and the summary's
// `multibody` section. Columns and keys are documented in scenarios/README.md.
#include <filesystem>

#include <nlohmann/json_fwd.hpp>

#include <stride/walking/multibody_truth.hpp>

namespace stride::walking {

/// Writes the samples; throws std::runtime_error naming the file if it cannot be written.
void write_truth_csv(const std::filesystem::path& file, const MultibodyTruth& truth);

/// The summary's numbers (NaN as null).
nlohmann::json truth_summary_json(const TruthSummary& summary);

}  // namespace stride::walking

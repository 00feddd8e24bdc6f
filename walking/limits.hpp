#pragma once
// Sizes stride refuses before allocating anything (scenario validation names the key): a
// horizon's dense condensed QP grows with its samples squared, a run's recorded trajectory with
// its samples. Far above any experiment of the thesis (horizons of 10–16 samples, runs of a few
// hundred samples); a scenario beyond them is a typing slip, not a study.
namespace stride::walking {

/// Stages of an MPC horizon (horizon.samples; a 3D scenario's horizon). At 500 the chapter-2
/// QP's matrices take about 0.5 GB.
inline constexpr int kMaxHorizonSamples = 500;

/// Samples of one closed-loop run (duration / sample time; 3D: footsteps × samples per step ×
/// plant_substeps rows).
inline constexpr double kMaxRunSamples = 1e6;

}  // namespace stride::walking

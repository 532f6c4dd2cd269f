#pragma once
/// \file The warnings of a run: the engine's, and the loop's judgement of what it measured.

#include <vector>

#include "model/run_summary.h"

namespace tocsim::sim {

/// Slip above this (m/s) is worth a warning: rolling without slip keeps it near 1e-4 m/s.
inline constexpr double kSlipWarning_mps = 0.01;

/// The run's warnings: the rigid report's, in the order they arose, then "slip" when a wheel
/// slipped by more than kSlipWarning_mps (the torque is above what friction transmits, so the
/// paper's no-slip model does not hold).
std::vector<model::Warning> RunWarnings(const model::RunSummary& summary);

}  // namespace tocsim::sim

#pragma once
/// \file The built-in laws, one row each: the factory, how the law's gains resolve and the rate a
/// formation's tracker may assume of it. Adding a law is its own file, a row here
/// (law_table.cpp) and its name in model/law.h (which the world reader and the plots read
/// without linking the laws).

#include <memory>
#include <string_view>

#include "control/controller.h"
#include "model/law.h"
#include "model/world_spec.h"

namespace tocsim::control {

/// The gains a run uses once "auto" is resolved (ALGORITHM.md sections 4 and 7).
struct ResolvedGains {
  double gain = 1.0;
  double alpha_max = 1.0;  ///< +inf for `alpha_max: inf`; 1 for a law whose alpha is fixed
};

/// How fast a law's own error dies out, as a formation's tracker sees it (ALGORITHM.md 9).
enum class InnerRate {
  kGain,               ///< k: alpha fixed at 1 (the baseline)
  kGainTimesAlphaMax,  ///< k alpha_max (the time-optimal laws)
  kDeadbeat,           ///< 1 / dt: the law lands in a tick as far as the tracker can tell
};

struct LawRow {
  model::Law id;
  std::unique_ptr<Controller> (*make)(const ControlSetup& setup);
  bool alpha_fixed;  ///< alpha = 1 on every tick, whatever controller.alpha_max says
  InnerRate inner_rate;
};

/// The row of the built-in law `name`, or nullptr (a plugin's name, a typo).
const LawRow* FindLawRow(std::string_view name);

/// The world's gain k (`auto`: the no-overshoot gain) and cap alpha_max for its law.
ResolvedGains ResolveGains(const model::World& world);

/// The inner law's rate for the formation's auto bandwidth (1/s): k, k alpha_max or 1 / dt as the
/// law's row says, at most 1 / dt; 1 / dt for a plugin.
double InnerRateOf(const model::World& world, const ResolvedGains& gains);

}  // namespace tocsim::control

#pragma once
/// \file Checks on a compiled world that need the robot's parameters: values the file could hold
/// (finite numbers) that would still overflow once the run starts. Bad input, caught before the
/// run.

#include "core/diagnostic.h"
#include "model/world_spec.h"

namespace tocsim::io {

/// The farthest a robot may start from the origin (m): beyond it double precision loses the
/// millimetres the contact and the trace need, and a grid spacing of 1e308 overflows to inf.
inline constexpr double kMaxStartDistance_m = 1e6;

/// Fails when a robot's start position is beyond kMaxStartDistance_m, or an initial or reference
/// wheel speed (from v, omega and the URDF's r, b) is not finite.
core::Status CheckWorldScales(const model::World& world);

/// Fails unless duration is a whole number of ticks of dt (within rounding): otherwise the run
/// would silently last a different time. `file`, `line` and `key` locate the value.
core::Status CheckWholeTicks(double duration_s, double dt_s, const std::string& file, int line,
                             const std::string& key);

}  // namespace tocsim::io

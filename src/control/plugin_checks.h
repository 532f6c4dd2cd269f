#pragma once
/// \file What a plugin returns is checked before anything uses it (the clamp, the trace).

#include <optional>
#include <span>
#include <string>

namespace tocsim::control {

/// A value a plugin returned that nothing may use, and the robot it was for.
struct BadPluginValue {
  std::string text;
  int robot = -1;
};

/// Nothing when every torque (2n, tauR0, tauL0, ...) and every alpha (n) is finite; otherwise the
/// first bad value, named by robot, wheel and tick: "returned tauR = inf for robot 1 at tick 10
/// (t = 0.01 s)". `dt_s` turns t into the tick number.
std::optional<BadPluginValue> CheckPluginOutput(std::span<const double> tau_flat,
                                                std::span<const double> alpha, double t_s,
                                                double dt_s);

/// "tick 10 (t = 0.01 s)".
std::string TickText(double t_s, double dt_s);

}  // namespace tocsim::control

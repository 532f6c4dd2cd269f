#pragma once
/// \file The trace columns: one table (name, unit, getter) in file order, used by trace.csv's
/// writer and reader and by the API's in-memory trace, so they cannot spell or order a column
/// differently.

#include <array>
#include <cstddef>
#include <string_view>

#include "model/tick_view.h"

namespace tocsim::model {

enum class TraceColumn {
  kT,
  kRobot,
  kX,
  kY,
  kYaw,
  kV,
  kOmega,
  kWR,
  kWL,
  kTauR,
  kTauL,
  kAlpha,
  kAR,
  kAL,
  kZ,
  kRoll,
  kPitch,
  kSlipR,
  kSlipL
};

struct TraceColumnInfo {
  TraceColumn column;
  std::string_view name;  ///< the header name in trace.csv
  std::string_view unit;  ///< SI unit; "" for the robot index
  /// Every trace reader needs it (z, roll and pitch came later; slip only some engines report).
  bool required;
  /// Only in traces of engines that report slip (Bullet).
  bool slip_only;
  /// The value for robot `i` of the tick (an index for kRobot, written as an integer).
  double (*get)(const TickView& view, std::size_t i);
};

/// The columns in file order: t, robot, pose and velocities, wheel speeds, torques after the clamp,
/// alpha, wheel accelerations, height and tilt, then the slip columns (see README, trace.csv).
inline constexpr std::array<TraceColumnInfo, 19> kTraceColumns = {{
    {TraceColumn::kT, "t", "s", true, false, [](const TickView& v, std::size_t) { return v.t_s; }},
    {TraceColumn::kRobot, "robot", "", true, false,
     [](const TickView&, std::size_t i) { return static_cast<double>(i); }},
    {TraceColumn::kX, "x", "m", true, false,
     [](const TickView& v, std::size_t i) { return v.robots[i].x_m; }},
    {TraceColumn::kY, "y", "m", true, false,
     [](const TickView& v, std::size_t i) { return v.robots[i].y_m; }},
    {TraceColumn::kYaw, "yaw", "rad", true, false,
     [](const TickView& v, std::size_t i) { return v.robots[i].yaw_rad; }},
    {TraceColumn::kV, "v", "m/s", true, false,
     [](const TickView& v, std::size_t i) { return v.robots[i].v_mps; }},
    {TraceColumn::kOmega, "omega", "rad/s", true, false,
     [](const TickView& v, std::size_t i) { return v.robots[i].omega_radps; }},
    {TraceColumn::kWR, "wR", "rad/s", true, false,
     [](const TickView& v, std::size_t i) { return v.robots[i].q[0]; }},
    {TraceColumn::kWL, "wL", "rad/s", true, false,
     [](const TickView& v, std::size_t i) { return v.robots[i].q[1]; }},
    {TraceColumn::kTauR, "tauR", "N m", true, false,
     [](const TickView& v, std::size_t i) { return v.tau[i][0]; }},
    {TraceColumn::kTauL, "tauL", "N m", true, false,
     [](const TickView& v, std::size_t i) { return v.tau[i][1]; }},
    {TraceColumn::kAlpha, "alpha", "", true, false,
     [](const TickView& v, std::size_t i) { return v.alpha[i]; }},
    {TraceColumn::kAR, "aR", "rad/s^2", true, false,
     [](const TickView& v, std::size_t i) { return v.accel[i][0]; }},
    {TraceColumn::kAL, "aL", "rad/s^2", true, false,
     [](const TickView& v, std::size_t i) { return v.accel[i][1]; }},
    {TraceColumn::kZ, "z", "m", false, false,
     [](const TickView& v, std::size_t i) { return v.robots[i].z_m; }},
    {TraceColumn::kRoll, "roll", "rad", false, false,
     [](const TickView& v, std::size_t i) { return v.robots[i].roll_rad; }},
    {TraceColumn::kPitch, "pitch", "rad", false, false,
     [](const TickView& v, std::size_t i) { return v.robots[i].pitch_rad; }},
    {TraceColumn::kSlipR, "slipR", "m/s", false, true,
     [](const TickView& v, std::size_t i) { return v.robots[i].slip_mps[0]; }},
    {TraceColumn::kSlipL, "slipL", "m/s", false, true,
     [](const TickView& v, std::size_t i) { return v.robots[i].slip_mps[1]; }},
}};

/// How many leading columns of kTraceColumns a trace has (the slip columns come last).
constexpr std::size_t TraceColumnCount(bool with_slip) {
  std::size_t count = 0;
  for (const TraceColumnInfo& c : kTraceColumns) count += (with_slip || !c.slip_only) ? 1 : 0;
  return count;
}

/// The table row of `column`.
constexpr const TraceColumnInfo& Info(TraceColumn column) {
  return kTraceColumns[static_cast<std::size_t>(column)];
}

// the table is in enum order, and the slip columns come last
static_assert([] {
  for (std::size_t k = 0; k < kTraceColumns.size(); ++k) {
    if (static_cast<std::size_t>(kTraceColumns[k].column) != k) return false;
    if (k + 1 < kTraceColumns.size() && kTraceColumns[k].slip_only &&
        !kTraceColumns[k + 1].slip_only)
      return false;
  }
  return true;
}());

}  // namespace tocsim::model

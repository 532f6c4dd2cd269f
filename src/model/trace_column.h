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
  kSlipL,
  kSx,
  kSy,
  kSyaw,
  kWRRef,
  kWLRef
};

struct TraceColumnInfo {
  TraceColumn column;
  std::string_view name;  ///< the header name in trace.csv
  std::string_view unit;  ///< SI unit; "" for the robot index
  /// Every trace reader needs it (z, roll and pitch came later; slip only some engines report).
  bool required;
  /// Only in traces of engines that report slip (Bullet).
  bool slip_only;
  /// Only in traces of runs with a formation (ALGORITHM.md section 9).
  bool formation_only;
  /// The value for robot `i` of the tick (an index for kRobot, written as an integer).
  double (*get)(const TickView& view, std::size_t i);
};

/// The columns in file order: t, robot, pose and velocities, wheel speeds, torques after the clamp,
/// alpha, wheel accelerations, height and tilt, then the slip columns (see README, trace.csv).
inline constexpr std::array<TraceColumnInfo, 24> kTraceColumns = {{
    {TraceColumn::kT, "t", "s", true, false, false,
     [](const TickView& v, std::size_t) { return v.t_s; }},
    {TraceColumn::kRobot, "robot", "", true, false, false,
     [](const TickView&, std::size_t i) { return static_cast<double>(i); }},
    {TraceColumn::kX, "x", "m", true, false, false,
     [](const TickView& v, std::size_t i) { return v.robots[i].x_m; }},
    {TraceColumn::kY, "y", "m", true, false, false,
     [](const TickView& v, std::size_t i) { return v.robots[i].y_m; }},
    {TraceColumn::kYaw, "yaw", "rad", true, false, false,
     [](const TickView& v, std::size_t i) { return v.robots[i].yaw_rad; }},
    {TraceColumn::kV, "v", "m/s", true, false, false,
     [](const TickView& v, std::size_t i) { return v.robots[i].v_mps; }},
    {TraceColumn::kOmega, "omega", "rad/s", true, false, false,
     [](const TickView& v, std::size_t i) { return v.robots[i].omega_radps; }},
    {TraceColumn::kWR, "wR", "rad/s", true, false, false,
     [](const TickView& v, std::size_t i) { return v.robots[i].q[0]; }},
    {TraceColumn::kWL, "wL", "rad/s", true, false, false,
     [](const TickView& v, std::size_t i) { return v.robots[i].q[1]; }},
    {TraceColumn::kTauR, "tauR", "N m", true, false, false,
     [](const TickView& v, std::size_t i) { return v.tau[i][0]; }},
    {TraceColumn::kTauL, "tauL", "N m", true, false, false,
     [](const TickView& v, std::size_t i) { return v.tau[i][1]; }},
    {TraceColumn::kAlpha, "alpha", "", true, false, false,
     [](const TickView& v, std::size_t i) { return v.alpha[i]; }},
    {TraceColumn::kAR, "aR", "rad/s^2", true, false, false,
     [](const TickView& v, std::size_t i) { return v.accel[i][0]; }},
    {TraceColumn::kAL, "aL", "rad/s^2", true, false, false,
     [](const TickView& v, std::size_t i) { return v.accel[i][1]; }},
    {TraceColumn::kZ, "z", "m", false, false, false,
     [](const TickView& v, std::size_t i) { return v.robots[i].z_m; }},
    {TraceColumn::kRoll, "roll", "rad", false, false, false,
     [](const TickView& v, std::size_t i) { return v.robots[i].roll_rad; }},
    {TraceColumn::kPitch, "pitch", "rad", false, false, false,
     [](const TickView& v, std::size_t i) { return v.robots[i].pitch_rad; }},
    {TraceColumn::kSlipR, "slipR", "m/s", false, true, false,
     [](const TickView& v, std::size_t i) { return v.robots[i].slip_mps[0]; }},
    {TraceColumn::kSlipL, "slipL", "m/s", false, true, false,
     [](const TickView& v, std::size_t i) { return v.robots[i].slip_mps[1]; }},
    {TraceColumn::kSx, "sx", "m", false, false, true,
     [](const TickView& v, std::size_t i) { return v.slots[i].x_m; }},
    {TraceColumn::kSy, "sy", "m", false, false, true,
     [](const TickView& v, std::size_t i) { return v.slots[i].y_m; }},
    {TraceColumn::kSyaw, "syaw", "rad", false, false, true,
     [](const TickView& v, std::size_t i) { return v.slots[i].yaw_rad; }},
    {TraceColumn::kWRRef, "wR_ref", "rad/s", false, false, true,
     [](const TickView& v, std::size_t i) { return v.q_ref[i][0]; }},
    {TraceColumn::kWLRef, "wL_ref", "rad/s", false, false, true,
     [](const TickView& v, std::size_t i) { return v.q_ref[i][1]; }},
}};

/// How many leading columns of kTraceColumns a trace without a formation has (the slip columns
/// come after the others, the formation columns last).
constexpr std::size_t TraceColumnCount(bool with_slip) {
  std::size_t count = 0;
  for (const TraceColumnInfo& c : kTraceColumns) {
    count += !c.formation_only && (with_slip || !c.slip_only) ? 1 : 0;
  }
  return count;
}

/// Whether column `c` is in a trace with or without slip and formation columns.
constexpr bool InTrace(const TraceColumnInfo& c, bool with_slip, bool with_formation) {
  return (with_slip || !c.slip_only) && (with_formation || !c.formation_only);
}

/// The table row of `column`.
constexpr const TraceColumnInfo& Info(TraceColumn column) {
  return kTraceColumns[static_cast<std::size_t>(column)];
}

// the table is in enum order: the always-there columns, then the slip ones, then the formation's
static_assert([] {
  auto rank = [](const TraceColumnInfo& c) { return c.formation_only ? 2 : c.slip_only ? 1 : 0; };
  for (std::size_t k = 0; k < kTraceColumns.size(); ++k) {
    if (static_cast<std::size_t>(kTraceColumns[k].column) != k) return false;
    if (k + 1 < kTraceColumns.size() && rank(kTraceColumns[k]) > rank(kTraceColumns[k + 1]))
      return false;
  }
  return true;
}());

}  // namespace tocsim::model

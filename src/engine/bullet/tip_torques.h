#pragma once
/// \file The stop reason that names the physics, with the closed-form onset torques at which a
/// robot on casters starts to pitch (model/tip_onsets.h), private to the Bullet engine; no Bullet
/// types.

#include <string>

#include "model/rigid_report.h"
#include "model/tip_onsets.h"

namespace tocsim::engine {

// the closed forms live in the model, where the `relay` law's setup reads them too
using model::ComputeTipTorques;
using model::MassInBase;
using model::TipTorques;
using model::WholeRobotMass;

/// What a robot looks like when it fails the engine's check.
struct StopState {
  bool finite = true;
  bool tilted = false;           ///< pitched or rolled past the stop angle
  bool touches_anything = true;  ///< some contact (ground or robot) in the last step
  double roll_rad = 0.0, pitch_rad = 0.0, z_m = 0.0;
  double speed_mps = 0.0;           ///< the base's linear speed
  bool joint_speed_capped = false;  ///< some joint at Bullet's cap (bullet.max_joint_speed)
  double tau_sum_Nm = 0.0;          ///< tauR + tauL held over the last tick (> 0 drives forward)
};

/// A base this far from the ground (m), or this fast (m/s), has not tipped or been launched: the
/// step exploded.
inline constexpr double kExplodedHeight_m = 1.0e3;
inline constexpr double kExplodedSpeed_mps = 1.0e3;

/// The kind of stop and its remedy, by what the state says first: non-finite or exploded
/// (unstable), then the tilt (wheelie, nose-dive, tipped: a tilted robot whose wheels hop is still
/// tilted), then no contact (airborne). `what`: the check that failed ("tilt 31 deg > 30 deg").
model::Anomaly ClassifyStop(const StopState& s, const TipTorques& tips, const std::string& what);

/// The one-time warning when a robot first pitches or rolls past the warning angle.
std::string TiltWarning(int robot, double t_s, double roll_rad, double pitch_rad,
                        const TipTorques& tips);

}  // namespace tocsim::engine

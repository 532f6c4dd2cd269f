#pragma once
/// \file Closed forms for the wheel torques at which a diff-drive robot on casters starts to pitch,
/// and the stop reason that names the physics (private to the Bullet engine; no Bullet types).
///
/// Planar model in the base frame B (x forward, wheels' contact at x = 0), whole robot of mass M
/// with centre of mass at x_c and height z_c above the ground, wheel radius R and spin inertia Iw,
/// casters (point supports) at x_k. Moments about a ground point, with the wheels rolling at
/// acceleration a = 2 tau / (M R + 2 Iw / R) (tau per wheel):
///   a support on the same side as the centre of mass unloads at a = M g x_c / (M z_c + 2 Iw / R),
///   i.e. tau = M g x_c (M R + 2 Iw / R) / (2 (M z_c + 2 Iw / R));
///   the wheels lift, pivoting about support k, when the motor torque beats the weight's moment
///   about it: 2 tau = M g (x_c - x_k) (with the wheels slipping, the only way they can unload).
/// Pioneer (rear caster at -0.2 m): braking tau = -1.2155 N m lifts the caster (nose-dive), and
/// tau = +6.945 N m lifts the wheels about the caster (wheelie).

#include <optional>
#include <string>

#include "model/diff_drive_params.h"
#include "model/rigid_report.h"
#include "model/robot_description.h"

namespace tocsim::engine {

/// The whole robot's mass properties in its base frame, from the URDF links.
struct MassInBase {
  double mass_kg = 0.0;
  double x_m = 0.0;         ///< centre of mass, forward of the axle midpoint
  double z_ground_m = 0.0;  ///< centre of mass above the ground at rest
};
MassInBase WholeRobotMass(const model::RobotDescription& robot, double rest_height_m);

/// Onset torques per wheel (N m, magnitudes) for one robot; nullopt where no caster makes the
/// pitch possible that way.
struct TipTorques {
  std::optional<double> wheelie_Nm;    ///< forward drive torque that lifts the nose
  std::optional<double> nose_dive_Nm;  ///< backward (braking) torque that lifts the tail
};

/// `rear_support_x_m` / `front_support_x_m`: the casters' ground contacts in B behind / ahead of
/// the wheels at rest (nullopt: none).
TipTorques ComputeTipTorques(const MassInBase& m, const model::DiffDriveParams& p,
                             std::optional<double> rear_support_x_m,
                             std::optional<double> front_support_x_m);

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

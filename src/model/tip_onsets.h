#pragma once
/// \file Closed forms for the wheel torques at which a diff-drive robot on casters starts to pitch
/// (the support statics of docs/ALGORITHM.md section 8, step 5), from the robot description alone:
/// what the rigid-body engine's stop messages quote and what the `relay` law stays under.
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

#include "model/diff_drive_params.h"
#include "model/robot_description.h"

namespace tocsim::model {

/// The whole robot's mass properties in its base frame, from the URDF links.
struct MassInBase {
  double mass_kg = 0.0;
  double x_m = 0.0;         ///< centre of mass, forward of the axle midpoint
  double z_ground_m = 0.0;  ///< centre of mass above the ground at rest
};
/// `rest_height_m`: the base origin above the ground at rest (RobotDescription::BaseRestHeight).
MassInBase WholeRobotMass(const RobotDescription& robot, double rest_height_m);

/// Onset torques per wheel (N m, magnitudes) for one robot; nullopt where no caster makes the
/// pitch possible that way.
struct TipTorques {
  std::optional<double> wheelie_Nm;    ///< forward drive torque that lifts the nose
  std::optional<double> nose_dive_Nm;  ///< backward (braking) torque that lifts the tail
};

/// `rear_support_x_m` / `front_support_x_m`: the casters' ground contacts in B behind / ahead of
/// the wheels at rest (nullopt: none).
TipTorques ComputeTipTorques(const MassInBase& m, const DiffDriveParams& p,
                             std::optional<double> rear_support_x_m,
                             std::optional<double> front_support_x_m);

/// Where the robot's other links touch flat ground at rest, in B: the rearmost support behind the
/// axle and the foremost ahead of it (nullopt: none on that side). A collision shape touches when
/// its lowest point is within kSupportContact_m of the ground with the wheels resting on it; a
/// sphere touches at its centre's x, a box at its lowest corners, a cylinder at its rims' lowest
/// points. The wheels' own links are not supports.
struct GroundSupports {
  std::optional<double> rear_x_m;
  std::optional<double> front_x_m;
};
inline constexpr double kSupportContact_m = 1.0e-3;
/// `pitch_rad`: the robot pitched about its axle by a rotation of that angle about B's y axis
/// (RestPitch), the supports' x then taken in B.
GroundSupports FindGroundSupports(const RobotDescription& robot, double wheel_radius_m,
                                  double pitch_rad = 0.0);

/// B's rotation about its axle (about B's y axis, the engines' pose convention) at which `robot`
/// rests when its wheels are `wheel_radius_scale` times the URDF's `urdf_radius_m` (a
/// heterogeneous team, README): the support on the centre of mass's side of the axle (the one
/// farthest from it) as high above the ground as on the URDF's wheels. Wider wheels lift the
/// casters and the robot tips onto them; narrower ones press them down and it tips off them.
/// Exactly 0 for the URDF's wheels, or for a robot with no support on that side.
double RestPitch(const RobotDescription& robot, double urdf_radius_m, double wheel_radius_scale);

/// The pose of B in the frame of the ground under the base origin, with the wheels resting on
/// the ground (radius wheel_radius_m) and B pitched by `pitch_rad` about the axle: the level pose
/// (a translation up by BaseRestHeight) when pitch_rad is 0.
Eigen::Isometry3d RestingBase(const RobotDescription& robot, double wheel_radius_m,
                              double pitch_rad);

/// The onsets of `robot` from its description alone: its mass, its supports at rest and `params`
/// (r, Iw). The rigid-body engine settles the robot and takes the supports from its contacts;
/// for casters that are spheres (the shipped robots) both give the same x.
TipTorques TipOnsets(const RobotDescription& robot, const DiffDriveParams& params,
                     double pitch_rad = 0.0);

}  // namespace tocsim::model

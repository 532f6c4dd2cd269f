#pragma once
/// \file The traction-aware bound: how fast a robot on casters can change its forward speed when
/// each driven wheel's ground force is capped at mu times its load, and that load moves onto or off
/// the casters as the robot accelerates (private to the Bullet engine; no Bullet types).
///
/// Planar model in the base frame B, as tip_torques.h: whole robot of mass M, centre of mass at
/// x_c and height z_c above the ground, wheels' contact at x = 0, frictionless point casters at
/// x_k, the chassis not pitching. Both wheels carry torque T (one sign), the ground pushes them
/// with F in all. Moments about the wheels' contact line (y-component, + nose down):
///   sum_k x_k N_k = M g x_c - H,   H = M z_c a + 2 Iw alpha,   M a = F,   N_w = M g - sum_k N_k,
/// with alpha the wheels' spin acceleration: a / R rolling, (T - F R / 2) / Iw slipping (then
/// F = mu N_w against the slip). Rolling needs |F| <= mu N_w, staying upright N_w, N_k >= 0.
/// With one caster the loads are statically determinate and the bound is exact for that model;
/// with two the rest loads are the engine's measurement and the moment H is carried by the caster
/// the load moves toward, taken off the wheels: a guide, not a bound.
///
/// Pioneer from rest to 0.5 m/s, mu = 1, enough torque: the wheels roll at the traction limit
/// a = mu M g (1 - x_c / x_k) / (M + mu (M z_c + 2 Iw / R) / |x_k|) = 4.29 m/s^2, 0.1165 s.

#include <optional>

#include "engine/bullet/tip_torques.h"
#include "model/diff_drive_params.h"

namespace tocsim::engine {

/// What the traction model needs of one robot.
struct TractionModel {
  MassInBase mass;
  double r_m = 0.0, Iw_kgm2 = 0.0;
  double mu = 1.0;            ///< the driven wheels' friction (the smaller of the two)
  double rest_wheel_N = 0.0;  ///< both driven wheels' load at rest (measured)
  std::optional<double> rear_x_m, front_x_m;  ///< the casters' ground contacts in B
  double tau_max_Nm = 0.0;                    ///< per wheel
};

/// The largest forward (direction > 0) or backward (< 0) chassis acceleration magnitude (m/s^2)
/// over every wheel torque |T| <= tau_max, rolling or slipping, that keeps every support loaded.
double MaxTractionAccel(const TractionModel& m, int direction);

/// The least time (s) to change the forward speed by dv (m/s): |dv| / MaxTractionAccel.
double TractionTime(const TractionModel& m, double dv_mps);

}  // namespace tocsim::engine

#pragma once
/// \file The paper's per-robot parameters (ALGORITHM.md section 1) and their derivation from the
/// robot description.

#include <Eigen/Core>

#include "core/diagnostic.h"
#include "model/robot_description.h"

namespace tocsim::model {

/// Mass, yaw inertia and wheel geometry of one diff-drive robot (SI units).
struct DiffDriveParams {
  double m_kg = 0.0;     ///< total mass, all links
  double J_kgm2 = 0.0;   ///< yaw inertia about the vertical through the axle midpoint
  double r_m = 0.0;      ///< wheel radius
  double b_m = 0.0;      ///< HALF the wheel separation (ALGORITHM.md section 1)
  double Iw_kgm2 = 0.0;  ///< one wheel's spin inertia about its axle

  // The model's choice of adding Iw to c1 is the world's model.wheel_inertia
  // (WorldSpec::wheel_inertia), its one place; callers pass it. The default is the paper's
  // eq. 10, without Iw.

  /// c1 = r^2 m / 4 + r^2 J / (4 b^2) (+ Iw when wheel_inertia: ALGORITHM.md section 1
  /// refinement) (paper eq. 10).
  double c1(bool wheel_inertia = false) const;
  /// c2 = r^2 m / 4 - r^2 J / (4 b^2) (paper eq. 10); Iw does not enter it.
  double c2() const;
  /// tau = C qdot (paper eq. 10).
  Eigen::Matrix2d C(bool wheel_inertia = false) const;
  /// C^-1, exact for the symmetric 2x2 form.
  Eigen::Matrix2d Cinv(bool wheel_inertia = false) const;

  /// Wheel speeds [wR, wL] (rad/s) for body velocities v (m/s), omega (rad/s) (eqs. 3, 4).
  Eigen::Vector2d WheelSpeeds(double v, double omega) const;
  /// Forward speed v (m/s) from wheel speeds (eq. 5).
  double V(const Eigen::Vector2d& q) const { return r_m * (q[0] + q[1]) / 2.0; }
  /// Yaw rate omega (rad/s) from wheel speeds (eq. 6).
  double Omega(const Eigen::Vector2d& q) const { return r_m * (q[0] - q[1]) / (2.0 * b_m); }

  /// The parameters of this robot with every link's mass and inertia times `mass_scale` and the
  /// wheels' radius times `wheel_radius_scale` (their mass kept): m, J and Iw scale with the mass,
  /// r with the radius, b not at all. DeriveParams(ScaleRobot(robot, s, q)) gives the same.
  DiffDriveParams Scaled(double mass_scale, double wheel_radius_scale) const;
};

/// Derives m, J, r, b and Iw from the robot description exactly as ALGORITHM.md section 1 says.
/// Requires the wheel joints to be resolved. Fails (naming the URDF file and line) when a wheel has
/// no cylinder or sphere collision, or the wheels coincide.
core::Result<DiffDriveParams> DeriveParams(const RobotDescription& robot);

/// `robot` with every link's mass and inertia tensor times `mass_scale` (centres of mass and
/// principal axes kept) and the wheel links' cylinder and sphere shapes, collision and visual,
/// `wheel_radius_scale` times as wide (README, "Heterogeneous teams").
RobotDescription ScaleRobot(const RobotDescription& robot, double mass_scale,
                            double wheel_radius_scale);

}  // namespace tocsim::model

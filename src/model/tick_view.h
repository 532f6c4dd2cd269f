#pragma once
/// \file One robot's sampled state, and the per-tick view that the loop hands to its observers
/// (trace writer, video recorder, comparisons).

#include <cstddef>
#include <cstdint>
#include <span>

#include <Eigen/Core>

#include "model/formation_spec.h"

namespace tocsim::model {

/// Robot i's wheel-speed reference among a team's: `refs` holds one per robot (a formation's
/// q_i*), or a single one that is every robot's (q_r).
inline const Eigen::Vector2d& ReferenceOf(std::span<const Eigen::Vector2d> refs, std::size_t i) {
  return refs[refs.size() == 1 ? 0 : i];
}

/// The true state of one robot at a tick, in the world frame (z up).
struct RobotSample {
  double x_m = 0.0, y_m = 0.0, yaw_rad = 0.0;
  /// Base origin height above the ground (m), and the base's roll and pitch (rad): the pose is
  /// Rz(yaw) Ry(pitch) Rx(roll) (URDF rpy), so pitch > 0 is nose down and roll > 0 lifts the
  /// left side. The ideal model holds the rest height and zeros.
  double z_m = 0.0, roll_rad = 0.0, pitch_rad = 0.0;
  double v_mps = 0.0, omega_radps = 0.0;               ///< body velocities
  Eigen::Vector2d q = Eigen::Vector2d::Zero();         ///< true wheel speeds [wR, wL] (rad/s)
  Eigen::Vector2d slip_mps = Eigen::Vector2d::Zero();  ///< rim speed minus contact ground speed
  /// The base's angular velocity about its own lateral (y) axis (rad/s), > 0 as the nose goes
  /// down: what a gyro on the chassis reads. 0 on the ideal model.
  double pitch_rate_radps = 0.0;
};

/// Everything the loop knows at tick k (t = k dt). Torques are those held over [t, t + dt).
struct TickView {
  std::int64_t k = 0;
  double t_s = 0.0;
  std::span<const RobotSample> robots;
  std::span<const Eigen::Vector2d> tau;  ///< applied after the clamp (N m), noise excluded
  std::span<const double> alpha;
  std::span<const Eigen::Vector2d> accel;  ///< (q_k - q_{k-1}) / dt (rad/s^2); 0 at k = 0
  double error = 0.0;                      ///< E(t) on the true speeds (rad/s)
  bool converged = false;                  ///< E <= tol E0 at this tick (not yet final)
  // formation only (ALGORITHM.md section 9); empty spans and zeros without one
  std::span<const Pose2> slots{};            ///< each robot's slot s_i with its heading yaw_i*
  std::span<const Eigen::Vector2d> q_ref{};  ///< each robot's wheel-speed reference q_i* (rad/s)
  Pose2 leader{};                            ///< the virtual leader
  double formation_error = 0.0;              ///< F(t) = max_i ||p_i - s_i|| on true poses (m)
};

/// Sees every tick of a run, in order. Observers filter for themselves (log_every, frame rate).
class TickObserver {
 public:
  virtual ~TickObserver() = default;
  virtual void OnTick(const TickView& view) = 0;
};

}  // namespace tocsim::model

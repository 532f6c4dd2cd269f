#pragma once
/// \file The world's `formation` block (ALGORITHM.md section 9): a shape the team takes around a
/// virtual leader that moves with the reference twist. Read-only once the world is built.

#include <string>
#include <vector>

#include <Eigen/Core>

namespace tocsim::model {

/// A planar pose in the world frame: position (m) and heading (rad).
struct Pose2 {
  double x_m = 0.0, y_m = 0.0, yaw_rad = 0.0;
};

struct FormationSpec {
  bool enabled = false;  ///< false: no `formation` block, nothing below is used
  /// How the shape was given: "offsets" (an explicit list) or a generator's kind (line, column,
  /// wedge, circle, grid). The offsets below are always expanded, one per robot.
  std::string shape_kind = "offsets";
  double spacing_m = 0.5;  ///< generator: distance between neighbouring slots
  int columns = 0;         ///< grid generator: slots per row (0: ceil(sqrt(n)))
  /// One offset per robot [forward, left] in the leader's frame (m).
  std::vector<Eigen::Vector2d> offsets;
  Pose2 origin;  ///< the virtual leader at t = 0 (default: the first pinned robot's start pose)
  bool bandwidth_auto = true;
  double bandwidth_radps = 2.0;  ///< w_n (1/s) as written; control::ResolveFormation resolves auto
  double damping = 0.7;          ///< zeta of the tracker
  double v_min_mps = 0.05;       ///< floor on the slot speed in the gains (m/s)
  double tol_m = 0.02;           ///< settle band on F(t) (m)
  bool start_at_slots = false;   ///< `start: slots`: robots begin at their slots
};

/// The leader's pose and the reference twist in force (m/s, rad/s): what the relay passes on.
struct LeaderState {
  model::Pose2 pose;
  double v_mps = 0.0, omega_radps = 0.0;
};

/// Where a slot is and how it moves: its pose (heading yaw_i*), speed v_i* (m/s, >= 0) and turn
/// rate omega_i* (rad/s).
struct Slot {
  model::Pose2 pose;
  double v_mps = 0.0, omega_radps = 0.0;
  double cos_yaw = 1.0, sin_yaw = 0.0;  ///< of its heading yaw_i*
};

/// The angle in (-pi, pi].
double WrapAngle(double a_rad);

/// The pose after dt_s under a constant twist: an exact arc (a straight line for omega = 0),
/// written so that it stays exact as omega tends to 0.
Pose2 AdvancePose(const Pose2& p, double v_mps, double omega_radps, double dt_s);

/// How the slot at offset d moves under the twist (v_r, omega_r), constant while the twist is:
/// its speed v_i* = |(v_r - omega_r c_i, omega_r a_i)| (m/s) and its heading relative to the
/// leader's, the direction of that velocity (0 when the slot is at rest).
struct SlotMotion {
  double v_mps = 0.0;
  double heading_rad = 0.0;
  double cos_heading = 1.0, sin_heading = 0.0;
};
SlotMotion SlotMotionOf(double v_mps, double omega_radps, const Eigen::Vector2d& d);

/// Slot s_i = p_L + R(yaw_L) d of a leader moving with (v_r, omega_r): a point of the leader's
/// rigid body. Its heading is that of its velocity (the leader's when it is at rest).
Slot SlotOf(const LeaderState& leader, const Eigen::Vector2d& d);

/// The same slot from parts a team shares: cos and sin of the leader's yaw (once per tick) and
/// the slot's motion (once per twist). Bit for bit SlotOf.
Slot SlotAt(const LeaderState& leader, double cos_yaw, double sin_yaw, const Eigen::Vector2d& d,
            const SlotMotion& motion);

/// The shape generators' names, as `formation.shape.kind` spells them.
inline constexpr const char* kShapeKinds[] = {"line", "column", "wedge", "circle", "grid"};

/// The offsets [forward, left] (m) of generator `kind` for n robots `spacing_m` apart, in robot
/// order: line abreast (robot 0 leftmost, centred on the leader), column (robot 0 at the leader,
/// the rest behind), wedge (robot 0 at the tip, then alternately left and right behind it on arms
/// at 45 degrees), circle (around the leader, neighbours `spacing_m` apart, robot 0 ahead) and grid
/// (`columns` per row, 0 for ceil(sqrt(n)); the first row centred on the leader, the rest behind).
/// An unknown kind gives an empty list.
std::vector<Eigen::Vector2d> ShapeOffsets(const std::string& kind, int n, double spacing_m,
                                          int columns);

}  // namespace tocsim::model

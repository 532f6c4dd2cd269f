#pragma once
/// \file What the renderer draws: the team's fixed setup and the state shown in one frame.
/// World frame W is the simulation's: x, y on the ground, z up, metres.

#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "model/formation_spec.h"
#include "model/graph.h"
#include "model/robot_description.h"

namespace tocsim::render {

/// The virtual leader at one instant (formation runs).
struct LeaderPoint {
  double x_m = 0.0, y_m = 0.0, yaw_rad = 0.0;
  double t_s = 0.0;  ///< simulated time
};

/// Everything about a team that stays fixed during a run.
struct SceneSetup {
  model::RobotDescription robot;  ///< drawn from its URDF visuals, the same for every robot
  int n_robots = 0;
  std::vector<model::Edge> edges;  ///< directed {i, j}; a pair linked both ways is drawn once
  std::vector<int> pinned;         ///< robots that see the reference, marked by a ring
  std::string title;               ///< the world's name, shown in the HUD
  std::string law;                 ///< the control law's name, shown in the HUD
  double tau_max_Nm = 0.0;
  /// A heterogeneous team's torque limits, one per robot (summary.json robot_tau_max); empty when
  /// every robot has tau_max_Nm.
  std::vector<double> robot_tau_max_Nm;
  /// Formation runs only (ALGORITHM.md section 9): the frames carry each robot's slot and the
  /// virtual leader, drawn as rings and a path on the ground, and F(t) in the HUD. False: the
  /// frames are drawn exactly as without the formation layer.
  bool formation = false;
  double formation_tol_m = 0.0;  ///< settle band on F(t), shown in the HUD
  /// The virtual leader over the whole run, oldest first (may be empty): drawn solid up to the
  /// frame's time and faint after it.
  std::vector<LeaderPoint> leader_path;
};

/// One robot's pose at a frame.
struct RobotPose {
  double x_m = 0.0, y_m = 0.0, yaw_rad = 0.0;
  /// Base origin height (m; NaN: resting on the ground, as traces without a z column are drawn)
  /// and the base's roll and pitch (rad, URDF rpy: the base is Rz(yaw) Ry(pitch) Rx(roll)).
  double z_m = std::numeric_limits<double>::quiet_NaN();
  double roll_rad = 0.0, pitch_rad = 0.0;
  double left_wheel_rad = 0.0;   ///< joint angle of the left wheel joint
  double right_wheel_rad = 0.0;  ///< joint angle of the right wheel joint
};

/// A past position of a robot, for its fading trail.
struct TrailPoint {
  double x_m = 0.0, y_m = 0.0;
  double t_s = 0.0;  ///< simulated time of the position
};

/// The state shown in one frame.
struct FrameState {
  double t_s = 0.0;                             ///< simulated time
  std::vector<RobotPose> robots;                ///< one per robot of the setup
  std::vector<std::vector<TrailPoint>> trails;  ///< per robot, oldest first (may be empty)
  double trail_s = 2.0;    ///< trail points older than this (simulated s) are invisible
  double alpha_min = 0.0;  ///< smallest and largest torque scale alpha over the team
  double alpha_max = 0.0;
  /// The busiest motor of the team at this instant, against its own robot's limit: max_i
  /// |tau_i| / tau_max,i (the HUD's max |tau| / tau_max).
  double max_tau_ratio = 0.0;
  bool converged = false;  ///< the team is within the convergence band
  // formation runs only (SceneSetup::formation); ignored otherwise
  std::vector<model::Pose2> slots;  ///< each robot's slot s_i with its heading yaw_i*
  model::Pose2 leader;              ///< the virtual leader at this frame
  double formation_error_m = 0.0;   ///< F(t) = max_i ||p_i - s_i|| (m)
};

/// The identity colour of robot i (RGB in [0, 1]), drawn on its top marker, its trail and its
/// slot ring.
Eigen::Vector3f RobotColor(int i);

/// Ground footprint of the robot: the radius (m) of the smallest vertical cylinder about the base
/// frame's z axis that holds every visual, the height (m) of the base origin above the ground (so
/// the lowest visual touches it) and the top of the highest visual above the ground (m).
struct RobotExtent {
  double radius_m = 0.0;
  double base_height_m = 0.0;
  double top_m = 0.0;
};
RobotExtent ComputeExtent(const model::RobotDescription& robot);

/// Radii (m) of the ring that marks a robot's slot on the ground (formation runs): just outside
/// the robot's footprint, inside the ring of a pinned robot, so a robot on its slot sits in it.
struct SlotRing {
  double inner_m = 0.0, outer_m = 0.0;
};
SlotRing SlotRingRadii(const RobotExtent& extent);

}  // namespace tocsim::render

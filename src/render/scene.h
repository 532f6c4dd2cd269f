#pragma once
/// \file What the renderer draws: the team's fixed setup and the state shown in one frame.
/// World frame W is the simulation's: x, y on the ground, z up, metres.

#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "model/graph.h"
#include "model/robot_description.h"

namespace tocsim::render {

/// Everything about a team that stays fixed during a run.
struct SceneSetup {
  model::RobotDescription robot;  ///< drawn from its URDF visuals, the same for every robot
  int n_robots = 0;
  std::vector<model::Edge> edges;  ///< directed {i, j}; a pair linked both ways is drawn once
  std::vector<int> pinned;         ///< robots that see the reference, marked by a ring
  std::string title;               ///< the world's name, shown in the HUD
  std::string law;                 ///< the control law's name, shown in the HUD
  double tau_max_Nm = 0.0;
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
  double max_abs_tau_Nm = 0.0;  ///< busiest motor of the team at this instant
  bool converged = false;       ///< the team is within the convergence band
};

/// The identity colour of robot i (RGB in [0, 1]), drawn on its top marker and its trail.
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

}  // namespace tocsim::render

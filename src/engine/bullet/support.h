#pragma once
/// \file The support at rest (private to the Bullet engine; no Bullet types): from the ground
/// loads and caster points of the start settled at rest, each robot's share of its weight on the
/// driven wheels, the torque at which they slip (mu N r), its tip-onset torques, its
/// traction-limited time and the team's traction bound (summary.json support, traction_bound).

#include <optional>
#include <span>
#include <vector>

#include "engine/bullet/island.h"
#include "engine/bullet/robot_contacts.h"
#include "engine/bullet/tip_torques.h"
#include "model/per_robot.h"
#include "model/rigid_report.h"
#include "model/world_spec.h"

namespace tocsim::engine {

/// What the settled start says.
struct MeasuredSupport {
  std::vector<model::Support> support;         ///< one per robot
  model::PerRobot<TipTorques> tips;            ///< one shared by identical robots
  double traction_bound_s = 0.0;               ///< max_i (d_i dt + traction_time_i)
  std::optional<model::Warning> slip_at_rest;  ///< the first robot whose wheels slip at rest
};

/// The support of every robot from `settled`, the contacts of the start settled at rest with zero
/// torque. In a team of identical robots only robot 0 was settled (`settled` holds its entries),
/// and its support is every robot's; a heterogeneous team (world.spec.variations) settled every
/// robot. `rest_height_m` and `params` are each robot's.
MeasuredSupport MeasureSupport(const model::World& world, std::span<const RobotHandles> robots,
                               const model::PerRobot<model::DiffDriveParams>& params,
                               const model::PerRobot<double>& rest_height_m,
                               const ContactState& settled);

}  // namespace tocsim::engine

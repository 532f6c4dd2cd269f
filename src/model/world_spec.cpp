#include "model/world_spec.h"

#include <cmath>

#include "core/check.h"

namespace tocsim::model {

int WorldSpec::LineOf(const std::string& key) const {
  const auto it = key_lines.find(key);
  return it == key_lines.end() ? 0 : it->second;
}

const ReferenceSegment& WorldSpec::ReferenceAt(double t_s) const {
  TOCSIM_CHECK(!reference.empty());
  std::size_t k = 0;
  while (k + 1 < reference.size() && reference[k + 1].t_s <= t_s) ++k;
  return reference[k];
}

std::int64_t WorldSpec::tick_count() const {
  return static_cast<std::int64_t>(std::llround(duration_s / dt_s));
}

Eigen::Vector2d World::ReferenceWheelSpeeds(double t_s) const {
  const ReferenceSegment& seg = spec.ReferenceAt(t_s);
  return params.WheelSpeeds(seg.v_mps, seg.omega_radps);
}

const DiffDriveParams& World::ParamsOf(int i) const {
  return robot_params.empty() ? params : robot_params[static_cast<std::size_t>(i)];
}

double World::TauMaxOf(int i) const {
  return robot_tau_max_Nm.empty() ? spec.tau_max_Nm : robot_tau_max_Nm[static_cast<std::size_t>(i)];
}

double World::SpeedScaleOf(int i) const {
  return spec.variations.empty() ? 1.0
                                 : spec.variations[static_cast<std::size_t>(i)].wheel_radius_scale;
}

bool World::wheel_radii_differ() const {
  for (const RobotVariation& v : spec.variations) {
    if (v.wheel_radius_scale != 1.0) return true;
  }
  return false;
}

void ResolveVariations(World* world) {
  world->robot_params.clear();
  world->robot_tau_max_Nm.clear();
  for (const RobotVariation& v : world->spec.variations) {
    world->robot_params.push_back(world->params.Scaled(v.mass_scale, v.wheel_radius_scale));
    world->robot_tau_max_Nm.push_back(v.tau_max_Nm.value_or(world->spec.tau_max_Nm));
  }
}

double RobotDescription::BaseRestHeight(double wheel_radius_m) const {
  // wheel centres: the wheel joints' origins in the base frame
  const Joint& jr = joints[right_wheel_joint];
  const Joint& jl = joints[left_wheel_joint];
  const double z_r = (X_BL_zero[jr.parent_link] * jr.X_PJ).translation().z();
  const double z_l = (X_BL_zero[jl.parent_link] * jl.X_PJ).translation().z();
  return wheel_radius_m - 0.5 * (z_r + z_l);
}

int RobotDescription::FindLink(const std::string& link_name) const {
  for (std::size_t i = 0; i < links.size(); ++i) {
    if (links[i].name == link_name) return static_cast<int>(i);
  }
  return -1;
}

int RobotDescription::FindJoint(const std::string& joint_name) const {
  for (std::size_t i = 0; i < joints.size(); ++i) {
    if (joints[i].name == joint_name) return static_cast<int>(i);
  }
  return -1;
}

}  // namespace tocsim::model

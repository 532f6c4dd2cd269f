#include <algorithm>

#include "control/controller.h"

namespace tocsim::control {

RobotModel ControlSetup::RobotAt(int i) const {
  if (!robots.empty()) return robots[static_cast<std::size_t>(i)];
  return {params, tau_max_Nm, 1.0, tip_onsets, body};
}

model::PerRobot<Eigen::Matrix2d> ControlSetup::LawC() const {
  if (robots.empty()) return model::PerRobot<Eigen::Matrix2d>(params.C(wheel_inertia));
  std::vector<Eigen::Matrix2d> each;
  each.reserve(robots.size());
  for (const RobotModel& r : robots) each.push_back(r.params.C(wheel_inertia) / r.speed_scale);
  return model::PerRobot<Eigen::Matrix2d>(std::move(each));
}

model::PerRobot<double> ControlSetup::TauMax() const {
  // one limit for the team when every robot has it (a team that differs only in friction): the
  // laws then take their shared-limit path, the same numbers as a team of identical robots
  const bool one = std::all_of(robots.begin(), robots.end(),
                               [&](const RobotModel& r) { return r.tau_max_Nm == tau_max_Nm; });
  if (one) return model::PerRobot<double>(tau_max_Nm);
  std::vector<double> each;
  each.reserve(robots.size());
  for (const RobotModel& r : robots) each.push_back(r.tau_max_Nm);
  return model::PerRobot<double>(std::move(each));
}

}  // namespace tocsim::control

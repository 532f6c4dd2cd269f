#include "control/formation.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "model/world_spec.h"

namespace tocsim::control {

namespace {

// a smooth bound: x for small x, tending to +-1 (tanh's shape at a square root's cost)
double Saturate(double x) { return x / std::sqrt(1.0 + x * x); }

}  // namespace

Eigen::Vector2d TrackSlot(const Formation& f, const model::Slot& slot,
                          const model::Pose2& measured) {
  // the slot in the robot's frame, and the heading error e_yaw through its cos and sin
  // (Kanayama et al., 1990)
  const double c = std::cos(measured.yaw_rad), s = std::sin(measured.yaw_rad);
  const double dx = slot.pose.x_m - measured.x_m, dy = slot.pose.y_m - measured.y_m;
  const double e_x = c * dx + s * dy;
  const double e_y = -s * dx + c * dy;
  const double cos_e = slot.cos_yaw * c + slot.sin_yaw * s;
  const double sin_e = slot.sin_yaw * c - slot.cos_yaw * s;
  // gains from one bandwidth and damping, on a slot speed floored at v_min
  const double v = std::max(slot.v_mps, f.v_min_mps);
  const double k_x = 2.0 * f.damping * f.bandwidth_radps;
  const double k_yaw = 2.0 * f.damping * f.bandwidth_radps / v;
  const double k_y = f.bandwidth_radps * f.bandwidth_radps / (v * v);
  // corrections bounded smoothly by what the torque can deliver (section 9, "Authority")
  const double v_c = slot.v_mps * cos_e + f.v_bound_mps * Saturate(k_x * e_x / f.v_bound_mps);
  const double w_c =
      slot.omega_radps +
      f.w_bound_radps * Saturate(slot.v_mps * (k_y * e_y + k_yaw * sin_e) / f.w_bound_radps);
  return {(v_c + f.b_m * w_c) / f.r_m, (v_c - f.b_m * w_c) / f.r_m};
}

namespace {

// the distance from the leader to the farthest slot, at least 0.1 m (a point formation still has
// the robot's own size to cover)
double ShapeSize(const std::vector<Eigen::Vector2d>& offsets) {
  double size = 0.1;
  for (const Eigen::Vector2d& d : offsets) size = std::max(size, d.norm());
  return size;
}

}  // namespace

Formation ResolveFormation(const model::World& world, double inner_rate_hz) {
  const model::FormationSpec& spec = world.spec.formation;
  const model::DiffDriveParams& p = world.params;
  const bool iw = world.spec.wheel_inertia;
  Formation f;
  f.offsets = spec.offsets;
  f.damping = spec.damping;
  f.v_min_mps = spec.v_min_mps;
  f.tol_m = spec.tol_m;
  f.r_m = p.r_m;
  f.b_m = p.b_m;
  // what tau_max gives the body: both wheels forward, and both turning (model C, eq. 10); in a
  // heterogeneous team what its weakest robot can give
  const auto accelerations = [&](const model::DiffDriveParams& q, double tau) {
    return std::pair{q.r_m * tau / (q.c1(iw) + q.c2()),
                     q.r_m * tau / (q.b_m * (q.c1(iw) - q.c2()))};
  };
  auto [a_max, alpha_max] = accelerations(p, world.spec.tau_max_Nm);
  for (int i = 0; i < static_cast<int>(world.robot_params.size()); ++i) {
    const auto [a, alpha] = accelerations(world.ParamsOf(i), world.TauMaxOf(i));
    a_max = i == 0 ? a : std::min(a_max, a);
    alpha_max = i == 0 ? alpha : std::min(alpha_max, alpha);
  }
  f.bandwidth_radps =
      spec.bandwidth_auto
          ? std::min({2.0, 0.5 * inner_rate_hz, std::sqrt(a_max / ShapeSize(f.offsets))})
          : spec.bandwidth_radps;
  f.v_bound_mps = a_max / (2.0 * f.bandwidth_radps);
  f.w_bound_radps = alpha_max / (2.0 * f.bandwidth_radps);
  return f;
}

}  // namespace tocsim::control

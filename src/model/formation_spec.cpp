#include "model/formation_spec.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace tocsim::model {

double WrapAngle(double a_rad) {
  const double two_pi = 2.0 * std::numbers::pi;
  double a = std::remainder(a_rad, two_pi);  // in [-pi, pi]
  if (a <= -std::numbers::pi) a += two_pi;
  return a;
}

Pose2 AdvancePose(const Pose2& p, double v_mps, double omega_radps, double dt_s) {
  // chord of the arc: length v dt sinc(omega dt / 2), along the mean heading
  const double half = 0.5 * omega_radps * dt_s;
  const double sinc = std::abs(half) < 1e-9 ? 1.0 - half * half / 6.0 : std::sin(half) / half;
  const double chord = v_mps * dt_s * sinc;
  const double mid = p.yaw_rad + half;
  return {p.x_m + chord * std::cos(mid), p.y_m + chord * std::sin(mid),
          p.yaw_rad + omega_radps * dt_s};
}

Slot SlotOf(const LeaderState& leader, const Eigen::Vector2d& d) {
  const double c = std::cos(leader.pose.yaw_rad), s = std::sin(leader.pose.yaw_rad);
  Slot slot;
  slot.pose.x_m = leader.pose.x_m + c * d[0] - s * d[1];
  slot.pose.y_m = leader.pose.y_m + s * d[0] + c * d[1];
  // the slot's velocity in the leader frame: (v_r - omega_r c_i, omega_r a_i)
  const double vx = leader.v_mps - leader.omega_radps * d[1];
  const double vy = leader.omega_radps * d[0];
  slot.v_mps = std::hypot(vx, vy);
  slot.pose.yaw_rad =
      slot.v_mps > 0.0 ? leader.pose.yaw_rad + std::atan2(vy, vx) : leader.pose.yaw_rad;
  slot.omega_radps = leader.omega_radps;
  return slot;
}

std::vector<Eigen::Vector2d> ShapeOffsets(const std::string& kind, int n, double spacing_m,
                                          int columns) {
  std::vector<Eigen::Vector2d> out;
  out.reserve(static_cast<std::size_t>(n));
  const double s = spacing_m;
  for (int i = 0; i < n; ++i) {
    if (kind == "line") {
      out.emplace_back(0.0, (0.5 * (n - 1) - i) * s);
    } else if (kind == "column") {
      out.emplace_back(-i * s, 0.0);
    } else if (kind == "wedge") {
      // rank k behind the tip on two arms at 45 degrees, odd robots on the left, even on the
      // right; neighbours along an arm `spacing` apart
      const int k = (i + 1) / 2;
      const double step = s * std::numbers::sqrt2 / 2.0;
      out.emplace_back(-k * step, k == 0 ? 0.0 : (i % 2 == 1 ? 1.0 : -1.0) * k * step);
    } else if (kind == "circle") {
      const double radius = n > 1 ? s / (2.0 * std::sin(std::numbers::pi / n)) : 0.0;
      const double a = 2.0 * std::numbers::pi * i / n;
      out.emplace_back(radius * std::cos(a), radius * std::sin(a));
    } else if (kind == "grid") {
      const int cols =
          columns > 0 ? columns : static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n))));
      const int row = i / cols, col = i % cols;
      out.emplace_back(-row * s, (0.5 * (cols - 1) - col) * s);
    } else {
      return {};
    }
  }
  return out;
}

}  // namespace tocsim::model

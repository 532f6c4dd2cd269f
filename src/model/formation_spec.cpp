#include "model/formation_spec.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace tocsim::model {

double WrapAngle(double a_rad) {
  // what remainder gives inside (-pi, pi], without its cost
  if (a_rad > -std::numbers::pi && a_rad <= std::numbers::pi) return a_rad;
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

SlotMotion SlotMotionOf(double v_mps, double omega_radps, const Eigen::Vector2d& d) {
  // the slot's velocity in the leader frame: (v_r - omega_r c_i, omega_r a_i)
  const double vx = v_mps - omega_radps * d[1];
  const double vy = omega_radps * d[0];
  SlotMotion m;
  m.v_mps = std::hypot(vx, vy);
  m.heading_rad = m.v_mps > 0.0 ? std::atan2(vy, vx) : 0.0;
  m.cos_heading = std::cos(m.heading_rad);
  m.sin_heading = std::sin(m.heading_rad);
  return m;
}

Slot SlotAt(const LeaderState& leader, double cos_yaw, double sin_yaw, const Eigen::Vector2d& d,
            const SlotMotion& motion) {
  Slot slot;
  slot.pose.x_m = leader.pose.x_m + cos_yaw * d[0] - sin_yaw * d[1];
  slot.pose.y_m = leader.pose.y_m + sin_yaw * d[0] + cos_yaw * d[1];
  slot.v_mps = motion.v_mps;
  slot.pose.yaw_rad =
      motion.v_mps > 0.0 ? leader.pose.yaw_rad + motion.heading_rad : leader.pose.yaw_rad;
  slot.omega_radps = leader.omega_radps;
  // the heading's cos and sin by rotating the leader's (no trigonometry per robot and tick)
  slot.cos_yaw = cos_yaw * motion.cos_heading - sin_yaw * motion.sin_heading;
  slot.sin_yaw = sin_yaw * motion.cos_heading + cos_yaw * motion.sin_heading;
  return slot;
}

Slot SlotOf(const LeaderState& leader, const Eigen::Vector2d& d) {
  return SlotAt(leader, std::cos(leader.pose.yaw_rad), std::sin(leader.pose.yaw_rad), d,
                SlotMotionOf(leader.v_mps, leader.omega_radps, d));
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

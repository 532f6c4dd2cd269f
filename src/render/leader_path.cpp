#include "render/leader_path.h"

#include <cmath>
#include <cstdint>
#include <utility>

#include <Eigen/Geometry>

#include "core/check.h"

namespace tocsim::render {
namespace {

// offsets closer than this (m) give no usable heading
constexpr double kMinBaseline_m = 1e-6;

Eigen::Matrix2d Rot(double yaw_rad) { return Eigen::Rotation2Dd(yaw_rad).toRotationMatrix(); }

}  // namespace

void LeaderPathBuilder::Add(const model::Pose2& leader, double t_s) {
  last_ = {leader.x_m, leader.y_m, leader.yaw_rad, t_s};
  have_last_ = true;
  if (!kept_.empty() &&
      std::hypot(leader.x_m - kept_.back().x_m, leader.y_m - kept_.back().y_m) < step_m_) {
    return;
  }
  kept_.push_back(last_);
}

std::vector<LeaderPoint> LeaderPathBuilder::Finish() {
  if (have_last_ && kept_.back().t_s != last_.t_s) kept_.push_back(last_);
  have_last_ = false;
  return std::move(kept_);
}

std::vector<LeaderPoint> LeaderPathOfWorld(const model::WorldSpec& spec) {
  if (!spec.formation.enabled) return {};
  LeaderPathBuilder path;
  model::Pose2 leader = spec.formation.origin;
  const std::int64_t ticks = spec.tick_count();
  for (std::int64_t k = 0; k <= ticks; ++k) {
    const double t = static_cast<double>(k) * spec.dt_s;
    path.Add(leader, t);
    const model::ReferenceSegment& ref = spec.ReferenceAt(t);
    leader = model::AdvancePose(leader, ref.v_mps, ref.omega_radps, spec.dt_s);
  }
  return path.Finish();
}

LeaderFromSlots::LeaderFromSlots(std::vector<Eigen::Vector2d> offsets)
    : offsets_(std::move(offsets)) {
  TOCSIM_CHECK(!offsets_.empty());
  // the widest pair of offsets fixes the heading best
  double widest = 0.0;
  for (std::size_t i = 0; i < offsets_.size(); ++i) {
    for (std::size_t j = i + 1; j < offsets_.size(); ++j) {
      const double d = (offsets_[i] - offsets_[j]).norm();
      if (d > widest) {
        widest = d;
        a_ = i;
        b_ = j;
      }
    }
  }
  has_baseline_ = widest > kMinBaseline_m;
}

model::Pose2 LeaderFromSlots::Solve(std::span<const model::Pose2> slots) const {
  TOCSIM_CHECK(slots.size() == offsets_.size());
  double yaw = slots[0].yaw_rad;
  if (has_baseline_) {
    const Eigen::Vector2d ds(slots[a_].x_m - slots[b_].x_m, slots[a_].y_m - slots[b_].y_m);
    const Eigen::Vector2d dd = offsets_[a_] - offsets_[b_];
    yaw = model::WrapAngle(std::atan2(ds.y(), ds.x()) - std::atan2(dd.y(), dd.x()));
  }
  const Eigen::Matrix2d R = Rot(yaw);
  Eigen::Vector2d p = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < slots.size(); ++i) {
    p += Eigen::Vector2d(slots[i].x_m, slots[i].y_m) - R * offsets_[i];
  }
  p /= static_cast<double>(slots.size());
  return {p.x(), p.y(), yaw};
}

}  // namespace tocsim::render

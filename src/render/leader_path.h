#pragma once
/// \file The virtual leader of a formation run (ALGORITHM.md section 9) as the renderer draws it:
/// its path over the whole run, from the world (live recording) or from a trace's slots.

#include <span>
#include <vector>

#include <Eigen/Core>

#include "model/formation_spec.h"
#include "model/world_spec.h"
#include "render/scene.h"

namespace tocsim::render {

/// Collects leader poses in time order and keeps one every `step_m` of travel (and the last), so
/// that a long run's path stays a few hundred points: a 1 cm step on a 0.4 m arc is 3e-5 m off.
class LeaderPathBuilder {
 public:
  explicit LeaderPathBuilder(double step_m = 0.01) : step_m_(step_m) {}
  /// Appends the leader at time t_s (times increasing).
  void Add(const model::Pose2& leader, double t_s);
  /// The kept points, the last one added always among them.
  std::vector<LeaderPoint> Finish();

 private:
  double step_m_;
  std::vector<LeaderPoint> kept_;
  LeaderPoint last_;
  bool have_last_ = false;
};

/// The leader over a world's whole run, integrated as the tick loop does: from the formation's
/// origin, each tick k (t = k dt) an exact arc of the reference twist in force at t. Empty without
/// a formation.
std::vector<LeaderPoint> LeaderPathOfWorld(const model::WorldSpec& spec);

/// The leader pose behind a tick's slots, inverting s_i = p_L + R(yaw_L) d_i: the heading from the
/// two slots whose offsets lie farthest apart (s_i - s_j = R(yaw_L)(d_i - d_j)), the position as
/// the mean of s_i - R(yaw_L) d_i. With a single offset (or all equal) the heading is the first
/// slot's, exact for a slot on the leader's axis. The pair is chosen once, from the offsets.
class LeaderFromSlots {
 public:
  /// Precondition: at least one offset [forward, left] (m), one per robot.
  explicit LeaderFromSlots(std::vector<Eigen::Vector2d> offsets);
  /// The leader of one tick; precondition: one slot per offset.
  model::Pose2 Solve(std::span<const model::Pose2> slots) const;

 private:
  std::vector<Eigen::Vector2d> offsets_;
  std::size_t a_ = 0, b_ = 0;  // the widest pair of offsets
  bool has_baseline_ = false;  // false: no two offsets differ
};

}  // namespace tocsim::render

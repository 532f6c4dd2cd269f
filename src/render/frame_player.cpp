#include "render/frame_player.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/check.h"

namespace tocsim::render {
namespace {

constexpr double kPi = 3.14159265358979323846;

// frame times are compared with logged times printed as shortest decimals: a relative slack
double Slack(double t) { return 1e-9 * std::max(1.0, std::abs(t)); }

double WrapPi(double a) { return a - 2.0 * kPi * std::floor((a + kPi) / (2.0 * kPi)); }

// straight-line between two planar poses, the heading the short way round
model::Pose2 Lerp(const model::Pose2& a, const model::Pose2& b, double u) {
  return {a.x_m + u * (b.x_m - a.x_m), a.y_m + u * (b.y_m - a.y_m),
          a.yaw_rad + u * WrapPi(b.yaw_rad - a.yaw_rad)};
}

}  // namespace

core::Status CheckPlayback(const PlaybackSettings& p, const RenderSettings& r) {
  if (!(p.fps > 0.0) || p.fps > 1000.0) {
    return core::BadInput("", 0, "--fps", "must be in (0, 1000], got " + std::to_string(p.fps));
  }
  if (!(p.speed > 0.0) || !std::isfinite(p.speed)) {
    return core::BadInput("", 0, "--speed", "must be positive, got " + std::to_string(p.speed));
  }
  if (r.width < 16 || r.height < 16 || r.width > 8192 || r.height > 8192) {
    return core::BadInput("", 0, "--width/--height",
                          "must be between 16 and 8192 pixels, got " + std::to_string(r.width) +
                              "x" + std::to_string(r.height));
  }
  return core::Ok{};
}

double FrameInterval(const PlaybackSettings& p) { return p.speed / p.fps; }

std::int64_t FrameCount(double t_end_s, const PlaybackSettings& p) {
  return static_cast<std::int64_t>(std::floor(t_end_s / FrameInterval(p) + 1e-9)) + 1;
}

FramePlayer::FramePlayer(const SceneSetup& setup, const PlaybackSettings& playback,
                         Renderer* renderer, FrameSink* sink)
    : setup_(setup),
      extent_(ComputeExtent(setup.robot)),
      playback_(playback),
      renderer_(renderer),
      sink_(sink) {
  frame_.robots.resize(setup_.n_robots);
  frame_.trails.resize(setup_.n_robots);
  frame_.trail_s = playback_.trail_s;
}

double FramePlayer::next_frame_time() const {
  return static_cast<double>(next_frame_) * FrameInterval(playback_);
}

core::Status FramePlayer::Push(const TeamSample& sample) {
  TOCSIM_CHECK(static_cast<int>(sample.robots.size()) == setup_.n_robots);
  const int n = setup_.n_robots;
  const model::RobotDescription& robot = setup_.robot;
  // wheel joint angles: trapezoidal integral of the joint rates (rate = sign * wheel speed)
  if (!have_prev_) {
    cur_wheels_.assign(n, Eigen::Vector2d::Zero());
  } else {
    TOCSIM_CHECK(sample.t_s > cur_.t_s);
    prev_wheels_ = cur_wheels_;
    const double dt = sample.t_s - cur_.t_s;
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector2d q = 0.5 * (cur_.robots[i].q + sample.robots[i].q);
      cur_wheels_[i] += dt * Eigen::Vector2d(robot.right_sign * q[0], robot.left_sign * q[1]);
    }
    prev_ = std::move(cur_);
  }
  cur_ = sample;
  // trail points from the samples, at most a few hundred per trail whatever the log rate
  if (!have_trail_ || cur_.t_s - last_trail_t_s_ >= playback_.trail_s / 300.0) {
    for (int i = 0; i < n; ++i) {
      frame_.trails[i].push_back({cur_.robots[i].x_m, cur_.robots[i].y_m, cur_.t_s});
    }
    last_trail_t_s_ = cur_.t_s;
    have_trail_ = true;
  }
  if (!have_prev_) {
    have_prev_ = true;
    // frames before the first sample cannot be drawn
    while (next_frame_time() < cur_.t_s - Slack(cur_.t_s)) ++next_frame_;
    if (std::abs(next_frame_time() - cur_.t_s) <= Slack(cur_.t_s)) {
      prev_ = cur_;
      prev_wheels_ = cur_wheels_;
      if (auto s = Emit(cur_.t_s, 1.0); !s) return s;
    }
    return core::Ok{};
  }
  while (next_frame_time() <= cur_.t_s + Slack(cur_.t_s)) {
    const double t = next_frame_time();
    const double u = std::clamp((t - prev_.t_s) / (cur_.t_s - prev_.t_s), 0.0, 1.0);
    if (auto s = Emit(t, u); !s) return s;
  }
  return core::Ok{};
}

core::Status FramePlayer::Emit(double t_s, double u) {
  const int n = setup_.n_robots;
  // poses: straight-line between samples, angles the short way round
  for (int i = 0; i < n; ++i) {
    const model::RobotSample& a = prev_.robots[i];
    const model::RobotSample& b = cur_.robots[i];
    RobotPose& p = frame_.robots[i];
    p.x_m = a.x_m + u * (b.x_m - a.x_m);
    p.y_m = a.y_m + u * (b.y_m - a.y_m);
    p.yaw_rad = a.yaw_rad + u * WrapPi(b.yaw_rad - a.yaw_rad);
    p.z_m = a.z_m + u * (b.z_m - a.z_m);
    p.roll_rad = a.roll_rad + u * WrapPi(b.roll_rad - a.roll_rad);
    p.pitch_rad = a.pitch_rad + u * WrapPi(b.pitch_rad - a.pitch_rad);
    const Eigen::Vector2d w = prev_wheels_[i] + u * (cur_wheels_[i] - prev_wheels_[i]);
    p.right_wheel_rad = w[0];
    p.left_wheel_rad = w[1];
    // the trail ends at the robot: a temporary last point, removed after drawing
    auto& trail = frame_.trails[i];
    const auto keep = std::find_if(trail.begin(), trail.end(), [&](const TrailPoint& tp) {
      return t_s - tp.t_s <= playback_.trail_s;
    });
    trail.erase(trail.begin(), keep);
    trail.push_back({p.x_m, p.y_m, t_s});
  }
  // the numbers of the sample in force: torques are held from a tick to the next
  const TeamSample& held = u >= 1.0 ? cur_ : prev_;
  frame_.t_s = t_s;
  frame_.alpha_min = std::numeric_limits<double>::infinity();
  frame_.alpha_max = -std::numeric_limits<double>::infinity();
  for (double a : held.alpha) {
    frame_.alpha_min = std::min(frame_.alpha_min, a);
    frame_.alpha_max = std::max(frame_.alpha_max, a);
  }
  if (held.alpha.empty()) frame_.alpha_min = frame_.alpha_max = 0.0;
  frame_.max_tau_ratio = 0.0;
  for (std::size_t i = 0; i < held.tau.size(); ++i) {
    const double limit =
        setup_.robot_tau_max_Nm.empty() ? setup_.tau_max_Nm : setup_.robot_tau_max_Nm[i];
    if (limit > 0.0) {
      frame_.max_tau_ratio =
          std::max(frame_.max_tau_ratio, held.tau[i].cwiseAbs().maxCoeff() / limit);
    }
  }
  frame_.converged = held.converged;
  if (setup_.formation) {
    InterpolateFormation(u);
    frame_.formation_error_m = held.formation_error_m;
  }
  const RenderSettings& rs = renderer_->settings();
  const Camera cam = FrameCamera(playback_.camera, setup_, extent_, frame_, rs.width, rs.height);
  const Image& image = renderer_->Render(frame_, cam);
  for (auto& trail : frame_.trails) trail.pop_back();
  ++next_frame_;
  return sink_->Write(image);
}

// the slots and the leader at the frame's time, between the two samples like the poses
void FramePlayer::InterpolateFormation(double u) {
  TOCSIM_CHECK(prev_.slots.size() == cur_.slots.size());
  frame_.slots.resize(cur_.slots.size());
  for (std::size_t i = 0; i < cur_.slots.size(); ++i) {
    frame_.slots[i] = Lerp(prev_.slots[i], cur_.slots[i], u);
  }
  frame_.leader = Lerp(prev_.leader, cur_.leader, u);
}

}  // namespace tocsim::render

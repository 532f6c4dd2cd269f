#pragma once
/// \file Turns a run's samples (logged ticks, or live ticks) into frames at a fixed rate of
/// simulated time, interpolating poses between samples, and hands each frame to a sink.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "core/diagnostic.h"
#include "model/tick_view.h"
#include "render/camera.h"
#include "render/frame_sink.h"
#include "render/renderer.h"
#include "render/scene.h"

namespace tocsim::render {

struct PlaybackSettings {
  double fps = 30.0;   ///< frames per second of video
  double speed = 1.0;  ///< simulated seconds per video second (0.25: four times slower)
  CameraMode camera = CameraMode::kFollow;
  double trail_s = 2.0;  ///< trail length in simulated seconds
};

/// Checks fps, speed, width and height as the command line gave them (bad input on failure).
core::Status CheckPlayback(const PlaybackSettings& playback, const RenderSettings& render);

/// The team at one instant: a logged or live tick.
struct TeamSample {
  double t_s = 0.0;
  std::vector<model::RobotSample>
      robots;                        ///< the pose (x, y, z, roll, pitch, yaw) and wheel speeds q
  std::vector<Eigen::Vector2d> tau;  ///< held over [t, next t) (N m)
  std::vector<double> alpha;
  bool converged = false;
  // formation runs only (SceneSetup::formation); empty and ignored otherwise
  std::vector<model::Pose2> slots;  ///< each robot's slot, interpolated like the poses
  model::Pose2 leader;              ///< the virtual leader, interpolated like the poses
  double formation_error_m = 0.0;   ///< F(t) (m), held like the torques
};

/// Simulated time between two frames: speed / fps (s).
double FrameInterval(const PlaybackSettings& playback);
/// Frames of a run whose samples span [0, t_end_s]: one at t = 0 and every interval after.
std::int64_t FrameCount(double t_end_s, const PlaybackSettings& playback);

class FramePlayer {
 public:
  /// The renderer and the sink must outlive the player.
  FramePlayer(const SceneSetup& setup, const PlaybackSettings& playback, Renderer* renderer,
              FrameSink* sink);

  /// Feeds the next sample (times strictly increasing). Draws and writes every frame whose time
  /// lies in (previous sample, this sample], or at this sample for the first one.
  core::Status Push(const TeamSample& sample);

  std::int64_t frames_written() const { return next_frame_; }
  /// Simulated time of the next frame to draw.
  double next_frame_time() const;

 private:
  core::Status Emit(double t_s, double u);
  void InterpolateFormation(double u);

  SceneSetup setup_;
  RobotExtent extent_;  // the camera's, computed once
  PlaybackSettings playback_;
  Renderer* renderer_;
  FrameSink* sink_;
  bool have_prev_ = false;
  TeamSample prev_, cur_;
  std::vector<Eigen::Vector2d> prev_wheels_, cur_wheels_;  // integrated joint angles [R, L]
  FrameState frame_;
  std::int64_t next_frame_ = 0;
  bool have_trail_ = false;
  double last_trail_t_s_ = 0.0;
};

}  // namespace tocsim::render

#pragma once
/// \file Records a video while the simulation runs: a tick observer that renders each frame as
/// soon as the loop passes its time (`tocsim run WORLD --video FILE.mp4`).

#include <filesystem>
#include <memory>

#include "core/diagnostic.h"
#include "model/tick_view.h"
#include "model/world_spec.h"
#include "render/frame_player.h"
#include "render/renderer.h"
#include "render/scene.h"

namespace tocsim::render {

/// The scene of a compiled world: its robot, graph, pinned robots, name, law and tau_max, and for
/// a formation its settle band and the virtual leader's path over the whole run.
SceneSetup SetupFromWorld(const model::World& world);

class VideoRecorder final : public model::TickObserver {
 public:
  /// Checks the settings, creates the renderer and starts the encoder (MP4, or GIF for a .gif
  /// path). Bad input for bad settings; internal when OSMesa or ffmpeg is unavailable.
  static core::Result<std::unique_ptr<VideoRecorder>> Open(const model::World& world,
                                                           const std::filesystem::path& path,
                                                           const RenderSettings& render,
                                                           const PlaybackSettings& playback);
  ~VideoRecorder() override;

  /// Renders the frames up to this tick. After a failure it ignores further ticks; Finish()
  /// reports the failure.
  void OnTick(const model::TickView& view) override;
  /// Closes the encoder and moves the video into place (nothing is left on failure).
  core::Status Finish();
  std::int64_t frames_written() const { return player_->frames_written(); }

 private:
  VideoRecorder() = default;
  std::unique_ptr<Renderer> renderer_;
  std::unique_ptr<FrameSink> sink_;
  std::unique_ptr<FramePlayer> player_;
  TeamSample sample_;
  core::Status status_ = core::Ok{};
};

}  // namespace tocsim::render

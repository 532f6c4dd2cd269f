#pragma once
/// \file The off-screen renderer: one OSMesa core context, a multisampled framebuffer, the scene's
/// meshes and shaders. No GL type appears here.

#include <memory>

#include "core/diagnostic.h"
#include "render/camera.h"
#include "render/image.h"
#include "render/scene.h"

namespace tocsim::render {

struct RenderSettings {
  int width = 1280;      ///< pixels
  int height = 720;      ///< pixels
  int msaa_samples = 4;  ///< multisample anti-aliasing; clamped to what the context offers
  bool hud = true;       ///< draw the text overlay
  /// false: clear, resolve and read back only, no ground, marks, robots or HUD (the benchmarks'
  /// baseline frame)
  bool scene = true;
};

/// Draws frames of one team. Not thread-safe; the context is current on the creating thread.
class Renderer {
 public:
  /// Creates the context and uploads the robot's meshes. Fails (internal) when OSMesa gives no
  /// 3.3 core context, a shader does not compile or the framebuffer is incomplete.
  static core::Result<std::unique_ptr<Renderer>> Create(const SceneSetup& setup,
                                                        const RenderSettings& settings);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// Draws the frame as seen by `camera` (whose size must match the settings) and returns its
  /// pixels; the image stays valid until the next call. Same input, same bytes.
  const Image& Render(const FrameState& frame, const Camera& camera);

  const RenderSettings& settings() const;
  /// The robot's ground footprint used for markers and camera framing.
  const RobotExtent& extent() const;

 private:
  Renderer();
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tocsim::render

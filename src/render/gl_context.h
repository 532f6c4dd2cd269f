#pragma once
/// \file PRIVATE to src/render: an off-screen OpenGL 3.3+ core context from OSMesa (software
/// rasteriser: no GPU, no X server, no EGL device), made current on the calling thread.

#include <memory>

#include "core/diagnostic.h"
#include "render/gl_api.h"

namespace tocsim::render {

class GlContext {
 public:
  /// Creates a core-profile context of at least version 3.3 with a width x height RGBA default
  /// buffer, makes it current and loads the entry points. Fails (internal) when OSMesa cannot give
  /// a core context or a GL function is missing.
  static core::Result<std::unique_ptr<GlContext>> Create(int width, int height);
  ~GlContext();
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  const GlApi& gl() const { return gl_; }
  /// Makes this context current on the calling thread again (several may coexist in tests).
  bool MakeCurrent();

 private:
  GlContext() = default;
  struct OsMesa;
  std::unique_ptr<OsMesa> os_;
  GlApi gl_;
};

}  // namespace tocsim::render

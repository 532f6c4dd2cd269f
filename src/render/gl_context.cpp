#include "render/gl_context.h"

#include <cstdio>
#include <string>
#include <vector>

#include <GL/osmesa.h>

namespace tocsim::render {

struct GlContext::OsMesa {
  OSMesaContext context = nullptr;
  int width = 0, height = 0;
  // the default colour buffer OSMesa renders into; frames go to our own framebuffer objects
  std::vector<unsigned char> buffer;
};

core::Result<std::unique_ptr<GlContext>> GlContext::Create(int width, int height) {
  std::unique_ptr<GlContext> ctx(new GlContext());
  ctx->os_ = std::make_unique<OsMesa>();
  // ask for the core profile; Mesa's llvmpipe answers with the newest core version it has
  const int attribs[] = {OSMESA_FORMAT,
                         OSMESA_RGBA,
                         OSMESA_DEPTH_BITS,
                         24,
                         OSMESA_STENCIL_BITS,
                         0,
                         OSMESA_PROFILE,
                         OSMESA_CORE_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION,
                         3,
                         OSMESA_CONTEXT_MINOR_VERSION,
                         3,
                         0};
  ctx->os_->context = OSMesaCreateContextAttribs(attribs, nullptr);
  if (ctx->os_->context == nullptr) {
    return core::Internal(
        "OSMesa could not create an OpenGL 3.3 core context (is libosmesa6 from Mesa >= 20 "
        "installed?)");
  }
  ctx->os_->width = width;
  ctx->os_->height = height;
  ctx->os_->buffer.resize(static_cast<std::size_t>(width) * height * 4);
  if (!ctx->MakeCurrent()) {
    return core::Internal("OSMesaMakeCurrent failed for a " + std::to_string(width) + "x" +
                          std::to_string(height) + " buffer");
  }
  // load every entry point by name
#define TOCSIM_GL_LOAD(type, member, name)                                          \
  ctx->gl_.member = reinterpret_cast<type>(OSMesaGetProcAddress(name));             \
  if (ctx->gl_.member == nullptr) {                                                 \
    return core::Internal(std::string("OSMesa has no OpenGL entry point ") + name); \
  }
  TOCSIM_GL_FUNCTIONS(TOCSIM_GL_LOAD)
#undef TOCSIM_GL_LOAD
  int major = 0, minor = 0;
  ctx->gl_.GetIntegerv(GL_MAJOR_VERSION, &major);
  ctx->gl_.GetIntegerv(GL_MINOR_VERSION, &minor);
  if (major * 10 + minor < 33) {
    return core::Internal("OSMesa gave OpenGL " + std::to_string(major) + "." +
                          std::to_string(minor) + "; the renderer needs 3.3 core");
  }
  return ctx;
}

bool GlContext::MakeCurrent() {
  return OSMesaMakeCurrent(os_->context, os_->buffer.data(), GL_UNSIGNED_BYTE, os_->width,
                           os_->height) == GL_TRUE;
}

GlContext::~GlContext() {
  if (os_ && os_->context != nullptr) OSMesaDestroyContext(os_->context);
}

}  // namespace tocsim::render

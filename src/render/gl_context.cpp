#include "render/gl_context.h"

#include <cstdio>
#include <string>
#include <vector>

#include <GL/osmesa.h>
#include <dlfcn.h>

namespace tocsim::render {
namespace {

// OSMesa's entry points, resolved from the library loaded at the first context: a run that never
// renders never maps libOSMesa and the libLLVM it pulls in (tens of milliseconds of process start)
struct OsMesaLibrary {
  decltype(&OSMesaCreateContextAttribs) create_context = nullptr;
  decltype(&OSMesaMakeCurrent) make_current = nullptr;
  decltype(&OSMesaDestroyContext) destroy_context = nullptr;
  decltype(&OSMesaGetProcAddress) get_proc_address = nullptr;
  std::string error;  // why it could not be loaded; empty when every entry point is there
};

template <typename F>
bool Resolve(void* handle, const char* name, F& f, std::string& error) {
  f = reinterpret_cast<F>(dlsym(handle, name));
  if (f == nullptr) error = std::string("libOSMesa has no ") + name;
  return f != nullptr;
}

OsMesaLibrary LoadOsMesa() {
  OsMesaLibrary lib;
  // the soname Mesa ships (package libosmesa6), then older and development names
  void* handle = nullptr;
  for (const char* name : {"libOSMesa.so.8", "libOSMesa.so.6", "libOSMesa.so"}) {
    handle = dlopen(name, RTLD_NOW | RTLD_LOCAL);
    if (handle != nullptr) break;
  }
  if (handle == nullptr) {
    const char* why = dlerror();
    lib.error = std::string("cannot load libOSMesa.so.8 (install libosmesa6 from Mesa >= 20)") +
                (why != nullptr ? std::string(": ") + why : std::string());
    return lib;
  }
  // the library stays loaded for the life of the process: contexts may be made at any time
  Resolve(handle, "OSMesaCreateContextAttribs", lib.create_context, lib.error) &&
      Resolve(handle, "OSMesaMakeCurrent", lib.make_current, lib.error) &&
      Resolve(handle, "OSMesaDestroyContext", lib.destroy_context, lib.error) &&
      Resolve(handle, "OSMesaGetProcAddress", lib.get_proc_address, lib.error);
  return lib;
}

// loaded once, on first use, by whichever thread gets there first
const OsMesaLibrary& Library() {
  static const OsMesaLibrary lib = LoadOsMesa();
  return lib;
}

}  // namespace

struct GlContext::OsMesa {
  OSMesaContext context = nullptr;
  int width = 0, height = 0;
  // the default colour buffer OSMesa renders into; frames go to our own framebuffer objects
  std::vector<unsigned char> buffer;
};

core::Result<std::unique_ptr<GlContext>> GlContext::Create(int width, int height) {
  const OsMesaLibrary& lib = Library();
  if (!lib.error.empty()) return core::Internal(lib.error);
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
  ctx->os_->context = lib.create_context(attribs, nullptr);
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
  ctx->gl_.member = reinterpret_cast<type>(lib.get_proc_address(name));             \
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
  return Library().make_current(os_->context, os_->buffer.data(), GL_UNSIGNED_BYTE, os_->width,
                                os_->height) == GL_TRUE;
}

GlContext::~GlContext() {
  if (os_ && os_->context != nullptr) Library().destroy_context(os_->context);
}

}  // namespace tocsim::render

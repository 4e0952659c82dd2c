#include "render/context/osmesa_context.h"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/glcorearb.h>

#include <cstdlib>
#include <stdexcept>

namespace apsis::render {

namespace {
constexpr int kBufferSide = 16;
}

OsMesaContext::OsMesaContext() : buffer_(kBufferSide * kBufferSide * 4) {
  // The shader cache would write to $HOME; rendering is identical without it.
  setenv("MESA_SHADER_CACHE_DISABLE", "true", 0);
  const int attribs[] = {OSMESA_FORMAT,
                         OSMESA_RGBA,
                         OSMESA_DEPTH_BITS,
                         24,
                         OSMESA_PROFILE,
                         OSMESA_CORE_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION,
                         3,
                         OSMESA_CONTEXT_MINOR_VERSION,
                         3,
                         0};
  ctx_ = OSMesaCreateContextAttribs(attribs, nullptr);
  if (!ctx_) throw std::runtime_error("OSMesa: cannot create a GL 3.3 core context");
  make_current();
}

OsMesaContext::~OsMesaContext() {
  if (ctx_) OSMesaDestroyContext(ctx_);
}

void OsMesaContext::make_current() {
  if (!OSMesaMakeCurrent(ctx_, buffer_.data(), GL_UNSIGNED_BYTE, kBufferSide, kBufferSide)) {
    throw std::runtime_error("OSMesa: cannot make the context current");
  }
}

std::string OsMesaContext::fingerprint() const {
  const auto* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  const auto* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  if (!renderer || !version) {
    throw std::runtime_error("OSMesa: glGetString returned NULL (link -lOSMesa before -lOpenGL)");
  }
  return std::string(renderer) + " | " + version;
}

std::unique_ptr<GlContext> create_offscreen_context() { return std::make_unique<OsMesaContext>(); }

}  // namespace apsis::render

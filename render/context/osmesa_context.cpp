#include "render/context/osmesa_context.h"

#include "render/context/gl_functions.h"
// After epoxy/gl.h: osmesa.h's #include <GL/gl.h> is then a no-op, the types are epoxy's.
#include <GL/osmesa.h>

#include <stdexcept>

#include "render/context/mesa_shader_cache.h"

namespace apsis::render {

namespace {
constexpr int kBufferSide = 16;
void* osmesa_proc(const char* name) { return reinterpret_cast<void*>(OSMesaGetProcAddress(name)); }
}  // namespace

OsMesaContext::OsMesaContext() : buffer_(kBufferSide * kBufferSide * 4) {
  configure_mesa_environment();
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
  if (!ctx_) return;
  try {
    make_current();
    release_resources();
  } catch (const std::exception&) {
  }
  OSMesaDestroyContext(static_cast<OSMesaContext>(ctx_));
}

void OsMesaContext::make_current() {
  if (!OSMesaMakeCurrent(static_cast<OSMesaContext>(ctx_), buffer_.data(), GL_UNSIGNED_BYTE,
                         kBufferSide, kBufferSide)) {
    throw std::runtime_error("OSMesa: cannot make the context current");
  }
  load_gl_functions(osmesa_proc, "OSMesa");
}

std::string OsMesaContext::fingerprint() const {
  const auto* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  const auto* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  if (!renderer || !version) throw std::runtime_error("OSMesa: glGetString returned NULL");
  return std::string(renderer) + " | " + version;
}

}  // namespace apsis::render

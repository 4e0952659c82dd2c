#include "render/context/osmesa_context.h"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/glcorearb.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <stdexcept>

namespace apsis::render {

namespace {
constexpr int kBufferSide = 16;

// llvmpipe compiles every shader variant with LLVM at first use, about 0.3 s of CPU a process
// (measured: `apsis render` 1.0 s CPU without the cache, 0.7 s with it). Mesa's disk cache keeps
// the machine code between processes; the pixels are the same either way. It goes to apsis's
// own folder under $XDG_CACHE_HOME (or ~/.cache), never Mesa's default, and is disabled when no
// such folder can be made. The user's MESA_SHADER_CACHE_* settings win (the tests disable it).
void use_shader_cache() {
  namespace fs = std::filesystem;
  if (std::getenv("MESA_SHADER_CACHE_DISABLE") || std::getenv("MESA_SHADER_CACHE_DIR")) return;
  fs::path base;
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg) {
    base = xdg;
  } else if (const char* home = std::getenv("HOME"); home && *home) {
    base = fs::path(home) / ".cache";
  }
  std::error_code ec;
  const fs::path dir = base / "apsis" / "mesa-shader-cache";
  if (base.empty() || (fs::create_directories(dir, ec), ec) || access(dir.c_str(), W_OK) != 0) {
    setenv("MESA_SHADER_CACHE_DISABLE", "true", 0);
    return;
  }
  setenv("MESA_SHADER_CACHE_DIR", dir.c_str(), 0);
}
}  // namespace

OsMesaContext::OsMesaContext() : buffer_(kBufferSide * kBufferSide * 4) {
  use_shader_cache();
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

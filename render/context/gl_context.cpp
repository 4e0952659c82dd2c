#include "render/context/gl_context.h"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <stdexcept>

#include "compute/core/input_error.h"
#include "render/context/egl_context.h"
#include "render/context/mesa_shader_cache.h"
#ifdef APSIS_HAVE_OSMESA
#include "render/context/osmesa_context.h"
#endif

namespace apsis::render {

void use_apsis_shader_cache() {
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

void use_unoptimised_shader_jit() { setenv("GALLIVM_PERF", "nopt", 0); }

void configure_mesa_environment() {
  static std::once_flag once;
  std::call_once(once, [] {
    use_apsis_shader_cache();
    use_unoptimised_shader_jit();
  });
}

GlBackend parse_gl_backend(const std::string& name, const std::string& field) {
  if (name == "osmesa") return GlBackend::osmesa;
  if (name == "egl") return GlBackend::egl;
  if (name == "auto") return GlBackend::automatic;
  throw InputError(field + ": expected osmesa, egl or auto, got '" + name + "'");
}

std::string gl_backend_name(GlBackend b) {
  switch (b) {
    case GlBackend::osmesa:
      return "osmesa";
    case GlBackend::egl:
      return "egl";
    case GlBackend::automatic:
      break;
  }
  return "auto";
}

GlBackend gl_backend_from_environment() {
  const char* env = std::getenv("APSIS_GL");
  return env && *env ? parse_gl_backend(env, "APSIS_GL") : GlBackend::automatic;
}

std::vector<GlBackend> compiled_gl_backends() {
#ifdef APSIS_HAVE_OSMESA
  return {GlBackend::egl, GlBackend::osmesa};
#else
  return {GlBackend::egl};
#endif
}

std::unique_ptr<GlContext> create_offscreen_context(GlBackend backend) {
  switch (backend) {
    case GlBackend::egl:
      return std::make_unique<EglContext>();
    case GlBackend::osmesa:
#ifdef APSIS_HAVE_OSMESA
      return std::make_unique<OsMesaContext>();
#else
      throw std::runtime_error("this build of apsis has no OSMesa (APSIS_WITH_OSMESA=OFF)");
#endif
    case GlBackend::automatic:
      break;
  }
  try {
    return std::make_unique<EglContext>();
  } catch (const std::runtime_error& egl_error) {
#ifdef APSIS_HAVE_OSMESA
    return std::make_unique<OsMesaContext>();
#else
    throw;
#endif
  }
}

std::unique_ptr<GlContext> create_offscreen_context() {
  return create_offscreen_context(gl_backend_from_environment());
}

GlContext& thread_offscreen_context(GlBackend backend) {
  // Destroyed at thread exit (for the main thread: in exit(), before static destructors and
  // atexit handlers, so while Mesa is still whole).
  thread_local std::map<GlBackend, std::unique_ptr<GlContext>> contexts;
  std::unique_ptr<GlContext>& ctx = contexts[backend];
  if (ctx) {
    ctx->make_current();
  } else {
    ctx = create_offscreen_context(backend);
  }
  return *ctx;
}

}  // namespace apsis::render

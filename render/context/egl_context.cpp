#include "render/context/egl_context.h"

#include <epoxy/egl.h>

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "render/context/gl_functions.h"
#include "render/context/mesa_shader_cache.h"

namespace apsis::render {

namespace {

bool has_extension(const char* list, const char* name) {
  if (!list) return false;
  const size_t n = std::strlen(name);
  for (const char* p = list; (p = std::strstr(p, name)); p += n) {
    if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
  }
  return false;
}

void* egl_proc(const char* name) { return reinterpret_cast<void*>(eglGetProcAddress(name)); }

// Mesa's software device when the client can enumerate devices, else the surfaceless platform.
EGLDisplay open_display(std::string& platform) {
  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (has_extension(client, "EGL_EXT_device_enumeration") &&
      has_extension(client, "EGL_EXT_platform_device")) {
    EGLint count = 0;
    eglQueryDevicesEXT(0, nullptr, &count);
    std::vector<EGLDeviceEXT> devices(static_cast<size_t>(std::max(count, 0)));
    if (count > 0 && eglQueryDevicesEXT(count, devices.data(), &count)) {
      for (EGLDeviceEXT d : devices) {
        if (!has_extension(eglQueryDeviceStringEXT(d, EGL_EXTENSIONS), "EGL_MESA_device_software"))
          continue;
        EGLDisplay dpy = eglGetPlatformDisplayEXT(EGL_PLATFORM_DEVICE_EXT, d, nullptr);
        if (dpy != EGL_NO_DISPLAY) {
          platform = "device (EGL_MESA_device_software)";
          return dpy;
        }
      }
    }
  }
  if (has_extension(client, "EGL_MESA_platform_surfaceless")) {
    EGLDisplay dpy =
        eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (dpy != EGL_NO_DISPLAY) {
      platform = "surfaceless";
      return dpy;
    }
  }
  throw std::runtime_error(
      "EGL: neither Mesa's software device nor the surfaceless platform is available");
}

}  // namespace

EglContext::EglContext() {
  configure_mesa_environment();
  EGLDisplay dpy = open_display(platform_);
  EGLint major = 0, minor = 0;
  if (!eglInitialize(dpy, &major, &minor)) throw std::runtime_error("EGL: eglInitialize failed");
  display_ = dpy;
  if (!has_extension(eglQueryString(dpy, EGL_EXTENSIONS), "EGL_KHR_surfaceless_context")) {
    throw std::runtime_error("EGL: no EGL_KHR_surfaceless_context");
  }
  if (!eglBindAPI(EGL_OPENGL_API)) throw std::runtime_error("EGL: no desktop OpenGL API");
  const EGLint config_attribs[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE,
                                   EGL_OPENGL_BIT, EGL_NONE};
  EGLConfig config = nullptr;
  EGLint n = 0;
  if (!eglChooseConfig(dpy, config_attribs, &config, 1, &n) || n < 1) {
    // Mesa offers configless contexts (EGL_KHR_no_config_context); we need no surface.
    config = EGL_NO_CONFIG_KHR;
  }
  const EGLint context_attribs[] = {EGL_CONTEXT_MAJOR_VERSION,
                                    3,
                                    EGL_CONTEXT_MINOR_VERSION,
                                    3,
                                    EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                    EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                    EGL_NONE};
  context_ = eglCreateContext(dpy, config, EGL_NO_CONTEXT, context_attribs);
  if (context_ == EGL_NO_CONTEXT) {
    throw std::runtime_error("EGL: cannot create a GL 3.3 core context (error " +
                             std::to_string(eglGetError()) + ")");
  }
  make_current();
}

EglContext::~EglContext() {
  if (context_ == EGL_NO_CONTEXT) return;
  try {
    make_current();
    release_resources();
  } catch (const std::exception&) {
  }
  eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  eglDestroyContext(display_, context_);
  // No eglTerminate: the display is one per process and shared with any other context.
}

void EglContext::make_current() {
  if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_)) {
    throw std::runtime_error("EGL: cannot make the context current");
  }
  // EGL_KHR_client_get_all_proc_addresses: eglGetProcAddress gives core functions too.
  load_gl_functions(egl_proc, "EGL");
}

std::string EglContext::fingerprint() const {
  const auto* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  const auto* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  if (!renderer || !version) throw std::runtime_error("EGL: glGetString returned NULL");
  return std::string(renderer) + " | " + version;
}

}  // namespace apsis::render

// render/context/egl_context.h: the EGL backend, headless: Mesa's software device
// (EGL_EXT_platform_device with EGL_MESA_device_software), else the surfaceless platform
// (EGL_MESA_platform_surfaceless), no X or Wayland, no surface (EGL_KHR_surfaceless_context:
// we draw into our own FBO). The software device is asked for by name so that a machine with a
// GPU still renders with llvmpipe and the goldens hold.
#pragma once
#include <string>

#include "render/context/gl_context.h"

namespace apsis::render {

class EglContext : public GlContext {
 public:
  EglContext();  // GL core profile 3.3 (Mesa 22.3 gives 4.5); throws std::runtime_error
  ~EglContext() override;
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;

  void make_current() override;
  std::string fingerprint() const override;
  std::string backend() const override { return "egl"; }
  // "device (EGL_MESA_device_software)" or "surfaceless": how the display was opened.
  const std::string& platform() const { return platform_; }

 private:
  void* display_ = nullptr;  // EGLDisplay
  void* context_ = nullptr;  // EGLContext
  std::string platform_;
};

}  // namespace apsis::render

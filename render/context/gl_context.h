// render/context/gl_context.h: one interface for an off-screen OpenGL context. Backends are
// sibling classes (the VTK way): OSMesa now; an EGL-surfaceless one can stand beside it (Mesa
// 25.1 removed OSMesa). Rendering always goes into a framebuffer object we own
// (render/context/framebuffer.h), so the backend only has to provide a current context.
#pragma once
#include <memory>
#include <string>

namespace apsis::render {

class GlContext {
 public:
  virtual ~GlContext() = default;
  // Makes the context current on this thread.
  virtual void make_current() = 0;
  // "GL_RENDERER | GL_VERSION", recorded in golden/FINGERPRINT.
  virtual std::string fingerprint() const = 0;
  // The backend's name ("osmesa").
  virtual std::string backend() const = 0;
};

// The default off-screen context of this build (a GL 3.3+ core profile). Throws
// std::runtime_error when no context can be created.
std::unique_ptr<GlContext> create_offscreen_context();

}  // namespace apsis::render

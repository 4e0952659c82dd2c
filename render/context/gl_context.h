// render/context/gl_context.h: one interface for an off-screen OpenGL context, with two sibling
// backends (the VTK way): EGL on Mesa's software device (render/context/egl_context.h), which
// survives Mesa 25.1's removal of OSMesa, and OSMesa (render/context/osmesa_context.h, built
// when APSIS_WITH_OSMESA is on). Both run llvmpipe and give the same pixels. Rendering always
// goes into a framebuffer object we own (render/context/framebuffer.h), so the backend only has
// to provide a current context and the GL entry points.
#pragma once
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace apsis::render {

enum class GlBackend { osmesa, egl, automatic };

class GlContext {
 public:
  virtual ~GlContext() = default;
  // Makes the context current on this thread and points the GL functions at this backend.
  virtual void make_current() = 0;
  // "GL_RENDERER | GL_VERSION", recorded in golden/FINGERPRINT.
  virtual std::string fingerprint() const = 0;
  // The backend's name ("osmesa", "egl").
  virtual std::string backend() const = 0;

  // A GL object kept as long as the context (the Earth texture and its mipmaps, meshes): made
  // by `make` the first time `key` is asked for, so a process that renders several views with
  // one context builds each once.
  template <class T>
  T& resource(const std::string& key, const std::function<std::unique_ptr<T>()>& make) {
    auto it = resources_.find(key);
    if (it == resources_.end()) {
      std::shared_ptr<T> made(make().release());
      it = resources_.emplace(key, std::shared_ptr<void>(made, made.get())).first;
    }
    return *static_cast<T*>(it->second.get());
  }

 protected:
  // Destroys the cached GL objects while the context still exists (backends call it first in
  // their destructors, current).
  void release_resources() { resources_.clear(); }

 private:
  std::map<std::string, std::shared_ptr<void>> resources_;
};

// "osmesa", "egl" or "auto"; throws apsis::InputError naming `field` otherwise.
GlBackend parse_gl_backend(const std::string& name, const std::string& field = "--gl");
std::string gl_backend_name(GlBackend backend);
// $APSIS_GL when set (osmesa, egl, auto), else auto.
GlBackend gl_backend_from_environment();
// The backends compiled into this build (EGL always; OSMesa with APSIS_WITH_OSMESA).
std::vector<GlBackend> compiled_gl_backends();

// An off-screen GL 3.3+ core context, current. `automatic` prefers EGL and falls back to OSMesa
// when EGL cannot make a context. Throws std::runtime_error when no context can be created.
std::unique_ptr<GlContext> create_offscreen_context(GlBackend backend);
// The backend of $APSIS_GL (auto when unset).
std::unique_ptr<GlContext> create_offscreen_context();

// This thread's off-screen context for `backend`, made on first use and kept (with its cached
// resources: compiled programs, the Earth textures, meshes) until the thread ends; current on
// return. A process that briefs many events (the nightly job, a benchmark) then creates the
// context, compiles the shaders (llvmpipe JIT-compiles each program's variants on first draw)
// and uploads the Earth maps once a thread instead of once an event. Views must therefore set
// every GL state they rely on, as they already do for the second view of a briefing.
GlContext& thread_offscreen_context(GlBackend backend);

}  // namespace apsis::render

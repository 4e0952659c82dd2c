// render/context/osmesa_context.h: the OSMesa backend (Mesa's llvmpipe, software,
// deterministic). Mesa removed OSMesa in 25.1; the build leaves it out with
// -DAPSIS_WITH_OSMESA=OFF.
#pragma once
#include <memory>
#include <vector>

#include "render/context/gl_context.h"

namespace apsis::render {

class OsMesaContext : public GlContext {
 public:
  OsMesaContext();  // GL core profile 3.3 (Mesa 22.3 gives 4.5); throws on failure
  ~OsMesaContext() override;
  OsMesaContext(const OsMesaContext&) = delete;
  OsMesaContext& operator=(const OsMesaContext&) = delete;

  void make_current() override;
  std::string fingerprint() const override;
  std::string backend() const override { return "osmesa"; }

 private:
  void* ctx_ = nullptr;  // OSMesaContext (osmesa.h includes GL/gl.h, which epoxy forbids here)
  // OSMesa needs a colour buffer to make a context current; we draw into our own FBO, so a
  // small one suffices.
  std::vector<unsigned char> buffer_;
};

}  // namespace apsis::render

// render/context/osmesa_context.h: the OSMesa backend (Mesa's llvmpipe, software, deterministic).
#pragma once
#include <GL/osmesa.h>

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
  OSMesaContext ctx_ = nullptr;
  // OSMesa needs a colour buffer to make a context current; we draw into our own FBO, so a
  // small one suffices.
  std::vector<unsigned char> buffer_;
};

}  // namespace apsis::render

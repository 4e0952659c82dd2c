#include "render/context/gl_functions.h"

#include <stdexcept>

namespace apsis::render {

void load_gl_functions(GlProcLoader load, const std::string& backend) {
  // `#name` and `epoxy_##name` take the argument unexpanded (epoxy #defines glFoo as
  // epoxy_glFoo), so each line assigns epoxy's pointer for glFoo.
#define APSIS_LOAD_GL(name)                                                          \
  if (void* p = load(#name)) {                                                       \
    epoxy_##name = reinterpret_cast<decltype(epoxy_##name)>(p);                      \
  } else {                                                                           \
    throw std::runtime_error(backend + ": no GL entry point " + std::string(#name)); \
  }
  APSIS_GL_FUNCTIONS(APSIS_LOAD_GL)
#undef APSIS_LOAD_GL
}

}  // namespace apsis::render

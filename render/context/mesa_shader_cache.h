// render/context/mesa_shader_cache.h: where Mesa keeps compiled shaders between processes.
#pragma once

namespace apsis::render {

// llvmpipe compiles every shader variant with LLVM at first use, about 0.3 s of CPU a process
// (measured: `apsis render` 1.0 s CPU without the cache, 0.7 s with it). Mesa's disk cache keeps
// the machine code between processes; the pixels are the same either way. It goes to apsis's
// own folder under $XDG_CACHE_HOME (or ~/.cache), never Mesa's default, and is disabled when no
// such folder can be made. The user's MESA_SHADER_CACHE_* settings win (the tests disable it).
// Call before creating a context (both backends do).
void use_apsis_shader_cache();

}  // namespace apsis::render

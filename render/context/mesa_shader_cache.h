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

// llvmpipe runs LLVM's IR optimisation passes on every shader variant it JIT-compiles; our
// shaders are a few lines each and the frames small, so the passes cost more than they save:
// GALLIVM_PERF=nopt (a documented Mesa setting) cut a default briefing from 1.07 to 0.91 s of
// CPU with the PDF byte-identical (the pixels do not change). Set unless the user set
// GALLIVM_PERF. Call before creating a context (both backends do).
void use_unoptimised_shader_jit();

// Both of the above, once a process: the nightly's worker threads make their contexts at the
// same time, and setenv must not run while another thread reads the environment.
void configure_mesa_environment();

}  // namespace apsis::render

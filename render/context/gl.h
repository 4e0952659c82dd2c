// render/context/gl.h: the OpenGL core-profile API as the render layer uses it, through
// libepoxy (Debian's GL loader): every glFoo is a call through epoxy's function pointer
// epoxy_glFoo, so no GL library's symbols are linked and the backend is chosen at run time.
// The backend fills the pointers the render layer uses (render/context/gl_functions.h) from its
// own get-proc-address, because epoxy on its own resolves only through GLX or EGL and aborts
// under OSMesa ("Couldn't find current GLX or EGL context", epoxy 1.5.10 dispatch_common.c).
#pragma once
#include <epoxy/gl.h>

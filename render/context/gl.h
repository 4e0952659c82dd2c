// render/context/gl.h: the OpenGL core-profile API as the render layer uses it. The OSMesa
// library exports the GL entry points itself; this build links it alone (no glvnd libOpenGL),
// so direct calls resolve to Mesa.
#pragma once
#define GL_GLEXT_PROTOTYPES 1
#include <GL/glcorearb.h>

// render/render.h: the rooms of the render layer (apsis_render: off-screen GL, scenes, views).
#pragma once
#include "render/assets/texture.h"          // JPEG/PNG decoding, GL textures, the Earth map
#include "render/context/framebuffer.h"     // our multisampled FBO and RGB read-back
#include "render/context/gl.h"              // the OpenGL core-profile API of the render layer
#include "render/context/gl_context.h"      // GlContext interface (OSMesa backend)
#include "render/context/osmesa_context.h"  // the OSMesa backend
#include "render/image/rgb_image.h"         // RGB images, PNG I/O
#include "render/scene/background.h"        // the dark gradient behind 3-D views
#include "render/scene/camera.h"            // perspective camera
#include "render/scene/flat_batch.h"        // screen-space lines, disks, rings
#include "render/scene/shader.h"            // GLSL programs
#include "render/scene/sphere_mesh.h"       // UV sphere
#include "render/views/mav_ascent_view.h"   // the "mav_ascent" view (a fan of ascents over Mars)
#include "render/views/orbits_view.h"       // the "orbits" view

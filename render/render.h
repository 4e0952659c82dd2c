// render/render.h: the rooms of the render layer (apsis_render: off-screen GL, scenes, views).
#pragma once
#include "render/assets/model.h"          // spacecraft models (assimp), the bundled ones by type
#include "render/assets/texture.h"        // JPEG/PNG decoding, GL textures, the Earth map
#include "render/context/egl_context.h"   // the EGL backend (Mesa software device, headless)
#include "render/context/framebuffer.h"   // our multisampled FBO and RGB read-back
#include "render/context/gl.h"            // the OpenGL core-profile API of the render layer
#include "render/context/gl_context.h"    // GlContext interface, backend factory (--gl)
#include "render/context/gl_functions.h"  // the GL entry points the backends load
#include "render/context/mesa_shader_cache.h"  // Mesa's shader cache folder
#include "render/context/osmesa_context.h"     // the OSMesa backend (APSIS_WITH_OSMESA)
#include "render/context/render_thread.h"      // a thread that draws, keeping its GL contexts
#include "render/image/rgb_image.h"            // RGB images, PNG I/O
#include "render/scene/background.h"           // the dark gradient behind 3-D views
#include "render/scene/camera.h"               // perspective camera
#include "render/scene/flat_batch.h"           // screen-space lines, disks, rings
#include "render/scene/lit_program.h"      // the shared lit shader, materials, depth-sorted scenes
#include "render/scene/mesh.h"             // meshes and primitive shapes
#include "render/scene/shader.h"           // GLSL programs
#include "render/views/encounter_view.h"   // the "encounter" close-up at TCA
#include "render/views/mav_ascent_view.h"  // the "mav_ascent" view (a fan of ascents over Mars)
#include "render/views/orbits_view.h"      // the "orbits" view
#include "render/views/ric_view.h"         // the "ric" view: relative track, 3-sigma tube
#include "render/views/scale_bar.h"        // the scale bar of the close-up and the RIC view
#include "render/views/view.h"             // view options, results, labels, object colours

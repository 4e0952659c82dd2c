# apsis_render: off-screen OpenGL. GL entry points go through libepoxy's dispatch, filled by the
# chosen backend (render/context/gl.h), so no GL library is linked and the EGL and OSMesa
# backends live in one binary without the glvnd/OSMesa symbol clash.
option(APSIS_WITH_OSMESA "Build the OSMesa backend (Mesa 25.1 removed OSMesa; EGL stays)" ON)
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)
find_package(PNG REQUIRED)
find_package(JPEG REQUIRED)
find_package(assimp REQUIRED)

add_library(apsis_render STATIC
  context/gl_context.cpp
  context/gl_functions.cpp
  context/egl_context.cpp
  context/framebuffer.cpp
  context/render_thread.cpp
  image/rgb_image.cpp
  scene/shader.cpp
  scene/camera.cpp
  scene/flat_batch.cpp
  scene/background.cpp
  scene/mesh.cpp
  scene/lit_program.cpp
  assets/texture.cpp
  assets/model.cpp
  views/orbits_view.cpp
  views/mav_ascent_view.cpp
  views/encounter_view.cpp
  views/ric_view.cpp
  views/scale_bar.cpp
)
target_include_directories(apsis_render PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(apsis_render PUBLIC apsis_compute PkgConfig::EPOXY PRIVATE PNG::PNG JPEG::JPEG)
# Eigen is in 9 of its 18 units (top-level CMakeLists.txt says why).
apsis_precompile_headers(apsis_render <Eigen/Dense> <algorithm> <cmath> <limits> <map> <memory>
  <optional> <stdexcept> <string> <vector>)
if(APSIS_WITH_OSMESA)
  pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
  target_sources(apsis_render PRIVATE context/osmesa_context.cpp)
  target_compile_definitions(apsis_render PRIVATE APSIS_HAVE_OSMESA=1)
  target_link_libraries(apsis_render PRIVATE PkgConfig::OSMESA)
endif()
target_link_libraries(apsis_render PRIVATE assimp::assimp)
target_compile_definitions(apsis_render PRIVATE APSIS_MODEL_DIR="${PROJECT_SOURCE_DIR}/data/models")

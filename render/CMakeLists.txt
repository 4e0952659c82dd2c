# apsis_render: off-screen OpenGL. The OSMesa backend links libOSMesa alone (it exports the GL
# entry points); linking glvnd's libOpenGL in front of it makes glGetString return NULL.
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_package(PNG REQUIRED)
find_package(JPEG REQUIRED)

add_library(apsis_render STATIC
  context/osmesa_context.cpp
  context/framebuffer.cpp
  image/rgb_image.cpp
  scene/shader.cpp
  scene/camera.cpp
  scene/sphere_mesh.cpp
  scene/flat_batch.cpp
  scene/background.cpp
  assets/texture.cpp
  views/orbits_view.cpp
  views/mav_ascent_view.cpp
)
target_include_directories(apsis_render PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(apsis_render PUBLIC apsis_compute PRIVATE PkgConfig::OSMESA PNG::PNG JPEG::JPEG)

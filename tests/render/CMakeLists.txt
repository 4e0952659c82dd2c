apsis_test_suite(apsis_render_tests
  SOURCES orbits_view_test.cpp mav_ascent_view_test.cpp gl_context_test.cpp encounter_view_test.cpp
    render_thread_test.cpp
  LIBS apsis_report apsis_render apsis_compute
  LABELS render)
# GoogleTest and nlohmann-json are in all 4 units, Eigen in 3 (top-level CMakeLists.txt).
apsis_precompile_headers(apsis_render_tests <gtest/gtest.h> <Eigen/Dense> <nlohmann/json.hpp>
  <algorithm> <cmath> <limits> <map> <memory> <optional> <stdexcept> <string> <vector>)
target_compile_definitions(apsis_render_tests PRIVATE
  APSIS_MAKE_MODELS="$<TARGET_FILE:apsis_make_models>")
add_dependencies(apsis_render_tests apsis_make_models)

apsis_test_suite(apsis_render_tests
  SOURCES orbits_view_test.cpp mav_ascent_view_test.cpp gl_context_test.cpp encounter_view_test.cpp
    render_thread_test.cpp
  LIBS apsis_report apsis_render apsis_compute
  LABELS render)
target_compile_definitions(apsis_render_tests PRIVATE
  APSIS_MAKE_MODELS="$<TARGET_FILE:apsis_make_models>")
add_dependencies(apsis_render_tests apsis_make_models)

apsis_test_suite(apsis_cli_tests
  SOURCES cli_test.cpp mav_cli_test.cpp
  LIBS apsis_report apsis_render apsis_compute
  LABELS cli)
target_compile_definitions(apsis_cli_tests PRIVATE
  APSIS_CLI="$<TARGET_FILE:apsis>"
  APSIS_MAKE_DEFAULT_EVENT="$<TARGET_FILE:apsis_make_default_event>")
add_dependencies(apsis_cli_tests apsis apsis_make_default_event)

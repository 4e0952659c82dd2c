apsis_test_suite(apsis_cli_tests
  SOURCES cli_test.cpp mav_cli_test.cpp
  LIBS apsis_report apsis_render apsis_compute
  LABELS cli)
target_compile_definitions(apsis_cli_tests PRIVATE
  APSIS_CLI="$<TARGET_FILE:apsis>"
  APSIS_MAKE_DEFAULT_EVENT="$<TARGET_FILE:apsis_make_default_event>")
add_dependencies(apsis_cli_tests apsis apsis_make_default_event)

# `apsis decide --json` validated against its JSON Schema, and `brief --decision` byte-identical
# to `brief EVENT` (python3-jsonschema from Debian as the validator).
add_test(NAME Cli.DecisionJsonMatchesSchema
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/decision_schema_test.py $<TARGET_FILE:apsis>
          ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/test-artifacts/decision)
set_tests_properties(Cli.DecisionJsonMatchesSchema PROPERTIES LABELS cli TIMEOUT 300
  ENVIRONMENT "MESA_SHADER_CACHE_DISABLE=true;LP_NUM_THREADS=1")

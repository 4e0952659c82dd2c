# The nightly job end to end (`apsis nightly`, `apsis nightly-summary`) on SQLite and PostgreSQL.
# One ctest test runs the whole executable, so the throwaway PostgreSQL cluster starts once.
find_package(SQLiteCpp REQUIRED)
add_executable(apsis_nightly_tests nightly_test.cpp)
# SQLiteCpp: a test edits a store behind the program's back.
target_link_libraries(apsis_nightly_tests PRIVATE apsis_store SQLiteCpp nlohmann_json::nlohmann_json
  GTest::gtest_main)
target_include_directories(apsis_nightly_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(apsis_nightly_tests PRIVATE
  APSIS_CLI="$<TARGET_FILE:apsis>"
  APSIS_SHARED_DIR_DEFAULT="${APSIS_SHARED_DIR}"
  APSIS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  APSIS_BUILD_DIR="${PROJECT_BINARY_DIR}")
add_dependencies(apsis_nightly_tests apsis)
add_test(NAME NightlyTests COMMAND apsis_nightly_tests)
set_tests_properties(NightlyTests PROPERTIES LABELS nightly TIMEOUT 1200
  ENVIRONMENT "MESA_SHADER_CACHE_DISABLE=true;LP_NUM_THREADS=1")

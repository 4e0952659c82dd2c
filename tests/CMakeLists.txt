# GoogleTest suites, one executable a layer, mirroring the source tree.
find_package(GTest REQUIRED)
include(GoogleTest)

function(apsis_test_suite name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest_main nlohmann_json::nlohmann_json)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    APSIS_SHARED_DIR_DEFAULT="${APSIS_SHARED_DIR}"
    APSIS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    APSIS_BUILD_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name}
    WORKING_DIRECTORY ${PROJECT_BINARY_DIR}
    PROPERTIES LABELS "${ARG_LABELS}"
    ENVIRONMENT "MESA_SHADER_CACHE_DISABLE=true;LP_NUM_THREADS=1"
    DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(compute)
add_subdirectory(render)
add_subdirectory(report)
add_subdirectory(cli)

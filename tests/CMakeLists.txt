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
  if(APSIS_FUZZ)
    # libFuzzer's coverage instrumentation is for the libraries the fuzz targets link; the test
    # suites' own units need only ASan + UBSan. Without it a test unit compiles in about a quarter
    # less CPU (tests/compute/pc/monte_carlo_test.cpp under clang 14: 23.3 s -> 18.2 s).
    # Not -O0: it halved the units' compile CPU (38.2 s -> 21.1 s for three units) but the
    # compute tests ran 3 to 18 times as long (Kolmogorov.CriticalValuesMatchScipy 5.5 s ->
    # 57 s, CI of 17 Dec 2026), probably because the linker keeps one copy of each inline
    # function (Eigen's templates, the headers') for the whole program, and may keep a test
    # unit's -O0 copy for the libraries' calls too.
    target_compile_options(${name} PRIVATE -fno-sanitize=fuzzer-no-link)
  else()
    # The gcc build compiles the suites' own units at -O1 (after the Release -O3; CI's 40
    # minutes, issue 15): 54.1 s -> 41.7 s of CPU (user + sys) for six test units picked at
    # random (g++ 12, 17 Dec 2026; tests/cli/cli_test.cpp 14.1 s -> 9.0 s). The libraries' own
    # functions stay -O3; an inline function that a test unit also emits may run as its -O1
    # copy (the linker keeps one), with the same results: without -ffast-math, and without FMA
    # (not in x86-64's baseline), IEEE arithmetic does not depend on -O. ctest ran the whole
    # suite in 237 s after this against 281 s before (fresh clones, 17 Dec 2026).
    target_compile_options(${name} PRIVATE -O1)
  endif()
  gtest_discover_tests(${name}
    WORKING_DIRECTORY ${PROJECT_BINARY_DIR}
    PROPERTIES LABELS "${ARG_LABELS}"
    ENVIRONMENT "MESA_SHADER_CACHE_DISABLE=true;LP_NUM_THREADS=1"
    DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(compute)
add_subdirectory(store)
add_subdirectory(nightly)
add_subdirectory(render)
add_subdirectory(report)
add_subdirectory(cli)
add_subdirectory(fuzz)

# Acceptance criterion 6 of uq-mav.md 4.11: the MAV runs give the same bytes with g++ and
# clang++ (a build of its own, so it is a script test, not a GoogleTest).
add_test(NAME MavReproducibility.SameBytesWithGccAndClang
  COMMAND sh ${PROJECT_SOURCE_DIR}/tests/repro/two_compilers.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/repro)
set_tests_properties(MavReproducibility.SameBytesWithGccAndClang PROPERTIES
  SKIP_RETURN_CODE 77 LABELS compute TIMEOUT 900)

# Each layer's umbrella header lists every public header of the layer.
add_test(NAME Layout.UmbrellaHeadersListEveryHeader
  COMMAND python3 ${PROJECT_SOURCE_DIR}/tests/umbrella_headers_test.py ${PROJECT_SOURCE_DIR})
set_tests_properties(Layout.UmbrellaHeadersListEveryHeader PROPERTIES LABELS layout)

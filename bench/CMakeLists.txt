# Google Benchmark programs (speed is measured here, never in timed tests).
find_package(benchmark REQUIRED)
add_executable(apsis_bench_pc pc_bench.cpp)
target_link_libraries(apsis_bench_pc PRIVATE apsis_compute benchmark::benchmark)
target_compile_definitions(apsis_bench_pc PRIVATE
  APSIS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  APSIS_SHARED_DIR_DEFAULT="${APSIS_SHARED_DIR}")
add_executable(apsis_bench_casi casi_bench.cpp)
target_link_libraries(apsis_bench_casi PRIVATE apsis_compute benchmark::benchmark)
add_executable(apsis_bench_scaling scaling_bench.cpp)
target_link_libraries(apsis_bench_scaling PRIVATE apsis_compute benchmark::benchmark)
target_compile_definitions(apsis_bench_scaling PRIVATE
  APSIS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  APSIS_SHARED_DIR_DEFAULT="${APSIS_SHARED_DIR}")
add_executable(apsis_bench_mav_study mav_study_bench.cpp)
target_link_libraries(apsis_bench_mav_study PRIVATE apsis_compute benchmark::benchmark)
add_executable(apsis_bench_uq uq_bench.cpp)
target_link_libraries(apsis_bench_uq PRIVATE apsis_compute benchmark::benchmark)
add_executable(apsis_bench_mav mav_bench.cpp)
target_link_libraries(apsis_bench_mav PRIVATE apsis_compute benchmark::benchmark)
add_executable(apsis_bench_brief brief_bench.cpp)
target_link_libraries(apsis_bench_brief PRIVATE apsis_report apsis_render apsis_compute
  benchmark::benchmark)
target_compile_definitions(apsis_bench_brief PRIVATE APSIS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The allocator of the apsis command (cli/allocator.cpp), so the figures are the command's.
if(APSIS_JEMALLOC AND NOT APSIS_FUZZ)
  pkg_check_modules(JEMALLOC REQUIRED IMPORTED_TARGET jemalloc)
  target_sources(apsis_bench_brief PRIVATE ${PROJECT_SOURCE_DIR}/cli/allocator.cpp)
  target_link_libraries(apsis_bench_brief PRIVATE PkgConfig::JEMALLOC)
endif()
# `apsis brief` as a user runs it, a process a briefing, on every bundled event.
add_executable(apsis_bench_brief_command brief_command_bench.cpp)
target_link_libraries(apsis_bench_brief_command PRIVATE benchmark::benchmark)
target_compile_definitions(apsis_bench_brief_command PRIVATE APSIS_CLI="$<TARGET_FILE:apsis>"
  APSIS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(apsis_bench_brief_command apsis)
add_executable(apsis_bench_propagate propagate_bench.cpp)
target_link_libraries(apsis_bench_propagate PRIVATE apsis_compute benchmark::benchmark)
add_executable(apsis_bench_manoeuvre manoeuvre_bench.cpp)
target_link_libraries(apsis_bench_manoeuvre PRIVATE apsis_compute benchmark::benchmark)
target_compile_definitions(apsis_bench_manoeuvre PRIVATE APSIS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The store: SQLite and PostgreSQL (a throwaway local cluster, as the tests start).
add_executable(apsis_bench_store store_bench.cpp)
target_link_libraries(apsis_bench_store PRIVATE apsis_store benchmark::benchmark)
target_include_directories(apsis_bench_store PRIVATE ${PROJECT_SOURCE_DIR})
# The nightly job end to end (the apsis executable in a subprocess), SQLite and PostgreSQL.
add_executable(apsis_bench_nightly nightly_bench.cpp)
target_link_libraries(apsis_bench_nightly PRIVATE nlohmann_json::nlohmann_json benchmark::benchmark)
target_include_directories(apsis_bench_nightly PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(apsis_bench_nightly PRIVATE APSIS_CLI="$<TARGET_FILE:apsis>"
  APSIS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(apsis_bench_nightly apsis)
add_executable(apsis_bench_hall3d hall3d_bench.cpp)
target_link_libraries(apsis_bench_hall3d PRIVATE apsis_compute benchmark::benchmark)
target_compile_definitions(apsis_bench_hall3d PRIVATE APSIS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

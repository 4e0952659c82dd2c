# The `apsis` command.
find_package(CLI11 QUIET)
add_executable(apsis main.cpp event_options.cpp pc_command.cpp render_command.cpp brief_command.cpp decide_command.cpp casi_command.cpp
  scaled_pc_commands.cpp mav_command.cpp manoeuvre_command.cpp
  nightly/nightly_command.cpp nightly/nightly_run.cpp nightly/nightly_summary.cpp)
target_include_directories(apsis PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(apsis PRIVATE APSIS_VERSION="${PROJECT_VERSION}")
target_link_libraries(apsis PRIVATE apsis_report apsis_render apsis_store apsis_compute)
# CLI11, Eigen and nlohmann-json are in all 13 units (top-level CMakeLists.txt says why).
apsis_precompile_headers(apsis <CLI/CLI.hpp> <Eigen/Dense> <nlohmann/json.hpp> <algorithm> <cmath>
  <limits> <map> <memory> <optional> <stdexcept> <string> <vector>)
# jemalloc with transparent huge pages (cli/allocator.cpp says why); not under the sanitizers,
# whose allocator replaces malloc.
if(APSIS_JEMALLOC AND NOT APSIS_FUZZ)
  pkg_check_modules(JEMALLOC REQUIRED IMPORTED_TARGET jemalloc)
  target_sources(apsis PRIVATE allocator.cpp)
  target_link_libraries(apsis PRIVATE PkgConfig::JEMALLOC)
endif()

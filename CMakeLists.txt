cmake_minimum_required(VERSION 3.25)
project(apsis VERSION 0.1.0 LANGUAGES C CXX)

# apsis: conjunction assessment and UQ briefings. One library a layer, one-way dependencies:
# apsis_compute -> apsis_render -> apsis_report -> apsis (cli); apsis_store (the nightly job's
# event store) depends on apsis_compute only.
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(APSIS_BUILD_TESTS "Build the GoogleTest suite" ON)
option(APSIS_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(APSIS_JEMALLOC "Link the apsis command with jemalloc on huge pages (cli/allocator.cpp)" ON)
# Fuzzing and the sanitizer build (issue 15): clang's AddressSanitizer + UndefinedBehaviorSanitizer
# on every target, coverage for libFuzzer on every object, and tests/fuzz's targets as libFuzzer
# binaries. Configure a build of its own with CC=clang CXX=clang++ (scripts/fuzz does).
option(APSIS_FUZZ "Build with clang's ASan + UBSan and the libFuzzer targets of tests/fuzz" OFF)
# The reference material of other projects lives beside the checkout, never inside it.
set(APSIS_SHARED_DIR "${CMAKE_SOURCE_DIR}/../shared" CACHE PATH "Shared reference material (read in place)")

add_compile_options(-Wall -Wextra -Wno-unused-parameter)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # GCC 12 false positive on std::string concatenation (GCC PR 105651); clang has no such option.
  add_compile_options(-Wno-restrict)
endif()

if(APSIS_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "APSIS_FUZZ needs clang (CC=clang CXX=clang++): libFuzzer is clang's")
  endif()
  # -fno-sanitize-recover: undefined behaviour stops the run, so a fuzz run or a test fails on
  # it instead of printing a line nobody reads. float-divide-by-zero is left out of
  # -fsanitize=undefined by clang itself: IEEE division giving inf is used on purpose.
  set(apsis_sanitizers -fsanitize=address,undefined -fno-sanitize-recover=undefined)
  # -O1 -gline-tables-only (after the build type's -O2 -g, so they win): what AddressSanitizer's
  # documentation advises, and line tables are all a sanitizer's stack trace needs for file:line.
  # A compile costs 16 % less CPU than with -O2 -g (a sample of 10 units, .ci/run says how;
  # compute/decision/decision.cpp: 9.9 s against 12.3 s), which CI's 40 minutes need.
  add_compile_options(${apsis_sanitizers} -fsanitize=fuzzer-no-link -fno-omit-frame-pointer -O1
    -gline-tables-only)
  add_link_options(${apsis_sanitizers})
endif()

# Precompiled headers (issue 15: CI's 40 minutes on 2 cores). Eigen, nlohmann-json, GoogleTest
# and CLI11 take 1.5 to 2.5 s of CPU each to parse (g++ -fsyntax-only of the header alone), in
# most units; each library and test suite with many units parses them once into a PCH instead
# (apsis_precompile_headers, in the CMakeLists of those targets; one-unit programs get none: a
# PCH of their own costs more than it saves). clang also instantiates the headers' templates
# once in the PCH (CMake's default -fpch-instantiate-templates). The PCH is included first in
# every unit of its target, so a unit that forgets one of these #includes still compiles: a
# build with -DAPSIS_PCH=OFF checks each unit's own #includes.
# Off by default, so that a plain configure checks every unit's #includes; scripts/sanitize and
# scripts/fuzz (clang) turn it on. Not scripts/setup (gcc): its whole build with the PCH passed
# the suite (456 tests, 17 Dec 2026) but saved no time (scripts/test on a fresh clone 1,201 s
# against 1,167 s without; gcc's .gch of these headers is 114 to 196 MB, read by every unit,
# where clang's .pch is 23 to 35 MB).
option(APSIS_PCH "Precompile the heavy third-party headers of each library and test suite" OFF)
function(apsis_precompile_headers target)
  if(APSIS_PCH)
    target_precompile_headers(${target} PRIVATE ${ARGN})
  endif()
endfunction()
if(APSIS_PCH AND CMAKE_CXX_COMPILER_LAUNCHER MATCHES "ccache$")
  # ccache caches units that use a PCH only with these sloppiness settings (ccache manual,
  # "Precompiled headers"); set them for this build alone, on top of the user's own (the
  # environment variable replaces the configured value, so the configured one is read first).
  # gcc: -fpch-preprocess lets ccache's preprocessor pass see the .gch; clang: a PCH without
  # its build timestamp is the same file when rebuilt, so units using it can still hit. (Not
  # yet checked by a cached rebuild: the configure step and the flags are.)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER_LAUNCHER} --get-config sloppiness
    OUTPUT_VARIABLE apsis_ccache_sloppiness OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  string(REPLACE " " "" apsis_ccache_sloppiness "${apsis_ccache_sloppiness}")
  string(PREPEND apsis_ccache_sloppiness "pch_defines,time_macros,")
  foreach(lang C CXX)
    set(CMAKE_${lang}_COMPILER_LAUNCHER ${CMAKE_COMMAND} -E env
      CCACHE_SLOPPINESS=${apsis_ccache_sloppiness} ${CMAKE_${lang}_COMPILER_LAUNCHER})
  endforeach()
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    add_compile_options(-fpch-preprocess)
  elseif(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    add_compile_options("SHELL:-Xclang -fno-pch-timestamp")
  endif()
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(pugixml REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)

add_subdirectory(compute)
add_subdirectory(store)
add_subdirectory(render)
add_subdirectory(report)
add_subdirectory(cli)
add_subdirectory(data)

if(APSIS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(APSIS_BUILD_BENCH)
  add_subdirectory(bench)
endif()

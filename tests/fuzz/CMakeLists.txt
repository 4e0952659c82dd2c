# tests/fuzz: libFuzzer targets, one a reader of hostile input (issue 15 section 2).
#
# With -DAPSIS_FUZZ=ON (clang; the whole build is then instrumented with ASan + UBSan, see the
# top-level CMakeLists.txt) each target is a libFuzzer binary fuzz_<name>, run by
# `scripts/fuzz NAME SECONDS`. In every other build each target is linked with replay_main.cpp
# instead, as fuzz_<name>_replay. Either way ctest replays the target's regression inputs
# (tests/fuzz/regressions/<name>, what a fuzz run once found) and its seeds, so a fresh
# `scripts/test` checks that no old finding comes back.
set(apsis_fuzz_targets cdm_kvn cdm_xml casi_study mav_study runs_csv template decision_json)
set(apsis_fuzz_libs_cdm_kvn apsis_compute)
set(apsis_fuzz_libs_cdm_xml apsis_compute)
set(apsis_fuzz_libs_casi_study apsis_compute)
set(apsis_fuzz_libs_mav_study apsis_compute)
set(apsis_fuzz_libs_runs_csv apsis_compute)
set(apsis_fuzz_libs_template apsis_report apsis_render apsis_compute)
set(apsis_fuzz_libs_decision_json apsis_report apsis_render apsis_compute)

# The seeds of each target (scripts/fuzz copies them into the working corpus).
set(apsis_fuzz_seeds_cdm_kvn ${PROJECT_SOURCE_DIR}/data/events/default.cdm
    ${PROJECT_SOURCE_DIR}/data/events/casi/leo ${PROJECT_SOURCE_DIR}/data/events/casi/geo
    ${PROJECT_SOURCE_DIR}/data/events/casi/heo)
set(apsis_fuzz_seeds_cdm_xml ${CMAKE_CURRENT_SOURCE_DIR}/seeds/cdm_xml)
set(apsis_fuzz_seeds_casi_study ${PROJECT_SOURCE_DIR}/data/casi)
set(apsis_fuzz_seeds_mav_study ${PROJECT_SOURCE_DIR}/data/mav/study.toml)
set(apsis_fuzz_seeds_runs_csv ${CMAKE_CURRENT_SOURCE_DIR}/seeds/runs_csv)
set(apsis_fuzz_seeds_template ${PROJECT_SOURCE_DIR}/templates/brief
    ${PROJECT_SOURCE_DIR}/templates/mav)
set(apsis_fuzz_seeds_decision_json ${CMAKE_CURRENT_SOURCE_DIR}/seeds/decision_json)

foreach(t IN LISTS apsis_fuzz_targets)
  if(APSIS_FUZZ)
    set(exe fuzz_${t})
    add_executable(${exe} ${t}_fuzz.cpp)
    target_link_options(${exe} PRIVATE -fsanitize=fuzzer)
  else()
    set(exe fuzz_${t}_replay)
    add_executable(${exe} ${t}_fuzz.cpp replay_main.cpp)
  endif()
  target_link_libraries(${exe} PRIVATE ${apsis_fuzz_libs_${t}} nlohmann_json::nlohmann_json)
  target_include_directories(${exe} PRIVATE ${PROJECT_SOURCE_DIR})
  # The seeds, one path a line, for scripts/fuzz (which copies them into its working corpus).
  list(JOIN apsis_fuzz_seeds_${t} "\n" seed_lines)
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/${t}.seeds "${seed_lines}\n")
  set(folders_and_files ${apsis_fuzz_seeds_${t}})
  if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${t})
    list(PREPEND folders_and_files ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${t})
  endif()
  # Every input as a file of its own: a libFuzzer binary given folders takes them as corpora,
  # given files runs each once, and refuses a mix of the two ("Not a directory"), which the
  # cdm_kvn list is (its regressions and casi folders and default.cdm). CONFIGURE_DEPENDS: a new
  # regression file is picked up by the next build.
  set(inputs)
  foreach(input IN LISTS folders_and_files)
    if(IS_DIRECTORY ${input})
      file(GLOB folder_files LIST_DIRECTORIES false CONFIGURE_DEPENDS ${input}/*)
      list(SORT folder_files)
      list(APPEND inputs ${folder_files})
    else()
      list(APPEND inputs ${input})
    endif()
  endforeach()
  # libFuzzer runs each file once and stops (the replay driver ignores flags).
  add_test(NAME Fuzz.${t}.ReplaysRegressionsAndSeeds COMMAND ${exe} -runs=1 ${inputs})
  # LSAN_OPTIONS: the suppressions of tests/fuzz/lsan.supp (fontconfig's one-time
  # configuration) also when ctest runs without scripts/sanitize's environment.
  set_tests_properties(Fuzz.${t}.ReplaysRegressionsAndSeeds PROPERTIES LABELS fuzz TIMEOUT 300
    ENVIRONMENT "MESA_SHADER_CACHE_DISABLE=true;LP_NUM_THREADS=1;LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0")
endforeach()

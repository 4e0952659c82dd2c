apsis_test_suite(apsis_report_tests
  SOURCES plot_test.cpp golden_test.cpp brief_test.cpp scaled_pc_plots_test.cpp uq_plots_test.cpp
    mav_report_test.cpp nightly_summary_test.cpp
  LIBS apsis_report apsis_render apsis_compute
  LABELS report)
# GoogleTest and nlohmann-json are in all 7 units, Eigen in 5 (top-level CMakeLists.txt).
apsis_precompile_headers(apsis_report_tests <gtest/gtest.h> <Eigen/Dense> <nlohmann/json.hpp>
  <algorithm> <cmath> <limits> <map> <memory> <optional> <stdexcept> <string> <vector>)

apsis_test_suite(apsis_report_tests
  SOURCES plot_test.cpp golden_test.cpp brief_test.cpp scaled_pc_plots_test.cpp uq_plots_test.cpp
    mav_report_test.cpp nightly_summary_test.cpp
  LIBS apsis_report apsis_render apsis_compute
  LABELS report)

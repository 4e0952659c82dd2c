apsis_test_suite(apsis_render_tests
  SOURCES orbits_view_test.cpp mav_ascent_view_test.cpp
  LIBS apsis_report apsis_render apsis_compute
  LABELS render)

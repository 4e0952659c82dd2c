apsis_test_suite(apsis_compute_tests
  SOURCES
    time/epoch_test.cpp
    ccsds/units_test.cpp
    ccsds/cdm_reader_test.cpp
    stats/normal_test.cpp
    stats/kolmogorov_test.cpp
    stats/goodness_of_fit_test.cpp
    realism/scale_interval_test.cpp
    realism/mahalanobis_samples_test.cpp
    conjunction/encounter_test.cpp
    pc/foster_test.cpp
    pc/methods_2d_test.cpp
    pc/orekit_methods_test.cpp
    pc/hall3d_test.cpp
    pc/monte_carlo_test.cpp
    pc/reference_cases_test.cpp
    conjunction/coppola_test.cpp
    assessment/usage_checks_test.cpp
    propagate/two_body_test.cpp
    propagate/equinoctial_test.cpp
    casi/casi_test.cpp
    scaling/scaled_encounter_test.cpp
    scaling/kp_ks_map_test.cpp
    scaling/dilution_test.cpp
    uq/test_functions_test.cpp
  LIBS apsis_compute
  LABELS compute)

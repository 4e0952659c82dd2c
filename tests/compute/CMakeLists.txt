apsis_test_suite(apsis_compute_tests
  SOURCES
    time/epoch_test.cpp
    core/atomic_file_test.cpp
    core/utf8_text_test.cpp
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
    pc/edge_cases_test.cpp
    pc/foster_batch_test.cpp
    conjunction/coppola_test.cpp
    assessment/usage_checks_test.cpp
    propagate/two_body_test.cpp
    propagate/kepler_orbit_test.cpp
    propagate/equinoctial_test.cpp
    propagate/numerical_test.cpp
    casi/casi_test.cpp
    scaling/scaled_encounter_test.cpp
    scaling/kp_ks_map_test.cpp
    scaling/dilution_test.cpp
    uq/sample_csv_test.cpp
    uq/analysis_test.cpp
    mav/study_test.cpp
    mav/acceptance_test.cpp
    stats/normal_quantile_test.cpp
    decision/decision_test.cpp
    history/event_key_test.cpp
    assessment/od_quality_test.cpp
    assessment/collision_consequence_test.cpp
    manoeuvre/trade_space_test.cpp
    uq/distribution_test.cpp
    uq/design_test.cpp
    uq/runner_test.cpp
    uq/empirical_test.cpp
    uq/ks2_test.cpp
    uq/filtering_test.cpp
    uq/trend_test.cpp
    uq/test_functions_test.cpp
    uq/sobol_test.cpp
    uq/pce_test.cpp
    uq/openturns_peer_test.cpp
    uq/cart_test.cpp
    uq/design_io_test.cpp
    mav/mav_environment_test.cpp
    mav/mav_model_test.cpp
  LIBS apsis_compute
  LABELS compute)
# GoogleTest is in all 54 units, Eigen in 42, nlohmann-json in 41 (top-level CMakeLists.txt).
apsis_precompile_headers(apsis_compute_tests <gtest/gtest.h> <Eigen/Dense> <nlohmann/json.hpp>
  <filesystem> <fstream> <algorithm> <cmath> <limits> <map> <memory> <optional> <stdexcept>
  <string> <vector>)

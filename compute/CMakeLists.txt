# apsis_compute: numbers only (Eigen, Boost.Math, pugixml for CDM XML, nlohmann-json for results).
add_library(apsis_compute STATIC
  core/input_error.cpp
  core/atomic_file.cpp
  time/epoch.cpp
  frames/rtn.cpp
  frames/earth_rotation.cpp
  frames/sun.cpp
  ccsds/units.cpp
  ccsds/kvn_lexer.cpp
  ccsds/xml_lexer.cpp
  ccsds/cdm_reader.cpp
  ccsds/cdm_writer.cpp
  conjunction/conjunction.cpp
  conjunction/covariance_repair.cpp
  conjunction/encounter.cpp
  conjunction/coppola.cpp
  stats/normal.cpp
  stats/random.cpp
  stats/kolmogorov.cpp
  stats/goodness_of_fit.cpp
  pc/pc_method.cpp
  pc/principal_plane.cpp
  pc/foster.cpp
  pc/elrod.cpp
  pc/alfano2005.cpp
  pc/chan1997.cpp
  pc/patera2005.cpp
  pc/laas2015.cpp
  pc/alfriend1999.cpp
  pc/square.cpp
  pc/hall3d.cpp
  pc/hall3d_elements.cpp
  pc/lebedev.cpp
  pc/monte_carlo.cpp
  pc/plausibility.cpp
  assessment/assessment.cpp
  assessment/usage_checks.cpp
  propagate/two_body.cpp
  propagate/kepler_elements.cpp
  propagate/equinoctial.cpp
  casi/casi.cpp
  casi/series.cpp
  casi/study.cpp
  realism/scale_interval.cpp
  realism/mahalanobis_samples.cpp
  realism/realistic_box.cpp
  scaling/pc_gradient.cpp
  scaling/scaled_encounter.cpp
  scaling/dilution.cpp
  scaling/kp_ks_map.cpp
  history/event_history.cpp
  uq/test_functions.cpp
  uq/sobol.cpp
)
target_include_directories(apsis_compute PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(apsis_compute PUBLIC Eigen3::Eigen Boost::headers nlohmann_json::nlohmann_json
  PRIVATE pugixml::pugixml tomlplusplus::tomlplusplus)

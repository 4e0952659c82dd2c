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
  stats/normal.cpp
  pc/foster.cpp
  assessment/assessment.cpp
  propagate/two_body.cpp
  propagate/kepler_elements.cpp
)
target_include_directories(apsis_compute PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(apsis_compute PUBLIC Eigen3::Eigen Boost::headers nlohmann_json::nlohmann_json
  PRIVATE pugixml::pugixml)

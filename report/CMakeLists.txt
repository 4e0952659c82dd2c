# apsis_report: plots on Cairo (+Pango), PDF on libharu, Markdown (cmark-gfm) + Mustache
# (kainjow) templates, golden images.
pkg_check_modules(REPORT_DEPS REQUIRED IMPORTED_TARGET cairo pangocairo fontconfig)
find_library(HPDF_LIBRARY hpdf REQUIRED)
find_library(CMARK_GFM_LIBRARY cmark-gfm REQUIRED)
find_library(CMARK_GFM_EXT_LIBRARY cmark-gfm-extensions REQUIRED)

add_library(apsis_report STATIC
  text/fonts.cpp
  plot/ticks.cpp
  plot/figure.cpp
  plot/legend.cpp
  plot/orbits_labels.cpp
  plot/encounter_labels.cpp
  plot/view_labels.cpp
  plot/axes.cpp
  plot/encounter_plane_plot.cpp
  plot/colormap.cpp
  plot/contour.cpp
  plot/heat_map.cpp
  plot/scaled_pc_plots.cpp
  plot/manoeuvre_plots.cpp
  plot/uq_plots.cpp
  pdf/pdf_document.cpp
  template/mustache_fill.cpp
  template/markdown_layout.cpp
  brief/brief.cpp
  template/report_pipeline.cpp
  brief/scaled_pc_figures.cpp
  brief/manoeuvre_figures.cpp
  mav_report/mav_report.cpp
  nightly/summary.cpp
  image/golden.cpp
)
target_include_directories(apsis_report PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(apsis_report PRIVATE
  APSIS_TEMPLATE_DIR="${PROJECT_SOURCE_DIR}/templates"
  APSIS_VERSION="${PROJECT_VERSION}")
target_link_libraries(apsis_report
  PUBLIC apsis_render apsis_compute nlohmann_json::nlohmann_json PkgConfig::REPORT_DEPS
  PRIVATE ${HPDF_LIBRARY} ${CMARK_GFM_EXT_LIBRARY} ${CMARK_GFM_LIBRARY})
# Eigen is in 12 of its 25 units, nlohmann-json in 7 (top-level CMakeLists.txt says why).
apsis_precompile_headers(apsis_report <Eigen/Dense> <nlohmann/json.hpp> <algorithm> <cmath>
  <limits> <map> <memory> <optional> <stdexcept> <string> <vector>)

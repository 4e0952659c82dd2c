// report/mav_report/mav_report.h: the MAV uncertainty study as a PDF report, laid out from
// templates/mav/report.md: the study's tables (percentiles with bootstrap bounds, the filtering
// KS ranking, Sobol main and total indices), CDFs with bands, histograms, Sobol bar charts, the
// classification tree, the requirement solve, the acceptance criteria, and a 3-D render of a
// fan of ascents over Mars.
#pragma once
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "compute/mav/acceptance.h"
#include "compute/mav/study.h"
#include "compute/uq/analysis.h"
#include "report/template/markdown_layout.h"

namespace apsis::report {

struct MavReportInput {
  compute::MavStudy study;
  compute::SampleTable sample;                       // the LHS runs
  compute::UqAnalysis analysis;                      // of `sample` under study.analysis
  std::optional<compute::SobolSample> sobol;         // the pick-freeze runs, if given
  std::vector<compute::SobolIndices> sobol_indices;  // one per model output
  int sobol_bootstrap = 0;  // resamples behind their intervals (0: the study's bootstrap)
  std::string run_name;     // shown in the footer ("runs of out/mav")
};

struct MavReportOptions {
  std::string template_dir;  // holds report.md; empty = the bundled templates/mav
  int fan_runs = 60;         // dispersed ascents drawn in the 3-D view
  int render_width = 1500, render_height = 900;  // [px]
};

struct MavReport {
  std::string pdf;
  nlohmann::json fields;                       // what the template was filled with
  std::map<std::string, FigureImage> figures;  // by the template's names
  std::vector<compute::AcceptanceCheck> criteria;
  std::vector<std::string> warnings;
};

std::string default_mav_template_dir();

// Builds the report. Throws InputError for a missing or malformed template.
MavReport make_mav_report(const MavReportInput& input, const MavReportOptions& options = {});

}  // namespace apsis::report

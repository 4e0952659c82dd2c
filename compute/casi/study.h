// compute/casi/study.h: a CASI study: a family of events whose parameters follow given
// distributions (fixed, uniform, normal, log-uniform: compute/uq/distribution.h, the vocabulary
// UQ uses too), read from a TOML file or built from the command line. Every parameter a study
// leaves out is drawn as the regime preset draws it (compute/casi/casi.h).
//
// Study file (TOML; every key optional except where said):
//
//   regime = "leo"                   # leo | meo | geo | heo (gto)
//   count  = 1000                    # events
//   seed   = 7
//   format = "kvn"                   # kvn | xml
//   tca    = "2027-03-01T12:00:00"   # fixes every event's TCA (UTC); drawn in 2027 otherwise
//   lead_days = 2.0                  # creation date before TCA [d]
//
//   [parameters]                     # a number is a fixed value; a table is a distribution
//   miss_m         = { distribution = "log-uniform", min = 10, max = 2000 }
//   miss_angle_deg = { distribution = "uniform", min = 0, max = 360 }
//   crossing_angle_deg = { distribution = "normal", mean = 90, sd = 20, min = 5, max = 175 }
//   hbr_m          = 15
//
//   [series]                         # optional: a CDM series per event
//   first_lead_days = 7.0
//   last_lead_days  = 1.0
//   step_hours      = 8.0
//   k_true_primary  = 1.0
//   k_true_secondary = 1.5
//
// Parameters (units in the name): altitude_km (primary semi-major axis minus the Earth's
// equatorial radius), eccentricity, inclination_deg, raan_deg, argp_deg, true_anomaly_deg,
// miss_m, miss_angle_deg, crossing_angle_deg, relative_speed_mps (replaces the crossing angle),
// hbr_m, and for each object (primary_ / secondary_) sigma_r_m, sigma_t_m, sigma_n_m (the
// velocity sigmas follow them as the preset ties them, through the mean motion) and
// sigma_scale (multiplies all six sigmas). A normal distribution is truncated to [min, max]
// when given, and always to the parameter's valid range, by rejection.
#pragma once
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "compute/casi/casi.h"
#include "compute/casi/series.h"
#include "compute/ccsds/cdm.h"
#include "compute/stats/random.h"
#include "compute/uq/distribution.h"

namespace apsis::compute {

// One parameter of a study: a Distribution of kind Fixed, Uniform, LogUniform, Normal or
// TruncatedNormal (a normal with min or max; an absent bound is infinite).
struct StudyParameter {
  Distribution distribution = Distribution::fixed(0);
  int line = 0;  // where the study file gave it (0: command line)
};

// One draw of a parameter, as CASI has always drawn them (so that a study's events stay the
// same bytes): a + (b - a) u for a uniform, exp of that in logs for a log-uniform, mu + sd z
// (ziggurat) for a normal, by rejection into [lo, hi] for a truncated one. Throws InputError
// (with the parameter's line) when a truncation almost never accepts (1e4 tries).
double draw_parameter(const StudyParameter& p, Xoshiro256pp& rng);

struct CasiStudy {
  Regime regime = Regime::leo;
  int64_t count = 1;
  uint64_t seed = 20261214;
  Cdm::Format format = Cdm::Format::kvn;
  std::optional<Epoch> tca;
  double lead_days = 2.0;  // [d]
  std::map<std::string, StudyParameter> parameters;
  std::optional<SeriesSpec> series;
  std::string source;  // the study file, for messages ("" when from the command line)
};

// The parameter names a study accepts, in the order they are drawn.
const std::vector<std::string>& casi_parameter_names();

// Checks a distribution against the parameter's valid range (positive sigmas, 0 <= e < 1, ...);
// throws InputError naming `source`, the line and the parameter.
void validate_parameter(const std::string& name, const StudyParameter& p,
                        const std::string& source);

// Largest study file apsis reads [bytes]; a study is a few dozen lines.
inline constexpr size_t kMaxStudyBytes = 1u << 20;

// Reads a study file; errors are InputError "FILE:LINE: KEY: message".
CasiStudy read_casi_study(const std::string& path);

// The same from the file's text; `source` names it in messages and in CasiStudy::source.
CasiStudy parse_casi_study(std::string_view text, const std::string& source);

// Event `index` of the study: the regime's draw, then the study's parameters drawn from their
// own stream (so event i is the same whatever the count).
CasiEventSpec draw_study_event(const CasiStudy& study, uint64_t index);

// The series spec of event `index`: the study's, with estimate errors from a seed of their own
// per event (independent series).
SeriesSpec study_series_spec(const CasiStudy& study, uint64_t index);

}  // namespace apsis::compute

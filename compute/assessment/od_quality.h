// compute/assessment/od_quality.h: one object's orbit-determination quality from a CDM's OD
// parameters, judged as CARA's ODQualityAssessment does (nasa/CARA_Analysis_Tools,
// DistributedMatlab/ODQualityAssessment/CDM_ODQualityAssessment.m and its default limits,
// Utils/SetODQualityAssessmentThresholds.m): 14 pass/fail checks in four groups and a weighted
// composite score in [0, 1].
#pragma once
#include <array>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "compute/ccsds/cdm.h"

namespace apsis::compute {

// CARA's default limits (SetODQualityAssessmentThresholds.m). Object-type rows are payload,
// rocket body, debris (index 0, 1, 2); EDR bins are those of EDRBinDetermination.m.
struct OdQualityLimits {
  // Force-model settings against the regime: rows of (eccentricity range, perigee height range
  // [km], minimum geopotential degree and order, drag expected on, SRP expected on).
  struct RegimeRow {
    double e_lo, e_hi, perigee_lo_km, perigee_hi_km;
    int min_geopotential;
    bool drag, srp;
  };
  std::vector<RegimeRow> regimes = {
      {0.00, 0.25, 0, 500, 36, true, false},      {0.00, 0.25, 500, 900, 36, true, true},
      {0.00, 0.25, 900, 2000, 24, true, true},    {0.25, 1.00, 0, 500, 36, true, false},
      {0.25, 1.00, 500, 1000, 24, true, true},    {0.25, 1.00, 1000, 2000, 18, false, true},
      {0.00, 1.00, 2000, 10000, 12, false, true}, {0.00, 1.00, 10000, 100000, 8, false, true}};
  // |CD A/m| reasonability [m^2/kg], (min, max) per object type, for EDR bin 1 and bins > 1
  // (bin 0 requires CD A/m = 0).
  std::array<std::array<double, 2>, 3> drag_edr1 = {{{0.001, 0.1}, {0.001, 0.2}, {0.001, 1.0}}};
  std::array<std::array<double, 2>, 3> drag_edr_gt1 = {{{0.001, 0.1}, {0.001, 0.2}, {0.001, 10}}};
  // |CR A/m| reasonability [m^2/kg], for EDR bins 0 and 1, and bins > 1.
  std::array<std::array<double, 2>, 3> srp_edr01 = {{{0.001, 0.1}, {0.001, 0.2}, {0.001, 1.0}}};
  std::array<std::array<double, 2>, 3> srp_edr_gt1 = {{{0.001, 0.1}, {0.001, 0.2}, {0.001, 1.0}}};
  double min_residuals_accepted = 0.80;  // fraction of residuals accepted, passes at or above [-]
  std::array<double, 3> max_wrms = {1.5, 2.0, 5.0};  // weighted RMS passes below [-]
  std::array<double, 3> min_wrms = {0, 0, 0};        // and above [-]
  double max_lupi_ratio = 1;  // actual OD span / CARA's upper-bound span passes below [-]
  double min_lupi_ratio = 1;  // lower-bound span / actual span passes below [-]
  // Epoch age (TCA - time of the last observation) passes below this, by EDR bin 0..10 [d];
  // checked only when the CDM was created less than epoch_age_days_to_tca before TCA.
  std::array<double, 11> max_epoch_age_days = {10, 10, 5, 5, 5, 5, 5, 5, 3, 3, 3};
  double epoch_age_days_to_tca = 3;  // [d]
  // A default covariance: all three position variances above this (ten Earth radii squared,
  // set by the ASW process, less a margin) [m^2].
  double default_covariance_m2 = 4.0e15;
  double max_intrack_sigma_per_rev = 0.125;            // in-track sigma / orbit circumference [-]
  std::array<double, 4> group_weights = {3, 2, 2, 1};  // of the composite score [-]
};

// One check: CARA's (row, group) position in its score matrix, its name, what was compared.
struct OdCheck {
  int group = 0;         // 1 force model and area-to-mass, 2 OD span and statistics, 3 covariance,
                         // 4 epoch age
  int row = 0;           // 1-based within the group, as CARA's CollectedScores
  std::string name;      // "geopotential", "drag_on", "srp_on", "lunar_solar", "earth_tides",
                         // "drag_area_to_mass", "srp_area_to_mass", "lupi_ratio",
                         // "residuals_accepted", "wrms", "default_covariance",
                         // "positive_definite", "intrack_sigma", "epoch_age"
  bool passed = false;   // CARA scores a check whose input is absent (NaN) as failed
  bool missing = false;  // an input of the check is not in the CDM
  std::string value;     // what the CDM gives, with units ("EGM-96: 36D 36O", "98.6 %", ...)
  std::string limit;     // what passes (">= 36D 36O", ">= 80 %", ...), short for a table
};

struct OdQuality {
  std::string object;              // "primary" or "secondary"
  std::string object_class;        // payload | rocket body | debris: the WRMS and A/m limits used
  std::string object_class_basis;  // "OBJECT_TYPE" or "OBJECT_NAME (CARA's rule)"
  int edr_bin = -1;                // -1 when SEDR is absent
  double semi_major_axis_m = 0, eccentricity = 0, perigee_height_m = 0;  // [m, -, m]
  std::string regime;  // what picked the limits: "debris, e 0.001, perigee 632 km, EDR bin 1"
  std::vector<OdCheck> checks;           // 14, CARA's order
  std::array<double, 4> group_scores{};  // fraction passed in each group [-]
  double composite = 0;                  // CARA's weighted composite [-]
  int failed = 0;                        // checks failed (missing inputs included)
  int missing = 0;                       // checks whose input the CDM does not give
  bool assessed = false;                 // false when the CDM gives none of the OD parameters
  std::string verdict;                   // "all checks pass" | "review" | "not assessed"
  std::string text;                      // one sentence: composite, failed checks named
};

// CARA's object class from its common name (DetermineObjectType): catalogue numbers 80000-89999
// and names with DEB, NEE or COO are debris; R/B, AKM, PKM or PLA a rocket body; else payload.
// Returns 0 payload, 1 rocket body, 2 debris.
int cara_object_class(const std::string& object_name, const std::string& designator);

// CARA's EDR bin (EDRBinDetermination.m) of an energy dissipation rate [W/kg]: 0..10.
int edr_bin(double sedr_w_per_kg);

// The OD quality of cdm.objects[index] (0 primary, 1 secondary). The object class is the CDM's
// OBJECT_TYPE when it is PAYLOAD, ROCKET BODY or DEBRIS, else CARA's rule on the name. ITRF
// states are turned inertial (frames/earth_rotation.h) for the orbit's shape.
OdQuality assess_od_quality(const Cdm& cdm, int index, const OdQualityLimits& limits = {});

nlohmann::json to_json(const OdQuality& q);

}  // namespace apsis::compute

// compute/realism/mahalanobis_samples.h: the squared Mahalanobis distances M_i^2 = dr' C^-1 dr
// that the realism test (compute/realism/scale_interval.h) takes, from the two data sources of
// ../shared/specs/scaled-pc-realism-manoeuvre.md section 3.2, with each sample's provenance.
//
// Mode A, a CDM series for one event: the CDM created last is the reference; for every earlier
// CDM i, dr_i = r_i - r_ref for one object at the reference's TCA in the inertial frame, and C
// is that object's inertial position covariance of CDM i, plus the reference's when asked. A CDM
// whose TCA differs from the reference's is moved to the reference TCA by two-body propagation
// of its state, and its 6x6 covariance by Phi C Phi' with the two-body state transition matrix
// Phi from central finite differences of propagate_two_body (steps 1 m and 1 mm/s; the
// truncation error is below 1e-8 of Phi for dt up to an hour in LEO).
//
// Mode B, predicted against definitive positions: a CSV file, one sample a row, header first:
//
//   epoch,age_s,pred_x,pred_y,pred_z,def_x,def_y,def_z,cov_xx,cov_xy,cov_xz,cov_yy,cov_yz,cov_zz
//
//   epoch        the matched epoch, ISO (2027-03-01T12:00:00.000) or day-of-year form, UTC
//   age_s        propagation age of the prediction at that epoch (epoch - OD epoch) [s], >= 0
//   pred_x..z    predicted position [m], any one inertial frame (the same for def and cov)
//   def_x..z     definitive (reference) position [m]
//   cov_xx..zz   the prediction's position covariance, upper triangle [m^2]
//
// Columns may come in any order; all fourteen are required and no others are allowed. Blank
// lines and lines starting with '#' are skipped. Values are plain decimal numbers. Errors are
// InputError "FILE:LINE: COLUMN: message" (a missing column names the header line).
#pragma once
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "compute/ccsds/cdm.h"
#include "compute/conjunction/conjunction.h"
#include "compute/core/constants.h"
#include "compute/core/types.h"
#include "compute/time/epoch.h"

namespace apsis::compute {

// Which object of a CDM series: OBJECT1 (primary) or OBJECT2 (secondary).
enum class RealismObject { primary = 1, secondary = 2 };
const char* realism_object_name(RealismObject o);  // "primary", "secondary"

struct MahalanobisSample {
  double m2 = 0;                    // squared Mahalanobis distance [-]
  Vector3d dr = Vector3d::Zero();   // position difference used (estimate - reference) [m]
  Matrix3d cov = Matrix3d::Zero();  // covariance used [m^2]
  std::string source;               // CDM file (mode A) or CSV file (mode B)
  int line = 0;                     // mode B: CSV line; 0 for mode A
  Epoch creation_date;              // mode A: the CDM's creation date; mode B: the epoch
  double lead_time_s = 0;           // mode A: reference TCA - creation date; mode B: age_s [s]
  double tca_shift_s = 0;           // mode A: reference TCA - this CDM's TCA, propagated [s]
};

struct MahalanobisSeries {
  std::vector<MahalanobisSample> samples;  // mode A: by creation date, oldest first
  double nu = 3;                           // degrees of freedom of each M^2 under H0 [-]
  std::string object;                      // "primary" / "secondary" (mode A), "" (mode B)
  std::string designator;                  // mode A: the object's OBJECT_DESIGNATOR
  std::string reference_source;            // mode A: the reference CDM's file
  Epoch reference_creation_date, tca;      // mode A: the reference's creation date and TCA
  std::string covariance_used;             // "C_i" or "C_i + C_ref" (mode A), "C_pred" (B)
  std::vector<std::string> warnings;

  std::vector<double> m2() const;  // the M_i^2 in sample order [-]
};

struct SeriesSamplesOptions {
  RealismObject object = RealismObject::secondary;
  // Use C_i + C_ref: dr_i = e_i - e_ref holds the reference's own error, so under H0(k) its
  // covariance is k^2 (C_i + C_ref) when the errors are independent. Default, from the coverage
  // study in tests/compute/realism/mahalanobis_samples_test.cpp (500 CASI series each): the 95 %
  // interval held k_true in 82-89 % of series with C_i + C_ref against 60-72 % with C_i alone.
  // Neither reaches 95 %: the samples share e_ref, so they are correlated and the i.i.d. KS
  // critical value is too small; the shortfall grows as the reference's sigmas approach the
  // samples'. Read the interval as approximate for CDM series.
  bool add_reference_covariance = true;
  // With add_reference_covariance: remove the shared reference error's correlation by whitening
  // the differences jointly (their covariance has blocks delta_ij C_i + C_ref), so the M^2 are
  // i.i.d. k^2 chi2(3) under H0(k) and the KS interval is a proper (1 - alpha) set. Default:
  // the coverage study (500 CASI series) puts it within the binomial error of 1 - alpha, where
  // C_i + C_ref alone reaches 0.84 at 95 % and C_i 0.65. Sample i's M^2 is then its innovation
  // given the earlier CDMs (the first is unchanged).
  bool decorrelate = true;
  double mu = kMuEarth;  // gravitational parameter for the TCA alignment [m^3/s^2]
};

// Mode A from events already built (conjunction_from_cdm). Needs >= 2 CDMs of one event: the
// object designators of both objects must match the reference's, else InputError naming the
// file that differs. A covariance that is not positive definite is an InputError naming its file.
MahalanobisSeries mahalanobis_samples_from_series(const std::vector<Conjunction>& series,
                                                  const SeriesSamplesOptions& options = {});
// The same from CDMs (the hard-body radius is not needed, so none is required of them).
MahalanobisSeries mahalanobis_samples_from_cdms(const std::vector<Cdm>& cdms,
                                                const SeriesSamplesOptions& options = {});

// One row of the mode-B CSV.
struct ResidualRow {
  Epoch epoch;
  double age_s = 0;                        // propagation age [s]
  Vector3d predicted = Vector3d::Zero();   // [m]
  Vector3d definitive = Vector3d::Zero();  // [m]
  Matrix3d cov = Matrix3d::Zero();         // predicted position covariance [m^2]
  int line = 0;                            // 1-based line in the file it was read from
};

// Parses mode-B CSV text; `name` is used in messages. Checks each covariance is symmetric
// positive definite (a Cholesky factorisation succeeds) and every number finite.
std::vector<ResidualRow> parse_residual_csv(std::string_view text, const std::string& name);
std::vector<ResidualRow> read_residual_csv(const std::string& path);
// The CSV text of rows (header first, 17 significant digits: reading it back gives the same
// doubles).
std::string format_residual_csv(const std::vector<ResidualRow>& rows);

// Mode B samples: dr = predicted - definitive, C = the predicted covariance, nu = 3.
MahalanobisSeries mahalanobis_samples_from_residuals(const std::vector<ResidualRow>& rows,
                                                     const std::string& source);

// Samples split by propagation age (lead_time_s): bin j holds edges[j] <= age < edges[j+1];
// edges ascending [s]. Samples outside every bin are dropped.
struct AgeBin {
  double age_min_s = 0, age_max_s = 0;  // [s]
  MahalanobisSeries series;
};
std::vector<AgeBin> bin_by_age(const MahalanobisSeries& series, const std::vector<double>& edges_s);

// JSON: nu, object, designator, reference_source, reference_creation_date, tca,
// covariance_used, warnings, samples [{m2, source, line, creation_date, lead_time_s,
// tca_shift_s}].
nlohmann::json to_json(const MahalanobisSeries& s);

}  // namespace apsis::compute

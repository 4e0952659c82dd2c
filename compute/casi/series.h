// compute/casi/series.h: a series of CDMs for one CASI event, as a screening service would send
// them while TCA approaches: from 7 days to 1 day before TCA every 8 hours by default, each with
// its creation date, its predicted covariance, and a state estimate drawn from the true state.
#pragma once
#include <cstdint>
#include <vector>

#include "compute/casi/casi.h"
#include "compute/ccsds/cdm.h"

namespace apsis::compute {

struct SeriesSpec {
  double first_lead_days = 7.0;  // lead time of the first CDM [d]
  double last_lead_days = 1.0;   // lead time of the last CDM [d]
  double step_hours = 8.0;       // spacing [h]
  // The true scale of each object's errors (K scales standard deviations): estimates are drawn
  // from N(truth, k_true^2 C) where C is the covariance the CDM states [-].
  double k_true_primary = 1.0, k_true_secondary = 1.0;
  // Prediction-age model: the event's RTN covariance is the one of the last CDM; at lead L [d]
  // the radial, normal and their rate sigmas are multiplied by (1 + g_rn L) / (1 + g_rn L_last)
  // and the along-track and radial-rate sigmas (tied by drag and period errors) by
  // (1 + (L / tau)^2) / (1 + (L_last / tau)^2): along-track error grows quadratically with
  // prediction age, the usual LEO behaviour (Vallado, Fundamentals, 4th ed. section 10.7).
  double g_rn_per_day = 0.10;  // [1/d]
  double tau_days = 2.0;       // [d]
  uint64_t seed = 20261214;    // of the estimate errors
};

// The series, oldest first. Every CDM shares the event's TCA; its states are the estimates
// (so its miss distance, relative state and Pc are the estimates' too). Errors are independent
// from one CDM to the next (real OD errors are correlated; the realism test assumes them not).
// Each CDM states the model's RTN covariance for its lead time, in the RTN frame of its own
// estimated state, and the estimate's error is drawn in that frame: the squared Mahalanobis
// distance of its position error under the stated covariance is exactly k_true^2 chi2(3).
std::vector<Cdm> make_cdm_series(const CasiEventSpec& event, const SeriesSpec& spec);

// The number of CDMs of the series, 1 to 10,000 (one every step_hours from the first lead to
// the last); an InputError for a spec without a positive step or with first < last lead, and
// for more than 10,000 CDMs.
int series_cdm_count(const SeriesSpec& spec);

// The factor applied to each RTN sigma (R, T, N, RDOT, TDOT, NDOT) at lead L [d] [-].
Vector6d series_sigma_factor(const SeriesSpec& spec, double lead_days);

}  // namespace apsis::compute

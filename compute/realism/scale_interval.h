// compute/realism/scale_interval.h: covariance realism as an interval of sigma scale factors
// [k_min, k_max] by inverting a one-sample EDF test of the squared Mahalanobis distances
// against chi-square(nu) (../shared/specs/scaled-pc-realism-manoeuvre.md sections 3.3-3.6).
// k scales standard deviations: H0(k) says the true covariance is k^2 C, so M^2 / k^2 ~ chi2(nu).
#pragma once
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "compute/stats/goodness_of_fit.h"

namespace apsis::compute {

struct ScaleIntervalOptions {
  double nu = 3;  // degrees of freedom of M^2 [-]: 3 for positions, 2 for encounter-plane data
  double alpha = 0.05;  // test level; the interval is a (1 - alpha) confidence set [-]
  EdfStatistic statistic = EdfStatistic::ks;
  int grid_points = 400;  // CvM/AD only: log-k scan points before refinement [-]
};

struct ScaleInterval {
  int n = 0;  // number of samples [-]
  double nu = 3, alpha = 0.05;
  EdfStatistic statistic = EdfStatistic::ks;
  double d_crit = 0;  // critical value of the statistic at alpha, sample size n [-]
  // The acceptance set {k : statistic(k) <= d_crit} [-]. KS: the closed form of spec 3.5, and
  // k_min > k_max when no single scale factor is consistent (never clamped). CvM/AD: the ends of
  // the accepted run found on a log-k grid, refined by TOMS 748; NaN (null in JSON) when no k
  // is accepted.
  double k_min = 0, k_max = 0;
  bool consistent = false;  // some k is accepted
  double k_hat_ks = 0;      // argmin_k D_n(k): where the increasing and decreasing halves of
                            // D_n cross (D_n is quasi-convex in k, so this is the minimiser) [-]
  double k_hat_mom = 0;     // sqrt(mean(M^2) / nu) [-]
  double k_hat = 0;         // argmin_k of the chosen statistic (= k_hat_ks for KS) [-]
  double stat_min = 0;      // the chosen statistic at k_hat [-]
  double d_at_1 = 0;        // the chosen statistic at k = 1 [-]
  double p_at_1 = 0;        // its p-value at k = 1 [-]
  // CvM/AD: the statistic, sampled on the grid, fell then rose (quasi-convex in log k), so the
  // accepted set is the single interval reported. When false the interval is the hull of the
  // accepted grid points and a warning says so. Always true for KS (proved, spec 3.5).
  bool unimodal = true;
  std::string method;  // how the ends were found
  std::vector<std::string> warnings;
  std::vector<double> samples;  // the M^2, sorted ascending [-]
};

// The interval for unscaled samples s_i = M_i^2 >= 0 (at least one > 0). Throws InputError for
// an empty sample, a negative or non-finite M^2, nu <= 0, alpha outside (0, 1).
ScaleInterval scale_interval(std::vector<double> m2, const ScaleIntervalOptions& options = {});

// The statistic of sorted samples against chi2(nu) at sigma scale k: of u_i = F(s_i / k^2) [-].
double edf_statistic_at_scale(EdfStatistic s, const std::vector<double>& m2_sorted, double nu,
                              double k);

// JSON: n, alpha, nu, statistic, d_crit, k_min, k_max, consistent, k_hat_ks, k_hat_mom, k_hat,
// stat_min, d_at_1, p_at_1, unimodal, method, warnings, samples (sorted M^2), interpretation.
nlohmann::json to_json(const ScaleInterval& r);

}  // namespace apsis::compute

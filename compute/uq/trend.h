// compute/uq/trend.h: the study's "automated linear fitting" of output percentiles over
// equiprobable input bins (../shared/specs/uq-mav.md 2.9, our reading of the paper's method), and
// the requirement solve built on it: which input deviation keeps the output's tails inside a
// requirement band ("attitude error under 0.25 deg keeps the orbit within +/-25 km").
#pragma once
#include <Eigen/Dense>
#include <cstdint>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

namespace apsis::compute {

using SampleRef = Eigen::Ref<const Eigen::VectorXd>;

// Least-squares line y ~ intercept + slope x with its coefficient of determination.
struct LineFit {
  double slope = 0;      // [y unit / x unit]
  double intercept = 0;  // [y unit]
  double r2 = 0;         // 1 - SS_res/SS_tot [-]; 0 when y is constant (nothing to explain)
};
// Needs x.size() == y.size() >= 2 and x not constant (std::invalid_argument).
LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y);

// The sample split into `bins` equiprobable bins by the sample quantiles of x (sorted by x,
// ranks [floor(b N/K), floor((b+1) N/K)); bins differ by at most one point, exactly N/K each
// when K divides N; tied x values at a boundary are split in sample order), with the bin
// medians of x and, for each level, the type-7 percentile of y in each bin.
struct BinnedPercentiles {
  std::vector<double> x;               // median of x in each bin [x unit]
  std::vector<std::vector<double>> q;  // q[level][bin] [y unit]
};
// Needs x.size() == y.size(), 1 <= bins <= N.
BinnedPercentiles binned_percentiles(const SampleRef& x, const SampleRef& y, int bins,
                                     const std::vector<double>& levels);

struct TrendOptions {
  int bins = 10;  // K
  std::vector<double> levels = {0.00135, 0.5, 0.99865};
  int replicates = 200;  // bootstrap R (0: no bootstrap)
  uint64_t seed = 20261215;
  uint64_t stream = 0;
  double ci_level = 0.95;     // central bootstrap percentile interval
  double nonlinear_r2 = 0.5;  // "nonlinear" needs R^2 below this ...
  // ... and max - min of the bin percentiles above noise_factor x the bootstrap noise (the
  // mean over bins of the replicates' sd of q_b). With K = 10 pure-noise bins the range of K
  // iid normals has mean 3.08 sd and sd 0.80 sd, so 6 is 3.7 sd above what noise alone gives.
  double noise_factor = 6.0;
};

// One input, one percentile level.
struct TrendLine {
  double level = 0;       // p [-]
  std::vector<double> x;  // bin medians of the input [input unit]
  std::vector<double> q;  // bin percentiles of the output [output unit]
  LineFit fit;
  double swing = 0;             // slope (x_K - x_1) [output unit]
  double normalised_swing = 0;  // |swing| / (Q(0.99865) - Q(0.00135)) of the whole output
                                // (0 for a constant output) [-]
  double slope_sd = 0;          // bootstrap sd of the slope (0 without bootstrap)
  double slope_ci_lo = 0, slope_ci_hi = 0;  // bootstrap percentile interval at ci_level
  double range = 0;                         // max - min of q [output unit]
  double noise = 0;                         // mean bootstrap sd of q_b [output unit]
  bool nonlinear = false;                   // R^2 < nonlinear_r2 and range > noise_factor noise
};

struct InputTrend {
  std::string name;
  std::vector<TrendLine> lines;     // one per level, in the order of TrendOptions::levels
  double max_normalised_swing = 0;  // over the levels: the ranking key
  int rank = 0;                     // 1 = largest max_normalised_swing (ties: input order)
};

// The trends of output y (N) over each input column of x (N x k) with names[k]. The bootstrap
// resamples whole rows (x and y together) R times and repeats the binning and the fits.
std::vector<InputTrend> percentile_trends(const Eigen::MatrixXd& x,
                                          const std::vector<std::string>& names, const SampleRef& y,
                                          const TrendOptions& options = {});

// ---- Requirement solve ----------------------------------------------------------------------

struct RequirementOptions {
  int bins = 20;  // equiprobable bins of the fits; the percentile of a bin is reached near
                  // its far edge, so d_max is conservative by up to half a bin width
  double p_low = 0.00135, p_high = 0.99865;  // the tails held inside the band
  std::optional<double> centre;      // c: the input's nominal; default the sample median of x
  bool allow_extrapolation = false;  // report bounds beyond the sampled range of x
};

enum class RequirementStatus {
  NotMetAtNominal,      // a fitted tail is outside the band at x = c already
  Bounded,              // met for deviations up to d_max, inside the sampled range
  MetOverSampledRange,  // no bound inside the sampled range (d_max = its edge, or the
                        // extrapolated bound, possibly +inf, with allow_extrapolation)
};
std::string requirement_status_name(RequirementStatus s);  // "not_met_at_nominal", ...

// One model of the tails: as lines of t = |x - c| (abs: V-shaped responses) or of x (signed).
struct RequirementFit {
  LineFit low, high;  // fitted p_low and p_high percentile lines
  double score = 0;   // min R^2 over the tails the band constrains [-]
  RequirementStatus status = RequirementStatus::NotMetAtNominal;
  double d_max = 0;           // largest allowed |x - c| [input unit] (0 when not met)
  double x_lo = 0, x_hi = 0;  // allowed signed interval [input unit] (c, c when not met)
  bool extrapolated = false;  // a reported bound lies beyond the sampled range
  // Whether a fitted tail line leaves the band inside the sampled range below c (signed fit
  // only) and above it: a side without a crossing is bounded by the sample, not the
  // requirement, and its x_lo / x_hi is the sampled edge.
  bool crossed_lo = false, crossed_hi = false;
};

struct RequirementSolve {
  double lo = 0, hi = 0;                    // the band [output unit]; -inf / +inf when open
  double centre = 0;                        // c [input unit]
  double sampled_min = 0, sampled_max = 0;  // of x [input unit]
  RequirementFit abs_fit, signed_fit;
  bool used_abs = true;  // abs_fit.score >= signed_fit.score
  const RequirementFit& chosen() const { return used_abs ? abs_fit : signed_fit; }
};

// Solves for the largest deviation of input x (N) from c for which both fitted tails of the
// output y (N) stay inside [lo, hi] (either side may be infinite; lo < hi).
RequirementSolve solve_requirement(const SampleRef& x, const SampleRef& y, double lo, double hi,
                                   const RequirementOptions& options = {});

// JSON forms: the structs' fields by name; infinite band ends and bounds as null.
nlohmann::json to_json(const InputTrend& t);
nlohmann::json to_json(const RequirementSolve& s);

}  // namespace apsis::compute

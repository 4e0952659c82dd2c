// compute/uq/empirical.h: what a Monte Carlo sample of one output says about its distribution
// (../shared/specs/uq-mav.md 2.4): the empirical CDF, Hyndman-Fan type-7 percentiles, the paper's
// summary table and bootstrap 3-sigma bands on the CDF and on each percentile, with the
// Dvoretzky-Kiefer-Wolfowitz band as a distribution-free cross-check.
#pragma once
#include <Eigen/Dense>
#include <cstdint>
#include <nlohmann/json_fwd.hpp>
#include <vector>

namespace apsis::compute {

using SampleRef = Eigen::Ref<const Eigen::VectorXd>;

// The sample sorted ascending (a copy); std::invalid_argument if it holds a NaN (the model
// contract keeps outputs finite, so a NaN is a bug upstream, not a value to sort).
std::vector<double> sorted_copy(const SampleRef& y);

// F_n(t) = #{y_i <= t} / n for a sorted sample [-]; 0 for an empty sample.
double ecdf_sorted(const std::vector<double>& sorted, double t);

// Hyndman and Fan (1996) type 7 (NumPy's and R's default): h = (n - 1) p, 0-based,
// Q(p) = y_(floor h) + (h - floor h)(y_(floor h + 1) - y_(floor h)), for a sorted sample and
// p in [0, 1]. Throws std::invalid_argument for an empty sample or p outside [0, 1].
double quantile_type7_sorted(const std::vector<double>& sorted, double p);

// Type-7 percentiles of an unsorted sample at each p.
std::vector<double> percentiles_type7(const SampleRef& y, const std::vector<double>& p);

// The paper's table levels: 0.135, 1, 5, 50, 95, 99, 99.865 % (0.135 % and 99.865 % are the
// one-sided 3-sigma levels Phi(-3) and Phi(3)).
std::vector<double> paper_percentile_levels();

// Runs of a sample of n expected beyond the level-p percentile, n min(p, 1 - p) [-]: 2.7 for
// the 0.135 % and 99.865 % levels of 2,000 runs. A percentile with fewer than
// kTailRunsResolved runs beyond it is read between the sample's few most extreme runs and is
// not resolved (its bootstrap band, drawn from the same few runs, understates that).
double tail_runs_expected(int n, double p);
inline constexpr double kTailRunsResolved = 10;

struct EmpiricalSummary {
  int n = 0;
  double mean = 0, sd = 0;  // sd with the n - 1 denominator [output unit]
  double min = 0, max = 0;
  std::vector<double> p;  // levels [-]
  std::vector<double> q;  // type-7 percentiles at p [output unit]
};

// Summary of a sample (n >= 1; sd = 0 for n = 1).
EmpiricalSummary summarize(const SampleRef& y,
                           const std::vector<double>& p = paper_percentile_levels());

struct BootstrapOptions {
  int replicates = 1000;         // R
  uint64_t seed = 20261214;      // fixed: the same sample gives the same bands
  uint64_t stream = 0;           // sub-stream, so that other draws of a study stay unchanged
  double k_sigma = 3.0;          // band = estimate +/- k_sigma sd of the replicates
  double interval_lo = 0.00135;  // levels of the bootstrap percentile interval (the
  double interval_hi = 0.99865;  // one-sided 3-sigma levels; needs R >= ~5000 to be steady)
};

// One band per grid point or per percentile level.
struct BootstrapBand {
  std::vector<double> at;         // grid point t_g [output unit] or level p [-]
  std::vector<double> estimate;   // F_n(t_g) or Q(p) of the sample itself
  std::vector<double> sd;         // sd of the R replicates (R - 1 denominator)
  std::vector<double> lower;      // estimate - k sd (clipped to [0, 1] for the CDF)
  std::vector<double> upper;      // estimate + k sd (clipped to [0, 1] for the CDF)
  std::vector<double> pct_lower;  // type-7 percentile interval_lo of the replicates
  std::vector<double> pct_upper;  // type-7 percentile interval_hi of the replicates
};

struct BootstrapResult {
  BootstrapBand cdf;
  BootstrapBand percentiles;
  int n = 0;
  int replicates = 0;
  uint64_t seed = 0, stream = 0;
};

// `points` equally spaced values from min to max of the sample (the CDF grid of spec 2.4).
std::vector<double> cdf_grid(const SampleRef& y, int points = 200);

// `points` order statistics of the sample at equally spaced ranks, y_(round(g (n - 1) / (points
// - 1))), ties merged (spec 2.4's "all order statistics", thinned): every point sits where the
// CDF steps, about n / points runs apart, however far a failed run stretches the range. An
// equally spaced grid over min..max leaves the bulk between a few points when one run lies
// far out (a 6 km spacing against an 8 km sd: the band was read at F = 0.25 for the median).
std::vector<double> cdf_grid_ranks(const SampleRef& y, int points = 200);

// The band's sd at the grid point nearest F = 1/2 beside the binomial sd sqrt(F (1 - F) / n)
// at that same F (the exact bootstrap sd of F*, spec 2.4): the caption's check.
struct BandAtMedian {
  bool found = false;
  double f = 0;            // F_n at the grid point [-]
  double sd = 0;           // bootstrap sd there [-]
  double binomial_sd = 0;  // sqrt(f (1 - f) / n) [-]
};
BandAtMedian band_at_median(const BootstrapResult& b);

// Efron's nonparametric bootstrap (Efron and Tibshirani 1993): R resamples of size n with
// replacement; each gives F*(t_g) on the grid and the type-7 Q*(p) at each level. Resamples
// are drawn as multiplicities of the sorted sample, so no replicate is sorted. Needs n >= 1,
// R >= 2.
BootstrapResult bootstrap_bands(const SampleRef& y, const std::vector<double>& grid,
                                const std::vector<double>& levels = paper_percentile_levels(),
                                const BootstrapOptions& options = {});

// Dvoretzky-Kiefer-Wolfowitz with Massart's (1990) constant: P(sup |F_n - F| > eps) <= alpha
// for eps = sqrt(ln(2/alpha) / (2 n)) [-].
double dkw_epsilon(int n, double alpha);

// JSON forms: the structs' fields by name (band vectors as arrays).
nlohmann::json to_json(const EmpiricalSummary& s);
nlohmann::json to_json(const BootstrapBand& b);
nlohmann::json to_json(const BootstrapResult& r);

}  // namespace apsis::compute

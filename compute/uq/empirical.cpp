#include "compute/uq/empirical.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "compute/uq/design.h"

namespace apsis::compute {
namespace {

double sample_sd(const std::vector<double>& v) {
  const size_t r = v.size();
  if (r < 2) return 0.0;
  double m = 0;
  for (double x : v) m += x;
  m /= static_cast<double>(r);
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / static_cast<double>(r - 1));
}

// Type-7 on a sample given as multiplicities of the sorted values: the order statistic of
// 0-based rank k is the first value whose cumulative count exceeds k.
double order_stat(const std::vector<double>& sorted, const std::vector<int>& cum, long k) {
  // cum[i] = number of resampled points among sorted[0..i].
  const auto it = std::upper_bound(cum.begin(), cum.end(), k);
  return sorted[static_cast<size_t>(it - cum.begin())];
}

}  // namespace

std::vector<double> sorted_copy(const SampleRef& y) {
  std::vector<double> s(static_cast<size_t>(y.size()));
  for (Eigen::Index i = 0; i < y.size(); ++i) {
    if (std::isnan(y(i)))
      throw std::invalid_argument("sample value " + std::to_string(i) + " is NaN");
    s[static_cast<size_t>(i)] = y(i);
  }
  std::sort(s.begin(), s.end());
  return s;
}

double ecdf_sorted(const std::vector<double>& sorted, double t) {
  if (sorted.empty()) return 0.0;
  const auto it = std::upper_bound(sorted.begin(), sorted.end(), t);
  return static_cast<double>(it - sorted.begin()) / static_cast<double>(sorted.size());
}

double quantile_type7_sorted(const std::vector<double>& sorted, double p) {
  if (sorted.empty()) throw std::invalid_argument("percentile of an empty sample");
  if (!(p >= 0.0 && p <= 1.0)) {
    throw std::invalid_argument("percentile level must be in [0, 1] (got " + std::to_string(p) +
                                ")");
  }
  const double h = static_cast<double>(sorted.size() - 1) * p;
  const size_t j = static_cast<size_t>(std::floor(h));
  if (j + 1 >= sorted.size()) return sorted.back();
  const double g = h - static_cast<double>(j);
  return sorted[j] + g * (sorted[j + 1] - sorted[j]);
}

std::vector<double> percentiles_type7(const SampleRef& y, const std::vector<double>& p) {
  const std::vector<double> s = sorted_copy(y);
  std::vector<double> q;
  q.reserve(p.size());
  for (double pi : p) q.push_back(quantile_type7_sorted(s, pi));
  return q;
}

double tail_runs_expected(int n, double p) { return n * std::min(p, 1.0 - p); }

std::vector<double> paper_percentile_levels() {
  return {0.00135, 0.01, 0.05, 0.50, 0.95, 0.99, 0.99865};
}

EmpiricalSummary summarize(const SampleRef& y, const std::vector<double>& p) {
  if (y.size() < 1) throw std::invalid_argument("summarize: empty sample");
  EmpiricalSummary s;
  const std::vector<double> v = sorted_copy(y);  // throws on NaN
  s.n = static_cast<int>(v.size());
  s.mean = y.mean();
  double ss = 0;
  for (Eigen::Index i = 0; i < y.size(); ++i) ss += (y(i) - s.mean) * (y(i) - s.mean);
  s.sd = s.n > 1 ? std::sqrt(ss / (s.n - 1)) : 0.0;
  s.min = v.front();
  s.max = v.back();
  s.p = p;
  for (double pi : p) s.q.push_back(quantile_type7_sorted(v, pi));
  return s;
}

std::vector<double> cdf_grid(const SampleRef& y, int points) {
  if (y.size() < 1 || points < 1) throw std::invalid_argument("cdf_grid: empty sample or grid");
  const double lo = y.minCoeff(), hi = y.maxCoeff();
  std::vector<double> g(static_cast<size_t>(points));
  for (int i = 0; i < points; ++i) {
    g[static_cast<size_t>(i)] = points == 1 ? lo : lo + (hi - lo) * i / (points - 1);
  }
  if (points > 1) g.back() = hi;
  return g;
}

std::vector<double> cdf_grid_ranks(const SampleRef& y, int points) {
  if (y.size() < 1 || points < 1)
    throw std::invalid_argument("cdf_grid_ranks: empty sample or grid");
  const std::vector<double> s = sorted_copy(y);
  const size_t n = s.size();
  std::vector<double> g;
  for (int i = 0; i < points; ++i) {
    const size_t r =
        points == 1
            ? 0
            : static_cast<size_t>(std::llround(static_cast<double>(i) * (n - 1) / (points - 1)));
    if (g.empty() || s[r] > g.back()) g.push_back(s[r]);
  }
  return g;
}

BandAtMedian band_at_median(const BootstrapResult& b) {
  BandAtMedian m;
  double best = 2;
  for (size_t i = 0; i < b.cdf.estimate.size() && i < b.cdf.sd.size(); ++i) {
    const double d = std::abs(b.cdf.estimate[i] - 0.5);
    if (d < best) {
      best = d;
      m.found = true;
      m.f = b.cdf.estimate[i];
      m.sd = b.cdf.sd[i];
    }
  }
  if (m.found && b.n > 0) m.binomial_sd = std::sqrt(m.f * (1 - m.f) / b.n);
  return m;
}

BootstrapResult bootstrap_bands(const SampleRef& y, const std::vector<double>& grid,
                                const std::vector<double>& levels, const BootstrapOptions& o) {
  if (y.size() < 1) throw std::invalid_argument("bootstrap_bands: empty sample");
  if (o.replicates < 2) throw std::invalid_argument("bootstrap_bands: needs at least 2 replicates");
  const std::vector<double> s = sorted_copy(y);
  const long n = static_cast<long>(s.size());
  const int R = o.replicates;
  const size_t G = grid.size(), P = levels.size();

  // Grid point t -> number of sorted values <= t; F*(t) = cumulative count there / n.
  std::vector<long> upto(G);
  for (size_t g = 0; g < G; ++g) {
    upto[g] = std::upper_bound(s.begin(), s.end(), grid[g]) - s.begin();
  }
  std::vector<std::vector<double>> fstar(G, std::vector<double>(static_cast<size_t>(R)));
  std::vector<std::vector<double>> qstar(P, std::vector<double>(static_cast<size_t>(R)));

  Xoshiro256pp gen = sub_stream(o.seed, o.stream, 0);
  std::vector<int> cum(static_cast<size_t>(n));
  for (int r = 0; r < R; ++r) {
    std::fill(cum.begin(), cum.end(), 0);
    for (long i = 0; i < n; ++i) ++cum[uniform_index(gen, static_cast<uint64_t>(n))];
    for (long i = 1; i < n; ++i) cum[static_cast<size_t>(i)] += cum[static_cast<size_t>(i - 1)];
    for (size_t g = 0; g < G; ++g) {
      fstar[g][static_cast<size_t>(r)] =
          upto[g] == 0 ? 0.0 : static_cast<double>(cum[static_cast<size_t>(upto[g] - 1)]) / n;
    }
    for (size_t k = 0; k < P; ++k) {
      const double h = static_cast<double>(n - 1) * levels[k];
      const long j = static_cast<long>(std::floor(h));
      const double lo = order_stat(s, cum, j);
      const double q = j + 1 >= n ? lo : lo + (h - j) * (order_stat(s, cum, j + 1) - lo);
      qstar[k][static_cast<size_t>(r)] = q;
    }
  }

  auto fill = [&](BootstrapBand& b, const std::vector<double>& at, const std::vector<double>& est,
                  std::vector<std::vector<double>>& reps, bool clip) {
    b.at = at;
    b.estimate = est;
    for (size_t i = 0; i < at.size(); ++i) {
      const double sd = sample_sd(reps[i]);
      double lo = est[i] - o.k_sigma * sd, hi = est[i] + o.k_sigma * sd;
      std::sort(reps[i].begin(), reps[i].end());
      double plo = quantile_type7_sorted(reps[i], o.interval_lo);
      double phi = quantile_type7_sorted(reps[i], o.interval_hi);
      if (clip) {
        lo = std::clamp(lo, 0.0, 1.0);
        hi = std::clamp(hi, 0.0, 1.0);
      }
      b.sd.push_back(sd);
      b.lower.push_back(lo);
      b.upper.push_back(hi);
      b.pct_lower.push_back(plo);
      b.pct_upper.push_back(phi);
    }
  };
  BootstrapResult res;
  std::vector<double> f(G), q(P);
  for (size_t g = 0; g < G; ++g) f[g] = static_cast<double>(upto[g]) / n;
  for (size_t k = 0; k < P; ++k) q[k] = quantile_type7_sorted(s, levels[k]);
  fill(res.cdf, grid, f, fstar, true);
  fill(res.percentiles, levels, q, qstar, false);
  res.n = static_cast<int>(n);
  res.replicates = R;
  res.seed = o.seed;
  res.stream = o.stream;
  return res;
}

double dkw_epsilon(int n, double alpha) {
  if (n < 1 || !(alpha > 0 && alpha < 1)) {
    throw std::invalid_argument("dkw_epsilon: needs n >= 1 and 0 < alpha < 1");
  }
  return std::sqrt(std::log(2.0 / alpha) / (2.0 * n));
}

nlohmann::json to_json(const EmpiricalSummary& s) {
  return {{"n", s.n},     {"mean", s.mean}, {"sd", s.sd}, {"min", s.min},
          {"max", s.max}, {"p", s.p},       {"q", s.q}};
}

nlohmann::json to_json(const BootstrapBand& b) {
  return {{"at", b.at},
          {"estimate", b.estimate},
          {"sd", b.sd},
          {"lower", b.lower},
          {"upper", b.upper},
          {"pct_lower", b.pct_lower},
          {"pct_upper", b.pct_upper}};
}

nlohmann::json to_json(const BootstrapResult& r) {
  return {
      {"n", r.n},           {"replicates", r.replicates}, {"seed", r.seed},
      {"stream", r.stream}, {"cdf", to_json(r.cdf)},      {"percentiles", to_json(r.percentiles)}};
}

}  // namespace apsis::compute

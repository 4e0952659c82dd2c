#include "compute/realism/scale_interval.h"

#include <algorithm>
#include <boost/math/tools/minima.hpp>
#include <boost/math/tools/roots.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>

#include "compute/core/input_error.h"
#include "compute/stats/kolmogorov.h"

namespace apsis::compute {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::vector<double> transformed(const std::vector<double>& s, double nu, double k) {
  std::vector<double> u(s.size());
  const double k2 = k * k;
  for (size_t i = 0; i < s.size(); ++i) u[i] = chi_squared_cdf(nu, s[i] / k2);
  return u;  // sorted, since F is increasing
}

// The increasing half A(k) = max_i (i/n - u_i) minus the decreasing half B(k) = max_i (u_i -
// (i-1)/n) of D_n(k) = max(A, B).
double ks_halves_difference(const std::vector<double>& s, double nu, double k) {
  const std::vector<double> u = transformed(s, nu, k);
  const double n = static_cast<double>(u.size());
  double a = -1, b = -1;
  for (size_t i = 0; i < u.size(); ++i) {
    a = std::max(a, (i + 1) / n - u[i]);
    b = std::max(b, u[i] - i / n);
  }
  return a - b;
}

double ks_hat(const std::vector<double>& s, double nu, double k0) {
  // A - B < 0 for k -> 0 and > 0 for k -> infinity; expand from k0, then bisect in log k.
  double lo = k0, hi = k0;
  for (int i = 0; i < 400 && ks_halves_difference(s, nu, lo) >= 0; ++i) lo *= 0.5;
  for (int i = 0; i < 400 && ks_halves_difference(s, nu, hi) <= 0; ++i) hi *= 2;
  for (int i = 0; i < 200 && hi / lo - 1 > 1e-15; ++i) {
    const double mid = std::sqrt(lo * hi);
    (ks_halves_difference(s, nu, mid) < 0 ? lo : hi) = mid;
  }
  return std::sqrt(lo * hi);
}

}  // namespace

double edf_statistic_at_scale(EdfStatistic st, const std::vector<double>& s, double nu, double k) {
  return edf_statistic_sorted(st, transformed(s, nu, k));
}

ScaleInterval scale_interval(std::vector<double> m2, const ScaleIntervalOptions& o) {
  if (m2.empty()) throw InputError("realism: no Mahalanobis samples");
  if (!(o.nu > 0) || !std::isfinite(o.nu)) throw InputError("realism: nu must be > 0");
  if (!(o.alpha > 0 && o.alpha < 1)) throw InputError("realism: alpha must be in (0, 1)");
  double sum = 0;
  for (size_t i = 0; i < m2.size(); ++i) {
    if (!(m2[i] >= 0) || !std::isfinite(m2[i])) {
      throw InputError("realism: sample " + std::to_string(i) +
                       ": M^2 must be finite and >= 0, got " + std::to_string(m2[i]));
    }
    sum += m2[i];
  }
  if (!(sum > 0)) throw InputError("realism: every M^2 is zero; no scale can be estimated");
  std::sort(m2.begin(), m2.end());
  ScaleInterval r;
  r.n = static_cast<int>(m2.size());
  r.nu = o.nu;
  r.alpha = o.alpha;
  r.statistic = o.statistic;
  const double n = r.n;
  r.k_hat_mom = std::sqrt(sum / n / o.nu);
  r.k_hat_ks = ks_hat(m2, o.nu, r.k_hat_mom);
  r.d_crit = edf_critical_value(o.statistic, r.n, o.alpha);
  r.d_at_1 = edf_statistic_at_scale(o.statistic, m2, o.nu, 1.0);
  r.p_at_1 = edf_pvalue(o.statistic, r.n, r.d_at_1);

  if (o.statistic == EdfStatistic::ks) {
    // Spec 3.5: k_min from the upper-deviation terms, k_max from the lower ones.
    const double d = r.d_crit;
    double kmin = 0, kmax = std::numeric_limits<double>::infinity();
    for (int i = 1; i <= r.n; ++i) {
      const double s = m2[i - 1];
      const double pl = (i - 1) / n + d;
      if (pl < 1) kmin = std::max(kmin, std::sqrt(s / chi_squared_quantile(o.nu, pl)));
      const double pu = i / n - d;
      if (pu > 0) kmax = std::min(kmax, std::sqrt(s / chi_squared_quantile(o.nu, pu)));
    }
    r.k_min = kmin;
    r.k_max = kmax;
    r.consistent = kmin <= kmax;
    r.k_hat = r.k_hat_ks;
    r.stat_min = edf_statistic_at_scale(o.statistic, m2, o.nu, r.k_hat);
    r.unimodal = true;
    r.method = "closed-form inversion (spec 3.5)";
  } else {
    const auto g = [&](double t) {
      return edf_statistic_at_scale(o.statistic, m2, o.nu, std::exp(t));
    };
    // Outside [k_lo, k_hi] every u_i is within 1e-12 of 1 (or of 0): the statistic is at its
    // extreme there and rejected at any usable alpha.
    const double s_pos = *std::find_if(m2.begin(), m2.end(), [](double s) { return s > 0; });
    const double t_lo = std::log(std::sqrt(s_pos / chi_squared_quantile(o.nu, 1 - 1e-12)) / 2);
    const double t_hi = std::log(std::sqrt(m2.back() / chi_squared_quantile(o.nu, 1e-12)) * 2);
    const int m = std::max(o.grid_points, 20);
    std::vector<double> t(m), v(m);
    for (int j = 0; j < m; ++j) {
      t[j] = t_lo + (t_hi - t_lo) * j / (m - 1);
      v[j] = g(t[j]);
    }
    const int jmin = static_cast<int>(std::min_element(v.begin(), v.end()) - v.begin());
    const double tol = 1e-12;
    bool unimodal = true;
    for (int j = 1; j <= jmin; ++j) unimodal &= v[j] <= v[j - 1] * (1 + tol) + tol;
    for (int j = jmin + 1; j < m; ++j) unimodal &= v[j] >= v[j - 1] * (1 - tol) - tol;
    r.unimodal = unimodal;
    // Refined minimum: Brent in log k between the grid neighbours of the grid minimum.
    const auto best = boost::math::tools::brent_find_minima(g, t[std::max(jmin - 1, 0)],
                                                            t[std::min(jmin + 1, m - 1)], 52);
    r.k_hat = std::exp(best.first);
    r.stat_min = best.second;
    const double c = r.d_crit;
    const auto f = [&](double tt) { return g(tt) - c; };
    const auto edge = [&](double a, double b) {  // f(a) <= 0 < f(b) (or the reverse)
      std::uintmax_t it = 200;
      const auto rr = boost::math::tools::toms748_solve(
          f, std::min(a, b), std::max(a, b), boost::math::tools::eps_tolerance<double>(50), it);
      return std::exp(0.5 * (rr.first + rr.second));
    };
    int first = -1, last = -1;
    for (int j = 0; j < m; ++j) {
      if (v[j] <= c) {
        if (first < 0) first = j;
        last = j;
      }
    }
    r.method = "log-k grid of " + std::to_string(m) + " points, ends by TOMS 748, minimum by Brent";
    if (first < 0) {
      if (r.stat_min <= c) {  // accepted only between two grid points
        const double tb = best.first;
        r.k_min = edge(t[std::max(jmin - 1, 0)], tb);
        r.k_max = edge(tb, t[std::min(jmin + 1, m - 1)]);
        r.consistent = true;
      } else {
        r.k_min = r.k_max = kNaN;
        r.consistent = false;
      }
    } else {
      r.k_min = first == 0 ? std::exp(t[0]) : edge(t[first - 1], t[first]);
      r.k_max = last == m - 1 ? std::exp(t[m - 1]) : edge(t[last], t[last + 1]);
      r.consistent = true;
      for (int j = first; j <= last; ++j) {
        if (v[j] > c) {
          r.warnings.push_back(
              "the accepted set is not one interval on the grid; "
              "[k_min, k_max] is its hull");
          break;
        }
      }
    }
    if (!unimodal) r.warnings.push_back("the statistic is not quasi-convex in log k on the grid");
  }
  if (!r.consistent) {
    r.warnings.push_back("no single scale factor is consistent with the samples at alpha = " +
                         std::to_string(o.alpha) +
                         ": the covariance is mis-shaped or the errors are not Gaussian");
  }
  r.samples = std::move(m2);
  return r;
}

nlohmann::json to_json(const ScaleInterval& r) {
  const auto num = [](double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); };
  return {{"n", r.n},
          {"alpha", r.alpha},
          {"nu", r.nu},
          {"statistic", edf_statistic_name(r.statistic)},
          {"d_crit", r.d_crit},
          {"k_min", num(r.k_min)},
          {"k_max", num(r.k_max)},
          {"consistent", r.consistent},
          {"k_hat_ks", r.k_hat_ks},
          {"k_hat_mom", r.k_hat_mom},
          {"k_hat", r.k_hat},
          {"stat_min", r.stat_min},
          {"d_at_1", r.d_at_1},
          {"p_at_1", r.p_at_1},
          {"unimodal", r.unimodal},
          {"method", r.method},
          {"warnings", r.warnings},
          {"samples", r.samples},
          {"interpretation",
           "(1 - alpha) confidence interval for the sigma scale factor k "
           "(covariance times k^2), by inverting the test of M^2/k^2 ~ chi2(nu)"}};
}

}  // namespace apsis::compute

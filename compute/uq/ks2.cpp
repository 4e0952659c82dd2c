#include "compute/uq/ks2.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <numeric>
#include <stdexcept>

namespace apsis::compute {

double ks2_statistic(std::vector<double> a, std::vector<double> b) {
  if (a.empty() || b.empty()) throw std::invalid_argument("ks2_statistic: an empty sample");
  auto has_nan = [](const std::vector<double>& v) {
    return std::any_of(v.begin(), v.end(), [](double x) { return std::isnan(x); });
  };
  if (has_nan(a) || has_nan(b)) throw std::invalid_argument("ks2_statistic: a sample holds NaN");
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());
  const int64_t n = static_cast<int64_t>(a.size()), m = static_cast<int64_t>(b.size());
  // |i/n - j/m| = |i m - j n| / (n m): kept as an integer until the end, so equal D from
  // different samples compare equal.
  int64_t best = 0, i = 0, j = 0;
  while (i < n && j < m) {
    const double t = std::min(a[static_cast<size_t>(i)], b[static_cast<size_t>(j)]);
    while (i < n && a[static_cast<size_t>(i)] == t) ++i;
    while (j < m && b[static_cast<size_t>(j)] == t) ++j;
    best = std::max(best, static_cast<int64_t>(std::llabs(i * m - j * n)));
  }
  // After one sample is exhausted the difference only shrinks towards 0: nothing to add.
  return static_cast<double>(best) / (static_cast<double>(n) * static_cast<double>(m));
}

double ks2_pvalue_exact(int n, int m, double d) {
  if (n < 1 || m < 1) throw std::invalid_argument("ks2_pvalue_exact: sample sizes must be >= 1");
  if (std::isnan(d)) throw std::invalid_argument("ks2_pvalue_exact: d is NaN");
  if (d <= 0) return 1.0;
  if (d > 1) return 0.0;
  const int64_t g = std::gcd(static_cast<int64_t>(n), static_cast<int64_t>(m));
  const int64_t L = static_cast<int64_t>(n) / g * m;  // lcm(n, m)
  const int64_t sa = L / n, sb = L / m;               // i/n = i sa / L, j/m = j sb / L
  double t = d * static_cast<double>(L);
  const double tr = std::round(t);
  if (std::fabs(t - tr) <= 1e-9 * std::max(1.0, t)) t = tr;
  auto inside = [&](int64_t i, int64_t j) {
    return static_cast<double>(std::llabs(static_cast<long long>(i * sa - j * sb))) < t;
  };

  // log k! for the path counts C(i + j, i) and C(n + m - i - j, n - i) of the exit terms.
  std::vector<double> lf(static_cast<size_t>(n + m + 1));
  for (size_t k = 0; k < lf.size(); ++k) lf[k] = std::lgamma(static_cast<double>(k) + 1.0);
  auto lchoose = [&](int64_t a, int64_t b) {
    return lf[static_cast<size_t>(a)] - lf[static_cast<size_t>(b)] - lf[static_cast<size_t>(a - b)];
  };
  const double ltotal = lchoose(n + m, n);

  // u(i, j) = (paths (0,0) -> (i,j) inside the band) / C(i + j, i), in [0, 1]: from
  // count(i,j) = count(i-1,j) + count(i,j-1), u(i,j) = (i u(i-1,j) + j u(i,j-1)) / (i + j).
  std::vector<double> prev(static_cast<size_t>(m + 1), 0.0), cur(static_cast<size_t>(m + 1), 0.0);
  double p = 0.0;
  // A path's first step out of the band, from inside point (pi, pj) to (i, j): its probability
  // is count(pi, pj) x paths((i, j) -> (n, m)) / C(n + m, n).
  auto exit_term = [&](double u, int64_t pi, int64_t pj, int64_t i, int64_t j) {
    if (u <= 0) return 0.0;
    return std::exp(std::log(u) + lchoose(pi + pj, pi) + lchoose(n + m - i - j, n - i) - ltotal);
  };
  for (int64_t i = 0; i <= n; ++i) {
    for (int64_t j = 0; j <= m; ++j) {
      const size_t sj = static_cast<size_t>(j);
      if (i == 0 && j == 0) {
        cur[0] = 1.0;
        continue;
      }
      const bool from_left = i > 0 && inside(i - 1, j);   // predecessor (i-1, j)
      const bool from_below = j > 0 && inside(i, j - 1);  // predecessor (i, j-1)
      if (!inside(i, j)) {
        cur[sj] = 0.0;
        if (from_left) p += exit_term(prev[sj], i - 1, j, i, j);
        if (from_below) p += exit_term(cur[sj - 1], i, j - 1, i, j);
        continue;
      }
      const double a = from_left ? static_cast<double>(i) * prev[sj] : 0.0;
      const double b = from_below ? static_cast<double>(j) * cur[sj - 1] : 0.0;
      cur[sj] = (a + b) / static_cast<double>(i + j);
    }
    std::swap(prev, cur);
  }
  return std::min(1.0, p);
}

double kolmogorov_q(double lambda) {
  if (std::isnan(lambda)) return lambda;
  if (lambda <= 0) return 1.0;
  constexpr double kPi = 3.14159265358979323846;
  if (lambda < 1.0) {
    // Jacobi's theta identity: P(K <= lambda) = sqrt(2 pi)/lambda sum exp(-(2k-1)^2 pi^2/(8
    // lambda^2)), whose terms fall at least as fast as exp(-8 k pi^2/8) here.
    const double c = -kPi * kPi / (8.0 * lambda * lambda);
    double s = 0;
    for (int k = 1; k <= 20; ++k) {
      const double term = std::exp(c * (2 * k - 1) * (2 * k - 1));
      s += term;
      if (term < 1e-17 * s) break;
    }
    return 1.0 - std::sqrt(2.0 * kPi) / lambda * s;
  }
  double s = 0;
  for (int k = 1; k <= 100; ++k) {
    const double term = std::exp(-2.0 * k * k * lambda * lambda);
    s += (k % 2 == 1) ? term : -term;
    if (term < 1e-18 * std::fabs(s) || term == 0) break;
  }
  return std::clamp(2.0 * s, 0.0, 1.0);
}

double ks2_pvalue_asymptotic(int n, int m, double d, bool stephens) {
  if (n < 1 || m < 1)
    throw std::invalid_argument("ks2_pvalue_asymptotic: sample sizes must be >= 1");
  const double ne = static_cast<double>(n) * m / (static_cast<double>(n) + m);
  const double s = std::sqrt(ne);
  const double lambda = stephens ? (s + 0.12 + 0.11 / s) * d : s * d;
  return kolmogorov_q(lambda);
}

std::string ks2_method_name(Ks2Method m) {
  switch (m) {
    case Ks2Method::Auto:
      return "auto";
    case Ks2Method::Exact:
      return "exact";
    case Ks2Method::Asymptotic:
      return "asymptotic";
    case Ks2Method::Stephens:
      return "stephens";
  }
  return "?";
}

Ks2Method ks2_resolve_method(int n, int m, Ks2Method method) {
  if (method != Ks2Method::Auto) return method;
  return static_cast<double>(n) * m <= 1e6 ? Ks2Method::Exact : Ks2Method::Stephens;
}

Ks2Result ks2_pvalue(int n, int m, double d, Ks2Method method) {
  method = ks2_resolve_method(n, m, method);
  Ks2Result r;
  r.d = d;
  r.n = n;
  r.m = m;
  r.method = method;
  switch (method) {
    case Ks2Method::Exact:
      r.p = ks2_pvalue_exact(n, m, d);
      break;
    case Ks2Method::Asymptotic:
      r.p = ks2_pvalue_asymptotic(n, m, d, false);
      break;
    default:
      r.p = ks2_pvalue_asymptotic(n, m, d, true);
      break;
  }
  return r;
}

Ks2Result ks2_test(const std::vector<double>& a, const std::vector<double>& b, Ks2Method method) {
  const double d = ks2_statistic(a, b);
  return ks2_pvalue(static_cast<int>(a.size()), static_cast<int>(b.size()), d, method);
}

double ks_c_alpha(double alpha) {
  if (!(alpha > 0 && alpha < 1)) throw std::invalid_argument("ks_c_alpha: needs 0 < alpha < 1");
  return std::sqrt(-std::log(alpha / 2.0) / 2.0);
}

double ks2_critical_value(int n, int m, double alpha) {
  if (n < 1 || m < 1) throw std::invalid_argument("ks2_critical_value: sample sizes must be >= 1");
  return ks_c_alpha(alpha) * std::sqrt((static_cast<double>(n) + m) / (static_cast<double>(n) * m));
}

std::vector<double> holm_adjust(const std::vector<double>& p) {
  const size_t k = p.size();
  std::vector<size_t> order(k);
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return p[a] < p[b]; });
  std::vector<double> adj(k);
  double running = 0;
  for (size_t r = 0; r < k; ++r) {
    const double v = std::min(1.0, static_cast<double>(k - r) * p[order[r]]);
    running = std::max(running, v);
    adj[order[r]] = running;
  }
  return adj;
}

nlohmann::json to_json(const Ks2Result& r) {
  return {{"d", r.d}, {"p", r.p}, {"method", ks2_method_name(r.method)}, {"n", r.n}, {"m", r.m}};
}

}  // namespace apsis::compute

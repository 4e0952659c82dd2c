#include "compute/uq/trend.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <numeric>
#include <stdexcept>

#include "compute/uq/design.h"
#include "compute/uq/empirical.h"

namespace apsis::compute {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::vector<size_t> sort_order(const SampleRef& x) {
  std::vector<size_t> order(static_cast<size_t>(x.size()));
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return x(static_cast<Eigen::Index>(a)) < x(static_cast<Eigen::Index>(b));
  });
  return order;
}

// Bins of a sample already sorted by x (ys aligned with xs).
BinnedPercentiles bins_of_sorted(const std::vector<double>& xs, const std::vector<double>& ys,
                                 int bins, const std::vector<double>& levels) {
  const size_t n = xs.size();
  BinnedPercentiles bp;
  bp.q.assign(levels.size(), std::vector<double>(static_cast<size_t>(bins)));
  std::vector<double> bx, by;
  for (int b = 0; b < bins; ++b) {
    const size_t i0 = n * static_cast<size_t>(b) / static_cast<size_t>(bins);
    const size_t i1 = n * static_cast<size_t>(b + 1) / static_cast<size_t>(bins);
    bx.assign(xs.begin() + static_cast<std::ptrdiff_t>(i0),
              xs.begin() + static_cast<std::ptrdiff_t>(i1));
    by.assign(ys.begin() + static_cast<std::ptrdiff_t>(i0),
              ys.begin() + static_cast<std::ptrdiff_t>(i1));
    std::sort(by.begin(), by.end());  // bx is sorted already
    bp.x.push_back(quantile_type7_sorted(bx, 0.5));
    for (size_t l = 0; l < levels.size(); ++l)
      bp.q[l][static_cast<size_t>(b)] = quantile_type7_sorted(by, levels[l]);
  }
  return bp;
}

void check_bins(Eigen::Index n, Eigen::Index ny, int bins) {
  if (n != ny) throw std::invalid_argument("trend: x and y differ in length");
  if (bins < 2 || bins > n) {
    throw std::invalid_argument("trend: needs 2 <= bins <= N (bins " + std::to_string(bins) +
                                ", N " + std::to_string(n) + ")");
  }
}

double sd_of(const std::vector<double>& v) {
  if (v.size() < 2) return 0.0;
  const double m = std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / static_cast<double>(v.size() - 1));
}

// {v : a + s v <= bound} as an interval [l, u] (l > u when empty).
std::pair<double, double> below(double a, double s, double bound) {
  if (bound == kInf) return {-kInf, kInf};
  if (s > 0) return {-kInf, (bound - a) / s};
  if (s < 0) return {(bound - a) / s, kInf};
  return a <= bound ? std::make_pair(-kInf, kInf) : std::make_pair(kInf, -kInf);
}

// The set where both fitted tails are inside [lo, hi].
std::pair<double, double> feasible(const LineFit& low, const LineFit& high, double lo, double hi) {
  const auto h = below(high.intercept, high.slope, hi);
  const auto l = below(-low.intercept, -low.slope, -lo);  // low >= lo  <=>  -low <= -lo
  return {std::max(h.first, l.first), std::min(h.second, l.second)};
}

}  // namespace

LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y) {
  if (x.size() != y.size() || x.size() < 2)
    throw std::invalid_argument("fit_line: needs >= 2 paired points");
  const double n = static_cast<double>(x.size());
  const double mx = std::accumulate(x.begin(), x.end(), 0.0) / n;
  const double my = std::accumulate(y.begin(), y.end(), 0.0) / n;
  double sxx = 0, sxy = 0, syy = 0;
  for (size_t i = 0; i < x.size(); ++i) {
    sxx += (x[i] - mx) * (x[i] - mx);
    sxy += (x[i] - mx) * (y[i] - my);
    syy += (y[i] - my) * (y[i] - my);
  }
  if (!(sxx > 0)) throw std::invalid_argument("fit_line: x is constant");
  LineFit f;
  f.slope = sxy / sxx;
  f.intercept = my - f.slope * mx;
  // SS_res = syy - slope^2 sxx for the least-squares line.
  f.r2 = syy > 0 ? std::clamp(f.slope * f.slope * sxx / syy, 0.0, 1.0) : 0.0;
  return f;
}

BinnedPercentiles binned_percentiles(const SampleRef& x, const SampleRef& y, int bins,
                                     const std::vector<double>& levels) {
  check_bins(x.size(), y.size(), bins);
  const std::vector<size_t> order = sort_order(x);
  std::vector<double> xs, ys;
  for (size_t i : order) {
    xs.push_back(x(static_cast<Eigen::Index>(i)));
    ys.push_back(y(static_cast<Eigen::Index>(i)));
  }
  return bins_of_sorted(xs, ys, bins, levels);
}

std::vector<InputTrend> percentile_trends(const Eigen::MatrixXd& x,
                                          const std::vector<std::string>& names, const SampleRef& y,
                                          const TrendOptions& o) {
  const Eigen::Index n = x.rows(), k = x.cols();
  if (static_cast<Eigen::Index>(names.size()) != k)
    throw std::invalid_argument("percentile_trends: names and columns differ");
  check_bins(n, y.size(), o.bins);
  if (o.levels.empty()) throw std::invalid_argument("percentile_trends: no percentile level");
  const size_t L = o.levels.size(), K = static_cast<size_t>(o.bins),
               R = static_cast<size_t>(std::max(0, o.replicates));

  const std::vector<double> ysorted = sorted_copy(y);
  const double spread =
      quantile_type7_sorted(ysorted, 0.99865) - quantile_type7_sorted(ysorted, 0.00135);

  std::vector<std::vector<size_t>> orders;
  std::vector<InputTrend> out(static_cast<size_t>(k));
  for (Eigen::Index j = 0; j < k; ++j) {
    orders.push_back(sort_order(x.col(j)));
    std::vector<double> xs, ys;
    for (size_t i : orders.back()) {
      xs.push_back(x(static_cast<Eigen::Index>(i), j));
      ys.push_back(y(static_cast<Eigen::Index>(i)));
    }
    const BinnedPercentiles bp = bins_of_sorted(xs, ys, o.bins, o.levels);
    InputTrend& t = out[static_cast<size_t>(j)];
    t.name = names[static_cast<size_t>(j)];
    for (size_t l = 0; l < L; ++l) {
      TrendLine line;
      line.level = o.levels[l];
      line.x = bp.x;
      line.q = bp.q[l];
      line.fit = fit_line(line.x, line.q);
      line.swing = line.fit.slope * (line.x.back() - line.x.front());
      line.normalised_swing = spread > 0 ? std::fabs(line.swing) / spread : 0.0;
      const auto mm = std::minmax_element(line.q.begin(), line.q.end());
      line.range = *mm.second - *mm.first;
      t.lines.push_back(line);
    }
  }

  if (R >= 2) {
    // slopes[j][l][r], qb[j][l][b][r]: the whole procedure on each resample of rows.
    std::vector<std::vector<std::vector<double>>> slopes(static_cast<size_t>(k),
                                                         std::vector<std::vector<double>>(L));
    std::vector<std::vector<std::vector<std::vector<double>>>> qb(
        static_cast<size_t>(k),
        std::vector<std::vector<std::vector<double>>>(L, std::vector<std::vector<double>>(K)));
    Xoshiro256pp gen = sub_stream(o.seed, o.stream, 0);
    std::vector<int> count(static_cast<size_t>(n));
    std::vector<double> xs, ys;
    for (size_t r = 0; r < R; ++r) {
      std::fill(count.begin(), count.end(), 0);
      for (Eigen::Index i = 0; i < n; ++i) ++count[uniform_index(gen, static_cast<uint64_t>(n))];
      for (Eigen::Index j = 0; j < k; ++j) {
        // The resample sorted by x_j: the original order with each row repeated count times.
        xs.clear();
        ys.clear();
        for (size_t i : orders[static_cast<size_t>(j)]) {
          for (int c = 0; c < count[i]; ++c) {
            xs.push_back(x(static_cast<Eigen::Index>(i), j));
            ys.push_back(y(static_cast<Eigen::Index>(i)));
          }
        }
        const BinnedPercentiles bp = bins_of_sorted(xs, ys, o.bins, o.levels);
        for (size_t l = 0; l < L; ++l) {
          double slope = 0;
          try {
            slope = fit_line(bp.x, bp.q[l]).slope;
          } catch (const std::invalid_argument&) {
            slope = 0;  // all bin medians equal in this resample (a near-constant input)
          }
          slopes[static_cast<size_t>(j)][l].push_back(slope);
          for (size_t b = 0; b < K; ++b) qb[static_cast<size_t>(j)][l][b].push_back(bp.q[l][b]);
        }
      }
    }
    const double a = 0.5 * (1.0 - o.ci_level);
    for (Eigen::Index j = 0; j < k; ++j) {
      for (size_t l = 0; l < L; ++l) {
        TrendLine& line = out[static_cast<size_t>(j)].lines[l];
        std::vector<double>& s = slopes[static_cast<size_t>(j)][l];
        line.slope_sd = sd_of(s);
        std::sort(s.begin(), s.end());
        line.slope_ci_lo = quantile_type7_sorted(s, a);
        line.slope_ci_hi = quantile_type7_sorted(s, 1.0 - a);
        double noise = 0;
        for (size_t b = 0; b < K; ++b) noise += sd_of(qb[static_cast<size_t>(j)][l][b]);
        line.noise = noise / static_cast<double>(K);
        line.nonlinear = line.fit.r2 < o.nonlinear_r2 && line.range > o.noise_factor * line.noise;
      }
    }
  }

  for (InputTrend& t : out) {
    for (const TrendLine& l : t.lines)
      t.max_normalised_swing = std::max(t.max_normalised_swing, l.normalised_swing);
  }
  std::vector<size_t> order(out.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return out[a].max_normalised_swing > out[b].max_normalised_swing;
  });
  for (size_t r = 0; r < order.size(); ++r) out[order[r]].rank = static_cast<int>(r) + 1;
  return out;
}

std::string requirement_status_name(RequirementStatus s) {
  switch (s) {
    case RequirementStatus::NotMetAtNominal:
      return "not_met_at_nominal";
    case RequirementStatus::Bounded:
      return "bounded";
    case RequirementStatus::MetOverSampledRange:
      return "met_over_sampled_range";
  }
  return "?";
}

RequirementSolve solve_requirement(const SampleRef& x, const SampleRef& y, double lo, double hi,
                                   const RequirementOptions& o) {
  check_bins(x.size(), y.size(), o.bins);
  if (std::isnan(lo) || std::isnan(hi) || !(lo < hi))
    throw std::invalid_argument("solve_requirement: needs lo < hi");
  if (lo == -kInf && hi == kInf)
    throw std::invalid_argument("solve_requirement: the band is open on both sides");
  RequirementSolve s;
  s.lo = lo;
  s.hi = hi;
  s.sampled_min = x.minCoeff();
  s.sampled_max = x.maxCoeff();
  s.centre = o.centre ? *o.centre : quantile_type7_sorted(sorted_copy(x), 0.5);
  const double c = s.centre;
  const std::vector<double> levels = {o.p_low, o.p_high};

  auto fits = [&](const SampleRef& v, RequirementFit& f) {
    const BinnedPercentiles bp = binned_percentiles(v, y, o.bins, levels);
    f.low = fit_line(bp.x, bp.q[0]);
    f.high = fit_line(bp.x, bp.q[1]);
    f.score = kInf;
    if (lo > -kInf) f.score = std::min(f.score, f.low.r2);
    if (hi < kInf) f.score = std::min(f.score, f.high.r2);
  };

  // abs model: t = |x - c| in [0, T].
  {
    const Eigen::VectorXd t = (x.array() - c).abs();
    const double T = t.maxCoeff();
    RequirementFit& f = s.abs_fit;
    fits(t, f);
    const auto [l, u] = feasible(f.low, f.high, lo, hi);
    if (!(l <= 0.0 && 0.0 <= u)) {
      f.status = RequirementStatus::NotMetAtNominal;
      f.d_max = 0;
    } else if (u >= T) {
      f.status = RequirementStatus::MetOverSampledRange;
      f.d_max = o.allow_extrapolation ? u : T;
      f.extrapolated = o.allow_extrapolation && u > T;
    } else {
      f.status = RequirementStatus::Bounded;
      f.d_max = u;
      f.crossed_hi = true;
    }
    f.x_lo = c - f.d_max;
    f.x_hi = c + f.d_max;
  }
  // signed model: x in [min x, max x].
  {
    RequirementFit& f = s.signed_fit;
    fits(x, f);
    const auto [l, u] = feasible(f.low, f.high, lo, hi);
    if (!(l <= c && c <= u)) {
      f.status = RequirementStatus::NotMetAtNominal;
      f.x_lo = f.x_hi = c;
      f.d_max = 0;
    } else {
      f.crossed_lo = l > s.sampled_min;
      f.crossed_hi = u < s.sampled_max;
      f.status = f.crossed_lo || f.crossed_hi ? RequirementStatus::Bounded
                                              : RequirementStatus::MetOverSampledRange;
      f.x_lo = o.allow_extrapolation ? l : std::max(l, s.sampled_min);
      f.x_hi = o.allow_extrapolation ? u : std::min(u, s.sampled_max);
      f.extrapolated = o.allow_extrapolation && (l < s.sampled_min || u > s.sampled_max);
      // The allowed deviation comes from the crossings only: a side without one is limited by
      // where the sample ends, which says nothing of the requirement (the sampled minimum was
      // reported as a bound before).
      if (f.crossed_lo && f.crossed_hi)
        f.d_max = std::min(c - f.x_lo, f.x_hi - c);
      else if (f.crossed_lo)
        f.d_max = c - f.x_lo;
      else if (f.crossed_hi)
        f.d_max = f.x_hi - c;
      else
        f.d_max = std::min(c - f.x_lo, f.x_hi - c);
    }
  }
  s.used_abs = s.abs_fit.score >= s.signed_fit.score;
  return s;
}

namespace {
nlohmann::json num(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); }
nlohmann::json line_json(const LineFit& f) {
  return {{"slope", f.slope}, {"intercept", f.intercept}, {"r2", f.r2}};
}
nlohmann::json fit_json(const RequirementFit& f) {
  return {{"low", line_json(f.low)},    {"high", line_json(f.high)},
          {"score", f.score},           {"status", requirement_status_name(f.status)},
          {"d_max", num(f.d_max)},      {"x_lo", num(f.x_lo)},
          {"x_hi", num(f.x_hi)},        {"extrapolated", f.extrapolated},
          {"crossed_lo", f.crossed_lo}, {"crossed_hi", f.crossed_hi}};
}
}  // namespace

nlohmann::json to_json(const InputTrend& t) {
  nlohmann::json lines = nlohmann::json::array();
  for (const TrendLine& l : t.lines) {
    lines.push_back({{"level", l.level},
                     {"x", l.x},
                     {"q", l.q},
                     {"fit", line_json(l.fit)},
                     {"swing", l.swing},
                     {"normalised_swing", l.normalised_swing},
                     {"slope_sd", l.slope_sd},
                     {"slope_ci", {l.slope_ci_lo, l.slope_ci_hi}},
                     {"range", l.range},
                     {"noise", l.noise},
                     {"nonlinear", l.nonlinear}});
  }
  return {{"name", t.name},
          {"rank", t.rank},
          {"max_normalised_swing", t.max_normalised_swing},
          {"lines", lines}};
}

nlohmann::json to_json(const RequirementSolve& s) {
  return {{"lo", num(s.lo)},
          {"hi", num(s.hi)},
          {"centre", s.centre},
          {"sampled_min", s.sampled_min},
          {"sampled_max", s.sampled_max},
          {"model", s.used_abs ? "abs" : "signed"},
          {"abs", fit_json(s.abs_fit)},
          {"signed", fit_json(s.signed_fit)}};
}

}  // namespace apsis::compute

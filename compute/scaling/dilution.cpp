#include "compute/scaling/dilution.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "compute/core/input_error.h"

namespace apsis::compute {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kLog10Two = 0.30102999566398119521;

// CARA's "constant within tolerance" test on a set of Pc values, read as a relative spread:
// (max - min) <= tol * max |value| (all zero is constant).
bool is_constant(const std::vector<double>& v, double tol) {
  if (v.empty()) return true;
  const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
  const double scale = std::max(std::fabs(*lo), std::fabs(*hi));
  return *hi - *lo <= tol * scale;
}

double pc_scaled(const ScaledEncounter& enc, DilutionScaling s, double sf) {
  const double kp = s == DilutionScaling::secondary ? 1.0 : sf;
  const double ks = s == DilutionScaling::primary ? 1.0 : sf;
  return scaled_pc(enc, kp, ks).pc;
}

}  // namespace

DilutionSweep pc_dilution(const ScaledEncounter& enc, DilutionScaling scaling,
                          const DilutionOptions& o) {
  if (!(o.red_fact > 1)) throw InputError("dilution: RedFact must be > 1");
  if (!(o.sf_init_lo > 0) || !(o.sf_init_hi > o.sf_init_lo)) {
    throw InputError("dilution: the initial sigma-factor range needs 0 < lo < hi");
  }
  if (o.dlog10_levels.empty() || std::any_of(o.dlog10_levels.begin(), o.dlog10_levels.end(),
                                             [](double d) { return !(d > 0); })) {
    throw InputError("dilution: the log10 spacing levels must be > 0");
  }
  DilutionSweep out;
  out.scaling = scaling;
  const bool both = scaling == DilutionScaling::both;
  double dca = enc.miss.norm();
  if (std::fabs(dca - enc.hbr) < o.miss_hbr_tol * enc.hbr) dca = enc.hbr;

  if (enc.primary_cov_zero && enc.secondary_cov_zero) {  // hard-body collision or none
    out.pc_one = dca < enc.hbr ? 1.0 : 0.0;
    out.pc_max = out.pc_one;
    return out;
  }
  out.pc_one = scaled_pc(enc, 1, 1).pc;
  if (std::isnan(out.pc_one)) {
    out.valid = out.converged = false;
    out.pc_max = out.sf_max = kNan;
    return out;
  }
  // The only covariance being scaled is zero: it cannot be scaled down, no dilution.
  if ((scaling == DilutionScaling::primary && enc.primary_cov_zero) ||
      (scaling == DilutionScaling::secondary && enc.secondary_cov_zero)) {
    out.pc_max = out.pc_one;
    return out;
  }
  // Pc at Sf = 0: for 'both' the hard-body limit; otherwise the other covariance alone.
  double pc_zero = 0;
  if (both) {
    if (dca <= enc.hbr) {
      const double limit = dca < enc.hbr ? 1.0 : 0.5;
      if (o.stop_if_robust) {  // theory: the maximum is the limit at Sf -> 0
        out.pc_max = limit;
        out.sf_max = 0;
        out.sf = {0.0};
        out.pc = {limit};
        out.diluted = !is_constant({out.pc_one, limit}, o.dilut_tol);
        return out;
      }
      pc_zero = limit;
    }
  } else {
    pc_zero = pc_scaled(enc, scaling, 0.0);
  }
  // Robust region: Pc falls when Sf drops below 1 (exact derivative sign, see the header).
  if (o.stop_if_robust) {
    const ScaledPcPoint p = scaled_pc_point(enc, 1, 1);
    const double slope =
        both ? p.g_p + p.g_s : (scaling == DilutionScaling::primary ? p.g_p : p.g_s);
    if (slope > 0) {
      out.pc_max = out.pc_one;
      out.sf = {1.0};
      out.pc = {out.pc_one};
      return out;
    }
  }

  double lf1 = std::log10(o.sf_init_lo), lf2 = std::log10(o.sf_init_hi);
  size_t level = 0;
  double dlf = std::min(o.dlog10_levels[0], (lf2 - lf1) / 5);
  std::vector<std::pair<double, double>> buf;  // (Sf, Pc), kept sorted by Sf
  out.converged = false;
  bool iterating = true;
  while (iterating) {
    // The new sweep: N points spanning [lf1, lf2] evenly, N from the spacing (MATLAB's colon).
    const int n = std::max(1, static_cast<int>(std::floor((lf2 - lf1) / dlf + 1e-10)) + 1);
    std::vector<double> fresh_pc;
    for (int i = 0; i < n; ++i) {
      const double lf = n == 1 ? lf2 : lf1 + (lf2 - lf1) * i / (n - 1);
      const double sf = std::pow(10.0, lf);
      buf.emplace_back(sf, pc_scaled(enc, scaling, sf));
    }
    std::stable_sort(buf.begin(), buf.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    double pc0 = 0;
    for (const auto& [s, p] : buf) pc0 = std::max(pc0, p);
    const double red = pc0 / o.red_fact;
    std::vector<double> top;  // the Pc of the n largest Sf in the buffer
    for (size_t i = buf.size() - std::min(buf.size(), static_cast<size_t>(n)); i < buf.size();
         ++i) {
      top.push_back(buf[i].second);
    }
    if (pc0 == 0) {  // every Pc so far is 0: widen both ways
      lf1 -= kLog10Two;
      lf2 += kLog10Two;
    } else if (buf.front().second > red &&
               !is_constant({buf.front().second, pc_zero}, o.const_tol)) {
      lf2 = std::log10(buf.front().first) - dlf;  // extend below
      lf1 = lf2 - kLog10Two;
    } else if (buf.back().second > red && !is_constant(top, o.const_tol)) {
      lf1 = std::log10(buf.back().first) + dlf;  // extend above
      lf2 = lf1 + kLog10Two;
    } else if (level + 1 < o.dlog10_levels.size()) {  // refine around the maximum
      ++level;
      size_t imax = 0;
      for (size_t i = 1; i < buf.size(); ++i) {
        if (buf[i].second > buf[imax].second) imax = i;
      }
      const size_t i1 = imax > 0 ? imax - 1 : 0, i2 = std::min(imax + 1, buf.size() - 1);
      lf1 = std::log10(buf[i1].first);
      lf2 = std::log10(buf[i2].first);
      dlf = std::min(o.dlog10_levels[level], (lf2 - lf1) / 5);
    } else {
      iterating = false;
      out.converged = true;
    }
    ++out.iterations;
    if (out.iterations > o.iter_max) iterating = false;
  }
  // Sf = 1 with PcOne joins the buffers (first, so that it wins a tie), then unique by Sf.
  buf.insert(buf.begin(), {1.0, out.pc_one});
  std::stable_sort(buf.begin(), buf.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  buf.erase(std::unique(buf.begin(), buf.end(),
                        [](const auto& a, const auto& b) { return a.first == b.first; }),
            buf.end());
  // Outside the HBR, Pc cannot exceed 1/2 but for rounding.
  if (dca > enc.hbr) {
    for (auto& e : buf) e.second = std::min(e.second, 0.5);
  }
  size_t imax = 0;
  for (size_t i = 0; i < buf.size(); ++i) {
    out.sf.push_back(buf[i].first);
    out.pc.push_back(buf[i].second);
    if (buf[i].second > buf[imax].second) imax = i;
  }
  out.pc_max = buf[imax].second;
  out.sf_max = buf[imax].first;
  out.diluted = out.sf_max < 1 && !is_constant({out.pc_one, out.pc_max}, o.dilut_tol);
  return out;
}

DilutionMaxPc dilution_max_pc(const ScaledEncounter& enc, const std::string& mode,
                              const DilutionOptions& options) {
  DilutionMaxPc r;
  r.mode = mode;
  if (mode == "separate") {
    r.primary = pc_dilution(enc, DilutionScaling::primary, options);
    r.secondary = pc_dilution(enc, DilutionScaling::secondary, options);
    r.pc_one = r.primary.pc_one;
    r.code = 10 * (r.primary.diluted ? 1 : 0) + (r.secondary.diluted ? 1 : 0);
    r.pc_max = r.pc_one;
    r.sf_max = 1;
    if (r.primary.diluted && (!r.secondary.diluted || r.primary.pc_max >= r.secondary.pc_max)) {
      r.pc_max = r.primary.pc_max;
      r.sf_max = r.primary.sf_max;
    } else if (r.secondary.diluted) {
      r.pc_max = r.secondary.pc_max;
      r.sf_max = r.secondary.sf_max;
    }
    return r;
  }
  DilutionScaling s;
  int code;
  if (mode == "both") {
    s = DilutionScaling::both, code = 11;
  } else if (mode == "primary") {
    s = DilutionScaling::primary, code = 10;
  } else if (mode == "secondary") {
    s = DilutionScaling::secondary, code = 1;
  } else {
    throw InputError(
        "", 0, "PriSecScaling",
        "dilution mode must be both, separate, primary or secondary, not '" + mode + "'");
  }
  const DilutionSweep run = pc_dilution(enc, s, options);
  r.primary = r.secondary = run;
  r.pc_one = run.pc_one;
  r.code = run.diluted ? code : 0;
  r.pc_max = run.diluted ? run.pc_max : run.pc_one;
  r.sf_max = run.diluted ? run.sf_max : 1.0;
  return r;
}

}  // namespace apsis::compute

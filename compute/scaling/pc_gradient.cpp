#include "compute/scaling/pc_gradient.h"

#include <algorithm>
#include <array>
#include <boost/math/quadrature/gauss.hpp>
#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <cmath>
#include <limits>
#include <queue>
#include <vector>

#include "compute/conjunction/covariance_repair.h"
#include "compute/core/constants.h"
#include "compute/numerics/log_peak.h"
#include "compute/stats/normal.h"

namespace apsis::compute {
namespace {

constexpr double kInvSqrt2Pi = 0.39894228040143267794;
constexpr double kLogSqrt2Pi = 0.91893853320467274178;
constexpr double kInvSqrt2 = 0.70710678118654752440;
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// The principal axes of A in closed form (this runs once per map node, where Eigen's iterative
// solver would cost a fifth of the budget): minor axis e_z with sigma_z <= sigma_x along e_x.
// The minor eigenvalue is det / lambda_max, which does not cancel for elongated ellipses.
// Eigenvalues below (1e-4 R)^2 are clipped as CARA (and pc_foster) do.
struct Principal {
  double sz = 0, sx = 0;  // standard deviations, minor and major [m]
  Vector2d ez = Vector2d::Zero(), ex = Vector2d::Zero();
  bool usable = true, repaired = false, zero = false;
};

Principal principal_axes(const Matrix2d& cov, double hbr) {
  Principal p;
  const double a = cov(0, 0), c = cov(1, 1), b = 0.5 * (cov(0, 1) + cov(1, 0));
  if (a == 0 && b == 0 && c == 0) {
    p.zero = true;
    return p;
  }
  // sqrt, not hypot (a third of the decomposition's cost): h^2 + b^2 of covariances [m^4] cannot
  // overflow.
  const double mean = 0.5 * (a + c), h = 0.5 * (a - c), r = std::sqrt(h * h + b * b);
  const double lmax = mean + r;
  double lmin = mean - r;
  const double det = a * c - b * b;
  if (lmax > 0 && det > 0) lmin = det / lmax;
  if (!(lmax > 0)) {
    p.usable = false;
    return p;
  }
  Vector2d v = r == 0 ? Vector2d(1, 0) : (h >= 0 ? Vector2d(h + r, b) : Vector2d(b, r - h));
  v.normalize();
  p.ex = v;
  p.ez = Vector2d(-v.y(), v.x());
  const double clip = (kClipFactor * hbr) * (kClipFactor * hbr);
  double l0 = lmin, l1 = lmax;
  if (l0 < clip) {
    l0 = clip;
    p.repaired = true;
  }
  if (l1 < clip) {
    l1 = clip;
    p.repaired = true;
  }
  p.sz = std::sqrt(l0);
  p.sx = std::sqrt(l1);
  return p;
}

// The chord across the minor axis, in standard units: z in [m - d, m + d], mu = |m|, d >= 0.
// Returns I0 = Phi(m+d) - Phi(m-d) (caller computes it), and, without cancellation (factoring
// phi(mu - d) and e = expm1(-2 mu d) out):
//   I1 = phi(m-d) - phi(m+d)               = sgn(m) phi(mu-d) (-e)
//   I2 = (m-d)phi(m-d) - (m+d)phi(m+d)     = phi(mu-d) (-2d - (mu+d) e)
// (the integrals of z phi and (z^2 - 1) phi over the chord; I1 is odd in m, I2 even).
struct ChordMoments {
  double i1_over_phi, i2_over_phi;  // I1 / phi(mu - d), I2 / phi(mu - d)
  double base_exponent;             // -(mu - d)^2 / 2, so phi(mu - d) = exp(it) / sqrt(2 pi)
};

inline ChordMoments chord_moments(double m, double d) {
  const double mu = std::fabs(m);
  // exp(-40) = 4e-18 is below half an ulp of 1: expm1 is -1 to double precision. expm1 is only
  // needed where exp(-x) - 1 cancels (x < 1/2: at most 1.5 eps there otherwise); exp is the
  // cheaper call (a sixth of a map's time went to expm1).
  const double x = 2.0 * mu * d;
  const double e = x > 40 ? -1.0 : (x < 0.5 ? std::expm1(-x) : std::exp(-x) - 1.0);
  const double s = m < 0 ? -1.0 : 1.0;
  const double q = mu - d;
  return {s * -e, -2.0 * d - (mu + d) * e, -0.5 * q * q};
}

// I0 = Phi(mu + d) - Phi(mu - d), mu, d >= 0, as erf_difference does (erfc on the far side, no
// cancellation), skipping the term that cannot change the result: erfc(a) against erfc(b) when
// a^2 - b^2 = 2 mu d > 40 (their ratio is below exp(-40) = 4e-18), erf(a) = 1 for a >= 6
// (erfc(6) = 2e-17). The chord's far end is beyond those bounds at most nodes of a map, and one
// erfc is a third of a node's cost.
inline double chord_probability(double mu, double d) {
  const double a = (mu + d) * kInvSqrt2, b = (mu - d) * kInvSqrt2;
  if (b >= 0) return 0.5 * (2.0 * mu * d > 40 ? std::erfc(b) : std::erfc(b) - std::erfc(a));
  return 0.5 * ((a >= 6 ? 1.0 : std::erf(a)) + std::erf(-b));
}

// Gauss-Chebyshev nodes of the second kind, cos(k pi / 128), k = 1..127: the nested rules
// 3/7/15/31/63/127 (stride 32, 16, 8, 4, 2, 1) reuse every node of the rule before.
constexpr int kNodes = 127;
constexpr double kJTol = 1e-7;
const std::array<std::pair<double, double>, kNodes + 1>& gc_nodes() {
  static const auto nodes = [] {
    std::array<std::pair<double, double>, kNodes + 1> t{};
    for (int k = 1; k <= kNodes; ++k) {
      t[k] = {std::cos(k * kPi / (kNodes + 1)), std::sin(k * kPi / (kNodes + 1))};
    }
    return t;
  }();
  return nodes;
}

// The four integrals over the disk, in principal standard units (z_x along the major axis,
// z_z along the minor): P = int p, Jxx = int p (z_x^2 - 1), Jzz = int p (z_z^2 - 1),
// Jxz = int p z_x z_z; all carry the same scale (exp(shift) in the log-scaled path).
struct Moments {
  double p = 0, jxx = 0, jzz = 0, jxz = 0;
};

// Fast path: along the major axis x = R t (disk centre at the origin, mean at (Z, X)), nested
// Gauss-Chebyshev rules of the second kind as pc_foster's fast path, with the same trust region
// (major sigma >= R/4, the disk inside a 4-sigma window of the major axis, nearest point within
// 30 sigma, minor sigma > R/10 so the chord is no step). Accepts when two successive rules agree
// to 1e-7 on P and on every J (relative to |J| + P, the size that matters for d ln Pc): the
// finer rule is then ~1e-13 off (its error is about the square of the coarser one's).
bool moments_fast(double zc, double xc, double sz, double sx, double r, Moments& out, int& used) {
  const double X = std::fabs(xc);
  if (!(sz > 0.1 * r) || sx < 0.25 * r) return false;
  const double xlo = X - r, xhi = X + r;
  if (!(xlo > -4 * sx && xhi < std::max(xlo, 0.0) + 4 * sx)) return false;
  if (std::max(0.0, X - r) / sx > 30) return false;

  const auto& nodes = gc_nodes();
  // Node values, left uninitialised on purpose: only the nodes evaluated are ever summed, and
  // zeroing 4 kB per call would cost a fifth of a typical call.
  double fp[kNodes + 1], fxx[kNodes + 1], fzz[kNodes + 1], fxz[kNodes + 1];
  const double inv_sx = 1.0 / sx, inv_sz = 1.0 / sz, m = -zc * inv_sz;
  // Nodes k and 128 - k sit at t = +-cos(k pi / 128) with the same y = sin(k pi / 128): the same
  // chord, so its probability and moments (the costly erfc, exp, expm1) serve both; only the
  // outer Gaussian differs. Nested rules add nodes in such pairs (k = 64, t = 0, is alone).
  const double mu = std::fabs(m);
  auto eval = [&](int k) {
    const double y = nodes[k].second;
    const double d = r * y * inv_sz;
    const double i0 = chord_probability(mu, d);
    const ChordMoments cm = chord_moments(m, d);
    const double phi = std::exp(cm.base_exponent) * kInvSqrt2Pi;
    const double c2 = phi * cm.i2_over_phi, c1 = phi * cm.i1_over_phi;
    // Outer Gaussian at zx = (+-R t - xc) / sx: exp(-(b^2 + a^2)/2) exp(-+ab), a = R t / sx,
    // b = xc / sx: one exp and one division for the pair instead of two exps. |ab| <= 136 in the
    // trust region (|X| - R <= 30 sx, R <= 4 sx), so neither factor overflows.
    const double ta = r * nodes[k].first * inv_sx, tb = xc * inv_sx;
    const double common = std::exp(-0.5 * (ta * ta + tb * tb));
    const double f = std::exp(ta * tb);
    auto store = [&](int j, double zx, double g) {
      const double w = y * g;  // GC weight's y times the outer Gaussian
      fp[j] = w * i0;
      fxx[j] = w * (zx * zx - 1.0) * i0;
      fzz[j] = w * c2;
      fxz[j] = w * zx * c1;
    };
    store(k, ta - tb, common * f);
    if (k != (kNodes + 1) / 2) store(kNodes + 1 - k, -ta - tb, common / f);
  };
  auto rule = [&](int stride) {
    Moments s;
    for (int k = stride; k <= kNodes; k += stride) {
      s.p += fp[k];
      s.jxx += fxx[k];
      s.jzz += fzz[k];
      s.jxz += fxz[k];
    }
    const double wgt = kPi / (kNodes + 1) * stride * r * inv_sx * kInvSqrt2Pi;
    s.p *= wgt;
    s.jxx *= wgt;
    s.jzz *= wgt;
    s.jxz *= wgt;
    return s;
  };
  // Pc as pc_foster (successive rules within 1e-7: the finer ~1e-14 off); the weighted integrals
  // within kJTol of |J| + P, which leaves d ln Pc / d ln K ~kJTol^2 off on the same argument.
  auto agree = [](const Moments& a, const Moments& b) {
    const double p = std::fabs(b.p);
    return std::fabs(a.p - b.p) <= 1e-7 * p &&
           std::fabs(a.jxx - b.jxx) <= kJTol * (std::fabs(b.jxx) + p) &&
           std::fabs(a.jzz - b.jzz) <= kJTol * (std::fabs(b.jzz) + p) &&
           std::fabs(a.jxz - b.jxz) <= kJTol * (std::fabs(b.jxz) + p);
  };
  // 3 nodes, then 7, 15, 31, 63 and 127 until two successive rules agree. pc_foster starts at
  // 7: where sigma >> R the integrand is nearly a low polynomial and 3 and 7 nodes already agree
  // (Chebyshev coefficients past degree 5 below 1e-7 leave the 7-node rule, exact to degree 13,
  // ~1e-16 off). It stops at 31: the weighted integrals (z^2 - 1 weights) converge later than Pc
  // itself, and a 63- or 127-node rule costs 1.5-3 us where the adaptive path costs ~100 us.
  for (int k = 32; k <= (kNodes + 1) / 2; k += 32) eval(k);
  Moments coarse = rule(32), fine = coarse;
  used = 3;
  bool ok = false;
  for (int stride = 16; stride >= 1; stride /= 2) {
    for (int k = stride; k < (kNodes + 1) / 2; k += 2 * stride) eval(k);
    coarse = fine;
    fine = rule(stride);
    used = 2 * used + 1;
    if (agree(coarse, fine)) {
      ok = true;
      break;
    }
  }
  if (!ok) return false;
  if (!(fine.p > 1e-280) || !std::isfinite(fine.p)) return false;
  out = fine;
  return true;
}

// Adaptive path: theta in [-pi/2, pi/2], x = R sin(theta) along the major axis, chord half
// length c = R cos(theta); every integrand is exp(log-scaled part - shift) times a bounded
// factor, so Pc from 1 down to far below the double range keeps its relative accuracy. Globally
// adaptive 21-point Kronrod on all four integrands at once, bisecting the piece with the largest
// error (measured against P for P, |J| + P for each J) until the total is below 1e-12.
struct AdaptiveIntegrand {
  double zc, xc, sz, sx, r;
  double shift = 0;
  double log_common(double theta, double& zx, double& m, double& d) const {
    const double c = r * std::cos(theta);
    if (!(c > 0)) return -kInf;
    zx = (r * std::sin(theta) - xc) / sx;
    m = -zc / sz;
    d = c / sz;
    return std::log(c) - 0.5 * zx * zx - std::log(sx) - kLogSqrt2Pi;
  }
  double log_p(double theta) const {  // log of the P integrand (for the scale)
    double zx, m, d;
    const double l = log_common(theta, zx, m, d);
    if (!std::isfinite(l)) return l;
    const double mu = std::fabs(m);
    return l + log_normal_interval(mu - d, mu + d);
  }
  Moments operator()(double theta) const {
    double zx = 0, m = 0, d = 0;
    const double l = log_common(theta, zx, m, d);
    Moments v;
    if (!std::isfinite(l)) return v;
    const double mu = std::fabs(m);
    const double p = std::exp(l - shift + log_normal_interval(mu - d, mu + d));
    const ChordMoments cm = chord_moments(m, d);
    const double phi = std::exp(l - shift + cm.base_exponent - kLogSqrt2Pi);
    v.p = p;
    v.jxx = (zx * zx - 1.0) * p;
    v.jzz = phi * cm.i2_over_phi;
    v.jxz = zx * phi * cm.i1_over_phi;
    return v;
  }
};

struct Piece {
  double a, b;
  Moments value, error;
  double weight;  // the error that drives bisection (set after the scale is known)
  bool operator<(const Piece& o) const { return weight < o.weight; }
};

Moments moments_adaptive(double zc, double xc, double sz, double sx, double r, double& shift,
                         int& used) {
  AdaptiveIntegrand g{zc, xc, sz, sx, r};
  // Breakpoints where the integrand's features are (as pc_foster's adaptive path): the major-axis
  // Gaussian's peak and +-1, 3, 8 sigma; the chord's edges passing the minor-axis mean +-2, 6
  // sigma (where the erf and the phi terms are near steps); the end and side peaks of a mean
  // outside the disk.
  const double lo = -0.5 * kPi, hi = 0.5 * kPi;
  std::vector<double> pts;
  pts.reserve(64);
  pts.push_back(lo);
  pts.push_back(hi);
  for (const double k : {-8.0, -3.0, -1.0, 0.0, 1.0, 3.0, 8.0}) {
    const double u = (xc + k * sx) / r;
    if (u > -1 && u < 1) pts.push_back(std::asin(u));
  }
  for (const double k : {-6.0, -2.0, 0.0, 2.0, 6.0}) {
    const double c = (std::fabs(zc) + k * sz) / r;
    if (c > 0 && c < 1) {
      pts.push_back(std::acos(c));
      pts.push_back(-std::acos(c));
    }
  }
  if (std::fabs(xc) > r - 3 * sx) {
    const double w = std::min(0.3, sx / std::sqrt(r * std::max(sx, std::fabs(xc) - r + sx)));
    const double end = xc >= 0 ? hi : lo, dir = xc >= 0 ? -1.0 : 1.0;
    for (const double k : {1.0, 4.0, 16.0}) pts.push_back(end + dir * k * w);
  }
  if (std::fabs(zc) > r - 3 * sz) {
    const double wz = std::min(0.3, sz / std::sqrt(r * std::max(sz, std::fabs(zc) - r + sz)));
    for (const double k : {1.0, 4.0}) {
      pts.push_back(k * wz);
      pts.push_back(-k * wz);
    }
  }
  // The scale and breakpoints of the true peak (as pc_foster): a mean outside the disk and off
  // both axes puts it on the edge between the points above, as narrow as sigma / sqrt(R |b|)
  // [rad], where a scale taken at fixed points can be thousands of nats low.
  const LogPeak peak = locate_log_peak([&](double t) { return g.log_p(t); }, lo, hi, pts);
  add_peak_breakpoints(pts, peak, lo, hi);
  const int n = static_cast<int>(pts.size());
  const double best = peak.log_max;
  shift = best;
  used = 0;
  if (!std::isfinite(best)) return Moments{kNan, kNan, kNan, kNan};
  g.shift = best;

  using Kronrod = boost::math::quadrature::gauss_kronrod<double, 21>;
  using Gauss = boost::math::quadrature::gauss<double, 10>;
  const auto& xk = Kronrod::abscissa();
  const auto& wk = Kronrod::weights();
  const auto& wg = Gauss::weights();
  // One 21-point Kronrod rule per piece, with QUADPACK's error scaling per component.
  auto eval = [&](double a, double b) {
    const double c = 0.5 * (a + b), h = 0.5 * (b - a);
    std::array<Moments, 21> fv;
    fv[0] = g(c);
    for (size_t j = 1; j < xk.size(); ++j) {
      fv[2 * j - 1] = g(c - h * xk[j]);
      fv[2 * j] = g(c + h * xk[j]);
    }
    used += 21;
    Piece pc{a, b, {}, {}, 0};
    auto component = [&](auto get, double& value, double& error) {
      double resk = wk[0] * get(fv[0]), resg = 0;
      for (size_t j = 1; j < xk.size(); ++j) {
        const double s = get(fv[2 * j - 1]) + get(fv[2 * j]);
        resk += wk[j] * s;
        if (j % 2 == 1) resg += wg[(j - 1) / 2] * s;
      }
      const double mean = 0.5 * resk;
      double resasc = wk[0] * std::fabs(get(fv[0]) - mean);
      for (size_t j = 1; j < xk.size(); ++j) {
        resasc += wk[j] * (std::fabs(get(fv[2 * j - 1]) - mean) + std::fabs(get(fv[2 * j]) - mean));
      }
      resk *= h;
      resg *= h;
      resasc *= h;
      double err = std::fabs(resk - resg);
      if (resasc != 0 && err != 0) err = resasc * std::min(1.0, std::pow(200 * err / resasc, 1.5));
      if (!std::isfinite(err)) err = std::fabs(resk);
      // Rounding floor of one rule: the integrand values carry ~eps (1 + |shift|) relative error.
      value = resk;
      error = std::max(err, 50 * std::numeric_limits<double>::epsilon() * std::fabs(resk));
    };
    component([](const Moments& m) { return m.p; }, pc.value.p, pc.error.p);
    component([](const Moments& m) { return m.jxx; }, pc.value.jxx, pc.error.jxx);
    component([](const Moments& m) { return m.jzz; }, pc.value.jzz, pc.error.jzz);
    component([](const Moments& m) { return m.jxz; }, pc.value.jxz, pc.error.jxz);
    return pc;
  };
  std::vector<Piece> pieces;
  Moments total;
  for (int i = 0; i + 1 < n; ++i) {
    if (!(pts[i + 1] > pts[i])) continue;
    pieces.push_back(eval(pts[i], pts[i + 1]));
    total.p += pieces.back().value.p;
    total.jxx += pieces.back().value.jxx;
    total.jzz += pieces.back().value.jzz;
    total.jxz += pieces.back().value.jxz;
  }
  // Every error relative to the size that matters: P for P, |J| + P for a J (the J's enter
  // d ln Pc divided by P; far in the tails |J| >> P, and J's relative accuracy is what is
  // reachable there).
  const double sp = total.p, sxx = std::fabs(total.jxx) + sp, szz = std::fabs(total.jzz) + sp,
               sxz = std::fabs(total.jxz) + sp;
  auto weight = [&](const Piece& p, double) {
    return std::max({p.error.p / sp, p.error.jxx / sxx, p.error.jzz / szz, p.error.jxz / sxz});
  };
  const double noise = std::numeric_limits<double>::epsilon() * (1.0 + std::fabs(best));
  const double tol = std::max(1e-12, 100 * noise);
  std::priority_queue<Piece> queue;
  double err_sum = 0;
  for (Piece& p : pieces) {
    p.weight = weight(p, total.p);
    err_sum += p.weight;
    queue.push(p);
  }
  int count = static_cast<int>(queue.size());
  while (!queue.empty() && err_sum > tol && count < 400) {
    const Piece worst = queue.top();
    const double mid = 0.5 * (worst.a + worst.b);
    if (!(mid > worst.a && mid < worst.b)) break;
    queue.pop();
    Piece left = eval(worst.a, mid), right = eval(mid, worst.b);
    left.weight = weight(left, total.p);
    right.weight = weight(right, total.p);
    err_sum += left.weight + right.weight - worst.weight;
    queue.push(left);
    queue.push(right);
    ++count;
  }
  Moments sum;
  while (!queue.empty()) {
    const Piece& p = queue.top();
    sum.p += p.value.p;
    sum.jxx += p.value.jxx;
    sum.jzz += p.value.jzz;
    sum.jxz += p.value.jxz;
    queue.pop();
  }
  return sum;
}

}  // namespace

PcGradient pc_gradient(const Vector2d& miss, const Matrix2d& cov, double hbr) {
  PcGradient out;
  if (std::isnan(hbr) || !miss.allFinite() || !cov.allFinite()) {
    out.pc = out.log_pc = kNan;
    out.dlnpc_dcov.setConstant(kNan);
    return out;
  }
  if (!(hbr > 0)) {  // no area, no collision (CARA sets a negative HBR to 0)
    out.pc = 0;
    out.log_pc = -kInf;
    return out;
  }
  if (std::isinf(hbr)) {
    out.pc = 1;
    return out;
  }
  const Principal pa = principal_axes(cov, hbr);
  if (pa.zero) {  // both objects exactly known: the hard-body limit
    const double d = miss.norm();
    out.pc = d < hbr ? 1.0 : (d == hbr ? 0.5 : 0.0);
    out.log_pc = std::log(out.pc);
    return out;
  }
  if (!pa.usable) {
    out.pc = out.log_pc = kNan;
    out.dlnpc_dcov.setConstant(kNan);
    return out;
  }
  out.repaired = pa.repaired;
  const double zc = pa.ez.dot(miss), xc = pa.ex.dot(miss);
  Moments mo;
  int used = 0;
  double shift = 0;
  if (moments_fast(zc, xc, pa.sz, pa.sx, hbr, mo, used)) {
    out.fast = true;
    out.pc = std::min(mo.p, 1.0);
    out.log_pc = std::log(out.pc);
  } else {
    mo = moments_adaptive(zc, xc, pa.sz, pa.sx, hbr, shift, used);
    out.log_pc = std::min(shift + std::log(mo.p), 0.0);
    out.pc = std::exp(out.log_pc);
  }
  out.nodes = used;
  if (!(mo.p > 0) || !std::isfinite(mo.p)) {
    out.dlnpc_dcov.setConstant(mo.p == 0 ? 0.0 : kNan);
    return out;
  }
  // G in principal axes: G'_ij = J_ij / (2 s_i s_j P), then rotated back, G = E G' E'.
  const double gzz = mo.jzz / (2 * pa.sz * pa.sz * mo.p);
  const double gxx = mo.jxx / (2 * pa.sx * pa.sx * mo.p);
  const double gxz = mo.jxz / (2 * pa.sz * pa.sx * mo.p);
  Matrix2d e;
  e.col(0) = pa.ez;
  e.col(1) = pa.ex;
  Matrix2d gp;
  gp << gzz, gxz, gxz, gxx;
  out.dlnpc_dcov = e * gp * e.transpose();
  return out;
}

}  // namespace apsis::compute

#include "compute/scaling/scaled_encounter.h"

#include <algorithm>
#include <boost/math/tools/minima.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "compute/core/input_error.h"
#include "compute/pc/foster.h"

namespace apsis::compute {
namespace {

constexpr double kLn10 = 2.30258509299404568402;
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

Matrix2d symmetric(const Matrix2d& m) { return 0.5 * (m + m.transpose()); }

void check_plane_covariance(const Matrix2d& c, const char* which) {
  if (!c.allFinite() || c(0, 0) < 0 || c(1, 1) < 0 ||
      std::fabs(c(0, 1) - c(1, 0)) > 1e-9 * (std::fabs(c(0, 0)) + std::fabs(c(1, 1)))) {
    throw InputError(std::string("the ") + which +
                     " encounter-plane covariance must be finite and symmetric with a "
                     "non-negative diagonal [m^2]");
  }
}

}  // namespace

ScaledEncounter make_scaled_encounter(const Vector3d& r1, const Vector3d& v1, const Matrix3d& c1,
                                      const Vector3d& r2, const Vector3d& v2, const Matrix3d& c2,
                                      double hbr) {
  if (!(hbr >= 0) || !std::isfinite(hbr)) {
    throw InputError("the hard-body radius must be finite and >= 0 [m]");
  }
  if (!c1.allFinite() || !c2.allFinite()) throw InputError("a covariance is not finite");
  // The axes and miss do not depend on the covariances: make_encounter with unit covariances
  // gives exactly its frame (and its checks on the states) even when the true ones are zero,
  // which make_encounter itself rejects.
  const Encounter frame = make_encounter(r1, v1, Matrix3d::Identity(), r2, v2, Matrix3d::Identity(),
                                         std::max(hbr, 1.0));
  ScaledEncounter e;
  e.axes = frame.plane.axes;
  e.miss = frame.plane.miss;
  e.hbr = hbr;
  const Matrix3d s1 = 0.5 * (c1 + c1.transpose()), s2 = 0.5 * (c2 + c2.transpose());
  e.cov_primary = symmetric(e.axes * s1 * e.axes.transpose());
  e.cov_secondary = symmetric(e.axes * s2 * e.axes.transpose());
  e.primary_cov_zero = (c1.array() == 0).all();
  e.secondary_cov_zero = (c2.array() == 0).all();
  return e;
}

ScaledEncounter make_scaled_encounter(const Conjunction& c) {
  return make_scaled_encounter(
      c.primary.r_eci, c.primary.v_eci, c.primary.cov_eci.topLeftCorner<3, 3>(), c.secondary.r_eci,
      c.secondary.v_eci, c.secondary.cov_eci.topLeftCorner<3, 3>(), c.hbr_m);
}

ScaledEncounter make_scaled_encounter(const Vector2d& miss, const Matrix2d& cov_primary,
                                      const Matrix2d& cov_secondary, double hbr) {
  if (!miss.allFinite()) throw InputError("the miss vector is not finite [m]");
  if (!(hbr >= 0) || !std::isfinite(hbr)) {
    throw InputError("the hard-body radius must be finite and >= 0 [m]");
  }
  check_plane_covariance(cov_primary, "primary");
  check_plane_covariance(cov_secondary, "secondary");
  ScaledEncounter e;
  e.miss = miss;
  e.cov_primary = symmetric(cov_primary);
  e.cov_secondary = symmetric(cov_secondary);
  e.hbr = hbr;
  e.axes.row(0) << 1, 0, 0;
  e.axes.row(1) << 0, 1, 0;
  e.primary_cov_zero = (cov_primary.array() == 0).all();
  e.secondary_cov_zero = (cov_secondary.array() == 0).all();
  return e;
}

Matrix2d scaled_covariance(const ScaledEncounter& enc, double kp, double ks) {
  return kp * kp * enc.cov_primary + ks * ks * enc.cov_secondary;
}

EncounterPlane scaled_plane(const ScaledEncounter& enc, double kp, double ks) {
  EncounterPlane p;
  p.miss = enc.miss;
  p.cov = scaled_covariance(enc, kp, ks);
  p.axes = enc.axes;
  return p;
}

PcResult scaled_pc(const ScaledEncounter& enc, double kp, double ks) {
  const Matrix2d a = scaled_covariance(enc, kp, ks);
  if ((a.array() == 0).all()) {  // hard-body limit, which pc_foster (no eigenvalue) refuses
    PcResult r;
    r.method = "foster";
    const double d = enc.miss.norm();
    r.pc = d < enc.hbr ? 1.0 : (d == enc.hbr ? 0.5 : 0.0);
    r.log10_pc = std::log10(r.pc);
    return r;
  }
  return pc_foster(scaled_plane(enc, kp, ks), enc.hbr);
}

ScaledPcPoint scaled_pc_point(const ScaledEncounter& enc, double kp, double ks) {
  ScaledPcPoint p;
  p.kp = kp;
  p.ks = ks;
  const PcGradient g = pc_gradient(enc.miss, scaled_covariance(enc, kp, ks), enc.hbr);
  p.pc = g.pc;
  p.log10_pc = g.log_pc / kLn10;
  p.repaired = g.repaired;
  // d ln Pc / d ln K_k = 2 K_k^2 tr(G A_k).
  p.g_p = 2 * kp * kp * (g.dlnpc_dcov.cwiseProduct(enc.cov_primary)).sum();
  p.g_s = 2 * ks * ks * (g.dlnpc_dcov.cwiseProduct(enc.cov_secondary)).sum();
  p.dpc_dkp = kp > 0 ? p.pc * p.g_p / kp : 0.0;
  p.dpc_dks = ks > 0 ? p.pc * p.g_s / ks : 0.0;
  p.d1p = p.g_p < 0;
  p.d1s = p.g_s < 0;
  p.d2 = p.g_p + p.g_s < 0;
  return p;
}

namespace {

// ln Pc and d ln Pc / d ln K along A(K) = K^2 A_scaled + A_fixed at u = ln K.
struct ScaleLine {
  const Vector2d& miss;
  const Matrix2d& a_scaled;
  const Matrix2d& a_fixed;
  double hbr;
  int evaluations = 0;
  void operator()(double u, double& log_pc, double& slope) {
    const double k2 = std::exp(2 * u);
    const PcGradient g = pc_gradient(miss, k2 * a_scaled + a_fixed, hbr);
    ++evaluations;
    log_pc = std::isnan(g.log_pc) ? -kInf : g.log_pc;
    slope = 2 * k2 * (g.dlnpc_dcov.cwiseProduct(a_scaled)).sum();
    if (!std::isfinite(slope)) slope = 0;
  }
};

// sign = +1 maximises ln Pc, -1 minimises it.
ScaleMaximum optimize_scale(const Vector2d& miss, const Matrix2d& a_scaled, const Matrix2d& a_fixed,
                            double hbr, double k_lo, double k_hi, int scan_points, double sign) {
  if (!(k_lo > 0) || !(k_hi >= k_lo) || !std::isfinite(k_hi)) {
    throw InputError("a scale-factor range must satisfy 0 < k_lo <= k_hi < inf");
  }
  ScaleLine line{miss, a_scaled, a_fixed, hbr};
  ScaleMaximum out;
  const double u_lo = std::log(k_lo), u_hi = std::log(k_hi);
  // A grid no coarser than 0.05 decade: a local maximum of ln Pc in ln K is wider than that
  // (ln Pc ~ -2 u - m^2 e^{-2u} / 2 near it has curvature ~4 per u^2).
  const int n =
      u_hi == u_lo
          ? 1
          : std::max(scan_points, static_cast<int>(std::ceil((u_hi - u_lo) / kLn10 / 0.05)) + 1);
  std::vector<double> u(n), v(n), s(n);
  for (int i = 0; i < n; ++i) {
    u[i] = n == 1 ? u_lo : u_lo + (u_hi - u_lo) * i / (n - 1);
    line(u[i], v[i], s[i]);
    v[i] *= sign;
    s[i] *= sign;
  }
  const int ib = static_cast<int>(std::max_element(v.begin(), v.end()) - v.begin());
  double best_u = u[ib], best_v = v[ib];
  auto finish = [&] {
    out.k_star = std::exp(best_u);
    out.log10_pc_max = sign * best_v / kLn10;
    out.pc_max = std::exp(sign * best_v);
    out.evaluations = line.evaluations;
    return out;
  };
  if (!std::isfinite(best_v) && sign > 0) {  // Pc = 0 everywhere in the range
    out.k_star = kNan;
    out.pc_max = 0;
    out.evaluations = line.evaluations;
    return out;
  }
  if (n == 1) return finish();
  // A maximum at a bound: the objective still rises outward there.
  if ((ib == 0 && s[0] <= 0) || (ib == n - 1 && s[n - 1] >= 0)) {
    out.at_bound = true;
    return finish();
  }
  // Bracket of the stationary point next to the best node.
  double a, b, sa, sb;
  if (s[ib] > 0) {
    a = u[ib], sa = s[ib], b = u[std::min(ib + 1, n - 1)], sb = s[std::min(ib + 1, n - 1)];
  } else {
    a = u[std::max(ib - 1, 0)], sa = s[std::max(ib - 1, 0)], b = u[ib], sb = s[ib];
  }
  if (sa > 0 && sb < 0) {
    // Illinois false position on the slope, with bisection when it stalls.
    int side = 0;
    for (int it = 0; it < 100 && b - a > 1e-10; ++it) {
      double m = (a * sb - b * sa) / (sb - sa);
      if (!(m > a && m < b)) m = 0.5 * (a + b);
      double vm, sm;
      line(m, vm, sm);
      vm *= sign;
      sm *= sign;
      if (vm > best_v) best_v = vm, best_u = m;
      if (sm == 0) {
        best_v = vm, best_u = m;
        break;
      }
      if (sm > 0) {
        a = m, sa = sm;
        if (side == 1) sb *= 0.5;
        side = 1;
      } else {
        b = m, sb = sm;
        if (side == -1) sa *= 0.5;
        side = -1;
      }
    }
    double vr, sr;
    const double root = 0.5 * (a + b);
    line(root, vr, sr);
    vr *= sign;
    if (vr >= best_v) best_v = vr, best_u = root;
    return finish();
  }
  // No sign change (a flat or noisy slope): Brent (Boost.Math) on the objective itself.
  std::uintmax_t iterations = 80;
  const auto m = boost::math::tools::brent_find_minima(
      [&](double uu) {
        double vv, dummy;
        line(uu, vv, dummy);
        return -sign * vv;
      },
      u[std::max(ib - 1, 0)], u[std::min(ib + 1, n - 1)], std::numeric_limits<double>::digits / 2,
      iterations);
  if (-m.second > best_v) best_v = -m.second, best_u = m.first;
  return finish();
}

}  // namespace

ScaleMaximum maximize_over_scale(const Vector2d& miss, const Matrix2d& a_scaled,
                                 const Matrix2d& a_fixed, double hbr, double k_lo, double k_hi,
                                 int scan_points) {
  return optimize_scale(miss, a_scaled, a_fixed, hbr, k_lo, k_hi, scan_points, 1.0);
}

ScaleMaximum minimize_over_scale(const Vector2d& miss, const Matrix2d& a_scaled,
                                 const Matrix2d& a_fixed, double hbr, double k_lo, double k_hi,
                                 int scan_points) {
  return optimize_scale(miss, a_scaled, a_fixed, hbr, k_lo, k_hi, scan_points, -1.0);
}

ScaleMaximum max_combined(const ScaledEncounter& enc, double k_lo, double k_hi) {
  return maximize_over_scale(enc.miss, enc.cov_primary + enc.cov_secondary, Matrix2d::Zero(),
                             enc.hbr, k_lo, k_hi);
}
ScaleMaximum max_primary(const ScaledEncounter& enc, double k_lo, double k_hi) {
  return maximize_over_scale(enc.miss, enc.cov_primary, enc.cov_secondary, enc.hbr, k_lo, k_hi);
}
ScaleMaximum max_secondary(const ScaledEncounter& enc, double k_lo, double k_hi) {
  return maximize_over_scale(enc.miss, enc.cov_secondary, enc.cov_primary, enc.hbr, k_lo, k_hi);
}

}  // namespace apsis::compute

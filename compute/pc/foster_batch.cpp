// The batch forms of Foster's 2-D Pc: the fixed rules of foster_rules.h evaluated node by node
// for every encounter at once, each step a loop over contiguous arrays of encounters (the
// transcendental functions through compute/numerics/vector_math.h, four encounters a call), so
// the cost per encounter is that of the rule's nodes and nothing else. The few encounters
// neither rule accepts (about 1 in 300 of the benchmark's) take the one-at-a-time adaptive path.
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "compute/conjunction/covariance_repair.h"
#include "compute/numerics/vector_math.h"
#include "compute/pc/foster.h"
#include "compute/pc/foster_rules.h"
#include "compute/pc/principal_plane.h"

namespace apsis::compute {
namespace {

using namespace foster_rules;

constexpr double k4OverSqrtPi = 2.25675833419102514553;

// The encounters of one batch in principal axes, and what the rules made of them.
struct Lanes {
  std::vector<double> xm, ym, sx, sy, r;  // [m]
  std::vector<double> pc, log10_pc, abs_error;
  std::vector<int> terms;
  std::vector<size_t> scalar;  // lanes left to pc_foster_principal
  void resize(size_t n) {
    for (auto* v : {&xm, &ym, &sx, &sy, &r, &pc, &log10_pc, &abs_error}) v->assign(n, 0.0);
    terms.assign(n, 0);
  }
};

void store(Lanes& l, size_t i, const PcResult& p) {
  l.pc[i] = p.pc;
  l.log10_pc[i] = p.log10_pc;
  l.abs_error[i] = p.abs_error;
  l.terms[i] = p.terms;
}

// The chord factor erf(m + h) - erf(m - h) of foster_rules::chord_erf_difference for arrays:
// m >= 0 and em2 = exp(-m^2) per element; h overwritten by the result. a, b: scratch.
void chord_array(const double* m, const double* em2, double* h, double* a, double* b, size_t n) {
  for (size_t i = 0; i < n; ++i) {
    a[i] = m[i] + h[i];
    b[i] = m[i] - h[i];
  }
  erfc_array(a, a, n);
  erfc_array(b, b, n);
  for (size_t i = 0; i < n; ++i) {
    // m >= 0, so m - h >= -(m + h): erfc(m - h) - erfc(m + h) keeps its digits in the tails.
    const double wide = b[i] - a[i];
    const double narrow = k4OverSqrtPi * em2[i] * chord_series(m[i], h[i]);
    h[i] = h[i] * (m[i] + 1) < kNarrowChord ? narrow : wide;
  }
}

}  // namespace

namespace foster_rules {

void common_rule_values(const CommonRule& rule, const int* ks, int count, double* f) {
  double g[kCommonNodes] = {}, h[kCommonNodes] = {}, a[kCommonNodes], b[kCommonNodes];
  double m[kCommonNodes] = {}, em2[kCommonNodes] = {};  // {}: GCC 12 cannot see count > 0
  const auto& nodes = common_nodes();
  const double mz = rule.Z * rule.inv_dz, e = std::exp(-mz * mz);
  for (int j = 0; j < count; ++j) {
    const auto& nd = nodes[ks[j]];
    const double x = (rule.X + rule.r * nd.first) * rule.inv_dx;
    g[j] = -x * x;
    h[j] = rule.r * nd.second * rule.inv_dz;
    m[j] = mz;
    em2[j] = e;
  }
  exp_array(g, g, count);
  chord_array(m, em2, h, a, b, count);
  for (int j = 0; j < count; ++j) f[j] = nodes[ks[j]].second * g[j] * h[j];
}

void hard_rule_values(const HardRule& rule, const double* phi, int count, double* f) {
  constexpr int kMax = 64;
  double s[kMax], c[kMax], g[kMax], h[kMax], a[kMax], b[kMax];
  double m[kMax] = {}, em2[kMax] = {};  // {}: GCC 12 cannot see count > 0
  sincos_array(phi, s, c, count);
  const double mb = rule.mB * rule.inv_db, e = std::exp(-mb * mb);
  for (int j = 0; j < count; ++j) {
    const double av = rule.r * s[j], cv = rule.r * c[j];
    const double d = rule.delta(av, cv);
    g[j] = -d * (d + 2 * rule.shift) * rule.inv_2sa2;
    h[j] = cv * rule.inv_db;
    c[j] = cv;
    m[j] = mb;
    em2[j] = e;
  }
  exp_array(g, g, count);
  chord_array(m, em2, h, a, b, count);
  for (int j = 0; j < count; ++j) f[j] = c[j] * g[j] * h[j];
}

}  // namespace foster_rules

namespace {

// The common rule (7, 15, 31 nested Gauss-Chebyshev nodes) on lanes `in`; the lanes it does not
// accept are appended to `left`.
void common_stage(Lanes& l, const std::vector<size_t>& in, std::vector<size_t>& left) {
  const size_t n = in.size();
  if (n == 0) return;
  std::vector<double> X(n), Z(n), idx(n), idz(n), r(n), scale(n), m(n), em2(n);
  for (size_t j = 0; j < n; ++j) {
    const CommonRule c(l.xm[in[j]], l.ym[in[j]], l.sx[in[j]], l.sy[in[j]], l.r[in[j]]);
    X[j] = c.X;
    Z[j] = c.Z;
    idx[j] = c.inv_dx;
    idz[j] = c.inv_dz;
    r[j] = c.r;
    scale[j] = c.scale;
    m[j] = c.Z * c.inv_dz;
    em2[j] = -m[j] * m[j];
  }
  exp_array(em2.data(), em2.data(), n);
  std::vector<double> s4(n, 0.0), s2(n, 0.0), s1(n, 0.0), g(n), h(n), a(n), b(n);
  const auto& nodes = common_nodes();
  // sum[j] += the integrand at node k for every lane j (of the first `count` in the arrays).
  auto add_node = [&](int k, std::vector<double>& sum, size_t count) {
    const double t = nodes[k].first, y = nodes[k].second;
    for (size_t j = 0; j < count; ++j) {
      const double x = (X[j] + r[j] * t) * idx[j];
      g[j] = -x * x;
      h[j] = r[j] * y * idz[j];
    }
    exp_array(g.data(), g.data(), count);
    chord_array(m.data(), em2.data(), h.data(), a.data(), b.data(), count);
    for (size_t j = 0; j < count; ++j) sum[j] += y * g[j] * h[j];
  };
  for (int k = 4; k <= kCommonNodes; k += 4) add_node(k, s4, n);
  for (int k = 2; k <= kCommonNodes; k += 4) add_node(k, s2, n);
  // Lanes whose 7- and 15-node rules agree are done; the others move to the front.
  std::vector<size_t> again;  // positions j
  for (size_t j = 0; j < n; ++j) {
    const double coarse = 4 * s4[j] * scale[j], fine = 2 * (s4[j] + s2[j]) * scale[j];
    PcResult p;
    if (common_rules_agree(coarse, fine)) {
      if (common_rule_finish(coarse, fine, 15, p)) {
        store(l, in[j], p);
      } else {
        left.push_back(in[j]);
      }
    } else {
      again.push_back(j);
    }
  }
  if (again.empty()) return;
  const size_t n2 = again.size();
  for (size_t q = 0; q < n2; ++q) {
    const size_t j = again[q];
    X[q] = X[j];
    Z[q] = Z[j];
    idx[q] = idx[j];
    idz[q] = idz[j];
    r[q] = r[j];
    scale[q] = scale[j];
    m[q] = m[j];
    em2[q] = em2[j];
    s4[q] = s4[j];
    s2[q] = s2[j];
  }
  for (int k = 1; k <= kCommonNodes; k += 2) add_node(k, s1, n2);
  for (size_t q = 0; q < n2; ++q) {
    const size_t lane = in[again[q]];
    const double coarse = 2 * (s4[q] + s2[q]) * scale[q];
    const double fine = (s4[q] + s2[q] + s1[q]) * scale[q];
    PcResult p;
    if (common_rules_agree(coarse, fine) && common_rule_finish(coarse, fine, 31, p)) {
      store(l, lane, p);
    } else {
      left.push_back(lane);
    }
  }
}

// The hard rule along the axis `along_minor` says, on lanes `in`; the lanes it does not accept
// are appended to `left`. Every (lane, piece) pair is one element of the arrays, so lanes with
// different piece counts share the same loops.
void hard_stage(Lanes& l, const std::vector<size_t>& in, bool along_minor,
                std::vector<size_t>& left) {
  std::vector<HardRule> rules;
  std::vector<size_t> lanes;
  for (const size_t i : in) {
    HardRule rule;
    const bool ok = along_minor ? hard_rule_setup(l.xm[i], l.sx[i], l.ym[i], l.sy[i], l.r[i], rule)
                                : hard_rule_setup(l.ym[i], l.sy[i], l.xm[i], l.sx[i], l.r[i], rule);
    if (ok) {
      rules.push_back(rule);
      lanes.push_back(i);
    } else {
      left.push_back(i);
    }
  }
  std::vector<int> factor(rules.size(), 1);  // 1: the first try, 2: twice the pieces
  std::vector<size_t> active(rules.size());
  for (size_t q = 0; q < active.size(); ++q) active[q] = q;
  for (int attempt = 0; attempt < 2 && !active.empty(); ++attempt) {
    // The pieces of every active rule, flattened.
    std::vector<size_t> owner;
    std::vector<double> mid, half;
    for (const size_t q : active) {
      const HardRule& u = rules[q];
      const int pieces = u.pieces * factor[q];
      const double hp = 0.5 * (u.phi_hi - u.phi_lo) / pieces;
      for (int p = 0; p < pieces; ++p) {
        owner.push_back(q);
        mid.push_back(u.phi_lo + (2 * p + 1) * hp);
        half.push_back(hp);
      }
    }
    const size_t n = owner.size();
    // Per-element copies of the rule's constants, so that every loop below runs on contiguous
    // arrays.
    std::vector<double> r(n), shift(n), i2s(n), m(n), em2(n), idb(n);
    std::vector<int> mode(n);  // +1: a* = R, -1: a* = -R, 0: a* inside
    std::vector<double> astar(n);
    for (size_t e = 0; e < n; ++e) {
      const HardRule& u = rules[owner[e]];
      r[e] = u.r;
      shift[e] = u.shift;
      i2s[e] = u.inv_2sa2;
      m[e] = u.mB * u.inv_db;
      em2[e] = -m[e] * m[e];
      idb[e] = u.inv_db;
      astar[e] = u.a_star;
      mode[e] = u.a_star == u.r ? 1 : u.a_star == -u.r ? -1 : 0;
    }
    exp_array(em2.data(), em2.data(), n);
    std::vector<double> phi(n), s(n), c(n), g(n), h(n), a(n), b(n), sum_k(n, 0.0), sum_g(n, 0.0);
    for (int j = 0; j < kKronrodHalf; ++j) {
      for (const double sign : {-1.0, 1.0}) {
        if (j == 0 && sign > 0) continue;  // the centre once
        for (size_t e = 0; e < n; ++e) phi[e] = mid[e] + sign * half[e] * kKronrodX[j];
        sincos_array(phi.data(), s.data(), c.data(), n);
        for (size_t e = 0; e < n; ++e) {
          const double av = r[e] * s[e], cv = r[e] * c[e];
          const double d = mode[e] > 0   ? -cv * cv / (r[e] + av)
                           : mode[e] < 0 ? cv * cv / (r[e] - av)
                                         : av - astar[e];
          g[e] = -d * (d + 2 * shift[e]) * i2s[e];
          h[e] = cv * idb[e];
          c[e] = cv;
        }
        exp_array(g.data(), g.data(), n);
        chord_array(m.data(), em2.data(), h.data(), a.data(), b.data(), n);
        const double wk = kKronrodW[j], wg = j % 2 == 0 ? kGaussW[j / 2] : 0.0;
        for (size_t e = 0; e < n; ++e) {
          const double f = c[e] * g[e] * h[e];
          sum_k[e] += wk * f;
          sum_g[e] += wg * f;
        }
      }
    }
    // Per rule: the sums of its pieces.
    std::vector<double> total_k(rules.size(), 0.0), total_diff(rules.size(), 0.0);
    for (size_t e = 0; e < n; ++e) {
      total_k[owner[e]] += sum_k[e] * half[e];
      total_diff[owner[e]] += std::fabs(sum_k[e] - sum_g[e]) * half[e];
    }
    std::vector<size_t> next;
    for (const size_t q : active) {
      PcResult p;
      const HardOutcome o =
          hard_rule_finish(rules[q], total_k[q], total_diff[q], rules[q].pieces * factor[q], p);
      if (o == HardOutcome::accepted) {
        store(l, lanes[q], p);
      } else if (o == HardOutcome::refine && attempt == 0) {
        factor[q] = 2;
        next.push_back(q);
      } else {
        left.push_back(lanes[q]);
      }
    }
    active.swap(next);
  }
}

// Every lane of l through the rules; the lanes neither accepts (and the degenerate ones: HBR
// <= 0 or infinite, a non-finite input) end in l.scalar.
void run_rules(Lanes& l) {
  const size_t n = l.r.size();
  std::vector<size_t> common, hard, minor_left, major_left;
  for (size_t i = 0; i < n; ++i) {
    const bool finite = std::isfinite(l.xm[i]) && std::isfinite(l.ym[i]) && l.sx[i] > 0 &&
                        l.sy[i] > 0 && std::isfinite(l.sy[i]);
    if (!(l.r[i] > 0) || std::isinf(l.r[i]) || !finite) {
      l.scalar.push_back(i);
    } else if (common_rule_applies(l.xm[i], l.ym[i], l.sx[i], l.sy[i], l.r[i])) {
      common.push_back(i);
    } else {
      hard.push_back(i);
    }
  }
  common_stage(l, common, hard);
  std::sort(hard.begin(), hard.end());
  hard_stage(l, hard, true, minor_left);
  hard_stage(l, minor_left, false, major_left);
  l.scalar.insert(l.scalar.end(), major_left.begin(), major_left.end());
}

}  // namespace

void pc_foster_batch(std::span<const EncounterPlane> planes, std::span<const double> hbr,
                     std::span<PcResult> out) {
  const size_t n = planes.size();
  Lanes l;
  l.resize(n);
  std::vector<uint8_t> repaired(n, 0), usable(n, 1);
  for (size_t i = 0; i < n; ++i) {
    const PrincipalPlane p = principal_plane(planes[i], hbr[i]);
    usable[i] = p.usable;
    repaired[i] = p.repaired;
    l.xm[i] = p.xm;
    l.ym[i] = p.ym;
    l.sx[i] = p.usable ? p.sigma_x : std::numeric_limits<double>::quiet_NaN();
    l.sy[i] = p.sigma_y;
    l.r[i] = hbr[i];
  }
  run_rules(l);
  std::vector<uint8_t> by_rule(n, 1);
  for (const size_t i : l.scalar) {
    by_rule[i] = 0;
    out[i] = pc_foster(planes[i], hbr[i]);  // the adaptive path, warnings and all
  }
  for (size_t i = 0; i < n; ++i) {
    if (!by_rule[i]) continue;
    PcResult& r = out[i];
    r = PcResult{};
    r.method = "foster";
    r.pc = l.pc[i];
    r.log10_pc = l.log10_pc[i];
    r.abs_error = l.abs_error[i];
    r.terms = l.terms[i];
    if (repaired[i]) {
      r.covariance_repaired = true;
      r.warnings.push_back(kClippedWarning);
    }
  }
}

void pc_foster_many_misses(const Matrix2d& cov, double hbr, std::span<const Vector2d> misses,
                           std::span<double> pc_out, std::span<double> log10_pc_out) {
  const size_t n = misses.size();
  // The covariance's principal axes once, with CARA's clipping (as principal_plane does for
  // each encounter); each miss is then rotated into them.
  const RepairedCovariance2d rep = repair_covariance_2d(cov, hbr);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Vector2d ux = rep.usable ? Vector2d(rep.eigenvectors.col(0)) : Vector2d(nan, nan);
  const Vector2d uy = rep.usable ? Vector2d(rep.eigenvectors.col(1)) : Vector2d(nan, nan);
  const double sx = rep.usable ? std::sqrt(rep.eigenvalues_used(0)) : nan;
  const double sy = rep.usable ? std::sqrt(rep.eigenvalues_used(1)) : nan;
  Lanes l;
  l.resize(n);
  for (size_t i = 0; i < n; ++i) {
    l.xm[i] = ux.dot(misses[i]);
    l.ym[i] = uy.dot(misses[i]);
    l.sx[i] = sx;
    l.sy[i] = sy;
    l.r[i] = hbr;
  }
  run_rules(l);
  for (const size_t i : l.scalar) {
    EncounterPlane e;
    e.cov = cov;
    e.miss = misses[i];
    const PcResult p = pc_foster(e, hbr);
    l.pc[i] = p.pc;
    l.log10_pc[i] = p.log10_pc;
  }
  std::copy(l.pc.begin(), l.pc.end(), pc_out.begin());
  if (!log10_pc_out.empty()) std::copy(l.log10_pc.begin(), l.log10_pc.end(), log10_pc_out.begin());
}

}  // namespace apsis::compute

// The "mc_twobody" method of compute/pc/monte_carlo.h: two-body motion over an encounter window
// (CARA's SDMC). The Kepler motion of a trial is compute/propagate/kepler_orbit.h.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>
#include <vector>

#include "compute/core/constants.h"
#include "compute/pc/monte_carlo.h"
#include "compute/pc/monte_carlo_shared.h"
#include "compute/pc/pc_methods.h"
#include "compute/propagate/equinoctial.h"
#include "compute/propagate/kepler_orbit.h"
#include "compute/propagate/two_body.h"
#include "compute/stats/random.h"

namespace apsis::compute {
namespace {

using namespace mc_detail;

// ---- a trial: both objects along their Kepler orbits ----------------------------------------

// The relative state of a trial at one time.
struct RelState {
  Vector3d r, v;    // secondary minus primary [m, m/s]
  double d2 = 0;    // |r|^2 [m^2]
  double rdot = 0;  // r.v, half the derivative of d2 [m^2/s]
  double rn1 = 0, rn2 = 0;
  Vector3d r1, r2;
};

// The most full Kepler solves (up to 40 Newton steps, then universal variables) one trial may
// take: the work bound of a trial (issue 15, item 3). A trial near the nominal orbits takes
// none but at a span's first node and a few in refinements (the 53 CARA CDMs: at most 10); one
// drawn from a covariance of the size of the orbit takes hundreds, 5 us each. A trial that
// reaches the bound is left unresolved and counted as a possible hit in the interval.
constexpr int kMaxSlowSolvesPerTrial = 64;

struct TrialPair {
  KeplerOrbit o1, o2;
  mutable int slow_solves = 0;  // full solves so far (the work bound above)
  bool over_budget() const { return slow_solves > kMaxSlowSolvesPerTrial; }
  // Both objects at t. From a trial's guess (within ~1e-5 rad at the nodes) one Halley step
  // settles Kepler's equation: its error is of the order of the cube of the step (below 1e-14
  // rad for a step under 2e-5). The steps of both objects are taken side by side (two
  // independent dependency chains the core runs in parallel); an object whose step was larger
  // (a span's first node, refinement points) or an unbound one goes on alone.
  RelState at(double t, Anomaly& k1, Anomaly& k2) const {
    RelState s;
    Vector3d v1, v2;
    if (o1.moderate && o2.moderate) {
      double d1, d2;
      o1.step(t, k1, d1, true);
      o2.step(t, k2, d2, true);
      if (std::fabs(d1) < 2e-5) {
        o1.state(t, k1, s.r1, v1, s.rn1);
      } else {
        ++slow_solves;
        o1.at(t, k1, s.r1, v1, s.rn1);
      }
      if (std::fabs(d2) < 2e-5) {
        o2.state(t, k2, s.r2, v2, s.rn2);
      } else {
        ++slow_solves;
        o2.at(t, k2, s.r2, v2, s.rn2);
      }
    } else {
      slow_solves += 2;
      o1.at(t, k1, s.r1, v1, s.rn1);
      o2.at(t, k2, s.r2, v2, s.rn2);
    }
    s.r = s.r2 - s.r1;
    s.v = v2 - v1;
    s.d2 = s.r.squaredNorm();
    s.rdot = s.r.dot(s.v);
    return s;
  }
  // d(r.v)/dt = |v|^2 + r.(a2 - a1), point-mass gravity [m^2/s^2].
  static double rdot_dt(const RelState& s) {
    const Vector3d acc =
        -kMuEarth * (s.r2 / (s.rn2 * s.rn2 * s.rn2) - s.r1 / (s.rn1 * s.rn1 * s.rn1));
    return s.v.squaredNorm() + s.r.dot(acc);
  }
};

// Search nodes: consecutive times of one interval with the nominal anomalies there (the
// Newton start of every trial).
struct NodeSpan {
  std::vector<double> t;
  std::vector<Anomaly> k1, k2;
  bool opens_window = false;  // t.front() is the window's start
};

// The smallest squared distance of a trial in [lo, hi] given a sign change of r.v there
// (f(lo) < 0 <= f(hi)): safeguarded Newton on r.v. Returns early once below hbr2.
double refine_minimum(const TrialPair& p, double lo, double hi, double f_lo, double f_hi,
                      const Anomaly& k1_lo, const Anomaly& k1_hi, const Anomaly& k2_lo,
                      const Anomaly& k2_hi, double hbr2) {
  const double t_lo0 = lo, span = hi - lo;
  // Newton starts from the anomalies interpolated between the bracket's ends.
  const auto guess = [&](const Anomaly& a, const Anomaly& b, double t) {
    return anomaly(a.x + (b.x - a.x) * (t - t_lo0) / span);
  };
  double best = kInf;
  // Start from the secant (regula falsi) point: exact for rectilinear motion.
  double t = lo + (hi - lo) * (-f_lo) / (f_hi - f_lo);
  if (!(t > lo && t < hi)) t = 0.5 * (lo + hi);
  for (int it = 0; it < 60; ++it) {
    Anomaly k1 = guess(k1_lo, k1_hi, t), k2 = guess(k2_lo, k2_hi, t);
    const RelState s = p.at(t, k1, k2);
    best = std::min(best, s.d2);
    if (best < hbr2 || p.over_budget()) return best;
    (s.rdot < 0 ? lo : hi) = t;
    const double fp = TrialPair::rdot_dt(s);
    double tn = fp > 0 ? t - s.rdot / fp : 0.5 * (lo + hi);
    if (!(tn > lo && tn < hi)) tn = 0.5 * (lo + hi);
    // Converged when the step moves the trial less than 0.1 mm along its relative path: the
    // minimum distance is then known to ~(0.1 mm)^2 / d, far below any HBR.
    if (std::fabs(tn - t) * s.v.norm() < 1e-4 || hi - lo < 1e-9) {
      Anomaly e1 = guess(k1_lo, k1_hi, tn), e2 = guess(k2_lo, k2_hi, tn);
      return std::min(best, p.at(tn, e1, e2).d2);
    }
    t = tn;
  }
  return best;
}

// True when the trial enters the hard-body sphere within the spans: the distance goes from at
// least the HBR at one node to below it at the next, or dips below it between two nodes that
// are both outside, at a minimum (r.v turning from negative to non-negative) that safeguarded
// Newton refines. This is CARA's "time of first contact" count (Pc_MC_Kep2body_parallel,
// SDMC's impingement time): a trial already inside the sphere when the window opens met the
// other object before it and is not counted, even if it leaves and comes back (a collision
// is destructive). Outside the window's core (see find_core) no trial of the core set is
// within the HBR, so starting a span at the core's edge is sound.
enum class Trial { miss, hit, unresolved };

Trial trial_outcome(const TrialPair& p, const std::vector<NodeSpan>& spans, double hbr2) {
  for (const NodeSpan& span : spans) {
    const size_t m = span.t.size();
    Anomaly k1p = span.k1[0], k2p = span.k2[0];
    RelState prev = p.at(span.t[0], k1p, k2p);
    if (span.opens_window && prev.d2 < hbr2) return Trial::miss;
    for (size_t j = 1; j < m; ++j) {
      // Newton starts from the nominal anomaly plus this trial's offset at the previous node:
      // the offset drifts slowly, so one Halley step settles it.
      Anomaly k1 = shifted(span.k1[j], k1p.x - span.k1[j - 1].x);
      Anomaly k2 = shifted(span.k2[j], k2p.x - span.k2[j - 1].x);
      const RelState cur = p.at(span.t[j], k1, k2);
      if (prev.d2 >= hbr2) {
        if (cur.d2 < hbr2) return Trial::hit;
        if (prev.rdot < 0 && cur.rdot >= 0 &&
            refine_minimum(p, span.t[j - 1], span.t[j], prev.rdot, cur.rdot, k1p, k1, k2p, k2,
                           hbr2) < hbr2) {
          return Trial::hit;
        }
      }
      if (p.over_budget()) return Trial::unresolved;
      prev = cur;
      k1p = k1;
      k2p = k2;
    }
  }
  return Trial::miss;
}

// ---- "mc_twobody" setup: the core of the window ---------------------------------------------

// A trial whose twelve standard normals have a norm above this searches the whole window
// (P(chi_12 > 8) = 4.2e-9).
constexpr double kCoreNorm = 8.0;
// Core margin in standard deviations: kCoreNorm plus 25 % for second-order terms.
constexpr double kCoreSigmas = 1.25 * kCoreNorm;

// ---- equinoctial elements: where mc_twobody draws its trials --------------------------------
//
// An orbit-determination covariance describes errors along the orbit: a 16 km along-track
// error is a shift in time along the same path, not a step along the tangent line. Drawn as a
// Cartesian normal, such a trial sits on the tangent line, ds^2 / (2 r) off the orbit (19 m for
// 16 km in LEO), enough to empty the hard-body disk of a thin encounter-plane covariance. So,
// as CARA's Monte Carlo does (Pc_MC_Kep2body_parallel, and its 3-D Nc), each object is drawn as a
// normal in the equinoctial elements (n, af, ag, chi, psi, lambda_M) (Broucke and Cefola 1972;
// Vallado and Alfano 2015), its covariance mapped from the Cartesian one by the Jacobian at the
// nominal state, and each draw is turned back into a Cartesian state exactly. fr = -1 (the
// retrograde set) within 9 degrees of i = 180 deg, as CARA chooses.

using Elements = Equinoctial;

// Elements of a bound state (compute/propagate/equinoctial.h); lambda_M not wrapped, so that
// central differences of it stay continuous.
Elements elements_from_cartesian(const Vector6d& x, double fr) {
  return *equinoctial_from_cartesian(x, kMuEarth, fr, false);
}

Vector6d cartesian_from_elements(const Elements& e, double fr) {
  return cartesian_from_equinoctial(e, kMuEarth, fr);
}

// How the trials of one object are drawn: a normal in equinoctial elements for a bound orbit,
// in Cartesian coordinates otherwise (unbound, or e > 0.99 where the elements stop behaving).
struct StateSampler {
  bool equinoctial = false;
  double fr = 1;
  Vector6d mean;    // elements or Cartesian state
  Matrix6d factor;  // L, L L^T = covariance in the same coordinates

  Vector6d state(const double* z) const {
    const Vector6d y = mean + factor * Eigen::Map<const Vector6d>(z);
    if (!equinoctial) return y;
    if (!(y(0) > 0) || y(1) * y(1) + y(2) * y(2) >= 0.9999) {
      // A draw past the elements' domain (a covariance of the size of the orbit): keep it
      // on the domain's edge rather than fail; its weight in any Pc is nil.
      Vector6d c = y;
      c(0) = std::max(c(0), 1e-3 * mean(0));
      const double e2 = c(1) * c(1) + c(2) * c(2);
      if (e2 >= 0.9999) c.segment<2>(1) *= std::sqrt(0.9999 / e2);
      return cartesian_from_elements(c, fr);
    }
    return cartesian_from_elements(y, fr);
  }
};

StateSampler make_sampler(const Vector3d& r, const Vector3d& v, const Matrix6d& cov,
                          bool* clipped) {
  StateSampler s;
  Vector6d x;
  x << r, v;
  const double rn = r.norm();
  const double energy = 0.5 * v.squaredNorm() - kMuEarth / rn;
  const Vector3d h = r.cross(v);
  const double ecc = (v.cross(h) / kMuEarth - r / rn).norm();
  if (energy < 0 && ecc < 0.99 && h.norm() > 0) {
    const double inc = std::acos(std::clamp(h.z() / h.norm(), -1.0, 1.0));
    s.fr = std::fabs(inc - kPi) < 0.05 * kPi ? -1.0 : 1.0;
    s.equinoctial = true;
    s.mean = elements_from_cartesian(x, s.fr);
    // Jacobian d(elements)/d(state) by central differences (1 m, 1 mm/s: relative steps of
    // ~1e-7, truncation and rounding both below 1e-9 of the result).
    Matrix6d jac;
    for (int k = 0; k < 6; ++k) {
      const double step = k < 3 ? 1.0 : 1e-3;
      Vector6d xp = x, xm = x;
      xp(k) += step;
      xm(k) -= step;
      Vector6d d = elements_from_cartesian(xp, s.fr) - elements_from_cartesian(xm, s.fr);
      d(5) = std::remainder(d(5), 2.0 * kPi);
      jac.col(k) = d / (2.0 * step);
    }
    s.factor = psd_factor<6>(jac * cov * jac.transpose(), clipped);
  } else {
    s.mean = x;
    s.factor = psd_factor<6>(cov, clipped);
  }
  return s;
}

struct TwoBodySetup {
  StateSampler s1, s2;
  KeplerOrbit nom1, nom2;
  double hbr2 = 0;
  EncounterWindow window;
  std::vector<NodeSpan> core, full;
  std::vector<std::pair<double, double>> core_intervals;
};

struct NodeEval {
  double t = 0, d = 0, vrel = 0, sigma = 0;
};

// The nominal anomaly difference at t (Newton from the mean motion times t).
Anomaly nominal_anomaly(const KeplerOrbit& o, double t) {
  if (!o.elliptic) return {};
  Anomaly k = anomaly(o.n * t);
  Vector3d r, v;
  double rn;
  o.at(t, k, r, v, rn);
  return k;
}

// Nominal distance and relative speed at t and the largest standard deviation of the relative
// position there, from sigma points +-L e_j of each object propagated to t (central
// differences at one sigma: the first-order spread, with the curvature at that scale in it).
NodeEval evaluate_node(const TwoBodySetup& s, double t) {
  NodeEval e;
  e.t = t;
  Anomaly k1 = nominal_anomaly(s.nom1, t), k2 = nominal_anomaly(s.nom2, t);
  Vector3d r1, v1, r2, v2;
  double rn;
  s.nom1.at(t, k1, r1, v1, rn);
  s.nom2.at(t, k2, r2, v2, rn);
  e.d = (r2 - r1).norm();
  e.vrel = (v2 - v1).norm();
  Eigen::Matrix<double, 3, 12> j;
  for (int obj = 0; obj < 2; ++obj) {
    const StateSampler& sampler = obj == 0 ? s.s1 : s.s2;
    const Anomaly& kg = obj == 0 ? k1 : k2;
    for (int c = 0; c < 6; ++c) {
      Vector3d rp, rm, vv;
      double zp[6] = {0, 0, 0, 0, 0, 0}, zm[6] = {0, 0, 0, 0, 0, 0};
      zp[c] = 1;
      zm[c] = -1;
      const Vector6d plus = sampler.state(zp), minus = sampler.state(zm);
      Anomaly kp = kg, km = kg;
      KeplerOrbit(plus.head<3>(), plus.tail<3>()).at(t, kp, rp, vv, rn);
      KeplerOrbit(minus.head<3>(), minus.tail<3>()).at(t, km, rm, vv, rn);
      j.col(obj * 6 + c) = 0.5 * (rp - rm);
    }
  }
  const Matrix3d jj = j * j.transpose();
  const double lmax =
      Eigen::SelfAdjointEigenSolver<Matrix3d>(jj, Eigen::EigenvaluesOnly).eigenvalues().maxCoeff();
  e.sigma = std::sqrt(std::max(lmax, 0.0));
  return e;
}

// Nodes from lo to hi with steps of at most h, with the nominal anomaly differences.
NodeSpan make_span(const TwoBodySetup& s, double lo, double hi, double h) {
  NodeSpan span;
  const int m = std::max(1, static_cast<int>(std::ceil((hi - lo) / h - 1e-9)));
  for (int k = 0; k <= m; ++k) {
    const double t = k == m ? hi : lo + (hi - lo) * k / m;
    span.t.push_back(t);
    span.k1.push_back(nominal_anomaly(s.nom1, t));
    span.k2.push_back(nominal_anomaly(s.nom2, t));
  }
  return span;
}

// The core: the union of the steps of a uniform grid (1024 steps over the window) on which a
// trial of the core set might come within the HBR. Its size costs the trials nothing (they
// search it with steps of up to P/64 anyway), so a plain grid with a conservative test is
// enough: no refinement of its edges.
void find_core(TwoBodySetup& s, double hbr) {
  const double lo = s.window.t_min, hi = s.window.t_max;
  // A step is clear when the distance stays clear on it. It changes no faster than the
  // relative speed, bounded on the step by 1.5 times the larger end value plus what the
  // relative (tidal) acceleration can add, |a2 - a1| <= 3 mu d / r_min^3 (the gravity gradient
  // is at most 2 mu / r^3; 3 covers the chord between the two objects dipping below the lower
  // perigee), so min d >= (d_a + d_b - V h) / 2; and sigma grows by at most 10 % over a step.
  const double rp = std::min(s.nom1.perigee(), s.nom2.perigee());
  const double tidal = 3.0 * kMuEarth / (rp * rp * rp);
  const auto clear = [&](const NodeEval& a, const NodeEval& b) {
    const double h = b.t - a.t;
    const double v0 = 1.5 * std::max(a.vrel, b.vrel) + 1e-3;
    const double vb = v0 + tidal * (std::max(a.d, b.d) + v0 * h) * h;
    const double dmin = 0.5 * (a.d + b.d - vb * h);
    return dmin - hbr - kCoreSigmas * 1.1 * std::max(a.sigma, b.sigma) > 0;
  };
  constexpr int kSteps = 1024;
  NodeEval prev = evaluate_node(s, lo);
  for (int k = 1; k <= kSteps; ++k) {
    const NodeEval cur = evaluate_node(s, k == kSteps ? hi : lo + (hi - lo) * k / kSteps);
    if (!clear(prev, cur)) {
      if (!s.core_intervals.empty() && s.core_intervals.back().second == prev.t) {
        s.core_intervals.back().second = cur.t;
      } else {
        s.core_intervals.emplace_back(prev.t, cur.t);
      }
    }
    prev = cur;
  }
}

TwoBodySetup twobody_setup(const PcInput& in, const EncounterWindow& w, bool* clipped) {
  TwoBodySetup s;
  s.s1 = make_sampler(in.r1, in.v1, in.c1, clipped);
  s.s2 = make_sampler(in.r2, in.v2, in.c2, clipped);
  s.nom1 = KeplerOrbit(in.r1, in.v1);
  s.nom2 = KeplerOrbit(in.r2, in.v2);
  s.hbr2 = in.hbr * in.hbr;
  s.window = w;
  // Sub-steps of at most 1/64 of the shorter period: two-body relative motion turns on the
  // scale of P / (2 pi), so two extrema of the distance closer than P/64 would need the origin
  // at the centre of curvature of the relative path, where the distance is stationary anyway.
  const double p = std::min(s.nom1.period(), s.nom2.period());
  const double h = std::isfinite(p) ? p / 64.0 : 60.0;
  if (!(w.t_max > w.t_min)) {
    NodeSpan one;
    one.t = {w.t_min};
    one.k1 = {nominal_anomaly(s.nom1, w.t_min)};
    one.k2 = {nominal_anomaly(s.nom2, w.t_min)};
    one.opens_window = true;
    s.core = s.full = {one};
    return s;
  }
  s.full.push_back(make_span(s, w.t_min, w.t_max, h));
  s.full.back().opens_window = true;
  find_core(s, in.hbr);
  for (const auto& [lo, hi] : s.core_intervals) {
    s.core.push_back(make_span(s, lo, hi, h));
    s.core.back().opens_window = lo == w.t_min;
  }
  return s;
}

constexpr int64_t kTwoBodyBlock = 4096;

struct TrialCounts {
  int64_t hits = 0, unresolved = 0;
};

TrialCounts twobody_counts(const TwoBodySetup& s, Xoshiro256pp& g, const ZigguratTables& t,
                           int64_t n) {
  TrialCounts c;
  for (int64_t i = 0; i < n; ++i) {
    double z[12];
    for (int k = 0; k < 12; k += 2) standard_normal_pair(g, t, z[k], z[k + 1]);
    double norm2 = 0;
    for (double v : z) norm2 += v * v;
    const Vector6d x1 = s.s1.state(z), x2 = s.s2.state(z + 6);
    TrialPair p{KeplerOrbit(x1.head<3>(), x1.tail<3>()), KeplerOrbit(x2.head<3>(), x2.tail<3>())};
    const bool in_core = norm2 <= kCoreNorm * kCoreNorm;
    const Trial outcome = trial_outcome(p, in_core ? s.core : s.full, s.hbr2);
    c.hits += outcome == Trial::hit;
    c.unresolved += outcome == Trial::unresolved;
  }
  return c;
}

}  // namespace

EncounterWindow mc_twobody_default_window(const PcInput& in) {
  const double p1 = orbital_period({in.r1, in.v1});
  const double p2 = orbital_period({in.r2, in.v2});
  const double p = std::min(p1, p2);
  const double half = std::isfinite(p) ? 0.25 * p : 3600.0;
  return {-half, half};
}

PcResult pc_mc_twobody(const PcInput& in, const PcOptions& opt,
                       std::optional<EncounterWindow> window) {
  if (!in.has_states) return no_states("mc_twobody");
  if (const auto why = beyond_physical_sense(in)) {
    PcResult r = no_states("mc_twobody");
    r.warnings = {*why};
    return r;
  }
  const EncounterWindow w = window ? *window : mc_twobody_default_window(in);
  bool clipped = false;
  const TwoBodySetup s = twobody_setup(in, w, &clipped);
  const int64_t n = opt.samples > 0 ? opt.samples : default_trials(in, opt, 1e5, 4e6);
  const int64_t n_blocks = block_count(n, kTwoBodyBlock);
  const ZigguratTables& tables = ziggurat_tables();
  std::vector<TrialCounts> counts(n_blocks);
  for_each_block(n_blocks, opt.threads, [&](int64_t b) {
    Xoshiro256pp g(opt.seed, stream_id(kTagTwoBody, b));
    counts[b] = twobody_counts(s, g, tables, std::min(kTwoBodyBlock, n - b * kTwoBodyBlock));
  });
  TrialCounts total;
  for (const TrialCounts& c : counts) {
    total.hits += c.hits;
    total.unresolved += c.unresolved;
  }
  PcResult r = binomial_result("mc_twobody", total.hits, n);
  if (total.unresolved > 0) {
    // Each unresolved trial may have been a hit: the interval's upper end counts them so.
    r.interval->hi = clopper_pearson(total.hits + total.unresolved, n).hi;
    r.abs_error = std::max(r.interval->hi - r.pc, r.pc - r.interval->lo);
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "%lld of %lld trials reached the work bound of a trial (%d full Kepler solves) "
                  "and count as possible hits in the interval",
                  static_cast<long long>(total.unresolved), static_cast<long long>(n),
                  kMaxSlowSolvesPerTrial);
    r.warnings.push_back(buf);
  }
  if (clipped) r.warnings.push_back(kClipWarning);
  return r;
}

std::unique_ptr<PcMethod> make_mc_twobody_method() {
  return std::make_unique<MonteCarloMethod>(
      "mc_twobody",
      "Monte Carlo, two-body motion (CARA SDMC): both TCA states sampled and propagated by "
      "Kepler over +-P/4, minimum distance by range-rate roots (Clopper-Pearson 95 %)",
      [](const PcInput& in, const PcOptions& opt) { return pc_mc_twobody(in, opt); });
}

}  // namespace apsis::compute

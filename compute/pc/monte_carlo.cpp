#include "compute/pc/monte_carlo.h"

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <algorithm>
#include <atomic>
#include <boost/math/special_functions/beta.hpp>
#include <cmath>
#include <cstdio>
#include <limits>
#include <thread>
#include <utility>
#include <vector>

#include "compute/core/constants.h"
#include "compute/pc/foster.h"
#include "compute/pc/pc_methods.h"
#include "compute/propagate/equinoctial.h"
#include "compute/propagate/two_body.h"
#include "compute/stats/random.h"

namespace apsis::compute {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kLn10 = 2.30258509299404568402;

// Stream tags: one seed gives unrelated streams to each method (and to the importance pilot),
// so running two methods with one seed does not reuse draws.
constexpr uint64_t kTagMc = 1, kTagTwoBody = 2, kTagImportance = 3, kTagPilot = 4;
uint64_t stream_id(uint64_t tag, int64_t block) {
  return (tag << 56) ^ static_cast<uint64_t>(block);
}

// ---- shared machinery -----------------------------------------------------------------------

int worker_count(int requested, int64_t n_blocks) {
  int t = requested > 0 ? requested : static_cast<int>(std::thread::hardware_concurrency());
  if (t < 1) t = 1;
  return static_cast<int>(std::min<int64_t>(t, std::max<int64_t>(n_blocks, 1)));
}

// body(block) for every block in [0, n_blocks), shared out over the workers by an atomic
// counter; the results must be stored per block so that their reduction is in block order.
template <class Body>
void for_each_block(int64_t n_blocks, int threads, Body&& body) {
  const int t = worker_count(threads, n_blocks);
  if (t == 1) {
    for (int64_t b = 0; b < n_blocks; ++b) body(b);
    return;
  }
  std::atomic<int64_t> next{0};
  auto worker = [&] {
    for (;;) {
      const int64_t b = next.fetch_add(1, std::memory_order_relaxed);
      if (b >= n_blocks) break;
      body(b);
    }
  };
  std::vector<std::thread> pool;
  pool.reserve(t - 1);
  for (int i = 0; i + 1 < t; ++i) pool.emplace_back(worker);
  worker();
  for (std::thread& th : pool) th.join();
}

// A factor L with L L^T = c for a symmetric positive-semidefinite c; lower triangular (Cholesky
// when c is positive definite; otherwise the eigenvalues are clipped to >= 0 and the square-root
// factor made triangular by a QR step). The work is done on the correlation matrix (c scaled by
// its standard deviations), since the entries mix units (m^2 beside m^2/s^2, or a mean motion
// beside a mean longitude) and differ by 20 orders of magnitude. clipped is set when an
// eigenvalue of the correlation matrix below -1e-12 had to be raised (a covariance that is not
// positive semidefinite).
template <int N>
Eigen::Matrix<double, N, N> psd_factor(const Eigen::Matrix<double, N, N>& c_in, bool* clipped) {
  using M = Eigen::Matrix<double, N, N>;
  using V = Eigen::Matrix<double, N, 1>;
  const M c = 0.5 * (c_in + c_in.transpose());
  V scale;
  for (int i = 0; i < N; ++i) scale(i) = c(i, i) > 0 ? std::sqrt(c(i, i)) : 0.0;
  V inv = V::Zero();
  for (int i = 0; i < N; ++i) inv(i) = scale(i) > 0 ? 1.0 / scale(i) : 0.0;
  const M rho = inv.asDiagonal() * c * inv.asDiagonal();
  Eigen::LLT<M> llt(rho);
  if (llt.info() == Eigen::Success) {
    const M l = llt.matrixL();
    if (l.diagonal().minCoeff() > 0 && l.allFinite()) return scale.asDiagonal() * l;
  }
  // A negative variance is itself a clipped eigenvalue.
  for (int i = 0; i < N; ++i) {
    if (c(i, i) < 0 && clipped) *clipped = true;
  }
  Eigen::SelfAdjointEigenSolver<M> es(rho);
  V ev = es.eigenvalues();
  for (int i = 0; i < N; ++i) {
    if (ev(i) < 0) {
      if (ev(i) < -1e-12 && clipped) *clipped = true;
      ev(i) = 0;
    }
  }
  const M a = es.eigenvectors() * ev.cwiseSqrt().asDiagonal();
  Eigen::HouseholderQR<M> qr(a.transpose());
  M r = qr.matrixQR().template triangularView<Eigen::Upper>();
  return scale.asDiagonal() * r.transpose();
}

// Clopper-Pearson interval of k successes in n trials at confidence conf [-].
PcInterval clopper_pearson(int64_t k, int64_t n, double conf = 0.95) {
  PcInterval iv;
  iv.kind = "95 % Clopper-Pearson";
  if (n <= 0) {
    iv.lo = 0;
    iv.hi = 1;
    return iv;
  }
  const double a = 0.5 * (1.0 - conf);
  const double kd = static_cast<double>(k), nd = static_cast<double>(n);
  iv.lo = k == 0 ? 0.0 : boost::math::ibeta_inv(kd, nd - kd + 1.0, a);
  iv.hi = k == n ? 1.0 : boost::math::ibeta_inv(kd + 1.0, nd - kd, 1.0 - a);
  return iv;
}

// A binomial estimate as a PcResult.
PcResult binomial_result(std::string method, int64_t hits, int64_t n) {
  PcResult r;
  r.method = std::move(method);
  r.samples = n;
  r.hits = hits;
  r.pc = n > 0 ? static_cast<double>(hits) / static_cast<double>(n) : kNaN;
  r.log10_pc = r.pc > 0 ? std::log10(r.pc) : (r.pc == 0 ? -kInf : kNaN);
  r.interval = clopper_pearson(hits, n);
  r.abs_error = std::max(r.interval->hi - r.pc, r.pc - r.interval->lo);
  return r;
}

PcResult no_states(std::string method) {
  PcResult r;
  r.method = std::move(method);
  r.pc = r.log10_pc = kNaN;
  r.warnings.push_back("Monte Carlo needs both objects' states and 6x6 covariances");
  return r;
}

// Trials for a 95 % interval of +-10 % at the expected Pc (the caller's hint, else the 2-D Pc of
// the input), clamped to [lo, hi].
int64_t default_trials(const PcInput& in, const PcOptions& opt, double lo, double hi) {
  const double p = opt.pc_hint > 0 ? opt.pc_hint : pc_foster(in.plane, in.hbr).pc;
  if (!(p > 0) || !(p < 1)) return static_cast<int64_t>(p >= 1 ? lo : hi);
  const double n = 1.96 * 1.96 * (1.0 - p) / (0.01 * p);
  return static_cast<int64_t>(std::ceil(std::clamp(n, lo, hi)));
}

// Rows: an orthonormal frame whose z axis is the nominal relative velocity (any frame when it
// is zero). Working in it keeps the hit test's cross product well scaled (v is mostly along z).
Matrix3d encounter_frame(const Vector3d& v_rel) {
  Vector3d z = v_rel.norm() > 0 ? Vector3d(v_rel.normalized()) : Vector3d::UnitZ();
  Vector3d a = std::fabs(z.x()) < 0.9 ? Vector3d::UnitX() : Vector3d::UnitY();
  const Vector3d x = a.cross(z).normalized();
  const Vector3d y = z.cross(x);
  Matrix3d f;
  f.row(0) = x.transpose();
  f.row(1) = y.transpose();
  f.row(2) = z.transpose();
  return f;
}

// The relative 6-D state (secondary minus primary) in the encounter frame: mean [m, m/s] and
// covariance c1 + c2 rotated [m^2, m^2/s, m^2/s^2].
struct RelativeGaussian {
  Vector6d mean;
  Matrix6d cov;
};

RelativeGaussian relative_gaussian(const PcInput& in) {
  const Matrix3d f = encounter_frame(in.v2 - in.v1);
  Matrix6d rot = Matrix6d::Zero();
  rot.topLeftCorner<3, 3>() = f;
  rot.bottomRightCorner<3, 3>() = f;
  RelativeGaussian g;
  g.mean.head<3>() = f * (in.r2 - in.r1);
  g.mean.tail<3>() = f * (in.v2 - in.v1);
  const Matrix6d c = in.c1 + in.c2;
  g.cov = rot * (0.5 * (c + c.transpose())) * rot.transpose();
  return g;
}

const char* kClipWarning =
    "a 6x6 covariance is not positive semidefinite: its negative eigenvalues were clipped to 0";

// The straight line through a drawn state tilts with the drawn velocity, and in an orbit-
// determination covariance the velocity error is tied to the along-track error (a shift ds
// along the orbit turns the velocity by ds / r): the line then misses the orbit by about
// z v_perp / |v| in the encounter plane, z the position along the relative velocity. 2-D Pc
// has no such term. Its root mean square (Isserlis: E[z^2 v^2] = (C_zz + m_z^2) C_vv +
// 2 C_zv^2 for v of mean 0, which it has in the encounter frame) against the plane's smaller
// standard deviation says how far linear motion may stray from 2-D Pc; from a tenth on, a
// warning says so (of CARA's 53 CDMs with 2-D Pc > 1e-5, every one where "mc" left the 2-D
// value outside its 95 % interval is flagged).
void warn_linear_tilt(const RelativeGaussian& g, std::vector<std::string>& warnings) {
  const double v = g.mean.tail<3>().norm();
  if (!(v > 0)) return;
  const Matrix6d& c = g.cov;
  const double zz = c(2, 2) + g.mean(2) * g.mean(2);
  const double ms = zz * (c(3, 3) + c(4, 4)) + 2.0 * (c(2, 3) * c(2, 3) + c(2, 4) * c(2, 4));
  const double rms = std::sqrt(std::max(ms, 0.0)) / v;
  const Eigen::SelfAdjointEigenSolver<Matrix2d> es(Matrix2d(c.topLeftCorner<2, 2>()),
                                                   Eigen::EigenvaluesOnly);
  const double sigma_min = std::sqrt(std::max(es.eigenvalues()(0), 0.0));
  if (rms > 0.1 * sigma_min) {
    char buf[400];
    if (sigma_min > 0) {
      std::snprintf(buf, sizeof buf,
                    "straight lines leave the orbit here (the velocity covariance moves the miss "
                    "by %.3g m rms, %.2g of the smaller plane sigma %.3g m): mc_twobody is the "
                    "faithful Monte Carlo",
                    rms, rms / sigma_min, sigma_min);
    } else {
      std::snprintf(buf, sizeof buf,
                    "straight lines leave the orbit here (the velocity covariance moves the miss "
                    "by %.3g m rms across a degenerate plane covariance): mc_twobody is the "
                    "faithful Monte Carlo",
                    rms);
    }
    warnings.push_back(buf);
  }
}

// ---- "mc" -----------------------------------------------------------------------------------

constexpr int64_t kMcBlock = 1 << 16;

// Hits among n trials of the linear model. The 21 factor entries and the mean live in locals so
// the loop runs from registers; no allocation, no branch but the hit count and the rare slow
// ziggurat path.
int64_t linear_hits(const Vector6d& m, const Matrix6d& l, double hbr2, Xoshiro256pp& g,
                    const ZigguratTables& t, int64_t n) {
  const double m0 = m(0), m1 = m(1), m2 = m(2), m3 = m(3), m4 = m(4), m5 = m(5);
  const double l00 = l(0, 0);
  const double l10 = l(1, 0), l11 = l(1, 1);
  const double l20 = l(2, 0), l21 = l(2, 1), l22 = l(2, 2);
  const double l30 = l(3, 0), l31 = l(3, 1), l32 = l(3, 2), l33 = l(3, 3);
  const double l40 = l(4, 0), l41 = l(4, 1), l42 = l(4, 2), l43 = l(4, 3), l44 = l(4, 4);
  const double l50 = l(5, 0), l51 = l(5, 1), l52 = l(5, 2), l53 = l(5, 3), l54 = l(5, 4),
               l55 = l(5, 5);
  int64_t hits = 0;
  for (int64_t i = 0; i < n; ++i) {
    double z0, z1, z2, z3, z4, z5;
    standard_normal_pair(g, t, z0, z1);
    standard_normal_pair(g, t, z2, z3);
    standard_normal_pair(g, t, z4, z5);
    const double x = m0 + l00 * z0;
    const double y = m1 + l10 * z0 + l11 * z1;
    const double z = m2 + l20 * z0 + l21 * z1 + l22 * z2;
    const double vx = m3 + l30 * z0 + l31 * z1 + l32 * z2 + l33 * z3;
    const double vy = m4 + l40 * z0 + l41 * z1 + l42 * z2 + l43 * z3 + l44 * z4;
    const double vz = m5 + l50 * z0 + l51 * z1 + l52 * z2 + l53 * z3 + l54 * z4 + l55 * z5;
    const double cx = y * vz - z * vy, cy = z * vx - x * vz, cz = x * vy - y * vx;
    hits += (cx * cx + cy * cy + cz * cz < hbr2 * (vx * vx + vy * vy + vz * vz)) ? 1 : 0;
  }
  return hits;
}

// ---- two-body propagation of one trial ------------------------------------------------------

// sin and cos of a small angle by Taylor series (|d| <= 0.05: the first omitted terms are below
// 1e-21): the Newton steps of a trial start from the nominal orbit's anomaly, whose sine and
// cosine are stored per node, so a trial's position at a node costs no trig call.
inline void small_sincos(double d, double& s, double& c) {
  // Horner form with the inverse factors as constants: a division costs as much as ten
  // multiplications, and the compiler may not turn d / 6 into d * (1/6) itself.
  constexpr double k6 = 1.0 / 6, k20 = 1.0 / 20, k42 = 1.0 / 42, k72 = 1.0 / 72;
  constexpr double k2 = 0.5, k12 = 1.0 / 12, k30 = 1.0 / 30, k56 = 1.0 / 56, k90 = 1.0 / 90;
  const double d2 = d * d;
  s = d * (1.0 - d2 * k6 * (1.0 - d2 * k20 * (1.0 - d2 * k42 * (1.0 - d2 * k72))));
  c = 1.0 - d2 * k2 * (1.0 - d2 * k12 * (1.0 - d2 * k30 * (1.0 - d2 * k56 * (1.0 - d2 * k90))));
}

// An anomaly with its sine and cosine [rad, -, -].
struct Anomaly {
  double x = 0, s = 0, c = 1;
};

// Kepler motion from a state at t = 0. Elliptic orbits use f and g in the eccentric-anomaly
// difference x = E(t) - E(0), for which Kepler's equation reads
//   n t = x + (sigma0 / sqrt(a)) (1 - cos x) - (1 - r0 / a) sin x,  sigma0 = r0.v0 / sqrt(mu)
// (Battin 1999, sec. 4.4; no singularity at e = 0, so GEO and leader-follower orbits are fine).
// Unbound orbits fall back to universal variables (propagate_two_body).
struct KeplerOrbit {
  Vector3d r0, v0;
  double r0n = 0, a = 0, n = 0, inv_n = 0, a_over_r0 = 0, coef_a = 0, coef_b = 0;
  double sqrt_mu_a_over_r0 = 0;
  bool elliptic = false;
  bool moderate = false;  // e < 0.9: a single Halley step from a close guess is enough

  KeplerOrbit() = default;
  KeplerOrbit(const Vector3d& r, const Vector3d& v) : r0(r), v0(v) {
    r0n = r.norm();
    const double alpha = 2.0 / r0n - v.squaredNorm() / kMuEarth;  // 1/a [1/m]
    elliptic = alpha * r0n > 1e-9;
    if (elliptic) {
      a = 1.0 / alpha;
      n = std::sqrt(kMuEarth * alpha * alpha * alpha);
      inv_n = 1.0 / n;
      a_over_r0 = a / r0n;
      coef_a = r.dot(v) / std::sqrt(kMuEarth * a);  // e sin E0
      coef_b = 1.0 - r0n / a;                       // e cos E0
      sqrt_mu_a_over_r0 = std::sqrt(kMuEarth * a) / r0n;
      moderate = coef_a * coef_a + coef_b * coef_b < 0.81;
    }
  }

  double period() const { return elliptic ? 2.0 * kPi / n : kInf; }
  // Perigee radius [m]; for an unbound orbit half the radius at t = 0 (a floor for bounds).
  double perigee() const {
    return elliptic ? a * (1.0 - std::sqrt(coef_a * coef_a + coef_b * coef_b)) : 0.5 * r0n;
  }

  // Position and velocity at t [s]; k is the guess of the anomaly difference (with its sine
  // and cosine) on entry and the solution on exit; rn = |r| [m].
  [[gnu::always_inline]] inline void at(double t, Anomaly& k, Vector3d& r, Vector3d& v,
                                        double& rn) const {
    if (!elliptic || !solve(t, k)) {
      at_universal(t, r, v, rn);
      return;
    }
    state(t, k, r, v, rn);
  }

  // One Newton (halley = false) or Halley step on Kepler's equation from k; dx is the step
  // [rad].
  [[gnu::always_inline]] inline void step(double t, Anomaly& k, double& dx,
                                          bool halley = false) const {
    const double f = k.x + coef_a * (1.0 - k.c) - coef_b * k.s - n * t;
    const double fp = 1.0 + coef_a * k.s - coef_b * k.c;  // r / a > 0
    if (halley) {
      const double fpp = coef_a * k.c + coef_b * k.s;
      dx = f * fp / (fp * fp - 0.5 * f * fpp);
    } else {
      dx = f / fp;
    }
    k.x -= dx;
    if (std::fabs(dx) <= 0.05) {
      // Rotate sin and cos by -dx: exact to rounding, no trig call.
      double sd, cd;
      small_sincos(dx, sd, cd);
      const double s1 = k.s * cd - k.c * sd, c1 = k.c * cd + k.s * sd;
      k.s = s1;
      k.c = c1;
    } else {
      k.s = std::sin(k.x);
      k.c = std::cos(k.x);
    }
  }

  // Newton from k until it settles; false if it does not (never seen for e < 0.99).
  // Quadratic convergence: after a step dx the error is at most ~e/(1-e) dx^2, so a step below
  // 1e-7 rad ends it (error < 1e-13 rad: micrometres even in GEO) without one more evaluation.
  bool solve(double t, Anomaly& k) const {
    for (int it = 0; it < 40; ++it) {
      double dx;
      step(t, k, dx);
      if (std::fabs(dx) < 1e-7) return true;
    }
    return false;
  }

  // Position and velocity from the solved anomaly (f and g functions).
  [[gnu::always_inline]] inline void state(double t, const Anomaly& k, Vector3d& r, Vector3d& v,
                                           double& rn) const {
    const double s = k.s, c = k.c, omc = 1.0 - c;
    rn = a * (1.0 + coef_a * s - coef_b * c);
    const double inv_rn = 1.0 / rn;
    const double f = 1.0 - a_over_r0 * omc;
    const double g = t - (k.x - s) * inv_n;
    const double fd = -sqrt_mu_a_over_r0 * s * inv_rn;
    const double gd = 1.0 - a * omc * inv_rn;
    r = f * r0 + g * v0;
    v = fd * r0 + gd * v0;
  }

  [[gnu::noinline]] void at_universal(double t, Vector3d& r, Vector3d& v, double& rn) const {
    const CartesianState st = propagate_two_body({r0, v0}, t);
    r = st.r;
    v = st.v;
    rn = r.norm();
  }
};

// The anomaly a + d from a with its sine and cosine rotated (no trig call for small d).
inline Anomaly shifted(const Anomaly& a, double d) {
  if (std::fabs(d) > 0.05) return {a.x + d, std::sin(a.x + d), std::cos(a.x + d)};
  double sd, cd;
  small_sincos(d, sd, cd);
  return {a.x + d, a.s * cd + a.c * sd, a.c * cd - a.s * sd};
}

// The relative state of a trial at one time.
struct RelState {
  Vector3d r, v;    // secondary minus primary [m, m/s]
  double d2 = 0;    // |r|^2 [m^2]
  double rdot = 0;  // r.v, half the derivative of d2 [m^2/s]
  double rn1 = 0, rn2 = 0;
  Vector3d r1, r2;
};

struct TrialPair {
  KeplerOrbit o1, o2;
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
        o1.at(t, k1, s.r1, v1, s.rn1);
      }
      if (std::fabs(d2) < 2e-5) {
        o2.state(t, k2, s.r2, v2, s.rn2);
      } else {
        o2.at(t, k2, s.r2, v2, s.rn2);
      }
    } else {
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

Anomaly anomaly(double x) { return {x, std::sin(x), std::cos(x)}; }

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
    if (best < hbr2) return best;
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
bool trial_enters(const TrialPair& p, const std::vector<NodeSpan>& spans, double hbr2) {
  for (const NodeSpan& span : spans) {
    const size_t m = span.t.size();
    Anomaly k1p = span.k1[0], k2p = span.k2[0];
    RelState prev = p.at(span.t[0], k1p, k2p);
    if (span.opens_window && prev.d2 < hbr2) return false;
    for (size_t j = 1; j < m; ++j) {
      // Newton starts from the nominal anomaly plus this trial's offset at the previous node:
      // the offset drifts slowly, so one Halley step settles it.
      Anomaly k1 = shifted(span.k1[j], k1p.x - span.k1[j - 1].x);
      Anomaly k2 = shifted(span.k2[j], k2p.x - span.k2[j - 1].x);
      const RelState cur = p.at(span.t[j], k1, k2);
      if (prev.d2 >= hbr2) {
        if (cur.d2 < hbr2) return true;
        if (prev.rdot < 0 && cur.rdot >= 0 &&
            refine_minimum(p, span.t[j - 1], span.t[j], prev.rdot, cur.rdot, k1p, k1, k2p, k2,
                           hbr2) < hbr2) {
          return true;
        }
      }
      prev = cur;
      k1p = k1;
      k2p = k2;
    }
  }
  return false;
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

int64_t twobody_hits(const TwoBodySetup& s, Xoshiro256pp& g, const ZigguratTables& t, int64_t n) {
  int64_t hits = 0;
  for (int64_t i = 0; i < n; ++i) {
    double z[12];
    for (int k = 0; k < 12; k += 2) standard_normal_pair(g, t, z[k], z[k + 1]);
    double norm2 = 0;
    for (double v : z) norm2 += v * v;
    const Vector6d x1 = s.s1.state(z), x2 = s.s2.state(z + 6);
    TrialPair p{KeplerOrbit(x1.head<3>(), x1.tail<3>()), KeplerOrbit(x2.head<3>(), x2.tail<3>())};
    const bool in_core = norm2 <= kCoreNorm * kCoreNorm;
    hits += trial_enters(p, in_core ? s.core : s.full, s.hbr2) ? 1 : 0;
  }
  return hits;
}

// ---- "mc_importance" ------------------------------------------------------------------------

constexpr int64_t kImportanceBlock = 4096;
constexpr double kShareUniform = 0.45, kShareShifted = 0.45, kShareDefensive = 0.10;

// A 2-D normal: mean, factor and the pieces of its log density.
struct Normal2 {
  Vector2d mean;
  Matrix2d factor;      // L, L L^T = cov
  Matrix2d inverse;     // cov^-1
  double log_norm = 0;  // -log(2 pi sqrt(det cov))
  double log_density(const Vector2d& x) const {
    const Vector2d d = x - mean;
    return log_norm - 0.5 * d.dot(inverse * d);
  }
};

Normal2 make_normal2(const Vector2d& mean, const Matrix2d& cov) {
  Normal2 n;
  n.mean = mean;
  Eigen::LLT<Matrix2d> llt(cov);
  n.factor = llt.matrixL();
  n.inverse = cov.inverse();
  n.log_norm = -std::log(2.0 * kPi) - std::log(n.factor(0, 0) * n.factor(1, 1));
  return n;
}

struct ImportanceSetup {
  Normal2 plane;    // p: the true marginal of xi (plane coordinates of the relative position)
  Normal2 shifted;  // G
  double radius_u = 0, log_u = 0;         // U: disk radius [m], log of its density
  Eigen::Matrix<double, 4, 1> cond_mean;  // mean of (z, vx, vy, vz) at xi = plane mean
  Eigen::Matrix<double, 4, 2> gain;       // d(cond mean)/d xi
  Eigen::Matrix<double, 4, 4> cond_factor;
  double hbr2 = 0;
  double log_w_ref = 0;  // log of the weight at the closest point: the scale of the sums
};

// The point of the disk |x| <= radius closest to mean in the metric of cov [m].
Vector2d closest_point_on_disk(const Vector2d& mean, const Matrix2d& cov, double radius) {
  if (mean.norm() <= radius) return mean;
  Eigen::SelfAdjointEigenSolver<Matrix2d> es(cov);
  const Vector2d c = es.eigenvalues();
  const Vector2d mu = es.eigenvectors().transpose() * mean;
  // x_i = mu_i / (1 + lambda c_i), |x| = radius: g(lambda) decreases from |mean| to 0.
  const auto g = [&](double lam) {
    return std::hypot(mu(0) / (1 + lam * c(0)), mu(1) / (1 + lam * c(1))) - radius;
  };
  double lo = 0, hi = 1.0 / c.minCoeff();
  while (g(hi) > 0) hi *= 2;
  for (int it = 0; it < 200 && hi - lo > 1e-15 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    (g(mid) > 0 ? lo : hi) = mid;
  }
  const double lam = hi;
  const Vector2d x(mu(0) / (1 + lam * c(0)), mu(1) / (1 + lam * c(1)));
  return es.eigenvectors() * x;
}

ImportanceSetup importance_setup(const PcInput& in, std::vector<std::string>& warnings) {
  const RelativeGaussian rg = relative_gaussian(in);
  bool clipped = false;
  // Clip the joint covariance first, so that the conditionals below come from one valid normal.
  const Matrix6d l6 = psd_factor<6>(rg.cov, &clipped);
  if (clipped) warnings.push_back(kClipWarning);
  Matrix6d c = l6 * l6.transpose();
  Matrix2d cxi = c.topLeftCorner<2, 2>();
  {
    // A degenerate plane covariance: CARA's clipping to (1e-4 HBR)^2 (as pc_foster does).
    Eigen::SelfAdjointEigenSolver<Matrix2d> es(cxi);
    const double floor = std::pow(1e-4 * std::max(in.hbr, 1e-3), 2);
    if (es.eigenvalues().minCoeff() < floor) {
      Vector2d ev = es.eigenvalues().cwiseMax(floor);
      cxi = es.eigenvectors() * ev.asDiagonal() * es.eigenvectors().transpose();
      c.topLeftCorner<2, 2>() = cxi;
      warnings.push_back(
          "encounter-plane covariance not positive definite: eigenvalues clipped "
          "to (1e-4 HBR)^2 as CARA does");
    }
  }
  ImportanceSetup s;
  s.hbr2 = in.hbr * in.hbr;
  const Vector2d mxi = rg.mean.head<2>();
  s.plane = make_normal2(mxi, cxi);
  const Eigen::Matrix<double, 4, 2> crx = c.bottomLeftCorner<4, 2>();
  s.gain = crx * cxi.inverse();
  s.cond_mean = rg.mean.tail<4>();
  const Eigen::Matrix<double, 4, 4> cond = c.bottomRightCorner<4, 4>() - s.gain * crx.transpose();
  s.cond_factor = psd_factor<4>(cond, nullptr);

  // U: the disk, widened by the spread of a trial's own miss about xi: its along-track position
  // z times the tilt (vx, vy) / |v| of its velocity (at most one HBR more).
  const double vnom = std::max(rg.mean.tail<3>().norm(), 1e-9);
  const double zz = c(2, 2) + rg.mean(2) * rg.mean(2);
  const double tilt = c(3, 3) + c(4, 4) + rg.mean(3) * rg.mean(3) + rg.mean(4) * rg.mean(4);
  const double spread = std::sqrt(zz * tilt) / vnom;
  s.radius_u = in.hbr + std::min(4.0 * spread, in.hbr);
  s.log_u = -std::log(kPi * s.radius_u * s.radius_u);

  // G: centred on the closest point of the disk, principal variances clipped to (HBR/2)^2.
  const Vector2d centre = closest_point_on_disk(mxi, cxi, in.hbr);
  Eigen::SelfAdjointEigenSolver<Matrix2d> es(cxi);
  const Vector2d ev = es.eigenvalues().cwiseMin(0.25 * s.hbr2);
  s.shifted =
      make_normal2(centre, es.eigenvectors() * ev.asDiagonal() * es.eigenvectors().transpose());

  // Reference weight: at the closest point.
  const double lp = s.plane.log_density(centre);
  const double lu = centre.norm() <= s.radius_u ? s.log_u : -kInf;
  const double lg = s.shifted.log_density(centre);
  const double mx = std::max({lu, lg, lp});
  s.log_w_ref =
      lp - (mx + std::log(kShareUniform * std::exp(lu - mx) + kShareShifted * std::exp(lg - mx) +
                          kShareDefensive * std::exp(lp - mx)));
  return s;
}

struct WeightSums {
  double sum = 0, sum2 = 0;  // of w hit / w_ref and its square
  int64_t hits = 0;
};

WeightSums importance_block(const ImportanceSetup& s, Xoshiro256pp& g, const ZigguratTables& t,
                            int64_t n) {
  WeightSums out;
  for (int64_t i = 0; i < n; ++i) {
    const double pick = g.uniform_open();
    Vector2d xi;
    double a, b;
    if (pick < kShareUniform) {
      const double rad = s.radius_u * std::sqrt(g.uniform_open());
      const double ang = 2.0 * kPi * g.uniform_open();
      xi = Vector2d(rad * std::cos(ang), rad * std::sin(ang));
    } else {
      standard_normal_pair(g, t, a, b);
      const Normal2& src = pick < kShareUniform + kShareShifted ? s.shifted : s.plane;
      xi = src.mean + src.factor * Vector2d(a, b);
    }
    double z[4];
    standard_normal_pair(g, t, z[0], z[1]);
    standard_normal_pair(g, t, z[2], z[3]);
    const Eigen::Matrix<double, 4, 1> rest = s.cond_mean + s.gain * (xi - s.plane.mean) +
                                             s.cond_factor * Eigen::Map<const Eigen::Vector4d>(z);
    const Vector3d r(xi(0), xi(1), rest(0));
    const Vector3d v(rest(1), rest(2), rest(3));
    if (r.cross(v).squaredNorm() >= s.hbr2 * v.squaredNorm()) continue;  // a miss scores 0
    // The likelihood ratio p / q, in logs: the densities may be far below the double range.
    const double lp = s.plane.log_density(xi);
    const double lu = xi.squaredNorm() <= s.radius_u * s.radius_u ? s.log_u : -kInf;
    const double lg = s.shifted.log_density(xi);
    const double mx = std::max({lu, lg, lp});
    const double lq =
        mx + std::log(kShareUniform * std::exp(lu - mx) + kShareShifted * std::exp(lg - mx) +
                      kShareDefensive * std::exp(lp - mx));
    const double w = std::exp(lp - lq - s.log_w_ref);
    out.sum += w;
    out.sum2 += w * w;
    ++out.hits;
  }
  return out;
}

// Runs n importance trials of stream tag and returns the sums over them, reduced in block order.
WeightSums importance_run(const ImportanceSetup& s, int64_t n, uint64_t seed, uint64_t tag,
                          int threads) {
  const ZigguratTables& tables = ziggurat_tables();
  const int64_t n_blocks = (n + kImportanceBlock - 1) / kImportanceBlock;
  std::vector<WeightSums> parts(n_blocks);
  for_each_block(n_blocks, threads, [&](int64_t b) {
    Xoshiro256pp g(seed, stream_id(tag, b));
    const int64_t count = std::min(kImportanceBlock, n - b * kImportanceBlock);
    parts[b] = importance_block(s, g, tables, count);
  });
  WeightSums total;
  for (const WeightSums& p : parts) {
    total.sum += p.sum;
    total.sum2 += p.sum2;
    total.hits += p.hits;
  }
  return total;
}

}  // namespace

// ---- public entry points --------------------------------------------------------------------

PcResult pc_mc(const PcInput& in, const PcOptions& opt) {
  if (!in.has_states) return no_states("mc");
  const RelativeGaussian rg = relative_gaussian(in);
  bool clipped = false;
  const Matrix6d l = psd_factor<6>(rg.cov, &clipped);
  const int64_t n = opt.samples > 0 ? opt.samples : default_trials(in, opt, 1e6, 2e7);
  const int64_t n_blocks = (n + kMcBlock - 1) / kMcBlock;
  const ZigguratTables& tables = ziggurat_tables();
  const double hbr2 = in.hbr > 0 ? in.hbr * in.hbr : 0.0;
  std::vector<int64_t> hits(n_blocks, 0);
  for_each_block(n_blocks, opt.threads, [&](int64_t b) {
    Xoshiro256pp g(opt.seed, stream_id(kTagMc, b));
    hits[b] = linear_hits(rg.mean, l, hbr2, g, tables, std::min(kMcBlock, n - b * kMcBlock));
  });
  int64_t total = 0;
  for (const int64_t h : hits) total += h;
  PcResult r = binomial_result("mc", total, n);
  if (clipped) r.warnings.push_back(kClipWarning);
  warn_linear_tilt(rg, r.warnings);
  return r;
}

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
  const EncounterWindow w = window ? *window : mc_twobody_default_window(in);
  bool clipped = false;
  const TwoBodySetup s = twobody_setup(in, w, &clipped);
  const int64_t n = opt.samples > 0 ? opt.samples : default_trials(in, opt, 1e5, 4e6);
  const int64_t n_blocks = (n + kTwoBodyBlock - 1) / kTwoBodyBlock;
  const ZigguratTables& tables = ziggurat_tables();
  std::vector<int64_t> hits(n_blocks, 0);
  for_each_block(n_blocks, opt.threads, [&](int64_t b) {
    Xoshiro256pp g(opt.seed, stream_id(kTagTwoBody, b));
    hits[b] = twobody_hits(s, g, tables, std::min(kTwoBodyBlock, n - b * kTwoBodyBlock));
  });
  int64_t total = 0;
  for (const int64_t h : hits) total += h;
  PcResult r = binomial_result("mc_twobody", total, n);
  if (clipped) r.warnings.push_back(kClipWarning);
  return r;
}

PcResult pc_mc_importance(const PcInput& in, const PcOptions& opt) {
  if (!in.has_states) return no_states("mc_importance");
  PcResult r;
  r.method = "mc_importance";
  if (!(in.hbr > 0)) {
    r.pc = 0;
    r.log10_pc = -kInf;
    r.interval = PcInterval{0, 0, "95 % normal (importance-sampling weights)"};
    return r;
  }
  const ImportanceSetup s = importance_setup(in, r.warnings);
  warn_linear_tilt(relative_gaussian(in), r.warnings);
  int64_t n = opt.samples;
  if (n <= 0) {
    constexpr int64_t kPilot = 1 << 14;
    const WeightSums p = importance_run(s, kPilot, opt.seed, kTagPilot, opt.threads);
    if (p.sum > 0) {
      const double mean = p.sum / kPilot;
      const double var = std::max(p.sum2 / kPilot - mean * mean, 0.0) * kPilot / (kPilot - 1);
      const double need = 1.96 * 1.96 * var / (mean * mean) / (0.08 * 0.08);
      n = static_cast<int64_t>(std::ceil(std::clamp(need, double(kPilot), 1e8)));
    } else {
      n = 1000000;  // no hit in the pilot: Pc far below the proposal's reach, say so with 1e6
    }
  }
  const WeightSums t = importance_run(s, n, opt.seed, kTagImportance, opt.threads);
  const double nd = static_cast<double>(n);
  const double mean = t.sum / nd;
  const double var = n > 1 ? std::max(t.sum2 / nd - mean * mean, 0.0) * nd / (nd - 1) : 0.0;
  const double se = std::sqrt(var / nd);
  const double scale = std::exp(s.log_w_ref);
  r.samples = n;
  r.hits = t.hits;
  r.pc = mean * scale;
  r.log10_pc = mean > 0 ? (std::log(mean) + s.log_w_ref) / kLn10 : -kInf;
  r.interval = PcInterval{std::max(0.0, (mean - 1.96 * se) * scale), (mean + 1.96 * se) * scale,
                          "95 % normal (importance-sampling weights)"};
  r.abs_error = 1.96 * se * scale;
  return r;
}

// ---- the method interface -----------------------------------------------------------------

std::unique_ptr<PcMethod> make_mc_method() {
  return std::make_unique<FunctionPcMethod>(
      "mc",
      "Monte Carlo, linear relative motion: 6-D Gaussian relative state at TCA, hit when "
      "the straight-line closest approach is inside the HBR (Clopper-Pearson 95 %)",
      pc_mc, /*needs_states=*/true);
}
std::unique_ptr<PcMethod> make_mc_twobody_method() {
  return std::make_unique<FunctionPcMethod>(
      "mc_twobody",
      "Monte Carlo, two-body motion (CARA SDMC): both TCA states sampled and propagated by "
      "Kepler over +-P/4, minimum distance by range-rate roots (Clopper-Pearson 95 %)",
      [](const PcInput& in, const PcOptions& opt) { return pc_mc_twobody(in, opt); },
      /*needs_states=*/true);
}
std::unique_ptr<PcMethod> make_mc_importance_method() {
  return std::make_unique<FunctionPcMethod>(
      "mc_importance",
      "Monte Carlo, linear motion, importance sampling: defensive mixture on the hard-body "
      "disk, likelihood-ratio weights (unbiased; 95 % normal interval)",
      pc_mc_importance, /*needs_states=*/true);
}

}  // namespace apsis::compute

#include "compute/pc/hall3d.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <boost/math/tools/minima.hpp>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "compute/numerics/vector_math.h"
#include "compute/pc/hall3d_elements.h"
#include "compute/pc/lebedev.h"

namespace apsis::compute {
namespace {

constexpr double kTwoPi = 2 * kPi;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Mahalanobis distance squared beyond which exp(-MD2/2) is 0 in double (CARA's MD2cut).
constexpr double kMd2Cut = 1491;
// Collision rates at or below this are taken as 0 (just above the smallest double) [1/s].
constexpr double kNcdotTiny = 1e-300;
// The Coppola window is abandoned for the whole segment when a scan of the segment finds a
// Mahalanobis distance squared this much below the window's smallest (a density e^5 = 150
// times higher).
constexpr double kMissedPeakMd2 = 10;
constexpr int kSegmentScan = 101;  // points of that scan

// ---- the unit-sphere rules ---------------------------------------------------------------
//
// CARA integrates Ncdot over the sphere with the 5810-point Lebedev rule (degree 131) in the
// inertial axes (after its retrograde reorientation), and so does the default here
// (lebedev.h), so that its quadrature error is reproduced too: up to 1.5e-4 on Alfano's GEO
// cases (sharp integrands: 15 m sphere, 1.5 m cross-track sigma), ~1e-5 on LEO events.
//
// The alternative (Hall3dSphere::kGaussProduct) removes that error: Gauss-Legendre in
// u = cos(theta) on each hemisphere times the trapezoid rule in phi, with the polar axis along
// the mean relative velocity so that the great circle where the inward speed max(0, -v.rhat)
// has its kink lies on the seam between the two hemispheres, where a Gauss rule has no node.
// 48 nodes a hemisphere by 192 in phi (18432 nodes, 3x the cost of Lebedev's 5810).

// Gauss-Legendre nodes and weights on [-1, 1] by Newton's method on P_n.
void gauss_legendre(int n, std::vector<double>& x, std::vector<double>& w) {
  x.assign(n, 0);
  w.assign(n, 0);
  for (int i = 0; i < (n + 1) / 2; ++i) {
    double z = std::cos(kPi * (i + 0.75) / (n + 0.5));
    double dp = 0;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1, p1 = z;
      for (int k = 2; k <= n; ++k) {
        const double p2 = ((2 * k - 1) * z * p1 - (k - 1) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = n * (z * p1 - p0) / (z * z - 1);
      const double dz = p1 / dp;
      z -= dz;
      if (std::fabs(dz) < 1e-16) break;
    }
    {
      double p0 = 1, p1 = z;
      for (int k = 2; k <= n; ++k) {
        const double p2 = ((2 * k - 1) * z * p1 - (k - 1) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = n * (z * p1 - p0) / (z * z - 1);
    }
    x[i] = -z;
    x[n - 1 - i] = z;
    w[i] = w[n - 1 - i] = 2 / ((1 - z * z) * dp * dp);
  }
}

SphereQuadrature make_gauss_product(int n_u, int n_phi) {
  std::vector<double> gx, gw;
  gauss_legendre(n_u, gx, gw);
  SphereQuadrature r;
  r.nodes.reserve(2 * n_u * n_phi);
  r.weights.reserve(2 * n_u * n_phi);
  for (const double hemi : {-1.0, 1.0}) {
    for (int i = 0; i < n_u; ++i) {
      const double u = hemi * 0.5 * (gx[i] + 1);  // [0, 1] or [-1, 0]
      const double s = std::sqrt(std::max(0.0, 1 - u * u));
      for (int j = 0; j < n_phi; ++j) {
        const double phi = kTwoPi * (j + 0.5) / n_phi;
        r.nodes.emplace_back(s * std::cos(phi), s * std::sin(phi), u);
        r.weights.push_back(0.5 * gw[i] * kTwoPi / n_phi);
      }
    }
  }
  return r;
}

const SphereQuadrature& gauss_product_rule() {
  static const SphereQuadrature rule = make_gauss_product(48, 192);
  return rule;
}

// A rule laid out for the collision-rate sum: per node the weight, the unit vector and its six
// quadratic monomials, so that every quadratic form u'Mu of a time step is six multiply-adds a
// node on contiguous arrays (no 3x3 product a node).
struct SphereTable {
  std::vector<double> w, x, y, z, xx, yy, zz, xy, xz, yz;
};
SphereTable make_table(const SphereQuadrature& q) {
  SphereTable t;
  for (size_t k = 0; k < q.nodes.size(); ++k) {
    const Vector3d& u = q.nodes[k];
    t.w.push_back(q.weights[k]);
    t.x.push_back(u.x());
    t.y.push_back(u.y());
    t.z.push_back(u.z());
    t.xx.push_back(u.x() * u.x());
    t.yy.push_back(u.y() * u.y());
    t.zz.push_back(u.z() * u.z());
    t.xy.push_back(2 * u.x() * u.y());
    t.xz.push_back(2 * u.x() * u.z());
    t.yz.push_back(2 * u.y() * u.z());
  }
  return t;
}
const SphereTable& sphere_table(Hall3dSphere sphere) {
  static const SphereTable lebedev = make_table(lebedev_5810());
  static const SphereTable product = make_table(gauss_product_rule());
  return sphere == Hall3dSphere::kGaussProduct ? product : lebedev;
}

// ---- Gaussian pieces ---------------------------------------------------------------------

struct ClippedInverse {
  Matrix3d inv;
  double det;
};
// Inverse and determinant of a position covariance with its eigenvalues raised to >= clip, as
// CARA's CovRemEigValClip does (the eigenvectors of the raw matrix are kept).
ClippedInverse clipped_inverse(const Matrix3d& a, double clip) {
  const Matrix3d sym = 0.5 * (a + a.transpose());
  // Every eigenvalue above the clip (a - clip I positive definite, the usual case: the clip is
  // (1e-4 HBR)^2) leaves nothing to clip, and the Cholesky factor gives the inverse and the
  // determinant directly: the iterative eigensolver it saves was a quarter of hall3d's time on
  // the slow peak-overlap searches (CASI series-leo leo000000_005, 40 iterations a time).
  if (Eigen::LLT<Matrix3d>(sym - clip * Matrix3d::Identity()).info() == Eigen::Success) {
    const Eigen::LLT<Matrix3d> llt(sym);
    if (llt.info() == Eigen::Success) {
      const double d = Matrix3d(llt.matrixL()).diagonal().prod();
      return {llt.solve(Matrix3d::Identity()), d * d};
    }
  }
  Eigen::SelfAdjointEigenSolver<Matrix3d> es(sym);
  Vector3d l = es.eigenvalues();
  for (int k = 0; k < 3; ++k) l(k) = std::max(l(k), clip);
  const Matrix3d& v = es.eigenvectors();
  return {v * l.cwiseInverse().asDiagonal() * v.transpose(), l.prod()};
}

double wrap_angle(double a) { return std::atan2(std::sin(a), std::cos(a)); }

// The expected inward speed E[max(0, -s)] for s ~ N(nu0, sig^2) [m/s] (C12a eqs. 31-37), the
// flux factor through the sphere's surface element, is sig exp(-x^2) / sqrt(2 pi) -
// nu0 erfc(x) / 2 with x = nu0 / (sqrt(2) sig). Beyond |x| = 27 exp(-x^2) and erfc(|x|) are
// below 1e-316: the speed is -nu0 (inward) or 0 (outward) to the last bit. Most nodes of a fast
// encounter are there, and the underflowing exp and erfc calls (libm's slow path) were a third
// of hall3d's time. Hall3dModel::at evaluates it on arrays of nodes.
constexpr double kInvSqrt2Pi = 0.39894228040143267794;  // 1 / sqrt(2 pi)
constexpr double kInvSqrt2 = 0.70710678118654752440;

// Per node k of the rule: the exponent ex (without its constant), the inward-speed mean nu0 and
// variance sig2, and the speed in its limits (see Hall3dModel::at): -nu0 or 0 where sig2 > 0
// (right beyond |x| = 27, replaced below inside), max(0, -u.mv) where sig2 <= 0 (the
// zero-dispersion limit without the position regression, as CARA: a non-positive-definite
// covariance, or rounding; on Alfano's case 6 about 0.5 % of the nodes fall here, and other
// treatments of them move Nc at the 1e-4 level). Compiled for AVX-512 and AVX2 as well as the
// baseline (compute/numerics/vector_math.h): the passes were half of hall3d's time on a fast
// encounter.
APSIS_VECTOR_CLONES void node_terms(const SphereTable& rule, const double* qa, const double* la,
                                    const double* lin, const double* sb, const double* sc,
                                    const double* mv, double* __restrict ex, double* __restrict nu0,
                                    double* __restrict sig2, double* __restrict speed) {
  const size_t n = rule.w.size();
  const double *__restrict x = rule.x.data(), *__restrict y = rule.y.data(),
                           *__restrict z = rule.z.data();
  const double *__restrict xx = rule.xx.data(), *__restrict yy = rule.yy.data(),
                           *__restrict zz = rule.zz.data();
  const double *__restrict xy = rule.xy.data(), *__restrict xz = rule.xz.data(),
                           *__restrict yz = rule.yz.data();
  const double qa0 = qa[0], qa1 = qa[1], qa2 = qa[2], qa3 = qa[3], qa4 = qa[4], qa5 = qa[5];
  const double la0 = la[0], la1 = la[1], la2 = la[2], li0 = lin[0], li1 = lin[1], li2 = lin[2];
  const double sb0 = sb[0], sb1 = sb[1], sb2 = sb[2], sb3 = sb[3], sb4 = sb[4], sb5 = sb[5];
  const double sc0 = sc[0], sc1 = sc[1], sc2 = sc[2], sc3 = sc[3], sc4 = sc[4], sc5 = sc[5];
  const double mv0 = mv[0], mv1 = mv[1], mv2 = mv[2];
  for (size_t k = 0; k < n; ++k) {
    ex[k] = qa0 * xx[k] + qa1 * yy[k] + qa2 * zz[k] + qa3 * xy[k] + qa4 * xz[k] + qa5 * yz[k] +
            la0 * x[k] + la1 * y[k] + la2 * z[k];
    const double m0 = li0 * x[k] + li1 * y[k] + li2 * z[k] + sb0 * xx[k] + sb1 * yy[k] +
                      sb2 * zz[k] + sb3 * xy[k] + sb4 * xz[k] + sb5 * yz[k];
    const double v2 =
        sc0 * xx[k] + sc1 * yy[k] + sc2 * zz[k] + sc3 * xy[k] + sc4 * xz[k] + sc5 * yz[k];
    nu0[k] = m0;
    sig2[k] = v2;
    const double tail = -m0 > 0 ? -m0 : 0;
    const double zero_dispersion = -(mv0 * x[k] + mv1 * y[k] + mv2 * z[k]);
    speed[k] = v2 > 0 ? tail : (zero_dispersion > 0 ? zero_dispersion : 0);
  }
}

// term[k] = w[k] speed[k] term[k] (term: exp(ex - top) on entry), 0 where ex - top < -50 (exp(-50)
// = 2e-22: below the last bit of the sum even if all 5810 nodes were there).
APSIS_VECTOR_CLONES void node_sum_terms(const double* __restrict w, const double* __restrict speed,
                                        const double* __restrict ex, double top,
                                        double* __restrict term, size_t n) {
  for (size_t k = 0; k < n; ++k) {
    const double t = w[k] * speed[k] * term[k];
    term[k] = ex[k] - top < -50 ? 0.0 : t;
  }
}

// ---- the collision rate at one time ---------------------------------------------------------

struct ObjectModel {
  Equinoctial e0;  // mean elements at TCA
  Matrix6d q;      // their covariance
};

struct Ncdot {
  double value = 0;   // collision rate [1/s]
  double md2 = kInf;  // Mahalanobis distance squared of the relative mean at the overlap point [-]
  bool converged = false;  // the peak-overlap iteration converged
  int iterations = 0;
};

// Ncdot by time [s from TCA], kept so that a second grid over the same event (the whole segment
// after CARA's window) pays only for its new times.
using NcdotMemo = std::map<double, Ncdot>;

class Hall3dModel {
 public:
  // memo: shared evaluations of this same model (same states, covariances, HBR and options), or
  // null for a private one.
  Hall3dModel(const ObjectModel& o1, const ObjectModel& o2, double hbr, double fclip, double mu,
              Hall3dSphere sphere, NcdotMemo* memo = nullptr)
      : o1_(o1),
        o2_(o2),
        hbr_(hbr),
        clip_(std::pow(fclip * hbr, 2)),
        mu_(mu),
        sphere_(sphere),
        memo_(memo ? memo : &own_) {}
  Hall3dModel(const Hall3dModel&) = delete;
  Hall3dModel& operator=(const Hall3dModel&) = delete;

  // Ncdot at t [s from TCA]; with_rate = false stops after the peak-overlap point (md2 only).
  Ncdot at(double t, bool with_rate = true) const;
  // at(t) through the memo; counts the evaluations it had to make.
  const Ncdot& rate(double t) const {
    const auto it = memo_->find(t);
    if (it != memo_->end()) return it->second;
    ++evaluations_;
    return memo_->emplace(t, at(t)).first->second;
  }
  // The peak-overlap point's md2 only (a full evaluation when one is at hand).
  Ncdot md2_at(double t) const {
    const auto it = memo_->find(t);
    if (it != memo_->end()) return it->second;
    ++evaluations_;
    return at(t, false);
  }
  int evaluations() const { return evaluations_; }

 private:
  ObjectModel o1_, o2_;
  double hbr_, clip_, mu_;
  Hall3dSphere sphere_;
  NcdotMemo own_;
  NcdotMemo* memo_;
  mutable int evaluations_ = 0;
};

// Linearisation of one object at time t about an expansion centre (es0: epoch elements whose
// two-body state at t is the centre): the Cartesian Gaussian there.
struct Linearised {
  Vector6d mean;  // xs + J (E0 - Es0): the mean the linear map gives
  Matrix6d cov;   // J Q J'
};
Linearised linearise(const ObjectModel& o, const Equinoctial& es0, const PropagatedState& ps) {
  Vector6d de = o.e0 - es0;
  de(5) = wrap_angle(de(5));
  Linearised l;
  l.mean = ps.x + ps.jac * de;
  const Matrix6d c = ps.jac * o.q * ps.jac.transpose();
  l.cov = 0.5 * (c + c.transpose());  // not in place: Eigen would alias the transpose
  return l;
}

Ncdot Hall3dModel::at(double t, bool with_rate) const {
  Ncdot out;
  const double hbr2 = hbr_ * hbr_;
  // Peak-overlap point (Hall 2021 sec. III): the expansion centres of both objects move to the
  // position where the product of their position densities peaks, with each object's velocity
  // conditioned on being there, until that position stops moving. Starting from the means.
  Equinoctial es1 = o1_.e0, es2 = o2_.e0;
  PropagatedState p1 = propagate_equinoctial(es1, t, mu_);
  PropagatedState p2 = propagate_equinoctial(es2, t, mu_);
  Vector3d mup_old = Vector3d::Constant(kNaN);
  // Converged when the step is below 1e-11 in Mahalanobis distance squared (CARA stops at 1e-6;
  // the fixed point is the same); after 35 iterations the step is halved (oscillating cases),
  // and the last allowed iteration accepts 1e-3, CARA's loosest level.
  constexpr int kMaxIter = 100, kDampFrom = 35;
  constexpr double kTight = 1e-11, kLoose = 1e-3;
  bool done = false;
  for (int it = 0; it < kMaxIter && !done; ++it) {
    const Linearised l1 = linearise(o1_, es1, p1), l2 = linearise(o2_, es2, p2);
    const ClippedInverse a1 = clipped_inverse(l1.cov.topLeftCorner<3, 3>(), clip_);
    const ClippedInverse a2 = clipped_inverse(l2.cov.topLeftCorner<3, 3>(), clip_);
    const Matrix3d sinv = a1.inv + a2.inv;
    const Matrix3d sig = sinv.inverse();
    Vector3d mup = sig * (a1.inv * l1.mean.head<3>() + a2.inv * l2.mean.head<3>());
    // Oscillating cases settle when the step is halved.
    if (it > kDampFrom) mup = 0.5 * (mup + mup_old);
    const Vector3d v1 =
        l1.mean.tail<3>() + l1.cov.bottomLeftCorner<3, 3>() * a1.inv * (mup - l1.mean.head<3>());
    const Vector3d v2 =
        l2.mean.tail<3>() + l2.cov.bottomLeftCorner<3, 3>() * a2.inv * (mup - l2.mean.head<3>());
    if (it > 0) {
      // Step size measured against the overlap covariance convolved with the sphere.
      const Matrix3d srem = sig + hbr2 * Matrix3d::Identity();
      const Vector3d d = mup - mup_old;
      const double dmd2 = d.dot(srem.ldlt().solve(d));
      if (dmd2 <= kTight || (it + 1 == kMaxIter && dmd2 <= kLoose)) done = true;
    }
    out.iterations = it + 1;
    Vector6d x1, x2;
    x1 << mup, v1;
    x2 << mup, v2;
    const auto e1 = equinoctial_from_cartesian(x1, mu_);
    const auto e2 = equinoctial_from_cartesian(x2, mu_);
    if (!e1 || !e2) return out;  // an unbound or undefined orbit: no Ncdot here
    // Back to the epoch: only the mean longitude moves.
    es1 = *e1;
    es2 = *e2;
    es1(5) = std::fmod(es1(5) - es1(0) * t, kTwoPi);
    es2(5) = std::fmod(es2(5) - es2(0) * t, kTwoPi);
    p1 = propagate_equinoctial(es1, t, mu_);
    p2 = propagate_equinoctial(es2, t, mu_);
    // The centre is the peak-overlap state itself (the propagated one differs by rounding).
    p1.x = x1;
    p2.x = x2;
    mup_old = mup;
  }
  if (!done) return out;
  out.converged = true;

  // The relative state's Gaussian at t from the final linearisation.
  const Linearised l1 = linearise(o1_, es1, p1), l2 = linearise(o2_, es2, p2);
  const Vector3d mur = l2.mean.head<3>() - l1.mean.head<3>();
  const Vector3d muv = l2.mean.tail<3>() - l1.mean.tail<3>();
  const Matrix6d ps = l1.cov + l2.cov;
  const ClippedInverse a = clipped_inverse(ps.topLeftCorner<3, 3>(), clip_);
  const Matrix3d b = ps.bottomLeftCorner<3, 3>();  // cov(v, r)
  const Matrix3d q1 = b * a.inv;                   // velocity regression on position
  const Matrix3d q2 = ps.bottomRightCorner<3, 3>() - q1 * b.transpose();  // conditional cov(v)
  const Vector3d ainv_mur = a.inv * mur;
  out.md2 = mur.dot(ainv_mur);
  // First-order minimum of MD2 over the sphere; beyond kMd2Cut the rate underflows anyway.
  if (!with_rate || out.md2 - 2 * hbr_ * ainv_mur.norm() > kMd2Cut) return out;
  const double log_norm = -1.5 * std::log(kTwoPi) - 0.5 * std::log(a.det);

  // The product rule's axes: z along the mean relative velocity (the Lebedev rule stays in the
  // inertial axes, as CARA's).
  Matrix3d rot = Matrix3d::Identity();
  if (sphere_ == Hall3dSphere::kGaussProduct && muv.norm() > 0) {
    const Vector3d z = muv.normalized();
    const Vector3d seed = std::fabs(z.x()) < 0.9 ? Vector3d::UnitX() : Vector3d::UnitY();
    const Vector3d x = (seed - z * z.dot(seed)).normalized();
    rot.row(0) = x.transpose();
    rot.row(1) = z.cross(x).transpose();
    rot.row(2) = z.transpose();
  }
  const Vector3d m = rot * mur, mv = rot * muv;
  const Matrix3d ai = rot * a.inv * rot.transpose();
  const Matrix3d r1 = rot * q1 * rot.transpose();
  const Matrix3d r2 = rot * q2 * rot.transpose();

  // On the sphere point h u (dr = h u - m) the exponent -dr'A dr / 2 is, without its constant
  // -m'Am / 2 (added back below), -h^2 u'Au / 2 + h u'(Am); the inward-speed mean
  // u'(mv + R1 dr) is u'(mv - R1 m) + h u'R1 u (only R1's symmetric part enters a quadratic
  // form) and its variance u'R2 u. So each node needs six monomials and three coordinates.
  const SphereTable& rule = sphere_table(sphere_);
  const size_t n = rule.w.size();
  const Vector3d am = ai * m, lin = mv - r1 * m;
  const Matrix3d s1 = 0.5 * (r1 + r1.transpose()), s2 = 0.5 * (r2 + r2.transpose());
  const double qa[6] = {-0.5 * hbr2 * ai(0, 0), -0.5 * hbr2 * ai(1, 1), -0.5 * hbr2 * ai(2, 2),
                        -0.5 * hbr2 * ai(0, 1), -0.5 * hbr2 * ai(0, 2), -0.5 * hbr2 * ai(1, 2)};
  const double la[3] = {hbr_ * am(0), hbr_ * am(1), hbr_ * am(2)};
  const double sb[6] = {hbr_ * s1(0, 0), hbr_ * s1(1, 1), hbr_ * s1(2, 2),
                        hbr_ * s1(0, 1), hbr_ * s1(0, 2), hbr_ * s1(1, 2)};
  const double sc[6] = {s2(0, 0), s2(1, 1), s2(2, 2), s2(0, 1), s2(0, 2), s2(1, 2)};
  // Whole-array passes over the rule's columns, no branch a node: the exponents, the
  // inward-speed means and variances and the speeds in the two limits (node_terms, compiled for
  // AVX-512 and AVX2 too), their largest exponent, exp over every node and erfc over the nodes
  // that need it (libmvec through compute/numerics/vector_math.h, a few ulps), then a vectorised
  // sum. The node-by-node loop with one scalar exp and erfc call a node and a serial sum took
  // 55 % of hall3d's time on a slow encounter (CASI geo000001), and its running maximum, spilled
  // to memory, a fifth on a fast one (data/events/default.cdm).
  thread_local Eigen::ArrayXd ex, nu0, sig2, speed, wexp;
  ex.resize(n);
  nu0.resize(n);
  sig2.resize(n);
  speed.resize(n);
  const double mvs[3] = {mv(0), mv(1), mv(2)}, lins[3] = {lin(0), lin(1), lin(2)};
  node_terms(rule, qa, la, lins, sb, sc, mvs, ex.data(), nu0.data(), sig2.data(), speed.data());
  double top = ex.maxCoeff();
  thread_local std::vector<uint32_t> dispersed;
  thread_local std::vector<double> xarg, xexp, xerfc;
  dispersed.resize(n);
  size_t n_dispersed = 0;
  for (size_t k = 0; k < n; ++k) {
    dispersed[n_dispersed] = static_cast<uint32_t>(k);
    // No branch: & of the two tests as integers.
    n_dispersed +=
        static_cast<int>(sig2[k] > 0) & static_cast<int>(!(nu0[k] * nu0[k] > 1458 * sig2[k]));
  }
  xarg.resize(n_dispersed);
  xexp.resize(n_dispersed);
  xerfc.resize(n_dispersed);
  for (size_t i = 0; i < n_dispersed; ++i) {
    const size_t k = dispersed[i];
    xarg[i] = nu0[k] * kInvSqrt2 / std::sqrt(sig2[k]);
    xexp[i] = -xarg[i] * xarg[i];
  }
  exp_array(xexp.data(), xexp.data(), n_dispersed);
  erfc_array(xarg.data(), xerfc.data(), n_dispersed);
  for (size_t i = 0; i < n_dispersed; ++i) {
    const size_t k = dispersed[i];
    const double v = std::sqrt(sig2[k]) * kInvSqrt2Pi * xexp[i] - 0.5 * nu0[k] * xerfc[i];
    speed[k] = v > 0 ? v : 0;  // rounding in the far tail
  }
  wexp = ex - top;
  exp_array(wexp.data(), wexp.data(), n);
  node_sum_terms(rule.w.data(), speed.data(), ex.data(), top, wexp.data(), n);
  const double sum = wexp.sum();
  top -= 0.5 * m.dot(am);
  const double logv = std::log(hbr2) + log_norm + top;
  out.value = sum > 0 ? sum * std::exp(logv) : 0;
  if (out.value <= kNcdotTiny) out.value = 0;
  return out;
}

// ---- the ephemeris ---------------------------------------------------------------------------

struct Sample {
  double t;  // [s from TCA]
  Ncdot s;
};

// Ncdot on a sorted set of times; new times are evaluated as they are added.
class Ephemeris {
 public:
  explicit Ephemeris(const Hall3dModel& model) : model_(model) {}
  // A uniform grid of n points over [t0, t1], replacing the current one.
  void reset(double t0, double t1, int n) {
    samples_.clear();
    std::vector<double> ts;
    for (int i = 0; i < n; ++i) ts.push_back(n == 1 ? t0 : t0 + (t1 - t0) * i / (n - 1));
    add(ts);
  }
  // Adds the times not yet present; false when none was new.
  bool add(std::vector<double> ts) {
    std::sort(ts.begin(), ts.end());
    ts.erase(std::unique(ts.begin(), ts.end()), ts.end());
    bool any = false;
    for (const double t : ts) {
      const auto it = std::lower_bound(samples_.begin(), samples_.end(), t,
                                       [](const Sample& a, double b) { return a.t < b; });
      if (it != samples_.end() && it->t == t) continue;
      samples_.insert(it, Sample{t, model_.rate(t)});
      any = true;
    }
    return any;
  }
  const std::vector<Sample>& samples() const { return samples_; }

 private:
  const Hall3dModel& model_;
  std::vector<Sample> samples_;
};

// ---- the time grid -------------------------------------------------------------------------

struct RefineSettings {
  double ta = 0, tb = 0;  // encounter segment [s]
  double step = 0;        // outward step when the window grows [s]
  int neph = 101;         // first uniform grid
  int n_span = 51;        // steps above the cut are at most 1/n_span of their span
  double cut = 0;         // negligible fraction of the peak rate
  bool coppola_start = true;
  CoppolaBounds coppola;
};

struct Refined {
  std::vector<Sample> samples;
  int evaluations = 0;
  bool finished = true;  // the refinement stopped by itself (not at the round limit)
};

// The refinement, after CARA's Pc3D_Hall: grow the window while the rate at an end is not
// negligible (or the largest is at an end); then resolve every peak to 20 %; then split every
// step whose trapezoid share exceeds 2 % of the sum; then make the steps above the cut no
// longer than 1/n_span of their span. Nc is then the trapezoid sum over the final grid: that
// sum, not an exact integral, is what CARA reports, and its non-uniform steps leave a bias of
// up to ~9e-4 on a well-resolved Gaussian peak (the trapezoid's h^2 errors cancel only on a
// uniform grid), which is why the grid is rebuilt here instead of integrating adaptively.
//
// seed: times added to the first grid (those inside [w0, w1]), so that a wide window starts with
// the points of a narrower one inside it.
Refined refine_grid(const Hall3dModel& model, double w0, double w1, const RefineSettings& rs,
                    const std::vector<double>& seed = {}) {
  const int evaluations0 = model.evaluations();
  Ephemeris eph(model);
  int neph = std::max(rs.neph, 3);
  eph.reset(w0, w1, neph);
  {
    std::vector<double> inside;
    for (const double t : seed)
      if (t >= w0 && t <= w1) inside.push_back(t);
    eph.add(inside);
  }
  constexpr int kMaxRounds = 250;
  const double ta = rs.ta, tb = rs.tb;
  int rounds = 0;
  bool widened = false;
  Refined out;
  for (;;) {
    const std::vector<Sample>& e = eph.samples();
    const size_t n = e.size();
    const bool any_conv =
        std::any_of(e.begin(), e.end(), [](const Sample& x) { return x.s.converged; });
    if (!any_conv) {
      // No peak-overlap point anywhere: widen (first to the span Coppola's bounds suggest,
      // then to the segment), then densify.
      if (e.front().t <= ta && e.back().t >= tb) {
        if (neph > 8 * rs.neph) break;
        neph *= 2;
        eph.reset(ta, tb, neph);
      } else if (rs.coppola_start && !widened) {
        const double span =
            std::max({std::fabs(rs.coppola.tau0), std::fabs(rs.coppola.tau1), rs.coppola.duration});
        eph.reset(std::max(-span, ta), std::min(span, tb), neph);
      } else {
        eph.reset(ta, tb, neph);
      }
      widened = true;
      if (++rounds > kMaxRounds) {
        out.finished = false;
        break;
      }
      continue;
    }
    const auto rate = [&](size_t i) { return e[i].s.converged ? e[i].s.value : 0.0; };
    const auto mid = [&](size_t i, size_t j) { return 0.5 * (e[i].t + e[j].t); };
    size_t ipk = 0;
    double peak = -1;
    for (size_t i = 0; i < n; ++i) {
      if (e[i].s.converged && e[i].s.value > peak) {
        peak = e[i].s.value;
        ipk = i;
      }
    }
    double md2min = kInf;
    if (peak == 0) {  // no rate yet: the smallest Mahalanobis distance leads instead
      for (size_t i = 0; i < n; ++i) {
        if (e[i].s.converged && e[i].s.md2 < md2min) {
          md2min = e[i].s.md2;
          ipk = i;
        }
      }
    }
    const double cut = peak * rs.cut;
    const double first = e.front().t, last = e.back().t;
    std::vector<double> add;
    bool done = false;
    if (ipk == 0 && first > ta) {
      add.push_back(std::max(first - rs.step, ta));
    } else if (ipk == n - 1 && last < tb) {
      add.push_back(std::min(last + rs.step, tb));
    } else if (rate(0) > cut && first > ta) {
      add.push_back(std::max(first - rs.step, ta));
    } else if (rate(n - 1) > cut && last < tb) {
      add.push_back(std::min(last + rs.step, tb));
    } else if (n < 3) {
      done = true;
    } else if (peak == 0) {
      // Every rate underflowed: close in on the smallest Mahalanobis distance; stop once it
      // is resolved (a rate found on the way takes over at the next round).
      const size_t im = std::clamp<size_t>(ipk, 1, n - 2);
      const bool lo_down = e[im - 1].s.md2 <= e[im + 1].s.md2;
      const size_t ib = lo_down ? im - 1 : im + 1, ia = lo_down ? im + 1 : im - 1;
      const double gap_b = std::fabs(e[im].t - e[ib].t), gap_a = std::fabs(e[im].t - e[ia].t);
      const double dmd2 = std::fabs(e[ib].s.md2 - e[im].s.md2);
      // The vertex of the parabola through the three points: on a grid much coarser than the
      // encounter (a whole HEO segment, thousands of seconds in 101 points, against a rate peak
      // a fraction of a second wide) the two points either side of the smallest MD2 can be
      // nearly equal and both far above the true minimum, which their flatness alone took for
      // resolved: Nc came out exactly 0 where the Coppola window inside it found 1e-3.
      const double t0 = e[im - 1].t, t1 = e[im].t, t2 = e[im + 1].t;
      const double y0 = e[im - 1].s.md2, y1 = e[im].s.md2, y2 = e[im + 1].s.md2;
      double t_v = kNaN, m_v = kNaN;
      if (std::isfinite(y0) && std::isfinite(y1) && std::isfinite(y2)) {
        const double d01 = (y1 - y0) / (t1 - t0), d12 = (y2 - y1) / (t2 - t1);
        const double c = (d12 - d01) / (t2 - t0);  // half the second derivative [1/s^2]
        if (c > 0) {
          const double slope = d01 + c * (t1 - t0);  // at t1 [1/s]
          t_v = t1 - slope / (2 * c);
          m_v = y1 - slope * slope / (4 * c);
        }
      }
      const double y_lo = std::min({y0, y1, y2});
      const bool vertex_below =
          t_v > t0 && t_v < t2 && t_v != t1 && y_lo - m_v > 1e-2 * std::max(1.0, m_v);
      if (vertex_below) {
        // Both the vertex (fast on the near-quadratic MD2 of an encounter) and the bisection
        // towards the lower side (sure progress where MD2 is far from quadratic).
        add.push_back(t_v);
        add.push_back(mid(im, ib));
      } else if (gap_a > 3 * gap_b) {
        add.push_back(mid(im, ia));
      } else if ((dmd2 < 1e-2 || dmd2 < 1e-2 * md2min) && gap_b < 0.1 * (last - first)) {
        done = true;
      } else {
        add.push_back(mid(im, ib));
      }
    } else {
      // Resolve the (at most four highest) local maxima to 20 % of their height, keeping the
      // steps on their two sides within a factor of two of each other.
      std::vector<size_t> peaks;
      for (size_t i = 0; i < n; ++i) {
        const double r = rate(i);
        if (r > 0 && (i == 0 || r > rate(i - 1)) && (i + 1 == n || r > rate(i + 1)))
          peaks.push_back(i);
      }
      std::stable_sort(peaks.begin(), peaks.end(),
                       [&](size_t a, size_t b) { return rate(a) > rate(b); });
      if (peaks.size() > 4) peaks.resize(4);
      for (const size_t k : peaks) {
        const double tol = 0.2 * rate(k);
        if (k > 0 && (rate(k) - rate(k - 1) > tol ||
                      (k + 1 < n && e[k].t - e[k - 1].t >= 2 * (e[k + 1].t - e[k].t))))
          add.push_back(mid(k - 1, k));
        if (k + 1 < n && (rate(k) - rate(k + 1) > tol ||
                          (k > 0 && e[k + 1].t - e[k].t >= 2 * (e[k].t - e[k - 1].t))))
          add.push_back(mid(k, k + 1));
      }
      if (add.empty()) {
        // Split the steps around any point that carries more than 2 % of the trapezoid sum.
        std::vector<double> share(n);
        double sum = 0;
        for (size_t i = 0; i < n; ++i) {
          const double left = i > 0 ? e[i].t - e[i - 1].t : 0;
          const double right = i + 1 < n ? e[i + 1].t - e[i].t : 0;
          share[i] = rate(i) * 0.5 * (left + right);
          sum += share[i];
        }
        for (size_t i = 0; i < n; ++i) {
          if (!(share[i] > 0.02 * sum)) continue;
          if (i == 0) {
            if (first > ta) add.push_back(first - rs.step);
            add.push_back(mid(0, 1));
          } else if (i == n - 1) {
            if (last < tb) add.push_back(last + rs.step);
            add.push_back(mid(n - 2, n - 1));
          } else {
            add.push_back(mid(i - 1, i));
            add.push_back(mid(i, i + 1));
          }
        }
      }
      if (add.empty()) {
        // Steps above the cut no longer than 1/n_span of the span above it (one point more
        // on each side).
        size_t i0 = n, i1 = 0;
        for (size_t i = 0; i < n; ++i) {
          if (rate(i) > cut) {
            i0 = std::min(i0, i);
            i1 = i;
          }
        }
        if (i0 == n) {
          done = true;
        } else {
          if (i0 > 0) --i0;
          if (i1 + 1 < n) ++i1;
          const double dtmax = (e[i1].t - e[i0].t) / rs.n_span;
          for (size_t i = i0; i <= i1; ++i) {
            if (i > 0 && e[i].t - e[i - 1].t > dtmax) add.push_back(mid(i - 1, i));
            if (i + 1 < n && e[i + 1].t - e[i].t > dtmax) add.push_back(mid(i, i + 1));
          }
          if (add.empty()) done = true;
        }
      }
    }
    if (done || !eph.add(add)) break;
    if (++rounds > kMaxRounds) {
      out.finished = false;
      break;
    }
  }
  out.samples = eph.samples();
  out.evaluations = model.evaluations() - evaluations0;
  return out;
}

struct Summary {
  double trapezoid = 0, simpson = 0;  // sums of Ncdot over the grid [-]
  double peak = 0, peak_time = 0;     // largest Ncdot [1/s] and its time [s]
  double md2min = kInf;               // smallest Mahalanobis distance squared [-]
  bool any_converged = false;
  bool converged = false;  // no failed peak-overlap point next to a rate above the cut
};

Summary summarise(const std::vector<Sample>& e, double cut_fraction) {
  Summary s;
  const size_t n = e.size();
  const auto rate = [&](size_t i) { return e[i].s.converged ? e[i].s.value : 0.0; };
  for (const Sample& x : e) {
    if (!x.s.converged) continue;
    s.any_converged = true;
    s.md2min = std::min(s.md2min, x.s.md2);
    if (x.s.value > s.peak) {
      s.peak = x.s.value;
      s.peak_time = x.t;
    }
  }
  for (size_t i = 0; i + 1 < n; ++i)
    s.trapezoid += 0.5 * (rate(i) + rate(i + 1)) * (e[i + 1].t - e[i].t);
  // Non-uniform Simpson on consecutive pairs of steps (exact for quadratics); its difference
  // from the trapezoid sum estimates the latter's error.
  size_t i = 0;
  for (; i + 2 < n; i += 2) {
    const double h0 = e[i + 1].t - e[i].t, h1 = e[i + 2].t - e[i + 1].t;
    s.simpson += (h0 + h1) / 6 *
                 ((2 - h1 / h0) * rate(i) + (h0 + h1) * (h0 + h1) / (h0 * h1) * rate(i + 1) +
                  (2 - h0 / h1) * rate(i + 2));
  }
  if (i + 1 < n) s.simpson += 0.5 * (rate(i) + rate(i + 1)) * (e[i + 1].t - e[i].t);
  s.converged = s.any_converged;
  for (size_t k = 0; k < n && s.converged; ++k) {
    if (!(s.peak > 0 && rate(k) >= s.peak * cut_fraction)) continue;
    if ((k > 0 && !e[k - 1].s.converged) || (k + 1 < n && !e[k + 1].s.converged))
      s.converged = false;
  }
  return s;
}

// ---- set-up ---------------------------------------------------------------------------------

// Mean elements and their covariance (K C K', K = dE/dX) at TCA; with psd, the covariance's
// negative eigenvalues are raised to 0 (CARA's remediate_NPD_TCA_eq_covariances).
std::optional<ObjectModel> object_model(const Vector3d& r, const Vector3d& v, const Matrix6d& c,
                                        double mu, bool psd = false) {
  Vector6d x;
  x << r, v;
  const auto e = equinoctial_from_cartesian(x, mu);
  if (!e) return std::nullopt;
  const PropagatedState p = propagate_equinoctial(*e, 0, mu);
  const Matrix6d k = p.jac.inverse();  // dE/dX at TCA
  ObjectModel o;
  o.e0 = *e;
  // The symmetric part (an input can be slightly asymmetric, as Alfano's case 6 is at 2e-4);
  // formed out of place because Eigen aliases a transpose read while writing.
  const Matrix6d q = k * c * k.transpose();
  o.q = 0.5 * (q + q.transpose());
  if (!o.q.allFinite()) return std::nullopt;
  if (psd) {
    Eigen::SelfAdjointEigenSolver<Matrix6d> es(o.q);
    const Vector6d l = es.eigenvalues().cwiseMax(0.0);
    const Matrix6d r6 = es.eigenvectors() * l.asDiagonal() * es.eigenvectors().transpose();
    o.q = 0.5 * (r6 + r6.transpose());
  }
  return o;
}

double period_of(const Vector3d& r, const Vector3d& v, double mu) {
  const double beta = 2 * mu / r.norm() - v.squaredNorm();
  return beta > 0 ? kTwoPi * mu * std::pow(beta, -1.5) : kInf;
}

// The encounter segment: the maxima of the two-body mean distance that bracket TCA (or the
// Coppola midpoint, whichever is further out), found on a 51-point scan of +-1.1 periods and
// refined by Brent's method (Boost.Math). Falls back to +-half the shorter period.
std::pair<double, double> encounter_segment(const Equinoctial& e1, const Equinoctial& e2, double p1,
                                            double p2, double taum, double mu) {
  const double p0 = std::min(p1, p2);
  const std::pair<double, double> fallback{-0.5 * p0, 0.5 * p0};
  if (!std::isfinite(p0)) return fallback;
  const auto d2 = [&](double t) {
    const Vector6d x1 = propagate_equinoctial(e1, t, mu).x;
    const Vector6d x2 = propagate_equinoctial(e2, t, mu).x;
    return (x2.head<3>() - x1.head<3>()).squaredNorm();
  };
  constexpr int kN = 51;
  const double ts = std::min(1.10 * std::max(p1, p2), 2.20 * p0);
  std::array<double, kN> t{}, y{};
  for (int i = 0; i < kN; ++i) {
    t[i] = -ts + 2 * ts * i / (kN - 1);
    y[i] = d2(t[i]);
  }
  int ia = -1, ib = -1;
  for (int i = 1; i + 1 < kN; ++i) {
    if (!(y[i] > y[i - 1] && y[i] >= y[i + 1])) continue;
    if (t[i] < std::min(0.0, taum)) ia = i;            // the last one before
    if (t[i] > std::max(0.0, taum) && ib < 0) ib = i;  // the first one after
  }
  if (ia < 0 || ib < 0) return fallback;
  // Brent on -d2 between the scan neighbours, to half the mantissa's bits (3e-8 relative: 3 ms
  // for an end a day from TCA, where the golden section stopped at 1 ms; the ends are maxima of
  // the distance, where the collision rate is nil, so neither moves Nc).
  const auto refine = [&](int i) {
    std::uintmax_t iterations = 100;
    return boost::math::tools::brent_find_minima([&](double tt) { return -d2(tt); }, t[i - 1],
                                                 t[i + 1], std::numeric_limits<double>::digits / 2,
                                                 iterations)
        .first;
  };
  return {refine(ia), refine(ib)};
}

PcResult finish(PcResult r) {
  r.log10_pc = r.pc > 0 ? std::log10(r.pc) : (r.pc == 0 ? -kInf : kNaN);
  return r;
}

std::string fmt(const char* f, double a, double b = 0, double c = 0, double d = 0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, f, a, b, c, d);
  return buf;
}

// nc_hall3d with evaluations shared through memo (null: private), seed times added to the
// first grid, and the final grid's times returned in grid_out (when not null).
Hall3dResult run_hall3d(const Vector3d& r1_in, const Vector3d& v1_in, const Matrix6d& c1_in,
                        const Vector3d& r2_in, const Vector3d& v2_in, const Matrix6d& c2_in,
                        double hbr, const Hall3dOptions& opt, NcdotMemo* memo,
                        const std::vector<double>& seed, std::vector<double>* grid_out) {
  Hall3dResult res;
  res.pc.method = "hall3d";
  if (std::isinf(hbr) && hbr > 0) {
    res.pc.pc = res.nc = res.nc_simpson = 1;
    res.pc = finish(res.pc);
    return res;
  }
  if (!(hbr > 0)) {
    // CARA refuses HBR <= 0; no area means no collision.
    if (!(hbr == 0)) res.pc.warnings.push_back("hard-body radius <= 0 (or NaN): Nc = 0");
    res.pc = finish(res.pc);
    return res;
  }

  Vector3d r1 = r1_in, v1 = v1_in, r2 = r2_in, v2 = v2_in;
  Matrix6d c1 = c1_in, c2 = c2_in;
  // The prograde equinoctial set is singular at i = 180 deg: permute the axes (x, y, z) ->
  // (y, z, x) when either orbit is within 1e-6 of it (in 1 + cos i), as CARA does for the
  // Alfano 2009 cases. The permutation belongs to the Lebedev rule's symmetry group, so the
  // quadrature is unchanged.
  const auto near_retrograde = [](const Vector3d& r, const Vector3d& v) {
    const Vector3d h = r.cross(v);
    return 1 + h.z() / h.norm() < 1e-6;
  };
  if (near_retrograde(r1, v1) || near_retrograde(r2, v2)) {
    Matrix3d m;
    m << 0, 1, 0, 0, 0, 1, 1, 0, 0;
    Matrix6d m6 = Matrix6d::Zero();
    m6.topLeftCorner<3, 3>() = m;
    m6.bottomRightCorner<3, 3>() = m;
    r1 = m * r1;
    v1 = m * v1;
    r2 = m * r2;
    v2 = m * v2;
    c1 = m6 * c1 * m6.transpose();
    c2 = m6 * c2 * m6.transpose();
    res.reoriented = true;
  }

  res.coppola =
      coppola_bounds(Vector3d(r2 - r1), Vector3d(v2 - v1), Matrix6d(c1 + c2), hbr, opt.gamma);
  res.period1 = period_of(r1, v1, opt.mu);
  res.period2 = period_of(r2, v2, opt.mu);
  if (!std::isfinite(res.coppola.tau0) || !std::isfinite(res.coppola.tau1)) {
    res.pc.warnings.push_back("3-D Nc: no relative velocity at TCA (unbounded Coppola window)");
  }

  auto o1 = object_model(r1, v1, c1, opt.mu);
  auto o2 = object_model(r2, v2, c2, opt.mu);
  if (!o1 || !o2) {
    res.pc.pc = res.nc = res.nc_simpson = kNaN;
    res.converged = false;
    res.pc.warnings.push_back(
        "3-D Nc: an orbit has no equinoctial elements (unbound, or a covariance that does not "
        "map): no Nc");
    res.pc = finish(res.pc);
    return res;
  }

  // Encounter segment and first window.
  double ta = 0, tb = 0;
  if (opt.tmin_limit && opt.tmax_limit) {
    ta = *opt.tmin_limit;
    tb = *opt.tmax_limit;
  } else {
    std::tie(ta, tb) =
        encounter_segment(o1->e0, o2->e0, res.period1, res.period2, res.coppola.midpoint, opt.mu);
    if (opt.tmin_limit) ta = *opt.tmin_limit;
    if (opt.tmax_limit) tb = *opt.tmax_limit;
  }
  res.tmin_limit = ta;
  res.tmax_limit = tb;
  double w0 = opt.tmin_initial ? (std::isinf(*opt.tmin_initial) ? ta : *opt.tmin_initial)
                               : res.coppola.tau0;
  double w1 = opt.tmax_initial ? (std::isinf(*opt.tmax_initial) ? tb : *opt.tmax_initial)
                               : res.coppola.tau1;
  if (!std::isfinite(w0) || !std::isfinite(w1) || w1 <= ta || w0 >= tb) {
    w0 = ta;
    w1 = tb;
  } else {
    w0 = std::max(w0, ta);
    w1 = std::min(w1, tb);
  }

  RefineSettings rs;
  rs.ta = ta;
  rs.tb = tb;
  rs.neph = std::max(opt.neph, 3);
  rs.step = std::max({0.5 * (w1 - w0), std::fabs(ta) / 83, std::fabs(tb) / 83});
  rs.n_span = std::max(51, static_cast<int>(std::lround((rs.neph - 1) / 2.0)));
  // Negligible rate: the normal density at x = sqrt(2) erfcinv(max(gamma, 1e-6)), 2.5e-6 by
  // default, relative to the peak.
  const double xcut = std::sqrt(2.0) * coppola_alpha(std::max(opt.gamma, 1e-6));
  rs.cut = std::exp(-0.5 * xcut * xcut) / std::sqrt(kTwoPi);
  rs.coppola_start = !opt.tmin_initial || !opt.tmax_initial;
  rs.coppola = res.coppola;

  // A first grid too coarse for the linear encounter (a window given as the whole segment, its
  // points far apart against the Coppola duration) also gets a uniform grid over the Coppola
  // window, so that a wider window never starts blind to the peak a narrower one inside it
  // finds. (Where the uniform grid resolves the Coppola window, as on CARA's Alfano cases, it
  // is left as CARA builds it.)
  std::vector<double> first = seed;
  if (!rs.coppola_start && std::isfinite(res.coppola.tau0) && std::isfinite(res.coppola.tau1) &&
      (w1 - w0) / (rs.neph - 1) > 0.1 * res.coppola.duration) {
    const double k0 = std::max(res.coppola.tau0, w0), k1 = std::min(res.coppola.tau1, w1);
    for (int i = 0; k1 > k0 && i < rs.neph; ++i)
      first.push_back(k0 + (k1 - k0) * i / (rs.neph - 1));
  }

  int evaluations = 0;
  auto model = std::make_unique<Hall3dModel>(*o1, *o2, hbr, opt.fclip, opt.mu, opt.sphere, memo);
  Refined grid = refine_grid(*model, w0, w1, rs, first);
  Summary sum = summarise(grid.samples, rs.cut);

  if (!sum.any_converged) {
    // No peak-overlap point at any time: with a non-positive-definite covariance the
    // conditioned velocities can run away (unbound orbits). Retry once with the equinoctial
    // covariances clipped to positive semi-definite (CARA's remediate_NPD_TCA_eq_covariances).
    const auto p1 = object_model(r1, v1, c1, opt.mu, true);
    const auto p2 = object_model(r2, v2, c2, opt.mu, true);
    if (p1 && p2 && (p1->q != o1->q || p2->q != o2->q)) {
      o1 = p1;
      o2 = p2;
      // A different model: its evaluations are not the memo's.
      evaluations = model->evaluations();
      model = std::make_unique<Hall3dModel>(*o1, *o2, hbr, opt.fclip, opt.mu, opt.sphere);
      grid = refine_grid(*model, w0, w1, rs, first);
      sum = summarise(grid.samples, rs.cut);
      res.pc.covariance_repaired = true;
      res.pc.warnings.push_back(
          "3-D Nc: no peak-overlap point with the covariances as given (not positive "
          "definite); the equinoctial covariances were clipped to positive semi-definite");
    }
  }

  if (rs.coppola_start && sum.any_converged && sum.md2min > kMissedPeakMd2) {
    // Far from the linear TCA a curvilinear encounter can come much closer (low relative
    // velocity): scan the segment's Mahalanobis distance, and if it drops well below the
    // window's, integrate the whole segment instead (what CARA's PcMultiStep does for 3-D Nc).
    double best = kInf, t_best = 0;
    for (int i = 0; i < kSegmentScan; ++i) {
      const double t = ta + (tb - ta) * i / (kSegmentScan - 1);
      const Ncdot s = model->md2_at(t);
      if (s.converged && s.md2 < best) {
        best = s.md2;
        t_best = t;
      }
    }
    if (best < sum.md2min - kMissedPeakMd2) {
      res.pc.warnings.push_back(
          fmt("3-D Nc: the encounter comes closer outside the Coppola window (Mahalanobis "
              "distance squared %.1f at t = %.0f s against %.1f inside): the whole encounter "
              "segment [%.0f s, ",
              best, t_best, sum.md2min, ta) +
          fmt("%.0f s] was integrated", tb));
      RefineSettings full = rs;
      full.coppola_start = false;
      full.step = std::max({0.5 * (tb - ta), std::fabs(ta) / 83, std::fabs(tb) / 83});
      // Starting from the window's points, so the segment keeps the peak the window found.
      std::vector<double> window;
      for (const Sample& x : grid.samples) window.push_back(x.t);
      grid = refine_grid(*model, ta, tb, full, window);
      sum = summarise(grid.samples, rs.cut);
      res.whole_segment = true;
    }
  }

  evaluations += model->evaluations();
  const std::vector<Sample>& e = grid.samples;
  if (grid_out) {
    grid_out->clear();
    for (const Sample& x : e) grid_out->push_back(x.t);
  }
  res.tmin = e.front().t;
  res.tmax = e.back().t;
  res.ephemeris_points = static_cast<int>(e.size());
  res.pc.terms = evaluations;
  res.peak_time = sum.peak_time;
  res.converged = sum.converged && grid.finished;
  if (!res.converged) {
    res.nc = res.nc_simpson = res.pc.pc = kNaN;
    res.pc.warnings.push_back(
        sum.any_converged
            ? "3-D Nc not converged: the peak-overlap search failed next to the collision-rate "
              "peak, or the time refinement did not finish"
            : "3-D Nc not converged: the peak-overlap search failed at every time");
    res.pc = finish(res.pc);
    return res;
  }
  res.nc = sum.trapezoid <= 1e-300 ? 0 : sum.trapezoid;
  res.nc_simpson = sum.simpson <= 1e-300 ? 0 : sum.simpson;
  res.pc.abs_error = std::fabs(res.nc - res.nc_simpson);
  res.pc.pc = std::min(1.0, res.nc);  // quadrature error can push Nc above 1 at large HBR
  res.pc = finish(res.pc);
  return res;
}

}  // namespace

Hall3dResult nc_hall3d(const Vector3d& r1, const Vector3d& v1, const Matrix6d& c1,
                       const Vector3d& r2, const Vector3d& v2, const Matrix6d& c2, double hbr,
                       const Hall3dOptions& opt) {
  return run_hall3d(r1, v1, c1, r2, v2, c2, hbr, opt, nullptr, {}, nullptr);
}

Hall3dResult nc_hall3d(const PcInput& in, const Hall3dOptions& options) {
  return nc_hall3d(in.r1, in.v1, in.c1, in.r2, in.v2, in.c2, in.hbr, options);
}

}  // namespace apsis::compute

// ---- the method interface -----------------------------------------------------------------

#include "compute/pc/pc_methods.h"

namespace apsis::compute {
namespace {
// The method's compute: CARA's window, and the whole encounter segment where the window misses
// part of the encounter.
PcResult hall3d_of_event(const PcInput& in, const PcOptions&) {
  if (!in.has_states) {
    PcResult r;
    r.method = "hall3d";
    r.pc = r.log10_pc = std::numeric_limits<double>::quiet_NaN();
    r.warnings.push_back("3-D Nc needs both objects' states and 6x6 covariances");
    return r;
  }
  // CARA's default window starts on the Coppola bounds of the linear motion. In slow,
  // curved encounters (GEO co-location, leader-follower) the collision rate stays high well
  // outside them: Alfano 2009 case 1 gives 0.150 in that window against 0.218 over the whole
  // encounter segment (CARA's own test widens it by hand to +-6 h for 0.2168; its Monte Carlo
  // finds 0.2169). So the whole segment is summed too, and when the two differ by more than
  // 1 % the whole segment's value is the one reported. The segment's grid starts from the
  // window's final grid, so it keeps the peak the window resolved (a uniform grid over a
  // whole HEO segment has steps of minutes against a peak of a second), and shares its
  // evaluations, so only the times outside the window cost anything.
  NcdotMemo memo;
  std::vector<double> window;
  const Hall3dResult cara =
      run_hall3d(in.r1, in.v1, in.c1, in.r2, in.v2, in.c2, in.hbr, {}, &memo, {}, &window);
  Hall3dOptions whole;
  whole.tmin_initial = -std::numeric_limits<double>::infinity();
  whole.tmax_initial = std::numeric_limits<double>::infinity();
  const Hall3dResult all =
      run_hall3d(in.r1, in.v1, in.c1, in.r2, in.v2, in.c2, in.hbr, whole, &memo, window, nullptr);
  if (std::isfinite(all.nc) && std::isfinite(cara.nc) &&
      std::fabs(all.nc - cara.nc) > 0.01 * std::max(all.nc, cara.nc)) {
    PcResult r = all.pc;
    char buf[240];
    std::snprintf(buf, sizeof buf,
                  "the Coppola window [%.0f, %.0f] s misses part of the encounter: Nc over the "
                  "whole segment [%.0f, %.0f] s reported (CARA's default window gives %.4g)",
                  cara.tmin, cara.tmax, all.tmin, all.tmax, cara.nc);
    r.warnings.push_back(buf);
    return r;
  }
  return cara.pc;
}
}  // namespace

std::unique_ptr<PcMethod> make_hall3d_method() {
  return std::make_unique<FunctionPcMethod>(
      "hall3d",
      "3-D Nc (Hall 2021, as CARA's Pc3D_Hall): two-body motion in equinoctial elements, "
      "collision rate through the hard-body sphere summed over the encounter",
      hall3d_of_event, /*needs_states=*/true);
}

}  // namespace apsis::compute

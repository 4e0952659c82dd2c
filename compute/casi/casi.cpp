#include "compute/casi/casi.h"

#include <Eigen/Cholesky>
#include <cmath>
#include <cstdio>

#include "compute/conjunction/conjunction.h"
#include "compute/conjunction/encounter.h"
#include "compute/core/input_error.h"
#include "compute/frames/rtn.h"
#include "compute/pc/foster.h"
#include "compute/stats/random.h"

namespace apsis::compute {

namespace {
constexpr double kDeg = kPi / 180.0;

// The spec draws of one event: stream `index` of the seed (xoshiro256++ from
// compute/stats/random.h), so event i is the same whatever the family's size; the regime is
// mixed into the seed so that families of different regimes are not drawn from one sequence.
class Draw {
 public:
  Draw(Regime regime, uint64_t seed, uint64_t index)
      : rng_(seed ^ 0xCA51CA51CA51CA51ull ^
                 ((static_cast<uint64_t>(regime) + 1) * 0x9E3779B97F4A7C15ull),
             index) {}
  double uniform(double lo, double hi) { return lo + (hi - lo) * rng_.uniform_open(); }
  double log_uniform(double lo, double hi) { return std::exp(uniform(std::log(lo), std::log(hi))); }
  bool coin() { return rng_.uniform_open() < 0.5; }

 private:
  Xoshiro256pp rng_;
};
}  // namespace

const char* regime_name(Regime r) {
  switch (r) {
    case Regime::leo:
      return "leo";
    case Regime::meo:
      return "meo";
    case Regime::geo:
      return "geo";
    case Regime::heo:
      return "heo";
  }
  return "?";
}

std::optional<Regime> parse_regime(const std::string& s) {
  if (s == "leo") return Regime::leo;
  if (s == "meo") return Regime::meo;
  if (s == "geo") return Regime::geo;
  if (s == "heo" || s == "gto") return Regime::heo;
  return std::nullopt;
}

Matrix6d RtnUncertainty::covariance() const {
  return sigma.asDiagonal() * correlation * sigma.asDiagonal();
}

Matrix6d RtnUncertainty::od_correlation(double rho_r_t, double rho_r_tdot, double rho_t_rdot) {
  Matrix6d c = Matrix6d::Identity();
  c(0, 1) = c(1, 0) = rho_r_t;
  c(0, 4) = c(4, 0) = rho_r_tdot;
  c(1, 3) = c(3, 1) = rho_t_rdot;
  return c;
}

namespace {

// An OD-like uncertainty: position sigmas drawn log-uniform in [lo, hi] per axis (along-track
// the widest), velocity sigmas tied to them by the mean motion n (an along-track error of s is
// a radial velocity error of about n s, a radial one an along-track velocity error of 2 n s),
// correlations of the usual signs; shrunk towards independence until positive definite.
RtnUncertainty draw_uncertainty(Draw& d, double n, double r_lo, double r_hi, double t_lo,
                                double t_hi) {
  RtnUncertainty u;
  const double sr = d.log_uniform(r_lo, r_hi), st = d.log_uniform(t_lo, t_hi);
  const double sn = d.log_uniform(r_lo, r_hi);
  u.sigma << sr, st, sn, n * st, 2 * n * sr, n * sn;
  double rho_rt = d.uniform(-0.5, 0.2), rho_rtd = d.uniform(-0.95, -0.6),
         rho_trd = d.uniform(-0.3, 0.3);
  for (int k = 0; k < 20; ++k) {
    u.correlation = RtnUncertainty::od_correlation(rho_rt, rho_rtd, rho_trd);
    if (Eigen::LLT<Matrix6d>(u.correlation).info() == Eigen::Success) break;
    rho_rt *= 0.9;
    rho_rtd *= 0.9;
    rho_trd *= 0.9;
  }
  return u;
}

double mean_motion(double a) { return std::sqrt(kMuEarth / (a * a * a)); }

}  // namespace

CasiEventSpec draw_event_spec(Regime regime, uint64_t seed, uint64_t index) {
  Draw d(regime, seed, index);
  CasiEventSpec s;
  s.regime = regime;
  char id[32];
  std::snprintf(id, sizeof id, "%s%06llu", regime_name(regime),
                static_cast<unsigned long long>(index));
  s.id = id;
  KeplerElements& k = s.primary;
  k.raan = d.uniform(0, 2 * kPi);
  k.argp = d.uniform(0, 2 * kPi);
  k.nu = d.uniform(0, 2 * kPi);
  double n = 0;
  switch (regime) {
    case Regime::leo:
      k.a = kEarthRadius + d.uniform(300e3, 2000e3);
      k.e = d.uniform(0, 0.01);
      k.i = (d.coin() ? d.uniform(96, 100) : d.uniform(0, 180)) * kDeg;
      s.crossing_angle_rad = d.uniform(10, 175) * kDeg;
      s.miss_m = d.log_uniform(20, 3000);
      n = mean_motion(k.a);
      s.primary_uncertainty = draw_uncertainty(d, n, 3, 30, 20, 400);
      s.secondary_uncertainty = draw_uncertainty(d, n, 15, 150, 100, 4000);
      s.hbr_m = d.uniform(5, 25);
      break;
    case Regime::meo:
      k.a = kEarthRadius + 20200e3 + d.uniform(-300e3, 300e3);
      k.e = d.uniform(0, 0.02);
      k.i = d.uniform(50, 65) * kDeg;
      s.crossing_angle_rad = d.uniform(5, 120) * kDeg;
      s.miss_m = d.log_uniform(50, 5000);
      n = mean_motion(k.a);
      s.primary_uncertainty = draw_uncertainty(d, n, 2, 10, 5, 50);
      s.secondary_uncertainty = draw_uncertainty(d, n, 50, 500, 200, 5000);
      s.hbr_m = d.uniform(5, 20);
      break;
    case Regime::geo:
      k.a = 42164137.0 + d.uniform(-30e3, 30e3);
      k.e = d.uniform(0, 5e-4);
      k.i = d.uniform(0, 1.0) * kDeg;
      // GEO encounters are slow: the relative speed comes from inclination and drift.
      s.relative_speed_mps = d.log_uniform(5, 500);
      s.miss_m = d.log_uniform(100, 10000);
      n = mean_motion(k.a);
      s.primary_uncertainty = draw_uncertainty(d, n, 10, 100, 50, 1000);
      s.secondary_uncertainty = draw_uncertainty(d, n, 100, 1000, 500, 10000);
      s.hbr_m = d.uniform(10, 40);
      break;
    case Regime::heo:
      if (d.coin()) {  // GTO: perigee 200-600 km, apogee at GEO
        const double rp = kEarthRadius + d.uniform(200e3, 600e3), ra = 42164137.0;
        k.a = 0.5 * (rp + ra);
        k.e = (ra - rp) / (ra + rp);
        k.i = d.uniform(6, 28) * kDeg;
      } else {  // Molniya
        const double rp = kEarthRadius + d.uniform(500e3, 1500e3), ra = kEarthRadius + 39700e3;
        k.a = 0.5 * (rp + ra);
        k.e = (ra - rp) / (ra + rp);
        k.i = 63.4 * kDeg;
      }
      // Encounters near perigee, where LEO traffic is (|nu| < 40 deg).
      k.nu = d.uniform(-40, 40) * kDeg;
      s.crossing_angle_rad = d.uniform(10, 170) * kDeg;
      s.miss_m = d.log_uniform(50, 5000);
      n = mean_motion(k.a);
      s.primary_uncertainty = draw_uncertainty(d, n, 10, 100, 100, 3000);
      s.secondary_uncertainty =
          draw_uncertainty(d, mean_motion(kEarthRadius + 800e3), 15, 150, 100, 4000);
      s.hbr_m = d.uniform(5, 25);
      break;
  }
  s.miss_angle_rad = d.uniform(0, 2 * kPi);
  // TCA within 2027 at a whole millisecond.
  const double day = std::floor(d.uniform(0, 365));
  const double sec = std::floor(d.uniform(0, 86400) * 1000) / 1000;
  s.tca = parse_epoch("2027-01-01T00:00:00")->plus(day * 86400 + sec);
  return s;
}

Cdm make_casi_cdm(const CasiEventSpec& s, double lead_s) {
  if (!(s.primary.a > 0) || !(s.primary.e >= 0 && s.primary.e < 1)) {
    throw InputError("casi: the primary's elements are not a bound orbit (a > 0, 0 <= e < 1)");
  }
  if (!(s.miss_m >= 0) || !(s.hbr_m >= 0)) {
    throw InputError("casi: miss distance and hard-body radius must be >= 0 [m]");
  }
  const CartesianState p = cartesian_from_elements(s.primary);
  const Matrix3d rtn = rtn_to_inertial(p.r, p.v);
  const Vector3d R = rtn.col(0);
  // The secondary's velocity.
  Vector3d v2;
  if (s.secondary) {
    v2 = cartesian_from_elements(*s.secondary).v;
  } else {
    // Near-circular secondary at the primary's radius, its horizontal velocity turned by the
    // crossing angle about the local vertical.
    const double v2mag = std::sqrt(kMuEarth / p.r.norm());
    const Vector3d horizontal = (p.v - p.v.dot(R) * R).normalized();
    const Vector3d side = R.cross(horizontal);
    double phi = s.crossing_angle_rad;
    if (s.relative_speed_mps) {
      // |v1 - v2|^2 = |v1|^2 + v2^2 - 2 v2 (v1 . horizontal) cos(phi).
      const double vh = p.v.dot(horizontal);
      const double c = (p.v.squaredNorm() + v2mag * v2mag - std::pow(*s.relative_speed_mps, 2)) /
                       (2 * v2mag * vh);
      if (!(std::fabs(c) <= 1)) {
        throw InputError("casi: a relative speed of " + std::to_string(*s.relative_speed_mps) +
                         " m/s cannot be reached by a circular secondary at this radius");
      }
      phi = std::acos(c);
    }
    v2 = v2mag * (std::cos(phi) * horizontal + std::sin(phi) * side);
  }
  const Vector3d vrel = v2 - p.v;
  if (!(vrel.norm() > 1e-3)) throw InputError("casi: the relative velocity is zero");
  // The miss, in the encounter plane make_encounter uses: y the projected radial, x = y x z.
  const Vector3d z = vrel.normalized();
  const Vector3d y = (R - R.dot(z) * z).normalized();
  const Vector3d x = y.cross(z);
  const Vector3d e = std::cos(s.miss_angle_rad) * x + std::sin(s.miss_angle_rad) * y;
  CartesianState sec{p.r + s.miss_m * e, v2};

  for (const RtnUncertainty* u : {&s.primary_uncertainty, &s.secondary_uncertainty}) {
    if (Eigen::LLT<Matrix6d>(u->covariance()).info() != Eigen::Success) {
      throw InputError(
          "casi: an RTN covariance (sigmas and correlations) is not positive definite");
    }
  }

  Cdm cdm;
  cdm.ccsds_cdm_vers = "1.0";
  cdm.creation_date = s.tca.plus(-lead_s);
  cdm.originator = "APSIS CASI";
  cdm.message_for = "CASI " + s.id + " PRIMARY";
  cdm.message_id = "CASI_" + s.id;
  cdm.header_comments.push_back({"Simulated by apsis casi (regime " +
                                     std::string(regime_name(s.regime)) +
                                     "): not a real conjunction",
                                 0});
  cdm.tca = s.tca;
  const Vector3d dr = sec.r - p.r, dv = sec.v - p.v;
  cdm.miss_distance = dr.norm();
  cdm.relative_speed = dv.norm();
  cdm.relative_position_rtn = rtn.transpose() * dr;
  cdm.relative_velocity_rtn = rtn.transpose() * dv;
  cdm.hbr_comment_m = s.hbr_m;
  auto object = [&](int k, const CartesianState& st, const RtnUncertainty& u) {
    CdmObject o;
    o.object = k == 0 ? "OBJECT1" : "OBJECT2";
    o.object_designator = (k == 0 ? "P" : "S") + s.id;
    o.catalog_name = "CASI";
    o.object_name = "CASI " + s.id + (k == 0 ? " PRIMARY" : " SECONDARY");
    o.international_designator = "CASI-" + s.id + (k == 0 ? "A" : "B");
    o.object_type = k == 0 ? "PAYLOAD" : "DEBRIS";
    o.ephemeris_name = "NONE";
    o.covariance_method = "CALCULATED";
    o.maneuverable = k == 0 ? "YES" : "NO";
    o.ref_frame = "EME2000";
    o.r = st.r;
    o.v = st.v;
    o.cov_rtn.topLeftCorner<6, 6>() = u.covariance();
    return o;
  };
  cdm.objects[0] = object(0, p, s.primary_uncertainty);
  cdm.objects[1] = object(1, sec, s.secondary_uncertainty);
  // The Pc the "originator" states: apsis's own 2-D Pc of the exact event.
  const Conjunction c = conjunction_from_cdm(cdm);
  cdm.collision_probability = pc_foster(make_encounter(c).plane, s.hbr_m).pc;
  cdm.collision_probability_method = "FOSTER-1992";
  return cdm;
}

}  // namespace apsis::compute

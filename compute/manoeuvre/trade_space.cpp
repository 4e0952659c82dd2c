// compute/manoeuvre/trade_space.cpp: see trade_space.h. The grid is linear in the burn (one STM
// per lead time); nodes whose TCA moves far enough for the linear relative motion to be off by
// more than a metre are recomputed on the propagated states.
#include "compute/manoeuvre/trade_space.h"

#include <algorithm>
#include <boost/math/special_functions/bessel.hpp>
#include <boost/math/tools/roots.hpp>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "compute/core/input_error.h"
#include "compute/core/number_format.h"
#include "compute/frames/rtn.h"
#include "compute/pc/foster.h"
#include "compute/pc/plausibility.h"
#include "compute/propagate/two_body.h"
#include "compute/scaling/scaled_encounter.h"

namespace apsis::compute {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nullptr; }

// log F(rho) for F(rho) = 2 I1(rho) / rho, the mean of exp(g.x) over a disk of radius R with
// rho = R |g| (exact for the uniform disk), tabulated on [0, 64] in steps of 1/64 from
// Boost.Math's Bessel function: bounds from below and above by the neighbouring nodes (F rises
// with rho); beyond the table I1 < e^rho / sqrt(2 pi rho) and, there, > (1 - 1/rho) of it.
class LogDiskMean {
 public:
  static const LogDiskMean& get() {
    static const LogDiskMean t;
    return t;
  }
  void bounds(double rho, double& lo, double& hi) const {
    if (rho < kMax) {
      const double x = rho * kPerUnit;
      const size_t i = static_cast<size_t>(x);
      lo = table_[i];
      hi = table_[std::min(i + 1, table_.size() - 1)];
      return;
    }
    const double asym = rho - 0.5 * std::log(2 * M_PI * rho) + std::log(2 / rho);
    hi = asym;
    lo = asym + std::log1p(-1 / rho);
  }

 private:
  static constexpr double kMax = 64, kPerUnit = 64;
  LogDiskMean() {
    for (int i = 0; i <= static_cast<int>(kMax * kPerUnit); ++i) {
      const double rho = i / kPerUnit;
      table_.push_back(rho == 0 ? 0.0 : std::log(2 * boost::math::cyl_bessel_i(1, rho) / rho));
    }
  }
  std::vector<double> table_;
};

// The box of sigma factors sampled on a log grid, and the maximum of Pc(b, A, R) over its nodes.
// Each node is bounded without integrating: with W = A^-1 and N0 the density at the disk's
// centre, the density over the disk is N0 exp(x'W b - x'Wx / 2), so
//   pi R^2 N0 F(R |W b|) exp(-R^2 lambda_max(W) / 2) <= Pc <= pi R^2 N0 F(R |W b|),
// bounds a factor exp(R^2 / (2 sigma_min^2)) apart. The maximum is then exact (foster) at the
// nodes whose upper bound reaches the best lower bound, usually one to a few of the 310.
struct BoxNode {
  Matrix2d cov = Matrix2d::Zero();
  Matrix2d inverse = Matrix2d::Zero();
  double log_scale = 0;  // log(R^2 / (2 sqrt(det A))) [-]
  double penalty = 0;    // R^2 lambda_max(W) / 2 [-]
  bool bounded = false;  // a positive-definite covariance (else always integrated)
};

class BoxMaximiser {
 public:
  BoxMaximiser(const Matrix2d& ap, const Matrix2d& as, double hbr,
               const std::optional<RealisticBox>& box, int n_kp, int n_ks)
      : hbr_(hbr), disk_(LogDiskMean::get()) {
    std::vector<double> kp{1}, ks{1};
    if (box) {
      kp = log_grid(box->kp_lo, box->kp_hi, n_kp);
      ks = log_grid(box->ks_lo, box->ks_hi, n_ks);
    }
    for (double p : kp) {
      for (double s : ks) nodes_.push_back(prepare(p, s, ap, as));
    }
    upper_.resize(nodes_.size());
    order_.resize(nodes_.size());
  }

  // Max over the nodes of Pc(b, A_node, R).
  double maximum(const Vector2d& b) {
    const double inf = std::numeric_limits<double>::infinity();
    double best_lower = -inf;
    for (size_t q = 0; q < nodes_.size(); ++q) {
      const BoxNode& n = nodes_[q];
      if (!n.bounded || !(hbr_ > 0)) {
        upper_[q] = inf;
        continue;
      }
      const Vector2d g = n.inverse * b;
      const double m2 = std::max(0.0, b.dot(g));
      double lo = 0, hi = 0;
      disk_.bounds(hbr_ * g.norm(), lo, hi);
      const double base = n.log_scale - 0.5 * m2;
      upper_[q] = base + hi;
      best_lower = std::max(best_lower, base + lo - n.penalty);
    }
    // Integrate the candidates, highest bound first, until no bound can beat the best value.
    size_t count = 0;
    for (size_t q = 0; q < nodes_.size(); ++q) {
      if (upper_[q] >= best_lower) order_[count++] = q;
    }
    std::sort(order_.begin(), order_.begin() + count,
              [&](size_t x, size_t y) { return upper_[x] > upper_[y]; });
    double best = -1, log_best = -inf;
    for (size_t k = 0; k < count; ++k) {
      const size_t q = order_[k];
      if (upper_[q] < log_best) break;
      const PcResult r = exact(b, q);
      if (r.pc > best || (best == 0 && r.log10_pc * M_LN10 > log_best)) {
        best = r.pc;
        log_best = r.log10_pc * M_LN10;
      }
    }
    return std::max(best, 0.0);
  }

 private:
  static std::vector<double> log_grid(double lo, double hi, int n) {
    std::vector<double> v;
    if (!(hi > lo) || n < 2) return {lo};
    for (int i = 0; i < n; ++i) v.push_back(lo * std::pow(hi / lo, double(i) / (n - 1)));
    return v;
  }
  BoxNode prepare(double kp, double ks, const Matrix2d& ap, const Matrix2d& as) const {
    BoxNode n;
    n.cov = kp * kp * ap + ks * ks * as;
    const Eigen::SelfAdjointEigenSolver<Matrix2d> es(n.cov);
    const double lmin = es.eigenvalues()(0), lmax = es.eigenvalues()(1);
    // Foster repairs a covariance that is not positive definite; such a node is integrated.
    n.bounded = lmin > 1e-12 * lmax && lmin > 0;
    if (!n.bounded) return n;
    const Matrix2d v = es.eigenvectors();
    n.inverse = v * Eigen::Vector2d(1 / lmin, 1 / lmax).asDiagonal() * v.transpose();
    n.log_scale = std::log(hbr_ * hbr_ / 2) - 0.5 * std::log(lmin * lmax);
    n.penalty = hbr_ * hbr_ / (2 * lmin);
    return n;
  }
  PcResult exact(const Vector2d& b, size_t q) const {
    EncounterPlane p;
    p.miss = b;
    p.cov = nodes_[q].cov;
    return pc_foster(p, hbr_);
  }

  double hbr_;
  const LogDiskMean& disk_;
  std::vector<BoxNode> nodes_;
  std::vector<double> upper_;
  std::vector<size_t> order_;
};

// For the best direction: the unit u maximising (b - s G u)' W (b - s G u), s = |dv| > 0. With
// H = G'WG and g = G'Wb the objective is s^2 u'Hu - 2 s g'u + b'Wb; the maximiser solves
// (s^2 H - lambda I) u = s g with lambda >= s^2 h_max (the trust-region secular equation), or,
// when g has no part along H's top eigenvector (the hard case), lies along that eigenvector.
Vector3d best_direction(const Matrix3d& h, const Vector3d& g, double s) {
  const Eigen::SelfAdjointEigenSolver<Matrix3d> es(h);
  const Vector3d eig = es.eigenvalues() * s * s;  // ascending
  const Vector3d gam = es.eigenvectors().transpose() * g * s;
  const double top = eig(2);
  auto norm2 = [&](double lambda) {
    double sum = 0;
    for (int i = 0; i < 3; ++i) sum += gam(i) * gam(i) / ((lambda - eig(i)) * (lambda - eig(i)));
    return sum;
  };
  const double gnorm = gam.norm();
  Vector3d u_eig;
  if (gnorm == 0) return es.eigenvectors().col(2);
  double lo = top, hi = top + gnorm;  // at hi, |u| <= |s g| / (hi - top) = 1
  const double tiny = 1e-14 * std::max(std::abs(top), gnorm);
  if (norm2(lo + tiny) <= 1) {
    // Hard case: u = -(rest) + t v_top, with |u| = 1.
    for (int i = 0; i < 2; ++i) {
      const double d = top - eig(i);
      u_eig(i) = d > 0 ? -gam(i) / d : 0;
    }
    u_eig(2) = std::sqrt(std::max(0.0, 1 - u_eig(0) * u_eig(0) - u_eig(1) * u_eig(1)));
  } else {
    lo += tiny;
    for (int it = 0; it < 200 && hi - lo > 1e-15 * hi; ++it) {
      const double mid = 0.5 * (lo + hi);
      (norm2(mid) > 1 ? lo : hi) = mid;
    }
    const double lambda = 0.5 * (lo + hi);
    for (int i = 0; i < 3; ++i) u_eig(i) = -gam(i) / (lambda - eig(i));
    u_eig.normalize();
  }
  return es.eigenvectors() * u_eig;
}

// The event's geometry held for the grid.
struct EventGeometry {
  CartesianState primary, secondary;                            // at the CDM's TCA
  Matrix3d cov_p = Matrix3d::Zero(), cov_s = Matrix3d::Zero();  // inertial position [m^2]
  ScaledEncounter enc;
  Vector3d r_rel = Vector3d::Zero(), v_rel = Vector3d::Zero();  // secondary minus primary
};

EventGeometry geometry_of(const Conjunction& c) {
  EventGeometry g;
  g.primary = {c.primary.r_eci, c.primary.v_eci};
  g.secondary = {c.secondary.r_eci, c.secondary.v_eci};
  g.cov_p = c.primary.cov_eci.topLeftCorner<3, 3>();
  g.cov_s = c.secondary.cov_eci.topLeftCorner<3, 3>();
  g.enc = make_scaled_encounter(c);
  g.r_rel = g.secondary.r - g.primary.r;
  g.v_rel = g.secondary.v - g.primary.v;
  return g;
}

// One lead time's linear map of the burn: plane displacement G = P Phi_rv M per unit RTN dv, and
// the inertial position and velocity changes at TCA.
struct LeadMap {
  double lead_s = 0;
  CartesianState at_burn;
  Matrix3d rtn_to_eci = Matrix3d::Identity();
  Matrix3d phi_rv = Matrix3d::Zero(), phi_vv = Matrix3d::Zero();
  Eigen::Matrix<double, 2, 3> g = Eigen::Matrix<double, 2, 3>::Zero();
};

std::vector<LeadMap> lead_maps(const EventGeometry& geo, const std::vector<double>& leads,
                               const PropagationOptions& prop) {
  const std::vector<BurnPoint> bps = burn_points(geo.primary, leads, prop);
  std::vector<LeadMap> maps;
  for (const BurnPoint& bp : bps) {
    LeadMap m;
    m.lead_s = bp.lead_s;
    m.at_burn = bp.state_at_burn;
    m.rtn_to_eci = rtn_to_inertial(bp.state_at_burn.r, bp.state_at_burn.v);
    m.phi_rv = bp.stm_to_epoch.block<3, 3>(0, 3);
    m.phi_vv = bp.stm_to_epoch.block<3, 3>(3, 3);
    m.g = geo.enc.axes * m.phi_rv * m.rtn_to_eci;
    maps.push_back(m);
  }
  return maps;
}

// The linear relative motion's error after a TCA shift dt: the relative acceleration is the
// gravity gradient, at most about 3 n^2 |r| (n the mean motion); over the shift |r| grows by up
// to |v| dt, so the position error is about 3/2 n^2 (|r| + |v| |dt| / 3) dt^2 [m].
double linear_error_m(double n, double r_rel, double v_rel, double dt) {
  return 1.5 * n * n * (r_rel + v_rel * std::abs(dt) / 3) * dt * dt;
}

// The refined TCA of the manoeuvred primary against the secondary: the root of f = r.v near t0
// (s after the CDM's TCA) by Newton's method on the propagated states. f' = |v|^2 + r.a, and on
// slow encounters r.a (the gravity gradient) is as large as |v|^2, so f' is taken by central
// differences (h = 0.5 s) rather than as |v|^2; the steps are capped at a tenth of an orbit.
struct RefinedApproach {
  double t = 0;  // [s] after the CDM's TCA
  CartesianState primary, secondary;
};
RefinedApproach refine_tca(const CartesianState& primary_after_burn, double lead_s,
                           const CartesianState& secondary_at_tca, double t0, double period_s,
                           const PropagationOptions& prop) {
  // Both orbits are carried to t0 once; the iterations propagate from there by the short steps
  // of the search.
  const CartesianState p_ref = propagate(primary_after_burn, lead_s + t0, prop);
  const CartesianState s_ref = propagate(secondary_at_tca, t0, prop);
  auto f = [&](double t) {
    const CartesianState p = propagate(p_ref, t - t0, prop);
    const CartesianState s = propagate(s_ref, t - t0, prop);
    return (s.r - p.r).dot(s.v - p.v);
  };
  RefinedApproach a;
  a.t = t0;
  const double h = 0.5, cap = 0.1 * period_s;
  for (int it = 0; it < 60; ++it) {
    const double fp = (f(a.t + h) - f(a.t - h)) / (2 * h);
    const double value = f(a.t);
    if (!(fp > 0)) break;  // not near a minimum of the range: keep the last estimate
    const double step = std::clamp(-value / fp, -cap, cap);
    a.t += step;
    if (std::abs(step) < 1e-5) break;
  }
  a.primary = propagate(p_ref, a.t - t0, prop);
  a.secondary = propagate(s_ref, a.t - t0, prop);
  return a;
}

// The grid's dynamics for the propagations that are not linear (refined TCA, re-screen): the CW
// model has no absolute orbit, so those use two-body.
PropagationOptions absolute_model(const PropagationOptions& p) {
  PropagationOptions q = p;
  if (q.model == DynamicsModel::cw) q.model = DynamicsModel::two_body;
  return q;
}

std::string format_dv(const Vector3d& dv_rtn) {
  const double mag = dv_rtn.norm();
  std::string dir;
  const Vector3d u = mag > 0 ? Vector3d(dv_rtn / mag) : Vector3d::Zero();
  const char* names[3] = {"R", "T", "N"};
  for (int i = 0; i < 3; ++i) {
    if (std::abs(std::abs(u(i)) - 1) < 1e-9)
      dir = std::string(u(i) > 0 ? "+" : kMinusSign) + names[i];
  }
  if (dir.empty()) {
    dir = "RTN (" + fixed(u(0), 2) + ", " + fixed(u(1), 2) + ", " + fixed(u(2), 2) + ")";
  }
  return fixed(mag * 1e3, mag * 1e3 < 10 ? 2 : 1) + " mm/s " + dir;
}

}  // namespace

BurnDirection parse_burn_direction(std::string_view text) {
  BurnDirection d;
  std::string t(text);
  std::string up = t;
  for (char& ch : up) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
  if (up == "T" || up == "R" || up == "N") {
    d.rtn = up == "R" ? Vector3d::UnitX() : up == "T" ? Vector3d::UnitY() : Vector3d::UnitZ();
    d.label = up;
    return d;
  }
  if (up == "BEST") {
    d.kind = BurnDirection::Kind::best;
    d.label = "best";
    return d;
  }
  Vector3d v;
  char c1 = 0, c2 = 0;
  int used = 0;
  if (std::sscanf(t.c_str(), "%lf %c %lf %c %lf%n", &v(0), &c1, &v(1), &c2, &v(2), &used) == 5 &&
      c1 == ',' && c2 == ',' && used == static_cast<int>(t.size()) && v.allFinite() &&
      v.norm() > 0) {
    d.rtn = v.normalized();
    d.label = t;
    return d;
  }
  throw InputError("", 0, "--direction",
                   "'" + t + "' is not a burn direction: give T, R, N, best or x,y,z (RTN)");
}

Matrix3d execution_covariance(const Vector3d& dv, const ExecutionError& e) {
  const double mag = dv.norm();
  if (mag == 0) return Matrix3d::Zero();
  const Vector3d u = dv / mag;
  const double s_mag = e.magnitude_fraction * mag, s_point = e.pointing_rad * mag;
  return s_mag * s_mag * u * u.transpose() +
         s_point * s_point * (Matrix3d::Identity() - u * u.transpose());
}

std::vector<double> default_lead_grid(const Conjunction& event, int n) {
  const CartesianState s{event.primary.r_eci, event.primary.v_eci};
  const double period = orbital_period(s);
  double hi = 5 * period;
  const double available = event.tca.seconds_since(event.creation_date);
  // A second inside the CDM's creation, so that rounding never puts the first burn before it.
  if (available > 1) hi = std::min(hi, available - 1.0);
  double lo = std::min(0.25 * period, 0.5 * hi);
  std::vector<double> v;
  for (int i = 0; i < n; ++i) v.push_back(lo + (hi - lo) * i / std::max(1, n - 1));
  return v;
}

std::vector<double> default_dv_grid(double max_dv, int n_per_sign) {
  std::vector<double> mags;
  const double lo = 1e-4;  // 0.1 mm/s
  for (int i = 0; i < n_per_sign; ++i) {
    mags.push_back(lo * std::pow(max_dv / lo, double(i) / std::max(1, n_per_sign - 1)));
  }
  std::vector<double> v;
  for (auto it = mags.rbegin(); it != mags.rend(); ++it) v.push_back(-*it);
  for (double m : mags) v.push_back(m);
  return v;
}

TradeSpace manoeuvre_trade_space(const Conjunction& event, const TradeSpaceOptions& opt) {
  if (opt.lead_s.empty()) throw InputError("", 0, "--lead", "the lead-time grid is empty");
  if (opt.dv_mps.empty()) throw InputError("", 0, "--dv", "the delta-v grid is empty");
  for (double l : opt.lead_s) {
    if (!(std::isfinite(l) && l > 0)) {
      throw InputError("", 0, "--lead", "lead time " + format_number(l) + " s: must be > 0");
    }
    const Epoch burn = event.tca.plus(-l);
    if (burn.seconds_since(event.creation_date) < -1e-3) {  // 1 ms for rounding
      throw InputError(event.source, 0, "CREATION_DATE",
                       "a lead time of " + fixed(l / 3600, 2) + " h puts the burn at " +
                           burn.iso(0) + " UTC, before the CDM was created (" +
                           event.creation_date.iso(0) + "): beyond what this CDM can predict");
    }
  }
  for (double v : opt.dv_mps) {
    if (!(std::isfinite(v) && v != 0)) {
      throw InputError("", 0, "--dv", "delta-v " + format_number(v) + " m/s: must be non-zero");
    }
  }
  if (!(opt.t_post > 0 && opt.t_post < 1)) {
    throw InputError("", 0, "--post", "the post-burn threshold must lie in (0, 1)");
  }
  if (!(opt.max_dv_mps > 0)) throw InputError("", 0, "--max-dv", "must be > 0 m/s");
  if (opt.box && !(opt.box->kp_lo > 0 && opt.box->kp_hi >= opt.box->kp_lo && opt.box->ks_lo > 0 &&
                   opt.box->ks_hi >= opt.box->ks_lo)) {
    throw InputError("", 0, "--box", "a box needs 0 < lo <= hi on both axes");
  }
  if (opt.box_nodes_kp < 2 || opt.box_nodes_kp > 64 || opt.box_nodes_ks < 2 ||
      opt.box_nodes_ks > 64) {
    throw InputError("", 0, "box nodes", "between 2 and 64 box nodes a side");
  }

  const EventGeometry geo = geometry_of(event);
  const CartesianState& p0 = geo.primary;
  const double ecc = eccentricity(p0);
  if (opt.propagation.model == DynamicsModel::cw && ecc > kCwMaxEccentricity) {
    throw InputError(event.source, 0, "--model",
                     "Clohessy-Wiltshire needs a near-circular primary (e <= 0.01); this "
                     "primary's eccentricity is " +
                         fixed(ecc, 4) + ": use two-body or j2");
  }

  TradeSpace t;
  t.lead_s = opt.lead_s;
  t.model = std::string(dynamics_model_name(opt.propagation.model));
  t.direction = opt.direction.label;
  t.period_s = orbital_period(p0);
  t.t_post = opt.t_post;
  t.max_dv_mps = opt.max_dv_mps;
  t.box = opt.box;
  t.box_source = opt.box ? opt.box_source : "";
  const bool best = opt.direction.kind == BurnDirection::Kind::best;
  if (best) {
    // The best direction is chosen per node, so the sign of dv carries no meaning: magnitudes.
    std::vector<double> mags;
    for (double v : opt.dv_mps) mags.push_back(std::abs(v));
    std::sort(mags.begin(), mags.end());
    mags.erase(std::unique(mags.begin(), mags.end()), mags.end());
    t.dv_mps = mags;
  } else {
    t.dv_mps = opt.dv_mps;
  }
  if (!opt.box) {
    t.warnings.push_back(
        "no realistic box of covariance scale factors (no CDM history, no CSCALE_FACTOR_MIN/MAX, "
        "no --box): Pc′ box is the post-burn Pc at nominal covariances");
  }

  const PropagationOptions absolute = absolute_model(opt.propagation);
  const std::vector<LeadMap> maps = lead_maps(geo, t.lead_s, opt.propagation);
  const ScaledEncounter& enc = geo.enc;
  const Matrix2d a_nominal = enc.cov_primary + enc.cov_secondary;
  const Matrix2d w = a_nominal.inverse();
  const double n_mean = 2 * M_PI / t.period_s;

  BoxMaximiser box_nominal(enc.cov_primary, enc.cov_secondary, enc.hbr, opt.box, opt.box_nodes_kp,
                           opt.box_nodes_ks);
  t.nominal_pc = scaled_pc(enc, 1, 1).pc;
  t.nominal_pc_box = box_nominal.maximum(enc.miss);

  // The --also events: their geometry, and the linear maps of the same burns (same epochs).
  struct Also {
    EventGeometry geo;
    std::vector<LeadMap> maps;  // by grid lead; lead_s <= 0 (burn after its TCA) left empty
    std::vector<int> map_of_lead;
    std::unique_ptr<BoxMaximiser> box;
    double nominal_box = 0;
  };
  std::vector<Also> also;
  for (const Conjunction& other : opt.also) {
    if (other.primary.designator != event.primary.designator) {
      throw InputError(other.source, 0, "OBJECT_DESIGNATOR",
                       "--also event's primary " + other.primary.designator +
                           " is not this event's primary " + event.primary.designator);
    }
    Also a;
    a.geo = geometry_of(other);
    std::vector<double> leads;
    for (double l : t.lead_s) {
      const double lj = l + other.tca.seconds_since(event.tca);
      a.map_of_lead.push_back(lj > 0 ? static_cast<int>(leads.size()) : -1);
      if (lj > 0) leads.push_back(lj);
    }
    if (!leads.empty()) a.maps = lead_maps(a.geo, leads, absolute);
    a.box =
        std::make_unique<BoxMaximiser>(a.geo.enc.cov_primary, a.geo.enc.cov_secondary,
                                       a.geo.enc.hbr, opt.box, opt.box_nodes_kp, opt.box_nodes_ks);
    a.nominal_box = a.box->maximum(a.geo.enc.miss);
    t.also_events.push_back(other.secondary.name);
    also.push_back(std::move(a));
  }

  const size_t nl = t.lead_s.size(), nd = t.dv_mps.size(), nn = nl * nd;
  t.pc.assign(nn, kNaN);
  t.pc_box.assign(nn, kNaN);
  t.miss_m.assign(nn, kNaN);
  t.mahalanobis.assign(nn, kNaN);
  t.plausibility.assign(nn, kNaN);
  t.tca_shift_s.assign(nn, kNaN);
  t.geometry_changed.assign(nn, 0);
  t.dv_rtn.assign(nn, Vector3d::Zero());
  if (!also.empty()) t.pc_combined.assign(nn, kNaN);
  const Matrix6d& cov6_p = event.primary.cov_eci;
  const Matrix6d& cov6_s = event.secondary.cov_eci;

  for (size_t il = 0; il < nl; ++il) {
    const LeadMap& m = maps[il];
    const Matrix3d h = m.g.transpose() * w * m.g;
    const Vector3d gw = m.g.transpose() * w * enc.miss;
    for (size_t id = 0; id < nd; ++id) {
      const size_t i = t.index(il, id);
      const double dv = t.dv_mps[id];
      const Vector3d dv_rtn =
          best ? Vector3d(dv * best_direction(h, gw, dv)) : Vector3d(dv * opt.direction.rtn);
      t.dv_rtn[i] = dv_rtn;
      const Vector3d dv_eci = m.rtn_to_eci * dv_rtn;
      const Vector3d dr = m.phi_rv * dv_eci, dvel = m.phi_vv * dv_eci;
      const Vector3d r1 = geo.r_rel - dr, v1 = geo.v_rel - dvel;
      const double shift = -r1.dot(v1) / v1.squaredNorm();
      Vector2d b = enc.miss - m.g * dv_rtn;
      Matrix2d ap = enc.cov_primary;
      Matrix3d exec_cov = Matrix3d::Zero();
      if (opt.execution_error) {
        exec_cov = m.phi_rv * m.rtn_to_eci * execution_covariance(dv_rtn, *opt.execution_error) *
                   m.rtn_to_eci.transpose() * m.phi_rv.transpose();
        ap += enc.axes * exec_cov * enc.axes.transpose();
      }
      ScaledEncounter e = enc;
      e.miss = b;
      e.cov_primary = ap;
      double tca_shift = shift;
      if (linear_error_m(n_mean, r1.norm(), v1.norm(), shift) > opt.tca_refine_error_m) {
        // The linear relative motion is off by more than a metre at the new TCA: find it on the
        // propagated states and build the encounter there.
        CartesianState after = m.at_burn;
        after.v += dv_eci;
        const RefinedApproach ra =
            refine_tca(after, m.lead_s, geo.secondary, shift, t.period_s, absolute);
        tca_shift = ra.t;
        const StateWithStm sp = propagate_with_stm(geo.primary, ra.t, absolute);
        const StateWithStm ss = propagate_with_stm(geo.secondary, ra.t, absolute);
        const Matrix3d cp = (sp.stm * cov6_p * sp.stm.transpose()).topLeftCorner<3, 3>() + exec_cov;
        const Matrix3d cs = (ss.stm * cov6_s * ss.stm.transpose()).topLeftCorner<3, 3>();
        try {
          e = make_scaled_encounter(ra.primary.r, ra.primary.v, cp, ra.secondary.r, ra.secondary.v,
                                    cs, enc.hbr);
          b = e.miss;
          t.geometry_changed[i] = 1;
        } catch (const InputError&) {
          // No encounter plane at the refined approach (zero relative velocity): keep the linear
          // node, flagged.
          t.geometry_changed[i] = 1;
        }
      }
      t.tca_shift_s[i] = tca_shift;
      t.miss_m[i] = b.norm();
      const Matrix2d a_used = e.cov_primary + e.cov_secondary;
      t.mahalanobis[i] = std::sqrt(std::max(0.0, b.dot(a_used.inverse() * b)));
      EncounterPlane plane;
      plane.miss = b;
      plane.cov = a_used;
      t.pc[i] = pc_foster(plane, e.hbr).pc;
      t.plausibility[i] = plausibility_of_collision(plane, e.hbr).pc;
      if (opt.execution_error || t.geometry_changed[i]) {
        BoxMaximiser bm(e.cov_primary, e.cov_secondary, e.hbr, opt.box, opt.box_nodes_kp,
                        opt.box_nodes_ks);
        t.pc_box[i] = bm.maximum(b);
      } else {
        t.pc_box[i] = box_nominal.maximum(b);
      }
      if (!also.empty()) {
        double survive = 1 - t.pc_box[i];
        for (Also& a : also) {
          const int k = a.map_of_lead[il];
          double pj = a.nominal_box;
          if (k >= 0) {
            const LeadMap& mj = a.maps[k];
            const Vector3d dv_eci_j = mj.rtn_to_eci * dv_rtn;
            const Vector2d bj = a.geo.enc.miss - a.geo.enc.axes * (mj.phi_rv * dv_eci_j);
            pj = a.box->maximum(bj);
          }
          survive *= 1 - pj;
        }
        t.pc_combined[i] = 1 - survive;
      }
    }
  }

  // Selection (spec 5.4): the smallest |dv| with the metric at or below T_post, ties to the
  // latest burn (the shortest lead), then to the lower metric.
  auto better = [&](size_t i, size_t j) {
    const double ai = std::abs(t.dv_mps[i % nd]), aj = std::abs(t.dv_mps[j % nd]);
    if (ai != aj) return ai < aj;
    const double li = t.lead_s[i / nd], lj = t.lead_s[j / nd];
    if (li != lj) return li < lj;
    return t.selection_pc(i) < t.selection_pc(j);
  };
  auto feasible = [&](size_t i) {
    return t.selection_pc(i) <= t.t_post && std::abs(t.dv_mps[i % nd]) <= t.max_dv_mps;
  };
  std::optional<size_t> rec, dead;
  for (size_t i = 0; i < nn; ++i) {
    if (!feasible(i)) continue;
    if (!rec || better(i, *rec)) rec = i;
    // The deadline: the shortest lead with a feasible burn, the smallest |dv| there.
    const double li = t.lead_s[i / nd];
    if (!dead || li < t.lead_s[*dead / nd] || (li == t.lead_s[*dead / nd] && better(i, *dead))) {
      dead = i;
    }
  }
  auto solution = [&](size_t i) {
    BurnSolution s;
    s.i_lead = i / nd;
    s.i_dv = i % nd;
    s.lead_s = t.lead_s[s.i_lead];
    s.burn_epoch = event.tca.plus(-s.lead_s);
    s.dv_rtn = t.dv_rtn[i];
    s.pc = t.pc[i];
    s.pc_box = t.pc_box[i];
    s.pc_combined = t.pc_combined.empty() ? t.pc_box[i] : t.pc_combined[i];
    s.miss_m = t.miss_m[i];
    s.tca_shift_s = t.tca_shift_s[i];
    return s;
  };
  const double nominal_metric = [&] {
    double survive = 1 - t.nominal_pc_box;
    for (const Also& a : also) survive *= 1 - a.nominal_box;
    return 1 - survive;
  }();
  // No burn is recommended, and no deadline given, when the event is already at or below the
  // target without one: the smallest grid burn would otherwise be listed as "recommended"
  // under "No burn needed" (TROPICS: 0.100 mm/s).
  const bool burn_needed = !(nominal_metric <= t.t_post);
  if (rec && burn_needed) t.recommended = solution(*rec);
  if (dead && burn_needed) t.deadline = solution(*dead);

  if (t.recommended && opt.rescreen) {
    // Re-screen: the primary nominal before the burn, manoeuvred after, against the secondary
    // and the --also secondaries over TCA +- the window; every approach under the miss limit.
    BurnSolution& s = *t.recommended;
    s.rescreened = true;
    const LeadMap& m = maps[s.i_lead];
    CartesianState after = m.at_burn;
    const Vector3d dv_eci = m.rtn_to_eci * s.dv_rtn;
    after.v += dv_eci;
    Matrix3d exec_cov = Matrix3d::Zero();
    if (opt.execution_error) {
      exec_cov = m.rtn_to_eci * execution_covariance(s.dv_rtn, *opt.execution_error) *
                 m.rtn_to_eci.transpose();  // velocity covariance at the burn [m^2/s^2]
    }
    struct Target {
      std::string name;
      const EventGeometry* geo;
      const Matrix6d* cov6;
      double tca_offset;  // its TCA minus the event's [s]
    };
    std::vector<Target> targets{{event.secondary.name, &geo, &cov6_s, 0}};
    for (size_t k = 0; k < also.size(); ++k) {
      targets.push_back({opt.also[k].secondary.name, &also[k].geo, &opt.also[k].secondary.cov_eci,
                         opt.also[k].tca.seconds_since(event.tca)});
    }
    // Steps of 1/40 orbit (30 s to 10 min): range minima lie about half an orbit apart or more,
    // and r.v changes sign once at each.
    const double step = std::clamp(t.period_s / 40, 30.0, 600.0);
    const double t_lo = -opt.rescreen_window_s, t_hi = opt.rescreen_window_s;
    const double t_burn = -s.lead_s;
    auto primary_at = [&](double tt) {
      return tt < t_burn ? propagate(p0, tt, absolute) : propagate(after, tt - t_burn, absolute);
    };
    for (const Target& tg : targets) {
      auto secondary_at = [&](double tt) {
        return propagate(tg.geo->secondary, tt - tg.tca_offset, absolute);
      };
      // March the two orbits in steps (each from the last state, so the cost is one step each).
      CartesianState pa = primary_at(t_lo), sa = secondary_at(t_lo);
      double ta = t_lo;
      double fa = (sa.r - pa.r).dot(sa.v - pa.v);
      while (ta < t_hi) {
        const double tb = std::min(t_hi, ta + step);
        // Across the burn the primary restarts from its manoeuvred state.
        const CartesianState pb =
            ta < t_burn && tb >= t_burn ? primary_at(tb) : propagate(pa, tb - ta, absolute);
        const CartesianState sb = propagate(sa, tb - ta, absolute);
        const double fb = (sb.r - pb.r).dot(sb.v - pb.v);
        if (fa < 0 && fb >= 0) {
          // A minimum of the range in [ta, tb]: the root of r.v, both orbits propagated from
          // their states at ta (the primary's segment is the one it is on at tb).
          const bool burn_inside = ta < t_burn && tb >= t_burn;
          auto states_at = [&](double tt) {
            const CartesianState a =
                burn_inside ? primary_at(tt) : propagate(pa, tt - ta, absolute);
            const CartesianState b = propagate(sa, tt - ta, absolute);
            return std::pair{a, b};
          };
          auto rdotv = [&](double tt) {
            const auto [a, b] = states_at(tt);
            return (b.r - a.r).dot(b.v - a.v);
          };
          boost::uintmax_t iters = 60;
          const auto root = boost::math::tools::toms748_solve(
              rdotv, ta, tb, fa, fb, boost::math::tools::eps_tolerance<double>(40), iters);
          const double tc = 0.5 * (root.first + root.second);
          const auto [pc_state, sc_state] = states_at(tc);
          const double miss = (sc_state.r - pc_state.r).norm();
          if (miss < opt.rescreen_miss_m) {
            CloseApproach ca;
            ca.secondary = tg.name;
            ca.tca = event.tca.plus(tc);
            ca.miss_m = miss;
            ca.is_event = std::abs(tc - tg.tca_offset) < 0.1 * t.period_s;
            // The secondary's covariance mapped from its own TCA; the primary's from the event's
            // TCA along the nominal orbit, plus the execution error mapped from the burn.
            Matrix3d extra = Matrix3d::Zero();
            if (opt.execution_error && tc > t_burn) {
              const StateWithStm sb2 = propagate_with_stm(after, tc - t_burn, absolute);
              const Matrix3d prv = sb2.stm.block<3, 3>(0, 3);
              extra = prv * exec_cov * prv.transpose();
            }
            const StateWithStm sp = propagate_with_stm(geo.primary, tc, absolute);
            const StateWithStm ss =
                propagate_with_stm(tg.geo->secondary, tc - tg.tca_offset, absolute);
            const Matrix3d cp =
                (sp.stm * cov6_p * sp.stm.transpose()).topLeftCorner<3, 3>() + extra;
            const Matrix3d cs = (ss.stm * *tg.cov6 * ss.stm.transpose()).topLeftCorner<3, 3>();
            try {
              const ScaledEncounter e = make_scaled_encounter(
                  pc_state.r, pc_state.v, cp, sc_state.r, sc_state.v, cs, tg.geo->enc.hbr);
              ca.pc = scaled_pc(e, 1, 1).pc;
            } catch (const InputError&) {
              ca.pc = kNaN;
            }
            s.rescreen.push_back(ca);
          }
        }
        ta = tb;
        pa = pb;
        sa = sb;
        fa = fb;
      }
    }
    std::sort(s.rescreen.begin(), s.rescreen.end(),
              [](const CloseApproach& a, const CloseApproach& b) { return a.tca < b.tca; });
  }

  // One sentence for the verdict line and the briefing.
  const std::string metric = also.empty() ? "Pc′ box" : "the combined risk";
  if (nominal_metric <= t.t_post) {
    t.summary = "No burn needed: " + metric + " is already " + format_probability(nominal_metric) +
                ", at or below the post-manoeuvre threshold " + format_probability(t.t_post) + ".";
  } else if (t.recommended) {
    const BurnSolution& s = *t.recommended;
    t.summary = "Burn " + format_dv(s.dv_rtn) + " at " + s.burn_epoch.iso(0) + " UTC (" +
                fixed(s.lead_s / 3600, 1) + " h before TCA): Pc′ " + format_probability(s.pc) +
                ", " + metric + " " + format_probability(s.pc_combined) + " \u2264 " +
                format_probability(t.t_post) + ", miss " + fixed(s.miss_m, 0) + " m.";
    const double lead_max = *std::max_element(t.lead_s.begin(), t.lead_s.end());
    const double lead_min = *std::min_element(t.lead_s.begin(), t.lead_s.end());
    if (s.lead_s == lead_max && t.lead_s.size() > 1) {
      t.summary += " It is the grid's earliest burn: an earlier one may need less \u0394v.";
    }
    if (t.deadline) {
      t.summary += " Decide by " + t.deadline->burn_epoch.iso(0) +
                   " UTC (the last burn that "
                   "reaches it with at most " +
                   fixed(t.max_dv_mps * 1e3, 0) + " mm/s" +
                   (t.deadline->lead_s == lead_min && t.lead_s.size() > 1
                        ? "; the grid's latest burn, so a later one may still do"
                        : "") +
                   ").";
    }
  } else {
    t.summary = "No feasible burn: no burn of the grid (leads " +
                fixed(t.lead_s.front() / 3600, 1) + "\u2013" + fixed(t.lead_s.back() / 3600, 1) +
                " h, |dv| up to " + fixed(t.max_dv_mps * 1e3, 0) + " mm/s) brings " + metric +
                " to " + format_probability(t.t_post) + ".";
  }
  return t;
}

nlohmann::json to_json(const TradeSpace& t) {
  auto rows = [&](const std::vector<double>& v) {
    nlohmann::json out = nlohmann::json::array();
    for (size_t il = 0; il < t.lead_s.size(); ++il) {
      nlohmann::json row = nlohmann::json::array();
      for (size_t id = 0; id < t.dv_mps.size(); ++id) row.push_back(number(v[t.index(il, id)]));
      out.push_back(row);
    }
    return out;
  };
  auto solution = [&](const std::optional<BurnSolution>& s) -> nlohmann::json {
    if (!s) return nullptr;
    nlohmann::json rs = nlohmann::json::array();
    for (const CloseApproach& c : s->rescreen) {
      rs.push_back({{"secondary", c.secondary},
                    {"tca", c.tca.iso(3)},
                    {"miss_m", number(c.miss_m)},
                    {"pc", number(c.pc)},
                    {"is_event", c.is_event}});
    }
    nlohmann::json j = {{"i_lead", s->i_lead},
                        {"i_dv", s->i_dv},
                        {"burn_epoch", s->burn_epoch.iso(3)},
                        {"lead_s", s->lead_s},
                        {"dv_rtn_mps", {s->dv_rtn(0), s->dv_rtn(1), s->dv_rtn(2)}},
                        {"pc", number(s->pc)},
                        {"pc_box", number(s->pc_box)},
                        {"pc_combined", number(s->pc_combined)},
                        {"miss_m", number(s->miss_m)},
                        {"tca_shift_s", number(s->tca_shift_s)}};
    j["rescreen"] = s->rescreened ? nlohmann::json(rs) : nlohmann::json(nullptr);
    return j;
  };
  nlohmann::json box = nullptr;
  if (t.box) {
    box = {{"kp_lo", t.box->kp_lo},
           {"kp_hi", t.box->kp_hi},
           {"ks_lo", t.box->ks_lo},
           {"ks_hi", t.box->ks_hi},
           {"source", t.box_source}};
  }
  nlohmann::json j = {
      {"lead_s", t.lead_s},
      {"dv_mps", t.dv_mps},
      {"direction", t.direction},
      {"model", t.model},
      {"period_s", t.period_s},
      {"box", box},
      {"nominal", {{"pc", number(t.nominal_pc)}, {"pc_box", number(t.nominal_pc_box)}}},
      {"pc", rows(t.pc)},
      {"pc_box", rows(t.pc_box)},
      {"miss_m", rows(t.miss_m)},
      {"mahalanobis", rows(t.mahalanobis)},
      {"plausibility", rows(t.plausibility)},
      {"tca_shift_s", rows(t.tca_shift_s)},
      {"recommended", solution(t.recommended)},
      {"deadline", solution(t.deadline)},
      {"thresholds", {{"post", t.t_post}, {"max_dv_mps", t.max_dv_mps}}},
      {"summary", t.summary},
      {"warnings", t.warnings}};
  if (!t.pc_combined.empty()) {
    j["pc_combined"] = rows(t.pc_combined);
    j["also"] = t.also_events;
  }
  if (t.direction == "best") {
    nlohmann::json dirs = nlohmann::json::array();
    for (size_t il = 0; il < t.lead_s.size(); ++il) {
      nlohmann::json row = nlohmann::json::array();
      for (size_t id = 0; id < t.dv_mps.size(); ++id) {
        const Vector3d& d = t.dv_rtn[t.index(il, id)];
        row.push_back({d(0), d(1), d(2)});
      }
      dirs.push_back(row);
    }
    j["dv_rtn_mps"] = dirs;
  }
  return j;
}

}  // namespace apsis::compute

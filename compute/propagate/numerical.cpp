#include "compute/propagate/numerical.h"

#include <algorithm>
#include <array>
// GCC 12 warns (-Wmaybe-uninitialized) when odeint copies a stepper's scratch std::arrays, which
// are written before they are read; the warning is located in the header, so silence it there.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <boost/numeric/odeint.hpp>
#pragma GCC diagnostic pop
#include <cmath>
#include <cstdio>
#include <numeric>
#include <string>

#include "compute/core/constants.h"
#include "compute/core/input_error.h"
#include "compute/frames/rtn.h"
#include "compute/propagate/clohessy_wiltshire.h"

namespace apsis::compute {

namespace odeint = boost::numeric::odeint;

DynamicsModel parse_dynamics_model(std::string_view name) {
  if (name == "cw") return DynamicsModel::cw;
  if (name == "two-body") return DynamicsModel::two_body;
  if (name == "j2") return DynamicsModel::j2;
  throw InputError("dynamics model '" + std::string(name) + "' is not one of cw, two-body, j2");
}

std::string_view dynamics_model_name(DynamicsModel m) {
  switch (m) {
    case DynamicsModel::cw:
      return "cw";
    case DynamicsModel::two_body:
      return "two-body";
    case DynamicsModel::j2:
      break;
  }
  return "j2";
}

double eccentricity(const CartesianState& s, double mu) {
  const double r = s.r.norm();
  const Vector3d e = ((s.v.squaredNorm() - mu / r) * s.r - s.r.dot(s.v) * s.v) / mu;
  return e.norm();
}

Matrix6d symplectic_inverse(const Matrix6d& m) {
  Matrix6d inv;
  inv.topLeftCorner<3, 3>() = m.bottomRightCorner<3, 3>().transpose();
  inv.topRightCorner<3, 3>() = -m.topRightCorner<3, 3>().transpose();
  inv.bottomLeftCorner<3, 3>() = -m.bottomLeftCorner<3, 3>().transpose();
  inv.bottomRightCorner<3, 3>() = m.topLeftCorner<3, 3>().transpose();
  return inv;
}

namespace {

std::string decimals(double x, int d) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", d, x);
  return buf;
}

// ---- Force model (SI units) ---------------------------------------------------------------

// Exponential atmosphere, Vallado, Fundamentals of Astrodynamics (4th ed.), table 8-4: base
// altitude [km], base density [kg/m^3], scale height [km]. Hand-written because no Debian
// package carries an Earth atmosphere model; drag is an option off by default.
struct AtmosphereBand {
  double h0_km, rho0, scale_km;
};
constexpr std::array<AtmosphereBand, 28> kAtmosphere{{
    {0, 1.225, 7.249},         {25, 3.899e-2, 6.349},    {30, 1.774e-2, 6.682},
    {40, 3.972e-3, 7.554},     {50, 1.057e-3, 8.382},    {60, 3.206e-4, 7.714},
    {70, 8.770e-5, 6.549},     {80, 1.905e-5, 5.799},    {90, 3.396e-6, 5.382},
    {100, 5.297e-7, 5.877},    {110, 9.661e-8, 7.263},   {120, 2.438e-8, 9.473},
    {130, 8.484e-9, 12.636},   {140, 3.845e-9, 16.149},  {150, 2.070e-9, 22.523},
    {180, 5.464e-10, 29.740},  {200, 2.789e-10, 37.105}, {250, 7.248e-11, 45.546},
    {300, 2.418e-11, 53.628},  {350, 9.518e-12, 53.298}, {400, 3.725e-12, 58.515},
    {450, 1.585e-12, 60.828},  {500, 6.967e-13, 63.822}, {600, 1.454e-13, 71.835},
    {700, 3.614e-14, 88.667},  {800, 1.170e-14, 124.64}, {900, 5.245e-15, 181.05},
    {1000, 3.019e-15, 268.00},
}};

// Density [kg/m^3] at altitude h [m] above the equatorial radius, and its derivative d rho/dh
// [kg/m^4] within the band.
void atmosphere(double h_m, double& rho, double& drho_dh) {
  const double h_km = std::max(h_m / 1000.0, 0.0);
  auto band = std::upper_bound(kAtmosphere.begin(), kAtmosphere.end(), h_km,
                               [](double h, const AtmosphereBand& b) { return h < b.h0_km; });
  const AtmosphereBand& b = *(band == kAtmosphere.begin() ? band : band - 1);
  rho = b.rho0 * std::exp(-(h_km - b.h0_km) / b.scale_km);
  drho_dh = -rho / (b.scale_km * 1000.0);
}

struct ForceModel {
  bool j2 = true;
  bool drag = false;
  double ballistic = 0.01;  // Cd A / m [m^2/kg]

  // Acceleration a [m/s^2] at (r [m], v [m/s]); with G and H, its Jacobians da/dr [1/s^2] and
  // da/dv [1/s].
  void operator()(const Vector3d& r, const Vector3d& v, Vector3d& a, Matrix3d* G,
                  Matrix3d* H) const {
    const double r2 = r.squaredNorm();
    const double rn = std::sqrt(r2);
    const double ir3 = 1.0 / (r2 * rn);
    a = -kMuEarth * ir3 * r;
    if (G) *G = kMuEarth * ir3 * (3.0 / r2 * r * r.transpose() - Matrix3d::Identity());
    if (H) H->setZero();
    if (j2) {
      // a_J2 = k f(r), k = -3/2 J2 mu Re^2, f = r^-5 [x (1 - 5 z^2/r^2), y (1 - 5 z^2/r^2),
      // z (3 - 5 z^2/r^2)] (the gradient of -mu/r (J2/2)(Re/r)^2 (3 z^2/r^2 - 1)).
      const double k = -1.5 * kEarthJ2 * kMuEarth * kEarthRadius * kEarthRadius;
      const double ir2 = 1.0 / r2;
      const double ir5 = ir3 * ir2;
      const double ir7 = ir5 * ir2;
      const double z = r.z();
      const double zz = 5.0 * z * z * ir2;
      const Vector3d c(1.0, 1.0, 3.0);
      a += k * ir5 * Vector3d(r.x() * (1 - zz), r.y() * (1 - zz), z * (3 - zz));
      if (G) {
        // d f_i/d x_j = d_ij (c_i r^-5 - 5 z^2 r^-7) - 5 c_i x_i x_j r^-7
        //               - 10 x_i z d_jz r^-7 + 35 x_i x_j z^2 r^-9.
        const double ir9 = ir7 * ir2;
        Matrix3d df;
        for (int i = 0; i < 3; ++i) {
          for (int j = 0; j < 3; ++j) {
            double d = -5 * c[i] * r[i] * r[j] * ir7 + 35 * r[i] * r[j] * z * z * ir9;
            if (i == j) d += c[i] * ir5 - 5 * z * z * ir7;
            if (j == 2) d -= 10 * r[i] * z * ir7;
            df(i, j) = d;
          }
        }
        *G += k * df;
      }
    }
    if (drag) {
      const Vector3d omega(0, 0, kEarthRotationRate);
      const Vector3d vr = v - omega.cross(r);  // velocity relative to the air [m/s]
      const double vrn = vr.norm();
      double rho = 0, drho_dh = 0;
      atmosphere(rn - kEarthRadius, rho, drho_dh);
      const double q = -0.5 * ballistic;
      a += q * rho * vrn * vr;
      if (G || H) {
        // da/dv = q rho (|vr| I + vr vr^T / |vr|); d vr/dr = -[omega x];
        // da/dr = q |vr| vr (d rho/dh) r^T/|r| + da/dv d vr/dr.
        Matrix3d dadv = q * rho * (vrn * Matrix3d::Identity() + vr * vr.transpose() / vrn);
        Matrix3d omega_cross;
        omega_cross << 0, -omega.z(), omega.y(), omega.z(), 0, -omega.x(), -omega.y(), omega.x(), 0;
        if (H) *H += dadv;
        if (G) *G += q * vrn * drho_dh / rn * vr * r.transpose() - dadv * omega_cross;
      }
    }
  }
};

// ---- Integration in canonical units -------------------------------------------------------

// Length |r0|, time 1/n0 = sqrt(|r0|^3/mu), so positions, velocities and STM entries are all
// of order one and one pair of tolerances fits them all.
struct Canonical {
  double length, time, speed;
  explicit Canonical(const CartesianState& s0) {
    length = s0.r.norm();
    time = std::sqrt(length * length * length / kMuEarth);
    speed = length / time;
  }
};

using State6 = std::array<double, 6>;
using State42 = std::array<double, 42>;  // state, then the STM row by row

// dx/dsigma with sigma = direction * (t - t0) >= 0, so every integration runs forward in sigma
// (the backward sweep of burn_points is the same code as a forward one).
template <class State>
struct Dynamics {
  ForceModel force;
  Canonical units;
  double direction;

  void operator()(const State& x, State& dxdt, double /*sigma*/) const {
    const Vector3d r = Vector3d(x[0], x[1], x[2]) * units.length;
    const Vector3d v = Vector3d(x[3], x[4], x[5]) * units.speed;
    constexpr bool kWithStm = std::tuple_size_v<State> == 42;
    Vector3d a;
    Matrix3d G, H;
    force(r, v, a, kWithStm ? &G : nullptr, kWithStm ? &H : nullptr);
    const double accel_scale = direction * units.time * units.time / units.length;
    for (int i = 0; i < 3; ++i) {
      dxdt[i] = direction * x[3 + i];
      dxdt[3 + i] = accel_scale * a[i];
    }
    if constexpr (kWithStm) {
      // dPhi/dsigma = direction A Phi, A = [[0, I], [G, H]] in canonical units.
      const Matrix3d Gc = direction * units.time * units.time * G;
      const Matrix3d Hc = direction * units.time * H;
      using Block = Eigen::Map<const Eigen::Matrix<double, 6, 6, Eigen::RowMajor>>;
      const Block phi(x.data() + 6);
      Eigen::Map<Eigen::Matrix<double, 6, 6, Eigen::RowMajor>> dphi(dxdt.data() + 6);
      dphi.topRows<3>() = direction * phi.bottomRows<3>();
      dphi.bottomRows<3>() = Gc * phi.topRows<3>() + Hc * phi.bottomRows<3>();
    }
  }
};

// One integration that visits increasing times sigma_1 <= sigma_2 <= ... [canonical units] and
// gives the state at each. Runge-Kutta-Fehlberg 7(8), error-controlled (Boost.Odeint), with
// the step that would pass a requested time cut to end on it: the states at the leads are the
// integrator's own, with no interpolation error. Measured against the odeint steppers with
// dense output (Dormand-Prince 5(4), Bulirsch-Stoer) on LEO, 200 leads over 5 orbits at
// rel_tol 1e-12: 1.1 ms against 2.8 and 1.6 ms, and 10-orbit errors against the closed-form
// Kepler propagation of 1.2 mm against 5.1 and 0.6 mm; Bulirsch-Stoer's extrapolation lost
// three digits of the STM with drag on.
template <class State>
class Sweep {
 public:
  Sweep(const PropagationOptions& o, const Canonical& u, const Dynamics<State>& sys,
        const State& x0)
      : sys_(sys),
        stepper_(odeint::make_controlled(o.abs_tol_m / u.length, o.rel_tol, Stepper())),
        x_(x0) {}

  const State& at(double sigma) {
    while (t_ < sigma) {
      // A guard, not a limit met in use (LEO takes ~60 steps an orbit): a state that falls
      // through the Earth's centre would otherwise shrink the step forever.
      if (++steps_ > kMaxSteps)
        throw InputError("propagation: no convergence after " + std::to_string(kMaxSteps) +
                         " integration steps (does the orbit pass through the Earth?)");
      const double remaining = sigma - t_;
      const bool cut = remaining <= dt_;
      double h = cut ? remaining : dt_;
      if (stepper_.try_step(sys_, x_, t_, h) == odeint::success) {
        if (cut) {
          t_ = sigma;              // exactly, whatever the rounding of t + h
          dt_ = std::max(dt_, h);  // a cut step says nothing against the running step size
        } else {
          dt_ = h;
        }
      } else {
        dt_ = h;  // rejected: odeint has shrunk the step
      }
    }
    return x_;
  }

 private:
  using Stepper = odeint::runge_kutta_fehlberg78<State>;
  Dynamics<State> sys_;
  odeint::controlled_runge_kutta<Stepper> stepper_;
  State x_;
  double t_ = 0;
  static constexpr long kMaxSteps = 2'000'000;
  long steps_ = 0;
  double dt_ = 1e-2;  // first step [canonical time, 1/n0], adapted from there
};

ForceModel force_of(const PropagationOptions& o) {
  ForceModel f;
  f.j2 = o.model == DynamicsModel::j2;
  f.drag = o.drag;
  f.ballistic = o.ballistic_coefficient_m2_per_kg;
  return f;
}

template <class State>
State initial_state(const CartesianState& s0, const Canonical& u) {
  State x{};
  for (int i = 0; i < 3; ++i) {
    x[i] = s0.r[i] / u.length;
    x[3 + i] = s0.v[i] / u.speed;
  }
  if constexpr (std::tuple_size_v<State> == 42) {
    for (int i = 0; i < 6; ++i) x[6 + 7 * i] = 1.0;
  }
  return x;
}

template <class State>
CartesianState state_of(const State& x, const Canonical& u) {
  CartesianState s;
  s.r = Vector3d(x[0], x[1], x[2]) * u.length;
  s.v = Vector3d(x[3], x[4], x[5]) * u.speed;
  return s;
}

Matrix6d stm_of(const State42& x, const Canonical& u) {
  // Phi_SI = D Phi_c D^-1 with D = diag(L, L, L, V, V, V).
  Matrix6d m;
  const double d[6] = {u.length, u.length, u.length, u.speed, u.speed, u.speed};
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) m(i, j) = x[6 + 6 * i + j] * d[i] / d[j];
  return m;
}

void check_options(const CartesianState& s0, double dt, const PropagationOptions& o) {
  if (!std::isfinite(dt)) throw InputError("propagation: the time step is not a finite number");
  if (!(s0.r.norm() > 0) || !s0.r.allFinite() || !s0.v.allFinite())
    throw InputError("propagation: the initial state is not a finite state off the origin");
  if (!(o.rel_tol > 0) || !(o.abs_tol_m > 0))
    throw InputError("propagation: tolerances must be positive");
  if (o.drag && !(o.ballistic_coefficient_m2_per_kg >= 0))
    throw InputError("propagation: the ballistic coefficient must be >= 0 m^2/kg");
}

// ---- Clohessy-Wiltshire about the circular reference orbit of s0 --------------------------

// The circular orbit of radius |r0| through r0 in s0's orbit plane; perturbations are carried
// in its rotating RTN frame (rho, rho_dot), mapped to inertial by
// M(t) = [[R(t), 0], [R(t) Omega, R(t)]], Omega = [omega x], omega = (0, 0, n).
struct CwReference {
  double radius, n;
  Matrix3d rtn0;

  explicit CwReference(const CartesianState& s0) {
    const double e = eccentricity(s0);
    if (e > kCwMaxEccentricity)
      throw InputError(
          "dynamics model cw: the orbit is too eccentric for Clohessy-Wiltshire (e = " +
          decimals(e, 4) + " > " + decimals(kCwMaxEccentricity, 2) + "): use two-body or j2");
    radius = s0.r.norm();
    n = std::sqrt(kMuEarth / (radius * radius * radius));
    rtn0 = rtn_to_inertial(s0.r, s0.v);
  }
  Matrix3d rtn(double t) const {
    const double c = std::cos(n * t), s = std::sin(n * t);
    Matrix3d rot;
    rot << c, -s, 0, s, c, 0, 0, 0, 1;
    return rtn0 * rot;
  }
  Matrix6d to_inertial(double t) const {
    const Matrix3d R = rtn(t);
    Matrix3d omega;
    omega << 0, -n, 0, n, 0, 0, 0, 0, 0;
    Matrix6d m = Matrix6d::Zero();
    m.topLeftCorner<3, 3>() = R;
    m.bottomLeftCorner<3, 3>() = R * omega;
    m.bottomRightCorner<3, 3>() = R;
    return m;
  }
  Vector6d reference(double t) const {
    const Matrix3d R = rtn(t);
    Vector6d x;
    x << radius * R.col(0), radius * n * R.col(1);
    return x;
  }
};

StateWithStm cw_propagate(const CartesianState& s0, double dt) {
  const CwReference ref(s0);
  Vector6d x0;
  x0 << s0.r, s0.v;
  const Matrix6d m0 = ref.to_inertial(0);
  const Vector6d rel0 = m0.inverse() * (x0 - ref.reference(0));
  const Matrix6d stm = ref.to_inertial(dt) * cw_stm(ref.n, dt) * m0.inverse();
  const Vector6d x = ref.reference(dt) + ref.to_inertial(dt) * cw_stm(ref.n, dt) * rel0;
  return {CartesianState{x.head<3>(), x.tail<3>()}, stm};
}

}  // namespace

CartesianState propagate(const CartesianState& s0, double dt, const PropagationOptions& o) {
  check_options(s0, dt, o);
  if (o.model == DynamicsModel::cw) return cw_propagate(s0, dt).state;
  if (dt == 0) return s0;
  const Canonical u(s0);
  const Dynamics<State6> sys{force_of(o), u, dt > 0 ? 1.0 : -1.0};
  Sweep<State6> sweep(o, u, sys, initial_state<State6>(s0, u));
  return state_of(sweep.at(std::fabs(dt) / u.time), u);
}

StateWithStm propagate_with_stm(const CartesianState& s0, double dt, const PropagationOptions& o) {
  check_options(s0, dt, o);
  if (o.model == DynamicsModel::cw) return cw_propagate(s0, dt);
  if (dt == 0) return {s0, Matrix6d::Identity()};
  const Canonical u(s0);
  const Dynamics<State42> sys{force_of(o), u, dt > 0 ? 1.0 : -1.0};
  Sweep<State42> sweep(o, u, sys, initial_state<State42>(s0, u));
  const State42& x = sweep.at(std::fabs(dt) / u.time);
  return {state_of(x, u), stm_of(x, u)};
}

std::vector<BurnPoint> burn_points(const CartesianState& at_epoch, std::span<const double> lead_s,
                                   const PropagationOptions& o) {
  check_options(at_epoch, 0.0, o);
  for (double lead : lead_s)
    if (!(lead > 0) || !std::isfinite(lead))
      throw InputError("burn points: every lead time must be a positive number of seconds, not " +
                       decimals(lead, 3));
  std::vector<BurnPoint> out(lead_s.size());
  if (o.model == DynamicsModel::cw) {
    for (std::size_t i = 0; i < lead_s.size(); ++i) {
      const StateWithStm back = cw_propagate(at_epoch, -lead_s[i]);
      out[i] = {lead_s[i], back.state, back.stm.inverse()};
    }
    return out;
  }
  // One backward sweep in sigma = epoch - t, visiting the leads in increasing order, each a step
  // end of the integration.
  std::vector<std::size_t> order(lead_s.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](auto a, auto b) { return lead_s[a] < lead_s[b]; });
  const Canonical u(at_epoch);
  const Dynamics<State42> sys{force_of(o), u, -1.0};
  Sweep<State42> sweep(o, u, sys, initial_state<State42>(at_epoch, u));
  for (std::size_t i : order) {
    const State42& x = sweep.at(lead_s[i] / u.time);
    // x carries Phi(epoch - lead, epoch); the burn-to-epoch map is its inverse.
    const Matrix6d back = stm_of(x, u);
    out[i] = {lead_s[i], state_of(x, u),
              o.drag ? Matrix6d(back.inverse()) : symplectic_inverse(back)};
  }
  return out;
}

Vector3d epoch_displacement(const BurnPoint& p, const Vector3d& dv_rtn) {
  return p.stm_to_epoch.topRightCorner<3, 3>() *
         (rtn_to_inertial(p.state_at_burn.r, p.state_at_burn.v) * dv_rtn);
}

}  // namespace apsis::compute

// Tests of compute/propagate/numerical and clohessy_wiltshire against external references: the
// spec 5.2 displacement table (its digits), central finite differences of the propagator, the
// closed-form Kepler propagation (two_body.h), and the secular J2 node drift (Vallado eq. 9-41).
#include "compute/propagate/numerical.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "compute/core/input_error.h"
#include "compute/frames/rtn.h"
#include "compute/propagate/clohessy_wiltshire.h"
#include "compute/propagate/kepler_elements.h"

namespace apsis::compute {
namespace {

constexpr double kDeg = kPi / 180.0;
constexpr double kLeoRadius = kEarthRadius + 700e3;  // spec 5.2's LEO 700 km [m]
// Sidereal day [s] (IERS): the GEO period, as spec 5.2's 11.967 h half orbit reads.
constexpr double kSiderealDay = 86164.0905;
const double kGeoRadius = std::cbrt(kMuEarth * std::pow(kSiderealDay / (2 * kPi), 2));

// Spec 5.2 table, per 1 cm/s, LEO 700 km: tau [orbits], then dv_T: radial, along; dv_R:
// radial, along [m].
struct TableRow {
  double orbits, t_radial, t_along, r_radial, r_along;
};
constexpr TableRow kLeoTable[] = {
    {0.1, 3.603, 4.397, 5.544, -3.603},
    {0.25, 18.864, -6.719, 9.432, -18.864},
    {0.5, 37.729, -88.896, 0, -37.729},
    {1, 0, -177.791, 0, 0},
    {2, 0, -355.583, 0, 0},
    {5, 0, -888.957, 0, 0},
};
// The table gives three decimals: the value must round to them (half a unit, plus 1e-6 m of
// slack for the integrator in the numerical variant).
constexpr double kTableTol = 0.5e-3 + 1e-6;

TEST(ClohessyWiltshire, SpecTableLeo) {
  const double n = std::sqrt(kMuEarth / std::pow(kLeoRadius, 3));
  EXPECT_NEAR(n, 1.060206e-3, 0.5e-9);
  EXPECT_NEAR(2 * kPi / n, 5926.4, 0.05);
  for (const TableRow& row : kLeoTable) {
    const double tau = row.orbits * 2 * kPi / n;
    const Vector3d t = cw_displacement(n, tau, Vector3d(0, 0.01, 0));
    const Vector3d r = cw_displacement(n, tau, Vector3d(0.01, 0, 0));
    SCOPED_TRACE("tau = " + std::to_string(row.orbits) + " orbits");
    EXPECT_NEAR(t.x(), row.t_radial, kTableTol);
    EXPECT_NEAR(t.y(), row.t_along, kTableTol);
    EXPECT_NEAR(r.x(), row.r_radial, kTableTol);
    EXPECT_NEAR(r.y(), row.r_along, kTableTol);
    EXPECT_NEAR(t.z(), 0, 1e-12);
    EXPECT_NEAR(r.z(), 0, 1e-12);
  }
  // Cross-track: z = dv_N/n sin(n tau), bounded.
  EXPECT_NEAR(cw_displacement(n, 0.25 * 2 * kPi / n, Vector3d(0, 0, 0.01)).z(), 0.01 / n, 1e-9);
}

TEST(ClohessyWiltshire, SpecTableGeo) {
  const double n = 2 * kPi / kSiderealDay;
  EXPECT_NEAR(n, 7.292116e-5, 0.5e-11);
  const double half = 0.5 * kSiderealDay;
  EXPECT_NEAR(half / 3600, 11.967, 0.5e-3);
  const Vector3d d_half = cw_displacement(n, half, Vector3d(0, 0.01, 0));
  EXPECT_NEAR(d_half.x(), 548.538, kTableTol);
  EXPECT_NEAR(d_half.y(), -1292.461, kTableTol);
  EXPECT_NEAR(cw_displacement(n, kSiderealDay, Vector3d(0, 0.01, 0)).y(), -2584.923, kTableTol);
}

TEST(ClohessyWiltshire, StmIsAGroupAndSolvesTheEquations) {
  const double n = 1.1e-3;
  // Phi(a + b) = Phi(a) Phi(b), Phi(-t) = Phi(t)^-1.
  EXPECT_LT((cw_stm(n, 700) * cw_stm(n, 1300) - cw_stm(n, 2000)).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((cw_stm(n, -900) * cw_stm(n, 900) - Matrix6d::Identity()).cwiseAbs().maxCoeff(), 1e-10);
  // d/dt Phi = A Phi with the CW equations x'' = 3n^2 x + 2n y', y'' = -2n x', z'' = -n^2 z,
  // checked by central differences of the closed form.
  Matrix6d A = Matrix6d::Zero();
  A.topRightCorner<3, 3>().setIdentity();
  A(3, 0) = 3 * n * n;
  A(3, 4) = 2 * n;
  A(4, 3) = -2 * n;
  A(5, 2) = -n * n;
  const double t = 2500, h = 1e-2;
  const Matrix6d dphi = (cw_stm(n, t + h) - cw_stm(n, t - h)) / (2 * h);
  EXPECT_LT((dphi - A * cw_stm(n, t)).cwiseAbs().maxCoeff(), 1e-7);
}

// A circular orbit of radius a, inclined, at argument of latitude u [rad].
CartesianState circular(double a, double inclination, double u) {
  return cartesian_from_elements(KeplerElements{a, 0.0, inclination, 0.4, 0.0, u});
}

// Spec 5.2's table from the numerical two-body STM: burn in RTN at burn time mapped to
// inertial, the displacement at TCA mapped back to RTN at TCA.
TEST(NumericalStm, SpecTableFromTwoBodyStm) {
  const CartesianState tca = circular(kLeoRadius, 51.6 * kDeg, 1.0);
  const double period = orbital_period(tca);
  std::vector<double> leads;
  for (const TableRow& row : kLeoTable) leads.push_back(row.orbits * period);
  PropagationOptions o;
  o.model = DynamicsModel::two_body;
  const std::vector<BurnPoint> points = burn_points(tca, leads, o);
  const Matrix3d rtn_tca = rtn_to_inertial(tca.r, tca.v);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const BurnPoint& p = points[i];
    const Matrix3d rtn_burn = rtn_to_inertial(p.state_at_burn.r, p.state_at_burn.v);
    const auto displacement = [&](const Vector3d& dv_rtn) -> Vector3d {
      const Vector3d d = rtn_tca.transpose() * epoch_displacement(p, dv_rtn);
      // epoch_displacement against the product written out.
      EXPECT_LT(
          (d - rtn_tca.transpose() * p.stm_to_epoch.topRightCorner<3, 3>() * rtn_burn * dv_rtn)
              .norm(),
          1e-12);
      return d;
    };
    const Vector3d t = displacement(Vector3d(0, 0.01, 0));
    const Vector3d r = displacement(Vector3d(0.01, 0, 0));
    SCOPED_TRACE("tau = " + std::to_string(kLeoTable[i].orbits) + " orbits");
    EXPECT_NEAR(t.x(), kLeoTable[i].t_radial, kTableTol);
    EXPECT_NEAR(t.y(), kLeoTable[i].t_along, kTableTol);
    EXPECT_NEAR(r.x(), kLeoTable[i].r_radial, kTableTol);
    EXPECT_NEAR(r.y(), kLeoTable[i].r_along, kTableTol);
    EXPECT_NEAR(t.z(), 0, 1e-6);
    EXPECT_NEAR(r.z(), 0, 1e-6);
  }
  // GEO (equatorial): dv_T at half an orbit and at one orbit.
  const CartesianState geo = circular(kGeoRadius, 0.0, 0.3);
  const std::vector<double> geo_leads{0.5 * kSiderealDay, kSiderealDay};
  const std::vector<BurnPoint> g = burn_points(geo, geo_leads, o);
  const Matrix3d rtn_geo = rtn_to_inertial(geo.r, geo.v);
  const auto geo_displacement = [&](const BurnPoint& p) -> Vector3d {
    const Matrix3d rtn_burn = rtn_to_inertial(p.state_at_burn.r, p.state_at_burn.v);
    return rtn_geo.transpose() * p.stm_to_epoch.topRightCorner<3, 3>() * rtn_burn *
           Vector3d(0, 0.01, 0);
  };
  EXPECT_NEAR(geo_displacement(g[0]).x(), 548.538, kTableTol);
  EXPECT_NEAR(geo_displacement(g[0]).y(), -1292.461, kTableTol);
  EXPECT_NEAR(geo_displacement(g[1]).y(), -2584.923, kTableTol);
}

// The test orbits: LEO 700 km sun-synchronous-like, GEO, Molniya (e = 0.74).
struct Orbit {
  const char* name;
  KeplerElements elements;
  double kepler_tol;  // two-body against the closed form up to 10 orbits [relative]
  double fd_step;     // central-difference steps [fraction of |r0| and of |v0|]
  double fd_tol;      // STM against those differences up to 10 orbits [relative]
};
const Orbit kOrbits[] = {
    {"LEO", {kLeoRadius, 0.001, 98.2 * kDeg, 0.4, 0.5, 0.3}, 5e-10, 1e-6, 2e-8},
    {"GEO", {42164137.0, 0.0002, 0.05 * kDeg, 1.0, 0.2, 0.1}, 5e-10, 1e-6, 2e-8},
    {"Molniya", {26600e3, 0.74, 63.4 * kDeg, 0.7, 270 * kDeg, 0.2}, 5e-9, 3e-8, 2e-7},
};

// The STM in canonical units (length |r0|, time 1/n0): D^-1 Phi D, D = diag(L, L, L, V, V, V),
// so the four blocks weigh alike in a relative error.
Matrix6d canonical(const Matrix6d& phi, const CartesianState& s0) {
  const double l = s0.r.norm();
  const double v = l / std::sqrt(l * l * l / kMuEarth);
  Vector6d d;
  d << l, l, l, v, v, v;
  return d.cwiseInverse().asDiagonal() * phi * d.asDiagonal();
}

double relative_error(const Matrix6d& a, const Matrix6d& ref, const CartesianState& s0) {
  return (canonical(a, s0) - canonical(ref, s0)).norm() / canonical(ref, s0).norm();
}

// Central finite differences of a propagation function, steps `step` of |r0| and of |v0|: 1e-6
// in LEO and GEO (7 m and 7.5 mm/s in LEO), large enough that the integration error, which does
// not vary smoothly with the initial state, stays below 1e-8 of the derivative; 3e-8 for
// Molniya, whose third derivatives (the period's sensitivity at perigee) make the truncation
// (step^2 times their growth) the larger term there.
template <class F>
Matrix6d central_differences(const CartesianState& s0, double step, F&& f) {
  Matrix6d out;
  for (int j = 0; j < 6; ++j) {
    const double h = step * (j < 3 ? s0.r.norm() : s0.v.norm());
    CartesianState p = s0, m = s0;
    if (j < 3) {
      p.r[j] += h;
      m.r[j] -= h;
    } else {
      p.v[j - 3] += h;
      m.v[j - 3] -= h;
    }
    const CartesianState fp = f(p), fm = f(m);
    out.col(j) << (fp.r - fm.r) / (2 * h), (fp.v - fm.v) / (2 * h);
  }
  return out;
}

// The variational equations against central differences of propagate itself: two-body and
// J2, LEO / GEO / Molniya, 1 and 10 orbits. The differences use tight tolerances (rel 1e-14,
// 1e-9 m). Relative error (Frobenius, canonical units) of the STM at the default tolerances
// (rel 1e-12, 1e-6 m) and, printed, at the tight ones: they agree, so what remains is the
// differences' own error. Measured at most 6.7e-9 (LEO, GEO; bound 2e-8) and 8.9e-8 (Molniya,
// 10 orbits; bound 2e-7); dropping one term of the J2 gradient gives 1e-2 (LEO) and 1e-3 to 0.9
// (Molniya).
TEST(NumericalStm, MatchesFiniteDifferencesOfPropagate) {
  for (const DynamicsModel model : {DynamicsModel::two_body, DynamicsModel::j2}) {
    for (const Orbit& orbit : kOrbits) {
      for (const double orbits : {1.0, 10.0}) {
        const CartesianState s0 = cartesian_from_elements(orbit.elements);
        const double dt = orbits * orbital_period(s0);
        PropagationOptions o;
        o.model = model;
        PropagationOptions tight = o;
        tight.rel_tol = 1e-14;
        tight.abs_tol_m = 1e-9;
        const Matrix6d fd = central_differences(
            s0, orbit.fd_step, [&](const CartesianState& s) { return propagate(s, dt, tight); });
        const double err = relative_error(propagate_with_stm(s0, dt, o).stm, fd, s0);
        const double err_tight = relative_error(propagate_with_stm(s0, dt, tight).stm, fd, s0);
        std::printf("STM vs central differences, %-7s %-8s %4.0f orbits: %.2e (tight %.2e)\n",
                    orbit.name, std::string(dynamics_model_name(model)).c_str(), orbits, err,
                    err_tight);
        SCOPED_TRACE(std::string(orbit.name) + " " + std::string(dynamics_model_name(model)) + " " +
                     std::to_string(orbits) + " orbits");
        EXPECT_LT(err, orbit.fd_tol);
      }
    }
  }
}

// The numerical two-body propagation and STM against the closed-form Kepler propagation
// (universal variables, two_body.h), both directions: states to orbit.kepler_tol of the radius
// (measured at 10 orbits: LEO 1.8e-10, GEO 1.5e-10, Molniya 1.9e-9 at the default tolerances),
// the STM against central differences of the closed form to 5e-7 relative (measured 1.5e-7,
// Molniya at 10 orbits).
TEST(NumericalStm, TwoBodyAgainstClosedFormKepler) {
  PropagationOptions o;
  o.model = DynamicsModel::two_body;
  for (const Orbit& orbit : kOrbits) {
    const CartesianState s0 = cartesian_from_elements(orbit.elements);
    for (const double orbits : {0.37, 1.0, 10.0}) {
      const double dt = orbits * orbital_period(s0);
      SCOPED_TRACE(std::string(orbit.name) + " " + std::to_string(orbits) + " orbits");
      for (const double sign : {1.0, -1.0}) {
        const CartesianState num = propagate(s0, sign * dt, o);
        const CartesianState ref = propagate_two_body(s0, sign * dt);
        EXPECT_LT((num.r - ref.r).norm() / s0.r.norm(), orbit.kepler_tol);
        EXPECT_LT((num.v - ref.v).norm() / s0.v.norm(), orbit.kepler_tol);
      }
      const Matrix6d stm = propagate_with_stm(s0, dt, o).stm;
      const Matrix6d fd = central_differences(
          s0, orbit.fd_step, [&](const CartesianState& s) { return propagate_two_body(s, dt); });
      EXPECT_LT(relative_error(stm, fd, s0), 5e-7);
      // Symplectic: Phi^-1 from the transpose blocks is the inverse.
      EXPECT_LT((symplectic_inverse(canonical(stm, s0)) * canonical(stm, s0) - Matrix6d::Identity())
                    .cwiseAbs()
                    .maxCoeff(),
                1e-7 * canonical(stm, s0).squaredNorm());
    }
  }
}

// burn_points' one backward sweep with dense output against separate integrations at the same
// leads (states to 1e-9 of the radius, STMs to 1e-8 relative), given in any order.
TEST(BurnPoints, MatchSeparatePropagations) {
  for (const Orbit& orbit : kOrbits) {
    const CartesianState tca = cartesian_from_elements(orbit.elements);
    const double period = orbital_period(tca);
    const std::vector<double> leads{3.1 * period, 0.25 * period, 5 * period, 1e-3 * period,
                                    1.7 * period};
    const std::vector<BurnPoint> points = burn_points(tca, leads);
    ASSERT_EQ(points.size(), leads.size());
    for (std::size_t i = 0; i < leads.size(); ++i) {
      SCOPED_TRACE(std::string(orbit.name) + " lead " + std::to_string(leads[i] / period) +
                   " orbits");
      EXPECT_EQ(points[i].lead_s, leads[i]);
      const StateWithStm back = propagate_with_stm(tca, -leads[i]);
      EXPECT_LT((points[i].state_at_burn.r - back.state.r).norm() / tca.r.norm(), 1e-9);
      const Matrix6d forward = propagate_with_stm(points[i].state_at_burn, leads[i]).stm;
      EXPECT_LT(relative_error(points[i].stm_to_epoch, forward, tca), 1e-8);
      EXPECT_LT(relative_error(points[i].stm_to_epoch, Matrix6d(back.stm.inverse()), tca), 1e-8);
    }
  }
  EXPECT_THROW(burn_points(cartesian_from_elements(kOrbits[0].elements), std::vector{0.0}),
               InputError);
}

// The cw model: refused above e = 0.01 with the eccentricity named; on a circular orbit its
// inertial STM is the two-body variational one (CW is the exact linearisation there).
TEST(CwModel, RefusedWhenEccentricAndLinearisedTwoBodyWhenCircular) {
  PropagationOptions cw;
  cw.model = DynamicsModel::cw;
  const CartesianState eccentric =
      cartesian_from_elements(KeplerElements{kLeoRadius, 0.02, 1.0, 0.2, 0.3, 0.4});
  try {
    propagate(eccentric, 100, cw);
    FAIL() << "cw accepted e = 0.02";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("too eccentric for Clohessy-Wiltshire"), std::string::npos) << what;
    EXPECT_NE(what.find("e = 0.0200"), std::string::npos) << what;
  }
  EXPECT_THROW(propagate_with_stm(eccentric, 100, cw), InputError);
  EXPECT_THROW(burn_points(eccentric, std::vector{100.0}, cw), InputError);

  const CartesianState s0 = circular(kLeoRadius, 51.6 * kDeg, 0.7);
  PropagationOptions tb;
  tb.model = DynamicsModel::two_body;
  for (const double dt : {600.0, -2500.0, 12000.0}) {
    SCOPED_TRACE("dt = " + std::to_string(dt));
    const StateWithStm a = propagate_with_stm(s0, dt, cw);
    const StateWithStm b = propagate_with_stm(s0, dt, tb);
    EXPECT_LT((a.state.r - b.state.r).norm(), 1e-3);  // the reference orbit itself [m]
    EXPECT_LT(relative_error(a.stm, b.stm, s0), 1e-9);
  }
  // burn_points with cw: the inverse of the backward CW map.
  const std::vector<double> leads{1000.0, 4000.0};
  const std::vector<BurnPoint> p = burn_points(s0, leads, cw);
  const std::vector<BurnPoint> q = burn_points(s0, leads, tb);
  for (std::size_t i = 0; i < leads.size(); ++i)
    EXPECT_LT(relative_error(p[i].stm_to_epoch, q[i].stm_to_epoch, s0), 1e-9);
  // Near-circular (e = 0.005) is accepted.
  EXPECT_NO_THROW(propagate(
      cartesian_from_elements(KeplerElements{kLeoRadius, 0.005, 1.0, 0.2, 0.3, 0.4}), 100, cw));
}

// J2 against the secular node drift dOmega/dt = -3/2 n J2 (Re/p)^2 cos i (Vallado,
// Fundamentals of Astrodynamics, eq. 9-41) over 10 days, LEO 700 km at 51.6 deg. The
// osculating node also carries short-period terms of order J2 (Re/a)^2 ~ 1e-3 rad and the
// rate uses mean elements: measured agreement 0.1 %; the bound is 0.5 % of the drift.
TEST(PropagateJ2, SecularNodeDriftOverTenDays) {
  const KeplerElements k{kLeoRadius, 0.001, 51.6 * kDeg, 0.4, 0.5, 0.3};
  const CartesianState s0 = cartesian_from_elements(k);
  const double dt = 10 * kSecondsPerDay;
  const CartesianState s1 = propagate(s0, dt);
  const auto node = [](const CartesianState& s) {
    const Vector3d h = s.r.cross(s.v);
    return std::atan2(h.x(), -h.y());
  };
  double drift = node(s1) - node(s0);
  drift = std::remainder(drift, 2 * kPi);
  const double n = std::sqrt(kMuEarth / std::pow(k.a, 3));
  const double p = k.a * (1 - k.e * k.e);
  const double predicted = -1.5 * n * kEarthJ2 * std::pow(kEarthRadius / p, 2) * std::cos(k.i) * dt;
  std::printf("J2 node drift over 10 days: %.6f rad, secular rate gives %.6f rad\n", drift,
              std::remainder(predicted, 2 * kPi));
  EXPECT_NEAR(drift / std::remainder(predicted, 2 * kPi), 1.0, 5e-3)
      << "drift " << drift << " rad, predicted " << predicted << " rad";
  // Two-body keeps the node.
  PropagationOptions tb;
  tb.model = DynamicsModel::two_body;
  EXPECT_NEAR(std::remainder(node(propagate(s0, dt, tb)) - node(s0), 2 * kPi), 0, 1e-9);
}

TEST(PropagateModel, ParseModelNames) {
  EXPECT_EQ(parse_dynamics_model("cw"), DynamicsModel::cw);
  EXPECT_EQ(parse_dynamics_model("two-body"), DynamicsModel::two_body);
  EXPECT_EQ(parse_dynamics_model("j2"), DynamicsModel::j2);
  EXPECT_EQ(parse_dynamics_model(dynamics_model_name(DynamicsModel::two_body)),
            DynamicsModel::two_body);
  EXPECT_THROW(parse_dynamics_model("J2"), InputError);
  EXPECT_THROW(parse_dynamics_model("twobody"), InputError);
  EXPECT_EQ(PropagationOptions{}.model, DynamicsModel::j2);
  EXPECT_FALSE(PropagationOptions{}.drag);
}

// Drag (optional): the STM with drag against central differences (LEO 470 km, 1 orbit, inside
// one band of the exponential atmosphere: at a band base d rho/dh jumps, and differences across
// it lose digits), the orbit loses energy, and burn_points (LU inverse, drag is not
// Hamiltonian) agrees with separate propagations.
TEST(PropagateDrag, StmAndEnergyLoss) {
  const KeplerElements k{kEarthRadius + 470e3, 0.001, 51.6 * kDeg, 0.4, 0.5, 0.3};
  const CartesianState s0 = cartesian_from_elements(k);
  PropagationOptions o;
  o.drag = true;
  o.ballistic_coefficient_m2_per_kg = 0.02;
  const double dt = orbital_period(s0);
  PropagationOptions tight = o;
  tight.rel_tol = 1e-14;
  tight.abs_tol_m = 1e-9;
  const Matrix6d stm = propagate_with_stm(s0, dt, o).stm;
  const Matrix6d fd = central_differences(
      s0, 1e-6, [&](const CartesianState& s) { return propagate(s, dt, tight); });
  EXPECT_LT(relative_error(stm, fd, s0), 1e-7);
  const auto energy = [](const CartesianState& s) {
    return 0.5 * s.v.squaredNorm() - kMuEarth / s.r.norm();
  };
  PropagationOptions no_drag;
  no_drag.model = DynamicsModel::j2;
  const CartesianState with = propagate(s0, 10 * dt, o);
  const CartesianState without = propagate(s0, 10 * dt, no_drag);
  EXPECT_LT(energy(with), energy(without));
  const std::vector<BurnPoint> p = burn_points(s0, std::vector{2.5 * dt}, o);
  const Matrix6d forward = propagate_with_stm(p[0].state_at_burn, 2.5 * dt, o).stm;
  EXPECT_LT(relative_error(p[0].stm_to_epoch, forward, s0), 2e-7);  // measured 3.5e-8
  EXPECT_GT(
      relative_error(symplectic_inverse(propagate_with_stm(s0, -2.5 * dt, o).stm), forward, s0),
      1e-8);  // drag is not Hamiltonian: the symplectic shortcut would be wrong
}

}  // namespace
}  // namespace apsis::compute

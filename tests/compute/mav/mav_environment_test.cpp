// Tests of the MAV-lite environment: the Glenn atmosphere against values worked out by hand from
// its closed form, its joins at 7 and 60 km, the perturbations, the drag table and the J2
// gravity against a finite-difference gradient of the J2 potential.
#include <gtest/gtest.h>

#include <cmath>

#include "compute/mav/aero.h"
#include "compute/mav/atmosphere.h"
#include "compute/mav/gravity.h"

namespace apsis::compute {
namespace {

TEST(MavAtmosphere, GlennClosedFormByHand) {
  // h = 0: T = -31 C = 242.1 K; p = 0.699 kPa; rho = 0.699 / (0.1921 x 242.1) = 0.0150299;
  // a = sqrt(1.29 x 192.1 x 242.1) = 244.938 m/s.
  AtmosphereState a = mars_atmosphere(0.0);
  EXPECT_NEAR(a.temperature, 242.1, 1e-12);
  EXPECT_NEAR(a.pressure, 699.0, 1e-9);
  EXPECT_NEAR(a.rho, 0.0150299, 1e-7);
  EXPECT_NEAR(a.sound_speed, 244.938, 1e-3);
  // h = 5 km: T = -31 - 4.99 = -35.99 C = 237.11 K; p = 0.699 e^-0.45 = 0.445702 kPa;
  // rho = 0.445702 / (0.1921 x 237.11) = 0.00978515.
  a = mars_atmosphere(5000.0);
  EXPECT_NEAR(a.temperature, 237.11, 1e-9);
  EXPECT_NEAR(a.pressure, 445.702, 1e-3);
  EXPECT_NEAR(a.rho, 0.00978515, 1e-8);
  // h = 30 km: T = -23.4 - 66.6 = -90 C = 183.1 K; p = 0.699 e^-2.7 = 0.0469767 kPa;
  // rho = 0.0469767 / (0.1921 x 183.1) = 0.00133557.
  a = mars_atmosphere(30000.0);
  EXPECT_NEAR(a.temperature, 183.1, 1e-9);
  EXPECT_NEAR(a.pressure, 46.9767, 1e-4);
  EXPECT_NEAR(a.rho, 0.00133557, 1e-8);
  // Below the datum: the surface values.
  EXPECT_EQ(mars_atmosphere(-500.0).rho, mars_atmosphere(0.0).rho);
}

TEST(MavAtmosphere, JoinsAt7And60Km) {
  // 7 km: Glenn's two temperature lines do not meet (-37.986 C below, -38.940 C above: a
  // 0.954 K step in the published fit, kept as published); the pressure is one formula and
  // continuous, so rho steps by 235.114 / 234.160 - 1 = 0.407 %.
  const AtmosphereState lo = mars_atmosphere(7000.0 - 1e-6), hi = mars_atmosphere(7000.0);
  EXPECT_NEAR(lo.pressure / hi.pressure, 1.0, 1e-9);
  EXPECT_NEAR(hi.temperature - lo.temperature, -0.954, 1e-6);
  EXPECT_NEAR(hi.rho / lo.rho - 1.0, 235.114 / 234.160 - 1.0, 1e-6);
  // 60 km: T = -23.4 - 133.2 = -156.6 C = 116.5 K is then held; p and rho continuous.
  const AtmosphereState a = mars_atmosphere(60000.0 - 1e-6), b = mars_atmosphere(60000.0 + 1e-6);
  EXPECT_NEAR(a.temperature, 116.5, 1e-6);
  EXPECT_NEAR(b.temperature, 116.5, 1e-12);
  EXPECT_NEAR(b.pressure / a.pressure, 1.0, 1e-9);
  EXPECT_NEAR(b.rho / a.rho, 1.0, 1e-9);
}

TEST(MavAtmosphere, ScaleHeightContinuation) {
  // Above 60 km p falls with H = R T / g_ref = 192.1 x 116.5 / 3.71 = 6032.25 m (not Glenn's
  // 11.1 km): one scale height up p and rho drop by e exactly (isothermal).
  const double h_scale = 192.1 * 116.5 / 3.71;
  const AtmosphereState a = mars_atmosphere(60000.0), b = mars_atmosphere(60000.0 + h_scale);
  EXPECT_NEAR(a.pressure / b.pressure, std::exp(1.0), 1e-9);
  EXPECT_NEAR(a.rho / b.rho, std::exp(1.0), 1e-9);
  // 100 km by hand: p60 = 699 e^-5.4 = 3.15709 Pa; p = 3.15709 e^(-40000/6032.25) = 4.16361e-3
  // Pa; rho = 4.16361e-3 / (192.1 x 116.5) = 1.86044e-7 kg/m^3.
  const AtmosphereState c = mars_atmosphere(100000.0);
  EXPECT_NEAR(c.pressure, 4.16361e-3, 1e-8);
  EXPECT_NEAR(c.rho, 1.86044e-7, 1e-11);
  // Vacuum above 200 km.
  EXPECT_GT(mars_atmosphere(199999.0).rho, 0.0);
  EXPECT_EQ(mars_atmosphere(200001.0).rho, 0.0);
  EXPECT_EQ(mars_atmosphere(400000.0).rho, 0.0);
}

TEST(MavAtmosphere, DensityAndTemperaturePerturbations) {
  for (double h : {0.0, 12000.0, 45000.0, 90000.0}) {
    const AtmosphereState a = mars_atmosphere(h);
    const AtmosphereState k = mars_atmosphere(h, MarsAtmosphere::Glenn, 1.2, 0.0);
    EXPECT_NEAR(k.rho / a.rho, 1.2, 1e-12) << h;
    EXPECT_EQ(k.pressure, a.pressure);
    // dT = +5 K: rho scales by T / (T + 5), p unchanged, a by sqrt((T + 5) / T).
    const AtmosphereState t = mars_atmosphere(h, MarsAtmosphere::Glenn, 1.0, 5.0);
    EXPECT_NEAR(t.rho / a.rho, a.temperature / (a.temperature + 5.0), 1e-12) << h;
    EXPECT_EQ(t.pressure, a.pressure);
    EXPECT_NEAR(t.sound_speed / a.sound_speed, std::sqrt((a.temperature + 5.0) / a.temperature),
                1e-12);
  }
  // The exponential alternative: 0.020 kg/m^3 at the surface, 1/e at 11.1 km.
  EXPECT_NEAR(mars_atmosphere(0.0, MarsAtmosphere::Exponential).rho, 0.020, 1e-12);
  EXPECT_NEAR(mars_atmosphere(11100.0, MarsAtmosphere::Exponential).rho, 0.020 / std::exp(1.0),
              1e-12);
}

TEST(MavAtmosphere, WindTaper) {
  const Vector3d e = Vector3d::UnitY(), n = Vector3d::UnitZ();
  EXPECT_NEAR((mars_wind(10000.0, 8.0, -3.0, e, n) - Vector3d(0, 8, -3)).norm(), 0, 1e-15);
  EXPECT_NEAR((mars_wind(25000.0, 8.0, -3.0, e, n) - Vector3d(0, 4, -1.5)).norm(), 0, 1e-15);
  EXPECT_EQ(mars_wind(30000.0, 8.0, -3.0, e, n).norm(), 0.0);
}

TEST(MavAero, DragTableAndForces) {
  EXPECT_EQ(mav_drag_coefficient(0.3), 0.30);
  EXPECT_NEAR(mav_drag_coefficient(1.0), 0.51, 1e-12);  // half-way 0.40 -> 0.62
  EXPECT_NEAR(mav_drag_coefficient(4.0), 0.33, 1e-12);  // half-way 0.36 -> 0.30
  EXPECT_EQ(mav_drag_coefficient(25.0), 0.28);
  // Body along x, up along z: y_b = unit(z x x) = y, z_b = x x y = z. Velocity 10 deg above
  // the body axis in the x-z plane: alpha = atan2(-sin 10, cos 10) = -10 deg, beta = 0, Mach 2
  // (C_D 0.45). Drag q S C_D against v_rel; normal force q S CNa alpha z_b, i.e. toward -z:
  // away from the body's cross-flow velocity, as a body at incidence is pushed.
  const Vector3d x_b = Vector3d::UnitX(), up = Vector3d::UnitZ();
  const double ang = 10.0 * kPi / 180.0;
  const Vector3d v_hat(std::cos(ang), 0.0, std::sin(ang));
  const AeroResult a = mav_aerodynamics(x_b, up, 500.0 * v_hat, 0.01, 250.0, {});
  EXPECT_NEAR(a.q, 0.5 * 0.01 * 500.0 * 500.0, 1e-9);
  EXPECT_NEAR(a.mach, 2.0, 1e-12);
  EXPECT_NEAR(a.alpha, -ang, 1e-12);
  EXPECT_NEAR(a.beta, 0.0, 1e-12);
  const double qs = a.q * kMavRefArea;
  const Vector3d expected = qs * (-0.45 * v_hat - kMavCNalpha * ang * Vector3d::UnitZ());
  EXPECT_LT((a.force - expected).norm(), 1e-9 * qs);
  EXPECT_NEAR(a.moment_pitch, -qs * kMavRefLength * kMavCmalpha * ang, 1e-9);
  EXPECT_EQ(a.moment_yaw, 0.0);
  // Multipliers scale each term alone.
  const AeroResult k = mav_aerodynamics(x_b, up, 500.0 * v_hat, 0.01, 250.0, {1.1, 0.8, 1.3});
  EXPECT_LT(
      (k.force - qs * (-0.45 * 1.1 * v_hat - 0.8 * kMavCNalpha * ang * Vector3d::UnitZ())).norm(),
      1e-9 * qs);
  EXPECT_NEAR(k.moment_pitch, 1.3 * a.moment_pitch, 1e-9);
  // Sideslip: flow toward +y_b gives beta > 0 and a normal force toward -y.
  const AeroResult s =
      mav_aerodynamics(x_b, up, 500.0 * Vector3d(std::cos(ang), std::sin(ang), 0), 0.01, 250.0, {});
  EXPECT_NEAR(s.beta, ang, 1e-12);
  EXPECT_NEAR(s.alpha, 0.0, 1e-12);
  EXPECT_LT(s.force.y(), 0.0);
}

TEST(MavGravity, J2MatchesGradientOfPotential) {
  const Vector3d points[] = {Vector3d(3.4e6, 0.0, 0.0), Vector3d(2.1e6, -1.7e6, 2.4e6),
                             Vector3d(-1.0e5, 3.0e5, 3.9e6), Vector3d(2.5e6, 2.5e6, -1.5e6)};
  for (const Vector3d& r : points) {
    const Vector3d a = mars_gravity(r);
    Vector3d fd;
    const double step = 10.0;  // [m] truncation ~ g (step/r)^2 ~ 3e-11, rounding ~ 4e-11 of g
    for (int i = 0; i < 3; ++i) {
      Vector3d p = r, m = r;
      p[i] += step;
      m[i] -= step;
      fd[i] = (mars_potential(p) - mars_potential(m)) / (2 * step);
    }
    EXPECT_LT((a - fd).norm() / a.norm(), 1e-9);
    // J2 is seen: the point mass differs by ~1e-3 of g, 10^6 times the test tolerance.
    EXPECT_GT((a - mars_gravity(r, 0.0)).norm() / a.norm(), 3e-4);
  }
}

}  // namespace
}  // namespace apsis::compute

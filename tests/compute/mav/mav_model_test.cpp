// Tests of the MAV-lite ascent model (spec uq-mav.md 4): integrator and events, the nominal
// flight against the spec's stated figures, navigation-error relations derived by hand, LITVC
// bookkeeping, failure flags, determinism and the UqModel adapter.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "compute/mav/guidance.h"
#include "compute/mav/inputs.h"
#include "compute/mav/mav_uq.h"
#include "compute/mav/model.h"

namespace apsis::compute {
namespace {

double energy(const MavTrajectory::Point& p) {
  return 0.5 * p.v.squaredNorm() - kMuMars / p.r.norm();
}

bool all_finite(const MavOutputs& o) {
  const double v[] = {o.periapsis_alt,    o.apoapsis_alt,         o.inclination,   o.eccentricity,
                      o.litvc_propellant, o.propellant_remaining, o.max_q,         o.burn1_duration,
                      o.burn1_cutoff_alt, o.coast_duration,       o.burn2_duration};
  for (double x : v)
    if (!std::isfinite(x)) return false;
  return true;
}

TEST(MavIntegrator, VacuumCoastConservesTwoBodyInvariants) {
  // No atmosphere, no J2: between burn 1 and burn 2 nothing but the point mass acts, so energy
  // and angular momentum are constant up to the RK4 error, ~(dt/T)^4 per orbit fraction:
  // dt = 2 s against a 6,600 s period gives ~1e-14 here; 1e-11 leaves room for the compiler.
  MavOptions opt;
  opt.atmosphere = MarsAtmosphere::None;
  opt.j2 = false;
  MavTrajectory tr;
  const MavOutputs o = run_mav(MavInputs{}, opt, &tr);
  ASSERT_EQ(o.status, kMavOk);
  std::vector<MavTrajectory::Point> coast;
  for (const auto& p : tr.points)
    if (p.phase == 1) coast.push_back(p);
  ASSERT_GT(coast.size(), 300u);  // ~1,080 s at 2 s a step
  const double e0 = energy(coast.front());
  const Vector3d h0 = coast.front().r.cross(coast.front().v);
  for (const auto& p : coast) {
    EXPECT_NEAR(energy(p) / e0, 1.0, 1e-11);
    EXPECT_LT((p.r.cross(p.v) - h0).norm() / h0.norm(), 1e-11);
  }
  // The coast steps are 2 s apart (the last one is the located apoapsis event).
  EXPECT_NEAR(coast[5].t - coast[4].t, 2.0, 1e-9);
}

TEST(MavIntegrator, HalvingTheStepChangesLittle) {
  // RK4 at 0.2 s / 2 s against 0.1 s / 1 s, nominal and one dispersed flight. Measured
  // differences are below 1 m, 1e-6 deg and 1e-4 kg; the tolerances are 10-50 times that.
  MavInputs disp;
  disp.k_T = 1.01;
  disp.eps_y = 0.05;
  disp.att_pitch = 0.1;
  disp.att_roll = -0.3;
  disp.dpsi_L = 120;
  disp.k_Cm = 1.2;
  disp.b_ax = 50;
  disp.w_E = 8;
  MavOptions fine;
  fine.dt_thrust = 0.1;
  fine.dt_coast = 1.0;
  for (const MavInputs& in : {MavInputs{}, disp}) {
    const MavOutputs a = run_mav(in), b = run_mav(in, fine);
    EXPECT_NEAR(a.periapsis_alt, b.periapsis_alt, 20.0);                // [m]
    EXPECT_NEAR(a.apoapsis_alt, b.apoapsis_alt, 20.0);                  // [m]
    EXPECT_NEAR(a.inclination, b.inclination, 1e-6);                    // [rad]
    EXPECT_NEAR(a.litvc_propellant, b.litvc_propellant, 2e-3);          // [kg]
    EXPECT_NEAR(a.propellant_remaining, b.propellant_remaining, 2e-3);  // [kg]
    EXPECT_NEAR(a.burn1_duration, b.burn1_duration, 2e-3);              // [s]
    EXPECT_NEAR(a.max_q, b.max_q, 2.0);  // [Pa] sampled at step starts
  }
}

TEST(MavIntegrator, EventsLandOnTheirTargets) {
  MavTrajectory tr;
  const MavOutputs o = run_mav(MavInputs{}, {}, &tr);
  ASSERT_EQ(o.status, kMavOk);
  // Burn-1 cutoff: the navigated two-body apoapsis is on h_T (475 km) to 1 m, although one
  // 0.2 s step moves it by ~1 km there (4.5).
  size_t cut = 0;
  while (cut + 1 < tr.points.size() && tr.points[cut + 1].phase == 0) ++cut;
  const auto& c = tr.points[cut];
  EXPECT_NEAR(c.t, o.burn1_duration, 1e-12);
  EXPECT_NEAR(apoapsis_altitude(c.r_nav, c.v_nav), 475e3, 1.0);
  const auto& before = tr.points[cut - 1];
  EXPECT_GT(475e3 - apoapsis_altitude(before.r_nav, before.v_nav), 100.0);
  // Coast end: navigated radial velocity 0 to 1 mm/s (of ~150 m/s at the coast start).
  size_t coast_end = cut + 1;
  while (tr.points[coast_end + 1].phase == 1) ++coast_end;
  const auto& a = tr.points[coast_end];
  EXPECT_LT(std::fabs(a.r_nav.normalized().dot(a.v_nav)), 1e-3);
  // Burn-2 cutoff: navigated horizontal speed = sqrt(mu / r_nav) to 1 mm/s.
  const auto& e = tr.points.back();
  EXPECT_EQ(e.phase, 2);
  const Vector3d up = e.r_nav.normalized();
  EXPECT_NEAR((e.v_nav - e.v_nav.dot(up) * up).norm(), std::sqrt(kMuMars / e.r_nav.norm()), 1e-3);
  EXPECT_NEAR(e.t - a.t, o.burn2_duration, 1e-9);
  // Phases in order, time increasing.
  for (size_t i = 1; i < tr.points.size(); ++i) {
    EXPECT_GT(tr.points[i].t, tr.points[i - 1].t);
    EXPECT_GE(tr.points[i].phase, tr.points[i - 1].phase);
  }
}

TEST(MavNominal, MatchesTheSpecFigures) {
  const MavOutputs o = run_mav(MavInputs{});
  ASSERT_EQ(o.status, kMavOk);
  // Spec 4.1: "about 465 x 475 km" osculating (J2 and the burn-2 cutoff on horizontal speed
  // alone leave a few km of eccentricity). Measured 469.3 x 477.2 km; +-5 km is the spec's own
  // band for the osculating variation.
  EXPECT_NEAR(o.periapsis_alt, 465e3, 5e3);
  EXPECT_NEAR(o.apoapsis_alt, 475e3, 5e3);
  EXPECT_LT(o.eccentricity, 3e-3);
  // Inclination: measured 92.756 deg. The guidance of 4.5 nulls the cross-plane velocity but
  // not the cross-plane position: the 228 m/s planetary rotation carries the vehicle ~30 km out
  // of the target plane before it is cancelled, which tilts the final plane by ~-0.24 deg.
  EXPECT_NEAR(o.inclination / kDeg, 93.0, 0.3);
  // Spec 4.12: 10.2 kg = 2.4 % propellant margin, 4.15 km/s consumed (ideal rocket equation on
  // the mass used, LITVC included). Measured 10.26 kg and 4,154 m/s.
  EXPECT_NEAR(o.propellant_remaining, 10.2, 0.5);
  EXPECT_NEAR(o.propellant_remaining / 420.0, 0.024, 0.0015);
  const double dv = kG0 * 310.0 * std::log(550.0 / (130.0 + o.propellant_remaining));
  EXPECT_NEAR(dv, 4150.0, 20.0);
  // Sanity of the rest: burn 1 ~ 197 s (420 kg at 1.97 kg/s is 213 s), cutoff near 79 km,
  // a few-second circularisation, max q ~1.4 kPa, LITVC ~0.5 kg.
  EXPECT_NEAR(o.burn1_duration, 197.0, 5.0);
  EXPECT_NEAR(o.burn1_cutoff_alt, 79e3, 5e3);
  EXPECT_GT(o.burn2_duration, 5.0);
  EXPECT_LT(o.burn2_duration, 20.0);
  EXPECT_GT(o.coast_duration, 600.0);
  EXPECT_NEAR(o.max_q, 1435.0, 100.0);
  EXPECT_NEAR(o.litvc_propellant, 0.5, 0.1);
}

TEST(MavNavigation, ZeroErrorsNavigatedEqualsTrue) {
  MavTrajectory tr;
  run_mav(MavInputs{}, {}, &tr);
  // With dtheta = 0, s_a = 0 and b_a = 0 the navigated derivative is computed from the same
  // numbers as the true one: bit-identical, not just close.
  for (const auto& p : tr.points) {
    ASSERT_EQ(p.r, p.r_nav);
    ASSERT_EQ(p.v, p.v_nav);
  }
  MavInputs err;
  err.att_pitch = 0.1;
  run_mav(err, {}, &tr);
  EXPECT_GT((tr.points.back().r - tr.points.back().r_nav).norm(), 100.0);  // [m]
}

TEST(MavNavigation, RollErrorRotatesThePlane) {
  // An error rho about the launch vertical U0 rotates the navigation frame about U0: the
  // guidance flies the target plane in the navigation frame, so the true plane normal is n_T
  // rotated about U0 by rho (point-mass gravity is symmetric about any axis through the centre;
  // the initial velocity mismatch rho U0 x v0 is ~in-plane). With n_T = -cos(b) E + sin(b) N
  // at the site, U0 x n_T = -cos(b) N - sin(b) E, whose z component is -cos(b) cos(phi); so
  // d(cos i) = -rho cos(b) cos(phi) and di = rho cos(b) cos(phi) / sin(i)
  //   = rho x 0.99848 x 0.94865 / 0.99863 = 0.9485 rho,
  // b = asin(cos 93 / cos 18.44) = -3.163 deg. Measured 0.9544 (J2 and the rotation of the
  // initial velocity account for the rest); tolerance 2 %.
  const double expected = std::cos(std::asin(std::cos(93 * kDeg) / std::cos(18.44 * kDeg))) *
                          std::cos(18.44 * kDeg) / std::sin(93 * kDeg);
  EXPECT_NEAR(expected, 0.9485, 1e-4);
  const double i0 = run_mav(MavInputs{}).inclination;
  for (double roll : {-0.3, 0.3, 0.9}) {
    MavInputs in;
    in.att_roll = roll;
    const double di = run_mav(in).inclination - i0;
    EXPECT_NEAR(di / (roll * kDeg), expected, 0.02 * expected) << roll;
  }
}

TEST(MavNavigation, AccelerometerBiasIntegratesIntoVelocityError) {
  // 4.6: the navigation integrates f_nav = f + b_a; the nav-minus-true velocity error grows as
  // b_a t (plus the gravity-gradient feedback ~ (mu/r^3) b_a t^3 / 6, 0.3 % at 100 s, 1 % at
  // 196 s). 50 micro-g = 4.903e-4 m/s^2 along inertial x.
  MavInputs in;
  in.b_ax = 50.0;
  MavTrajectory tr;
  run_mav(in, {}, &tr);
  const double b = 50e-6 * kG0;
  int checked = 0;
  for (const auto& p : tr.points) {
    if (std::fabs(p.t - 100.0) < 1e-9 || std::fabs(p.t - 196.0) < 1e-9) {
      const Vector3d dv = p.v_nav - p.v;
      EXPECT_NEAR(dv.x() / (b * p.t), 1.0, 0.02) << p.t;
      EXPECT_LT(std::fabs(dv.y()), 0.01 * b * p.t);
      ++checked;
    }
  }
  EXPECT_EQ(checked, 2);
  // The spec's cross-check: a leveling error of b_a / g_Mars is 0.0076 deg per 50 micro-g,
  // well below the 0.1 deg attitude-knowledge sd (so the bias inputs stay minor).
  EXPECT_NEAR(b / 3.71 / kDeg, 0.0076, 0.0001);
}

TEST(MavLitvc, NoMomentSourcesNoInjectant) {
  // k_Cm = 0, eps = 0, y_cg = 0: only the steering term I_t |u''| remains, which at
  // dpsi_L = 0 is (40 deg / 16 s)^2 I_t ~ 0.5 N m in the pitch-over plus two kinks of the law
  // (t = 4 s and 20 s): 3.4e-3 kg measured against 0.50 kg nominal.
  MavInputs in;
  in.k_Cm = 0.0;
  const MavOutputs o = run_mav(in);
  EXPECT_LT(o.litvc_propellant, 0.01);
  EXPECT_GT(o.litvc_propellant, 0.0);
  // No aerodynamic moment in vacuum either: the same steering-only figure.
  MavOptions vac;
  vac.atmosphere = MarsAtmosphere::None;
  EXPECT_NEAR(run_mav(MavInputs{}, vac).litvc_propellant, o.litvc_propellant, 1e-3);
}

TEST(MavLitvc, GrowsWithAzimuthOffsetAndMomentSlope) {
  // |dpsi_L| from 0 to 90 deg, either sign: the yaw manoeuvre's sideslip at q ~ 50-160 Pa.
  // Measured 0.499 / 0.578-0.601 / 0.668-0.698 kg at 0 / 45 / 90 deg and 0.61 at 180 deg
  // (the maximum is near 135 deg, where the sideslip lasts longest: not monotonic to 180).
  double prev_pos = run_mav(MavInputs{}).litvc_propellant, prev_neg = prev_pos;
  const double l0 = prev_pos;
  for (double d : {45.0, 90.0}) {
    MavInputs p, n;
    p.dpsi_L = d;
    n.dpsi_L = -d;
    const double lp = run_mav(p).litvc_propellant, ln = run_mav(n).litvc_propellant;
    EXPECT_GT(lp, prev_pos + 0.05) << d;
    EXPECT_GT(ln, prev_neg + 0.05) << d;
    prev_pos = lp;
    prev_neg = ln;
  }
  MavInputs back;
  back.dpsi_L = 180.0;
  EXPECT_GT(run_mav(back).litvc_propellant, l0 + 0.05);
  // k_Cm: the aero moment dominates, so LITVC is nearly proportional to k_Cm: measured
  // 0.350 / 0.499 / 0.649 kg at 0.7 / 1 / 1.3 (slope 0.50 kg per unit k_Cm).
  double prev = 0;
  for (double k : {0.7, 1.0, 1.3}) {
    MavInputs in;
    in.k_Cm = k;
    const double l = run_mav(in).litvc_propellant;
    EXPECT_GT(l, prev + 0.1) << k;
    prev = l;
  }
  // And with the amplification K: injectant ~ 1 / K.
  MavInputs k22;
  k22.K = 2.2;
  EXPECT_NEAR(run_mav(k22).litvc_propellant / l0, 2.0 / 2.2, 0.01);
}

TEST(MavFailures, ExhaustionGivesItsFlagAndFiniteOutputs) {
  // k_T = 0.9: longer burn, more gravity loss; 10 kg of margin does not cover it.
  MavInputs in;
  in.k_T = 0.9;
  MavOutputs o = run_mav(in);
  EXPECT_EQ(o.status, kMavExhaustedBurn1);
  EXPECT_TRUE(all_finite(o));
  EXPECT_NEAR(o.propellant_remaining, 0.0, 1e-6);  // the exhaustion event is located
  EXPECT_GT(o.coast_duration, 0.0);                // coasted to apoapsis
  EXPECT_EQ(o.burn2_duration, 0.0);
  EXPECT_LT(o.periapsis_alt, 0.0);
  // 16 kg more inert mass (~0.73 kg of propellant each): burn 1 still reaches its cutoff, the
  // tanks run dry 8.3 s into the ~10 s burn 2 (flag 1), periapsis ~330 km.
  in = MavInputs{};
  in.dm_inert = 16.0;
  o = run_mav(in);
  EXPECT_EQ(o.status, kMavExhaustedBurn2);
  EXPECT_TRUE(all_finite(o));
  EXPECT_GT(o.burn2_duration, 0.0);
  EXPECT_LT(o.periapsis_alt, 450e3);
  EXPECT_NEAR(o.propellant_remaining, 0.0, 1e-6);
  // Too little thrust to fly: ground impact (flag 3).
  in = MavInputs{};
  in.k_T = 0.3;
  o = run_mav(in);
  EXPECT_EQ(o.status, kMavGroundImpact);
  EXPECT_TRUE(all_finite(o));
}

TEST(MavFailures, NeverNonFiniteForExtremeInputs) {
  std::vector<MavInputs> battery;
  auto add = [&](auto set) {
    MavInputs in;
    set(in);
    battery.push_back(in);
  };
  add([](MavInputs& i) { i.k_T = 0.0; });
  add([](MavInputs& i) { i.k_T = 3.0; });
  add([](MavInputs& i) { i.k_Isp = 0.0; });
  add([](MavInputs& i) { i.K = 0.0; });
  add([](MavInputs& i) { i.dx_cg = -1.5; });
  add([](MavInputs& i) { i.dm_p = -420.0; });
  add([](MavInputs& i) { i.dm_inert = -200.0; });
  add([](MavInputs& i) { i.k_rho = 50.0; });
  add([](MavInputs& i) { i.dT = -300.0; });
  add([](MavInputs& i) {
    i.w_E = 200.0;
    i.w_N = -200.0;
  });
  add([](MavInputs& i) { i.de0 = -80.0; });
  add([](MavInputs& i) { i.de0 = 10.0; });
  add([](MavInputs& i) { i.att_pitch = 30.0; });
  add([](MavInputs& i) { i.b_gx = 1e4; });
  add([](MavInputs& i) { i.s_a = 1e6; });
  add([](MavInputs& i) { i.b_az = 1e6; });
  add([](MavInputs& i) {
    i.eps_p = 20.0;
    i.k_Cm = 10.0;
  });
  add([](MavInputs& i) { i.k_T = std::numeric_limits<double>::quiet_NaN(); });
  add([](MavInputs& i) { i.att_roll = std::numeric_limits<double>::infinity(); });
  for (size_t k = 0; k < battery.size(); ++k) {
    MavTrajectory tr;
    const MavOutputs o = run_mav(battery[k], {}, &tr);
    EXPECT_TRUE(all_finite(o)) << k;
    EXPECT_GE(o.status, 0) << k;
    EXPECT_LE(o.status, kMavNumerical) << k;
  }
  MavInputs nan_in;
  nan_in.k_T = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(run_mav(nan_in).status, kMavNumerical);
}

TEST(MavDeterminism, TwoRunsAreBitIdentical) {
  MavInputs in;
  in.dpsi_L = 77.0;
  in.att_roll = 0.2;
  in.b_gy = 0.04;
  in.k_Cm = 1.17;
  const MavOutputs a = run_mav(in), b = run_mav(in);
  EXPECT_EQ(std::memcmp(&a, &b, sizeof(MavOutputs)), 0);
  MavTrajectory ta, tb;
  run_mav(in, {}, &ta);
  const MavOutputs c = run_mav(in, {}, &tb);
  EXPECT_EQ(std::memcmp(&a, &c, sizeof(MavOutputs)), 0);  // recording changes nothing
  ASSERT_EQ(ta.points.size(), tb.points.size());
  EXPECT_EQ(ta.points.back().r, tb.points.back().r);
}

TEST(MavInputs, NamesOrderAndRoundTrip) {
  const std::vector<UqVariable> v = mav_input_variables();
  ASSERT_EQ(static_cast<int>(v.size()), kMavInputCount);
  const char* names[] = {"k_T",   "k_Isp", "dm_p",   "eps_p", "eps_y",    "K",         "dm_inert",
                         "dx_cg", "y_cg",  "k_CD",   "k_CN",  "k_Cm",     "k_rho",     "dT",
                         "w_E",   "w_N",   "dpsi_L", "de0",   "att_roll", "att_pitch", "att_yaw",
                         "b_gx",  "b_gy",  "b_gz",   "b_ax",  "b_ay",     "b_az",      "s_a"};
  const char* units[] = {"",    "",      "kg",    "deg",   "deg", "",    "kg",  "m",   "mm",  "",
                         "",    "",      "",      "K",     "m/s", "m/s", "deg", "deg", "deg", "deg",
                         "deg", "deg/h", "deg/h", "deg/h", "ug",  "ug",  "ug",  "ppm"};
  for (int i = 0; i < kMavInputCount; ++i) {
    EXPECT_EQ(v[i].name, names[i]);
    EXPECT_EQ(v[i].unit, units[i]) << names[i];
    EXPECT_FALSE(v[i].description.empty());
  }
  double x[kMavInputCount];
  for (int i = 0; i < kMavInputCount; ++i) x[i] = 0.5 + i;
  const MavInputs in = mav_inputs_from(x);
  EXPECT_EQ(in.k_T, 0.5);
  EXPECT_EQ(in.K, 5.5);
  EXPECT_EQ(in.dpsi_L, 16.5);
  EXPECT_EQ(in.att_roll, 18.5);
  EXPECT_EQ(in.s_a, 27.5);
  double back[kMavInputCount];
  mav_inputs_to(in, back);
  for (int i = 0; i < kMavInputCount; ++i) EXPECT_EQ(back[i], x[i]);
  // Default = nominal.
  mav_inputs_to(MavInputs{}, back);
  for (int i = 0; i < kMavInputCount; ++i) {
    const double expect = (i == 0 || i == 1 || i == 9 || i == 10 || i == 11 || i == 12) ? 1.0
                          : i == 5                                                      ? 2.0
                                                                                        : 0.0;
    EXPECT_EQ(back[i], expect) << names[i];
  }
}

TEST(MavUq, AdapterConvertsUnits) {
  const UqModel m = mav_uq_model();
  ASSERT_EQ(m.inputs.size(), 28u);
  ASSERT_EQ(m.outputs.size(), 11u);
  const char* names[] = {"periapsis_alt",  "apoapsis_alt",     "inclination",
                         "eccentricity",   "litvc_propellant", "propellant_remaining",
                         "max_q",          "burn1_duration",   "burn1_cutoff_alt",
                         "coast_duration", "burn2_duration"};
  const char* units[] = {"km", "km", "deg", "", "kg", "kg", "Pa", "s", "km", "s", "s"};
  for (int j = 0; j < 11; ++j) {
    EXPECT_EQ(m.outputs[j].name, names[j]);
    EXPECT_EQ(m.outputs[j].unit, units[j]);
  }
  MavInputs in;
  in.att_pitch = 0.05;
  in.dpsi_L = -30;
  double x[28], y[11];
  mav_inputs_to(in, x);
  const int status = m.evaluate(x, y);
  const MavOutputs o = run_mav(in);
  EXPECT_EQ(status, o.status);
  EXPECT_EQ(y[0], o.periapsis_alt * 1e-3);
  EXPECT_EQ(y[1], o.apoapsis_alt * 1e-3);
  EXPECT_EQ(y[2], o.inclination / kDeg);
  EXPECT_EQ(y[4], o.litvc_propellant);
  EXPECT_EQ(y[8], o.burn1_cutoff_alt * 1e-3);
  EXPECT_EQ(y[10], o.burn2_duration);
}

}  // namespace
}  // namespace apsis::compute

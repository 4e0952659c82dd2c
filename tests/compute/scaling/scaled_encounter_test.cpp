// Tests of compute/scaling/pc_gradient.h and scaled_encounter.h: the spec's worked numbers
// (../shared/specs/scaled-pc-realism-manoeuvre.md 1.4, 2.2, 2.5 case A), the 40-digit Pc oracle
// of tests/fixtures/pc_oracle.json, and the scipy oracle of Pc(Kp, Ks) and its derivatives for
// anisotropic rotated encounters (tests/fixtures/make_scaled_pc_oracle.py).
#include "compute/scaling/scaled_encounter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "compute/core/input_error.h"
#include "compute/pc/foster.h"
#include "compute/scaling/pc_gradient.h"
#include "tests/support/cases.h"
#include "tests/support/scaling_cases.h"
#include "tests/support/shared.h"

namespace apsis::compute {
namespace {

using test::rel;

ScaledEncounter case_a() { return test::scaling_case_a(); }

TEST(ScaledPc, BaselineIsotropicOracle) {
  // Spec 1.4 [O]: isotropic, d = 100 m, R = 10 m, Pc(sigma) to rel 1e-6 (7 digits given).
  const double sigma[] = {10, 30, 50, 70.5331, 100, 300, 1000};
  const double expected[] = {3.413649e-20, 2.425361e-04, 2.733593e-03, 3.678810e-03,
                             3.028864e-03, 5.253952e-04, 4.974939e-05};
  for (int i = 0; i < 7; ++i) {
    const PcGradient g =
        pc_gradient(Vector2d(100, 0), sigma[i] * sigma[i] * Matrix2d::Identity(), 10.0);
    EXPECT_LT(rel(g.pc, expected[i]), 1e-6) << "sigma " << sigma[i];
  }
}

TEST(ScaledPc, GradientPcMatchesFortyDigitOracle) {
  // The 197 principal-axis cases of tests/fixtures/pc_oracle.json (mpmath, 40 digits), from
  // 1e-329 to 0.93, both quadrature paths: pc_gradient's Pc must hold pc_foster's 1e-10.
  const auto cases = test::load_json(test::source_dir() / "tests/fixtures/pc_oracle.json");
  ASSERT_GT(cases["cases"].size(), 190u);
  double worst = 0;
  int fast = 0;
  for (const auto& c : cases["cases"]) {
    const std::string text = c["pc"];
    const size_t epos = text.find('e');
    const double expected_log10 =
        std::log10(std::stod(text.substr(0, epos))) +
        (epos == std::string::npos ? 0 : std::stoi(text.substr(epos + 1)));
    const double sx = c["sx"], sy = c["sy"];
    Matrix2d a = Matrix2d::Zero();
    a(0, 0) = sx * sx;
    a(1, 1) = sy * sy;
    const PcGradient g = pc_gradient(Vector2d(c["xm"], c["ym"]), a, c["r"]);
    const double err = std::fabs(g.log_pc / std::log(10.0) - expected_log10);
    EXPECT_LT(err, 4.3e-11) << c.dump();  // 1e-10 relative on Pc
    worst = std::max(worst, err);
    fast += g.fast;
  }
  std::printf("pc_gradient vs 40-digit oracle: worst |d log10 Pc| %.2e (%d fast of %zu)\n", worst,
              fast, cases["cases"].size());
}

TEST(ScaledPc, GradientAgreesWithDifferencesOfFosterOnBothPaths) {
  // d ln Pc / d ln sigma on each principal axis of the 197 encounters of pc_oracle.json (down
  // to Pc 1e-329, both quadrature paths) against a Richardson-extrapolated central difference of
  // pc_foster's log10 Pc (an independent code; its 1e-12 accuracy over a 1e-3 step leaves ~1e-9):
  // |g - fd| <= 1e-7 (1 + |g|).
  const auto cases = test::load_json(test::source_dir() / "tests/fixtures/pc_oracle.json");
  double worst = 0;
  int adaptive = 0;
  for (const auto& c : cases["cases"]) {
    const double xm = c["xm"], ym = c["ym"], sx = c["sx"], sy = c["sy"], r = c["r"];
    Matrix2d ax = Matrix2d::Zero(), ay = Matrix2d::Zero();
    ax(0, 0) = sx * sx;
    ay(1, 1) = sy * sy;
    const PcGradient g = pc_gradient(Vector2d(xm, ym), ax + ay, r);
    adaptive += !g.fast;
    const double gx = 2 * g.dlnpc_dcov.cwiseProduct(ax).sum();
    const double gy = 2 * g.dlnpc_dcov.cwiseProduct(ay).sum();
    auto lnpc = [&](double fx, double fy) {
      return pc_foster_principal(xm, ym, sx * fx, sy * fy, r).log10_pc * std::log(10.0);
    };
    auto fd = [&](bool along_x) {
      auto d = [&](double h) {
        const double up = std::exp(h), dn = std::exp(-h);
        return along_x ? (lnpc(up, 1) - lnpc(dn, 1)) / (2 * h)
                       : (lnpc(1, up) - lnpc(1, dn)) / (2 * h);
      };
      return (4 * d(5e-4) - d(1e-3)) / 3;
    };
    const double ex = std::fabs(gx - fd(true)) / (1 + std::fabs(gx));
    const double ey = std::fabs(gy - fd(false)) / (1 + std::fabs(gy));
    EXPECT_LT(ex, 1e-7) << c.dump() << " g_x " << gx;
    EXPECT_LT(ey, 1e-7) << c.dump() << " g_y " << gy;
    worst = std::max({worst, ex, ey});
  }
  std::printf("gradient vs differences of pc_foster: worst %.2e (%d adaptive of %zu)\n", worst,
              adaptive, cases["cases"].size());
}

TEST(ScaledPc, CaseAPointValues) {
  // Spec 2.5 case A table [O], rel 1e-6; scaled_pc (foster) and the one-pass gradient kernel.
  const ScaledEncounter e = case_a();
  const double pts[][3] = {{1, 1, 4.065493e-04},   {0.5, 0.5, 1.098633e-04}, {2, 2, 1.996097e-04},
                           {0.5, 1, 4.080889e-04}, {1, 0.5, 2.639095e-04},   {2, 1, 3.560656e-04},
                           {1, 2, 2.256908e-04},   {0.1, 1, 4.059717e-04},   {1, 0.1, 6.400886e-05},
                           {3, 0.3, 3.302467e-04}};
  double worst = 0;
  for (const auto& p : pts) {
    const double a = scaled_pc(e, p[0], p[1]).pc, b = scaled_pc_point(e, p[0], p[1]).pc;
    EXPECT_LT(rel(a, p[2]), 1e-6) << p[0] << "," << p[1];
    EXPECT_LT(rel(b, p[2]), 1e-6) << p[0] << "," << p[1];
    worst = std::max({worst, rel(a, p[2]), rel(b, p[2])});
  }
  std::printf("case A point values: worst rel %.2e\n", worst);
}

TEST(ScaledPc, CaseADerivativesAndFlags) {
  // Spec 2.5 case A at (1, 1): exact dPc/dKp = -1.632698e-05, dPc/dKs = -6.530790e-05 (rel 1e-6),
  // both objects and the combined scaling diluted (D1p, D1s, D2).
  const ScaledPcPoint p = scaled_pc_point(case_a(), 1, 1);
  EXPECT_LT(rel(p.dpc_dkp, -1.632698e-05), 1e-6) << p.dpc_dkp;
  EXPECT_LT(rel(p.dpc_dks, -6.530790e-05), 1e-6) << p.dpc_dks;
  std::printf("case A dPc/dKp %.7e (rel %.1e), dPc/dKs %.7e (rel %.1e)\n", p.dpc_dkp,
              rel(p.dpc_dkp, -1.632698e-05), p.dpc_dks, rel(p.dpc_dks, -6.530790e-05));
  EXPECT_TRUE(p.d1p);
  EXPECT_TRUE(p.d1s);
  EXPECT_TRUE(p.d2);
  // Small-HBR criterion of spec 2.3 (0.36 < 0.40, 1.44 < 1.60) agrees in sign with g: m < sqrt(2).
  EXPECT_LT(p.g_p + p.g_s, 0);
}

TEST(ScaledPc, CaseAOneFactorMaxima) {
  // Spec 2.5 case A [O]: K* 0.948420 / 0.705336 / 0.935080 (rel 1e-4), Pc_max 4.087550e-04 for
  // all three (rel 1e-6).
  const ScaledEncounter e = case_a();
  const ScaleMaximum c = max_combined(e, 1e-3, 1e3), p = max_primary(e, 1e-3, 1e3),
                     s = max_secondary(e, 1e-3, 1e3);
  EXPECT_LT(rel(c.k_star, 0.948420), 1e-4);
  EXPECT_LT(rel(p.k_star, 0.705336), 1e-4);
  EXPECT_LT(rel(s.k_star, 0.935080), 1e-4);
  for (const ScaleMaximum* m : {&c, &p, &s}) {
    EXPECT_LT(rel(m->pc_max, 4.087550e-04), 1e-6);
    EXPECT_FALSE(m->at_bound);
  }
  std::printf("case A K*: %.6f %.6f %.6f; Pc_max rel %.1e %.1e %.1e; evaluations %d %d %d\n",
              c.k_star, p.k_star, s.k_star, rel(c.pc_max, 4.087550e-04),
              rel(p.pc_max, 4.087550e-04), rel(s.pc_max, 4.087550e-04), c.evaluations,
              p.evaluations, s.evaluations);
}

TEST(ScaledPc, IsotropicExactMaxima) {
  // Spec 2.2 [O] table: exact sigma* (rel 1e-4) and Pc_max (rel 1e-6) over sigma for A = s^2 I.
  const double rows[][4] = {{100, 10, 70.5331, 3.678810e-03},
                            {50, 10, 34.9951, 1.471619e-02},
                            {1000, 10, 707.089, 3.678794e-05},
                            {1000, 20, 707.036, 1.471518e-04}};
  double worst_k = 0, worst_pc = 0;
  for (const auto& r : rows) {
    const ScaleMaximum m = maximize_over_scale(Vector2d(r[0], 0), Matrix2d::Identity(),
                                               Matrix2d::Zero(), r[1], 1, 1e5);
    EXPECT_LT(rel(m.k_star, r[2]), 1e-4) << "d " << r[0] << " R " << r[1] << " got " << m.k_star;
    EXPECT_LT(rel(m.pc_max, r[3]), 1e-6) << "d " << r[0] << " R " << r[1] << " got " << m.pc_max;
    worst_k = std::max(worst_k, rel(m.k_star, r[2]));
    worst_pc = std::max(worst_pc, rel(m.pc_max, r[3]));
  }
  std::printf("isotropic maxima: worst rel sigma* %.2e, Pc_max %.2e\n", worst_k, worst_pc);
}

TEST(ScaledPc, AlfanoAspectRatioMaxima) {
  // Spec 2.2 [O] table, d = 1000 m, R = 10 m: exact max over sigma_major of Pc with
  // A = diag(smaj^2, smaj^2 / AR^2), miss on the major axis (rel 1e-6). AR = inf is the rank-1
  // covariance (CARA's clipping leaves a 1e-3 m minor sigma): sigma* = 999.9833, 4.839414e-03.
  const double rows[][2] = {{1, 3.678794e-05},   {2, 7.357037e-05},    {5, 1.838295e-04},
                            {10, 3.669723e-04},  {20, 7.285275e-04},   {50, 1.734183e-03},
                            {100, 3.000628e-03}, {1000, 4.815156e-03}, {INFINITY, 4.839414e-03}};
  double worst = 0;
  for (const auto& r : rows) {
    Matrix2d shape = Matrix2d::Zero();
    shape(0, 0) = 1;
    shape(1, 1) = std::isinf(r[0]) ? 0.0 : 1.0 / (r[0] * r[0]);
    const ScaleMaximum m =
        maximize_over_scale(Vector2d(1000, 0), shape, Matrix2d::Zero(), 10.0, 1, 1e6);
    EXPECT_LT(rel(m.pc_max, r[1]), 1e-6) << "AR " << r[0] << " got " << m.pc_max;
    worst = std::max(worst, rel(m.pc_max, r[1]));
    if (std::isinf(r[0])) {
      EXPECT_LT(rel(m.k_star, 999.9833), 1e-4) << m.k_star;
    }
  }
  std::printf("Alfano AR maxima: worst rel %.2e\n", worst);
}

TEST(ScaledPc, AnisotropicScipyOracle) {
  // tests/fixtures/scaled_pc_oracle.json (scipy dblquad in the plane's own axes; derivatives
  // checked there against Richardson differences): Pc rel 1e-8, dPc/dK to 1e-7 of
  // max(|dPc/dK|, Pc), i.e. d ln Pc / d ln K to ~1e-7 absolute, which decides the D1 flags.
  const auto j = test::load_json(test::source_dir() / "tests/fixtures/scaled_pc_oracle.json");
  ASSERT_EQ(j["cases"].size(), 3u);
  double worst_pc = 0, worst_d = 0;
  for (const auto& c : j["cases"]) {
    const ScaledEncounter e = make_scaled_encounter(
        Vector2d(c["miss"][0], c["miss"][1]), test::json_matrix<2>(c["cov_primary"]),
        test::json_matrix<2>(c["cov_secondary"]), c["hbr"]);
    for (const auto& p : c["points"]) {
      const double kp = p["kp"], ks = p["ks"], pc = p["pc"];
      const ScaledPcPoint s = scaled_pc_point(e, kp, ks);
      const double dp = p["dpc_dkp"], ds = p["dpc_dks"];
      const double ep = std::fabs(s.dpc_dkp - dp) / std::max(std::fabs(dp), pc);
      const double es = std::fabs(s.dpc_dks - ds) / std::max(std::fabs(ds), pc);
      EXPECT_LT(rel(s.pc, pc), 1e-8) << c["name"] << " " << kp << "," << ks;
      EXPECT_LT(rel(scaled_pc(e, kp, ks).pc, pc), 1e-8) << c["name"] << " " << kp << "," << ks;
      EXPECT_LT(ep, 1e-7) << c["name"] << " " << kp << "," << ks;
      EXPECT_LT(es, 1e-7) << c["name"] << " " << kp << "," << ks;
      EXPECT_EQ(s.d1p, dp < 0);
      EXPECT_EQ(s.d1s, ds < 0);
      worst_pc = std::max(worst_pc, rel(s.pc, pc));
      worst_d = std::max({worst_d, ep, es});
    }
  }
  std::printf("scipy oracle: worst Pc rel %.2e, worst derivative %.2e\n", worst_pc, worst_d);
}

TEST(ScaledPc, NominalEqualsFosterOfTheEncounterPlane) {
  // Pc(1, 1) from separate projections is pc_foster of make_encounter's plane: a real CDM event
  // (CARA's 53-case set) and the frames agree, to the rounding of the projection.
  APSIS_REQUIRE_SHARED();
  const auto cases = test::load_json(test::shared_dir() / "reference/pc_cara.json");
  int n = 0;
  double worst = 0;
  for (const auto& c : cases) {
    if (c["group"] != "cara_pcmethod_53") continue;
    ScaledEncounter se;
    Encounter enc;
    try {
      se = make_scaled_encounter(test::vec3(c["r1"]), test::vec3(c["v1"]), test::mat3(c["C1"]),
                                 test::vec3(c["r2"]), test::vec3(c["v2"]), test::mat3(c["C2"]),
                                 c["hbr"]);
      enc = test::encounter_of(c);
    } catch (const InputError&) {
      continue;  // the zero-relative-velocity cases have no plane
    }
    const double ref = pc_foster(enc.plane, c["hbr"]).pc;
    if (!(ref > 1e-300)) continue;
    // Projecting Cp and Cs apart and summing differs from projecting Cp + Cs by rounding,
    // eps |C| absolute [m^2]; on the minor eigenvalue that moves ln Pc by about
    // (1 + m^2) eps |C| / lambda_min, which reaches 1e-8 for the elongated 43613 events: the
    // tolerance is ten times that bound (and 1e-12 where it is smaller).
    const double c_norm = test::mat3(c["C1"]).norm() + test::mat3(c["C2"]).norm();
    const double lmin = enc.cov_plane_used.eigenvalues().real().minCoeff();
    const double m2 = enc.mahalanobis * enc.mahalanobis;
    const double tol = 1e-12 + 10 * (1 + m2) * 2.2e-16 * c_norm / lmin;
    EXPECT_LT(rel(scaled_pc(se, 1, 1).pc, ref), tol) << c["name"];
    EXPECT_LT(rel(scaled_pc_point(se, 1, 1).pc, ref), tol + 1e-9) << c["name"];
    worst = std::max(worst, rel(scaled_pc(se, 1, 1).pc, ref) / tol);
    EXPECT_LT((se.miss - enc.plane.miss).norm(), 1e-9 * enc.plane.miss.norm() + 1e-9);
    ++n;
  }
  EXPECT_GT(n, 40);
  std::printf("nominal vs pc_foster of make_encounter: worst error / tolerance %.2f\n", worst);
}

TEST(ScaledPc, EdgeCasesAndBadInput) {
  // Zero covariance: hard-body limit; no area; bad input is InputError.
  const ScaledEncounter e =
      make_scaled_encounter(Vector2d(5, 0), Matrix2d::Zero(), Matrix2d::Zero(), 10.0);
  EXPECT_EQ(scaled_pc(e, 1, 1).pc, 1.0);
  EXPECT_EQ(scaled_pc_point(e, 1, 1).pc, 1.0);
  EXPECT_EQ(pc_gradient(Vector2d(20, 0), Matrix2d::Zero(), 10.0).pc, 0.0);
  EXPECT_EQ(pc_gradient(Vector2d(20, 0), Matrix2d::Identity(), 0.0).pc, 0.0);
  EXPECT_THROW(make_scaled_encounter(Vector2d(5, 0), -Matrix2d::Identity(), Matrix2d::Zero(), 1),
               InputError);
  EXPECT_THROW(make_scaled_encounter(Vector2d(5, 0), Matrix2d::Identity(), Matrix2d::Zero(), -1),
               InputError);
  EXPECT_THROW(maximize_over_scale(Vector2d(5, 0), Matrix2d::Identity(), Matrix2d::Zero(), 1, 0, 1),
               InputError);
}

}  // namespace
}  // namespace apsis::compute

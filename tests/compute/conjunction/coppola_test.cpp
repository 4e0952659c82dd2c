// Tests of compute/conjunction/coppola.h: Orekit's two encounter-duration cases
// (../shared/reference/pc_orekit.json) and the behaviour CARA's conj_bounds_Coppola_UnitTest.m
// asserts. pc_cara.json holds no Coppola bound values (its "Pc3D_Coppola" is a probability), so
// CARA's numbers enter only through tests/compute/pc/hall3d_test.cpp, whose time windows start
// from these bounds.
#include "compute/conjunction/coppola.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "compute/core/constants.h"
#include "compute/frames/rtn.h"
#include "tests/support/cases.h"
#include "tests/support/shared.h"

namespace apsis::compute {
namespace {

using test::vec3;

nlohmann::json orekit_case(const std::string& name) {
  const auto all = test::load_json(test::shared_dir() / "reference/pc_orekit.json");
  for (const auto& c : all)
    if (c["name"] == name) return c;
  ADD_FAILURE() << "no case " << name;
  return {};
}

Matrix6d diag6(double a, double b, double c, double d, double e, double f) {
  Vector6d v;
  v << a, b, c, d, e, f;
  return v.asDiagonal();
}

struct Geometry {
  Vector3d r, v;  // secondary minus primary [m, m/s]
  Matrix6d cov;   // combined inertial [m^2 ...]
  double hbr;     // [m]
};

// Both RTN covariances (Orekit's QSW_INERTIAL: the CCSDS RTN axes, no rotation rate term)
// rotated to inertial and summed; Orekit sums them in the reference TNW frame, which is the same
// matrix rotated.
Geometry geometry(const nlohmann::json& in, const Vector3d& v_other, const Matrix6d& ref_rtn,
                  const Matrix6d& other_rtn) {
  const Vector3d r_ref = vec3(in["reference"]["position"]);
  const Vector3d v_ref = vec3(in["reference"]["velocity"]);
  const Vector3d r_oth = vec3(in["other"]["position"]);
  Geometry g;
  g.r = r_oth - r_ref;
  g.v = v_other - v_ref;
  g.cov = covariance_rtn_to_inertial(ref_rtn, r_ref, v_ref) +
          covariance_rtn_to_inertial(other_rtn, r_oth, v_other);
  g.hbr = in["radii"][0].get<double>() + in["radii"][1].get<double>();
  return g;
}

TEST(Coppola, OrekitShortEncounterDuration) {
  APSIS_REQUIRE_SHARED();
  // Orekit ShortTermEncounter2DDefinitionTest.testComputeShortEncounterDuration, via
  // ../shared/reference/pc_orekit.json "orekit/geometry/coppola_short_encounter_duration":
  // both covariances diag(100, 100, 200, 100, 100, 100) in RTN (as its "cov_6x6_rtn_both" says).
  const auto c = orekit_case("orekit/geometry/coppola_short_encounter_duration");
  const Matrix6d rtn = diag6(100, 100, 200, 100, 100, 100);
  const Geometry g = geometry(c["inputs"], vec3(c["inputs"]["other"]["velocity"]), rtn, rtn);
  const CoppolaBounds b = coppola_bounds_alpha(g.r, g.v, Matrix3d(g.cov.topLeftCorner<3, 3>()),
                                               g.hbr, kOrekitCoppolaAlpha);
  const double expected = c["expected"]["coppola_duration_s"];
  std::printf("Coppola short (Orekit): %.17g s, expected %.17g s, |diff| %.2e\n", b.duration,
              expected, std::fabs(b.duration - expected));
  EXPECT_NEAR(b.duration, expected, c["tol"]["coppola_duration_s"].get<double>());
  EXPECT_NEAR(b.tau1 - b.tau0, b.duration, 1e-15);
}

TEST(Coppola, OrekitLongEncounterDuration) {
  APSIS_REQUIRE_SHARED();
  // Orekit testComputeLongEncounterDuration, pc_orekit.json
  // "orekit/geometry/coppola_long_encounter_duration": the other object's velocity is
  // 7668.631425 (0, cos 0.01 deg, -sin 0.01 deg) m/s and its RTN covariance has the position
  // block [[100, 50, 40], [50, 100, 30], [40, 30, 200]], velocity diag 100 (the JSON gives
  // these as text, so they are built here from it).
  //
  // Orekit's 254.56056997152353 s is not Coppola's formula: its computeCoppolaEncounterDuration
  // takes b'b as b.multiplyTransposed(b).getEntry(0, 0) = b_x^2 and b'w as b_x w_x (the first
  // component of b = P^-1 w only, in its encounter frame z = v_rel, y = z x r_rel, x = y x z).
  // The short case has w = 0, where that does not matter. So: (1) apsis's duration is checked
  // against the same quantities written through A^-1 instead of the C12b partition
  // (sigma_v^2 = 1/(A^-1)_zz, b = -(A^-1)_xy,z / (A^-1)_zz); (2) the JSON value is reproduced by
  // Orekit's single-component expression evaluated here, to its tolerance (1e-14 s is Orekit's
  // regression tolerance, below one ulp of 254.56 s, so 4 ulps are allowed).
  const auto c = orekit_case("orekit/geometry/coppola_long_encounter_duration");
  const double ang = 0.01 * kPi / 180;
  const Vector3d v_other = 7668.631425 * Vector3d(0, std::cos(ang), -std::sin(ang));
  Matrix6d other = diag6(100, 100, 200, 100, 100, 100);
  other(0, 1) = other(1, 0) = 50;
  other(0, 2) = other(2, 0) = 40;
  other(1, 2) = other(2, 1) = 30;
  const Geometry g = geometry(c["inputs"], v_other, diag6(100, 100, 200, 100, 100, 100), other);
  const Matrix3d a = g.cov.topLeftCorner<3, 3>();
  const CoppolaBounds b = coppola_bounds_alpha(g.r, g.v, a, g.hbr, kOrekitCoppolaAlpha);

  // Orekit's encounter frame and both evaluations of the formula in it.
  const Vector3d z = g.v.normalized();
  const Vector3d y = z.cross(g.r).normalized();
  const Vector3d x = y.cross(z);
  Matrix3d rot;
  rot << x.transpose(), y.transpose(), z.transpose();
  const Matrix3d ae = rot * a * rot.transpose();
  const double speed = g.v.norm(), k = 2 * std::sqrt(2.0) * kOrekitCoppolaAlpha;
  const Matrix3d ai = ae.inverse();
  const Vector2d bvec = -ai.block<2, 1>(0, 2) / ai(2, 2);
  const double btb = bvec.squaredNorm();
  const double coppola =
      (k * std::sqrt(1 / ai(2, 2)) + g.hbr * (std::sqrt(1 + btb) + std::sqrt(btb))) / speed;
  const Vector2d w = ae.block<2, 1>(0, 2);
  const Vector2d bp = ae.topLeftCorner<2, 2>().inverse() * w;
  const double b0 = bp(0) * bp(0);
  const double orekit =
      (k * std::sqrt(ae(2, 2) - bp(0) * w(0)) + g.hbr * (std::sqrt(1 + b0) + std::sqrt(b0))) /
      speed;

  const double expected = c["expected"]["coppola_duration_s"];
  const double tol = std::max(c["tol"]["coppola_duration_s"].get<double>(),
                              4 * std::numeric_limits<double>::epsilon() * expected);
  std::printf(
      "Coppola long: apsis %.17g s (check %.17g s); Orekit's expression %.17g s, its "
      "value %.17g s (|diff| %.1e); Orekit is %.2f %% longer\n",
      b.duration, coppola, orekit, expected, std::fabs(orekit - expected),
      100 * (expected / b.duration - 1));
  EXPECT_NEAR(b.duration, coppola, 1e-12 * coppola);
  EXPECT_NEAR(orekit, expected, tol);
  EXPECT_GT(std::fabs(b.duration - expected), 0.5);  // the 0.29 % is Orekit's, not ours
}

TEST(Coppola, CaraBehaviour) {
  // conj_bounds_Coppola_UnitTest.m: its conjunction (HBR 14.8 m, gamma 1e-16); a 3x3 and a 6x6
  // covariance give the same bounds, a zero relative velocity gives -inf/+inf.
  const Vector3d r1(-2622716.15829145, 1698990.97254698, 7053401.88278209);
  const Vector3d v1(-4128.50471893557, -5878.79564655151, -118.60127274469);
  const Vector3d r2(-2631783.12714667, 1685565.41148418, 7053328.56776558);
  const Vector3d v2(-4112.58245687929, -5889.50355090998, -126.881531658755);
  Matrix3d a;
  a << 30945.8960599633 + 37176528.2096518, 44172.992380352 + 51779295.1953059,
      1094.127029015 + 1237287.58668701, 44172.992380352 + 51779295.195306,
      63081.0350093601 + 72120313.4426337, 1600.54857635509 + 1723250.32582261,
      1094.127029015 + 1237287.58668701, 1600.54857635509 + 1723250.32582261,
      110.587616642047 + 41984.4552410924;
  Matrix6d c6 = Matrix6d::Identity();
  c6.topLeftCorner<3, 3>() = a;
  const CoppolaBounds b3 = coppola_bounds(r2 - r1, v2 - v1, a, 14.8);
  const CoppolaBounds b6 = coppola_bounds(r2 - r1, v2 - v1, c6, 14.8);
  EXPECT_EQ(b3.tau0, b6.tau0);
  EXPECT_EQ(b3.tau1, b6.tau1);
  EXPECT_LT(b3.tau0, b3.tau0_gamma1);
  EXPECT_LT(b3.tau0_gamma1, b3.tau1_gamma1);
  EXPECT_LT(b3.tau1_gamma1, b3.tau1);
  const CoppolaBounds z = coppola_bounds(r2 - r1, Vector3d::Zero(), a, 14.8);
  EXPECT_EQ(z.tau0, -std::numeric_limits<double>::infinity());
  EXPECT_EQ(z.tau1, std::numeric_limits<double>::infinity());
  EXPECT_EQ(z.tau0_gamma1, -std::numeric_limits<double>::infinity());
  EXPECT_EQ(z.tau1_gamma1, std::numeric_limits<double>::infinity());
}

TEST(Coppola, ClosedFormAndGamma) {
  // Along-track uncorrelated with the plane (b = 0): tau = -/+ (alpha sqrt2 sigma) / v with the
  // sphere adding R on the entry side only (dmax = R, dmin = 0); erfcinv(1e-16) = 5.8723700905.
  const double sigma = 30, speed = 1000, hbr = 10;
  const Matrix3d a = Vector3d(sigma * sigma, 50 * 50, 70 * 70).asDiagonal();
  const CoppolaBounds b = coppola_bounds(Vector3d(0, 20, -5), Vector3d(speed, 0, 0), a, hbr);
  const double alpha = coppola_alpha(kCoppolaGamma);
  EXPECT_NEAR(alpha, 5.8723700904539631, 1e-12);
  EXPECT_NEAR(b.tau0, -(alpha * std::sqrt(2.0) * sigma + hbr) / speed, 1e-15);
  EXPECT_NEAR(b.tau1, alpha * std::sqrt(2.0) * sigma / speed, 1e-15);
  EXPECT_NEAR(b.tau0_gamma1, -hbr / speed, 1e-17);
  EXPECT_NEAR(b.tau1_gamma1, 0.0, 1e-17);
  EXPECT_NEAR(b.midpoint, 0.5 * (b.tau0 + b.tau1), 1e-17);
  // gamma = 1: alpha = 0, the bounds collapse to the sphere's own.
  const CoppolaBounds g1 = coppola_bounds(Vector3d(0, 20, -5), Vector3d(speed, 0, 0), a, hbr, 1.0);
  EXPECT_NEAR(g1.tau0, b.tau0_gamma1, 1e-17);
  EXPECT_NEAR(g1.tau1, b.tau1_gamma1, 1e-17);
}

}  // namespace
}  // namespace apsis::compute

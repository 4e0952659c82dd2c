// Tests of compute/conjunction (encounter geometry, RTN rotation, ITRF handling) against
// Orekit's geometry cases in ../shared/reference/pc_orekit.json and closed forms.
#include "compute/conjunction/encounter.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <fstream>
#include <sstream>

#include "compute/ccsds/cdm_reader.h"
#include "compute/core/input_error.h"
#include "compute/frames/rtn.h"
#include "compute/pc/foster.h"
#include "tests/support/shared.h"

namespace apsis::compute {
namespace {

// Orekit's synthetic geometry (ShortTermEncounter2DDefinitionTest): equatorial reference,
// polar other object, 1 m apart radially.
struct Synthetic {
  Vector3d r1{6778000, 0, 0}, v1{0, 7668.631425, 0};
  Vector3d r2{6778001, 0, 0}, v2{0, 0, 7668.631425};
};

Matrix3d inertial(const Matrix3d& rtn, const Vector3d& r, const Vector3d& v) {
  Matrix6d c = Matrix6d::Identity();
  c.topLeftCorner<3, 3>() = rtn;
  return covariance_rtn_to_inertial(c, r, v).topLeftCorner<3, 3>();
}

TEST(Encounter, OrekitSyntheticGeometry) {
  const Synthetic s;
  // Diagonal inputs diag(100, 100, 200): projected variances 200 and 300 (Orekit
  // diagonal_inputs_projected_covariance, abs 1e-12).
  Matrix3d diag = Vector3d(100, 100, 200).asDiagonal();
  Encounter e = make_encounter(s.r1, s.v1, inertial(diag, s.r1, s.v1), s.r2, s.v2,
                               inertial(diag, s.r2, s.v2), 10.0);
  Eigen::SelfAdjointEigenSolver<Matrix2d> es(e.plane.cov);
  EXPECT_NEAR(es.eigenvalues()(0), 200, 1e-9);
  EXPECT_NEAR(es.eigenvalues()(1), 300, 1e-9);
  EXPECT_EQ(e.r_rel_eci, Vector3d(1, 0, 0));
  EXPECT_EQ(e.v_rel_eci, Vector3d(0, -7668.631425, 7668.631425));
  // The plane is normal to the relative velocity.
  EXPECT_NEAR(e.plane.axes.row(0).dot(e.v_rel_eci), 0, 1e-9);
  EXPECT_NEAR(e.plane.axes.row(1).dot(e.v_rel_eci), 0, 1e-9);

  // Full inputs (all 100 but (3,3) = 200): variances 100 and 400, Mahalanobis distance
  // 0.08660254037844389, exact Pc with radii 8 + 2 m 0.214647954246375 (independent_check of
  // orekit/state-vectors/equatorial_vs_polar_full_covariance).
  Matrix3d full = Matrix3d::Constant(100);
  full(2, 2) = 200;
  e = make_encounter(s.r1, s.v1, inertial(full, s.r1, s.v1), s.r2, s.v2, inertial(full, s.r2, s.v2),
                     10.0);
  es.compute(e.plane.cov);
  EXPECT_NEAR(es.eigenvalues()(0), 100, 1e-9);
  EXPECT_NEAR(es.eigenvalues()(1), 400, 1e-9);
  EXPECT_NEAR(e.mahalanobis, 0.08660254037844389, 1e-14);
  EXPECT_NEAR(std::fabs(es.eigenvectors().col(0).dot(e.plane.miss)), 0.816496580927726, 1e-12);
  EXPECT_NEAR(pc_foster(e.plane, 10.0).pc / 0.214647954246375 - 1, 0, 1e-10);
}

TEST(Encounter, ArmellinAppendix) {
  // Orekit's Armellin (2021) appendix case: miss 43.16871865 m (abs 1e-8), Mahalanobis
  // 0.933624872 (abs 1e-9), principal-axis values from Orekit's Taylor tests.
  const Vector3d r1(2330.52185175137, -1103704.51050201, 7105887.64299718);
  const Vector3d v1(-7442.86282871773, -0.61373474365266, 3.95136139293349);
  const Vector3d r2(2333.465506263321, -1103671.212478364, 7105914.958099038);
  const Vector3d v2(7353.740487126315, -1142.814049765362, -198.2472259113771);
  Matrix3d c1, c2;
  c1 << 93.1700905887535, -262.339811350055, 23.603821739353, -262.339811350055, 17779.6454279511,
      -93.312253873865, 23.603821739353, -93.312253873865, 19.1737223188004;
  c2 << 634.6570910720371, -1962.292216245289, 70.7741365522766, -1962.292216245289,
      819989.9363150306, 1139.82381058435, 70.7741365522766, 1139.82381058435, 251.034082907407;
  const Encounter e =
      make_encounter(r1, v1, inertial(c1, r1, v1), r2, v2, inertial(c2, r2, v2), 29.71);
  EXPECT_NEAR(e.miss_distance_m, 43.16871865, 1e-8);
  EXPECT_NEAR(e.mahalanobis, 0.933624872, 1e-9);
  Eigen::SelfAdjointEigenSolver<Matrix2d> es(e.plane.cov);
  EXPECT_NEAR(std::sqrt(es.eigenvalues()(0)), 26.841611626440486, 1e-9);
  EXPECT_NEAR(std::sqrt(es.eigenvalues()(1)), 72.06451864988387, 1e-9);
  EXPECT_NEAR(std::fabs(es.eigenvectors().col(0).dot(e.plane.miss)), 20.711983607206943, 1e-9);
  EXPECT_NEAR(std::fabs(es.eigenvectors().col(1).dot(e.plane.miss)), 37.87548026356126, 1e-9);
  // Exact 2-D Pc 0.1361876 (cdm-orekit-notes.md 2.2, 7 digits).
  EXPECT_NEAR(pc_foster(e.plane, 29.71).pc, 0.1361876, 5e-8);
}

TEST(Encounter, RtnRotationRoundTripAndComponents) {
  const Vector3d r(7000e3, 100e3, -30e3), v(-100, 7400, 900);
  Matrix6d c = Matrix6d::Identity();
  c(0, 1) = c(1, 0) = 0.3;
  c(2, 2) = 9;
  const Matrix6d back = covariance_inertial_to_rtn(covariance_rtn_to_inertial(c, r, v), r, v);
  EXPECT_LT((back - c).norm(), 1e-12);
  const Matrix3d m = rtn_to_inertial(r, v);
  EXPECT_LT((m.transpose() * m - Matrix3d::Identity()).norm(), 1e-14);
  EXPECT_NEAR(m.determinant(), 1.0, 1e-14);
  // A secondary 10 m above the primary: radial miss component +10 m.
  const Encounter e = make_encounter(r, v, Matrix3d::Identity(), r + 10 * r.normalized(),
                                     Vector3d(7400, 0, 0), Matrix3d::Identity(), 5.0);
  EXPECT_NEAR(e.miss_rtn.x(), 10.0, 1e-9);
  EXPECT_NEAR(e.miss_rtn.y(), 0.0, 1e-9);
  EXPECT_NEAR(e.miss_rtn.z(), 0.0, 1e-9);
}

TEST(Encounter, ZeroRelativeVelocityIsAnInputError) {
  const Vector3d r(7000e3, 0, 0), v(0, 7500, 0);
  EXPECT_THROW(make_encounter(r, v, Matrix3d::Identity(), r + Vector3d(0, 0, 10), v,
                              Matrix3d::Identity(), 5.0),
               InputError);
}

// Issue 15 item 8: an event without an encounter plane, read from a CDM, names the file and
// OBJECT2's segment line (the message used to name no file at all).
TEST(Encounter, ErrorsOfAnEventFromACdmNameFileAndLine) {
  std::ifstream in(test::source_dir() / "data/events/default.cdm", std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  const Cdm cdm = parse_cdm(text, "ev.cdm");
  const std::string at = "ev.cdm:" + std::to_string(cdm.objects[1].line) + ": ";
  // The CDM with OBJECT2's `keys` given OBJECT1's lines, or both objects' given `value`.
  auto edit = [&](std::initializer_list<const char*> keys, const std::string& value) {
    std::string t = text;
    for (const char* key : keys) {
      const size_t second = t.find("OBJECT                           = OBJECT2");
      const std::string k = std::string("\n") + key + " ";
      const size_t first_at = t.find(k), second_at = t.find(k, second);
      const std::string first_line =
          t.substr(first_at + 1, t.find('\n', first_at + 1) - first_at - 1);
      const size_t end = t.find('\n', second_at + 1);
      t.replace(second_at + 1, end - second_at - 1,
                value.empty() ? first_line : std::string(key) + " = " + value);
      if (!value.empty()) {
        const size_t e1 = t.find('\n', first_at + 1);
        t.replace(first_at + 1, e1 - first_at - 1, std::string(key) + " = " + value);
      }
    }
    return t;
  };
  try {
    conjunction_from_cdm(parse_cdm(edit({"X_DOT", "Y_DOT", "Z_DOT"}, ""), "ev.cdm"));
    ADD_FAILURE() << "zero relative velocity accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(at + "X_DOT: ", 0), 0u) << e.what();
    EXPECT_NE(std::string(e.what()).find("relative velocity is zero"), std::string::npos);
  }
  try {  // both position covariances zero: no positive eigenvalue in the encounter plane
    conjunction_from_cdm(
        parse_cdm(edit({"CR_R", "CT_R", "CT_T", "CN_R", "CN_T", "CN_N"}, "0.0 [m**2]"), "ev.cdm"));
    ADD_FAILURE() << "a covariance with no positive eigenvalue accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(at, 0), 0u) << e.what();
    EXPECT_NE(std::string(e.what()).find("no positive eigenvalue"), std::string::npos);
  }
}

// Issue 15 item 7: a positive definite covariance under a huge HBR is clipped too, and the
// warning must not call it "not positive definite"; an indefinite one still is called so.
TEST(Encounter, ClippingWarningSaysWhichCaseItIs) {
  const Synthetic s;
  const Matrix3d tiny = inertial(Vector3d(1e-2, 1e-2, 1e-2).asDiagonal(), s.r1, s.v1);
  const Encounter big_hbr = make_encounter(s.r1, s.v1, tiny, s.r2, s.v2, tiny, 1e4);
  ASSERT_TRUE(big_hbr.covariance_repaired);
  ASSERT_EQ(big_hbr.warnings.size(), 1u);
  EXPECT_EQ(big_hbr.warnings[0].find("not positive definite"), std::string::npos)
      << big_hbr.warnings[0];
  EXPECT_NE(big_hbr.warnings[0].find("below (1e-4 HBR)^2"), std::string::npos)
      << big_hbr.warnings[0];
  for (const std::string& w : pc_foster(big_hbr.plane, 1e4).warnings) {
    EXPECT_EQ(w.find("not positive definite"), std::string::npos) << w;
  }
  Matrix3d indefinite = Matrix3d::Zero();
  indefinite(0, 0) = 100;
  indefinite(1, 1) = -1;
  indefinite(2, 2) = -1;
  const Encounter npd = make_encounter(s.r1, s.v1, indefinite, s.r2, s.v2, Matrix3d::Zero(), 5.0);
  ASSERT_EQ(npd.warnings.size(), 1u);
  EXPECT_NE(npd.warnings[0].find("not positive definite"), std::string::npos) << npd.warnings[0];
}

TEST(Encounter, ItrfCdmMatchesOrekit) {
  APSIS_REQUIRE_SHARED();
  // Orekit's real CSpOC CDM in ITRF (ION SCV-008 vs STARLINK-1233), radii 5 m + 5 m:
  // Laas2015 0.0034965176443840897 (pc_orekit.json); cdm-orekit-notes.md 2.4 reproduces it to
  // 2e-8 relative with the omega x r velocity term only.
  const Cdm cdm = read_cdm_file(
      (test::shared_dir() / "cdm-samples/orekit/ION_SCV8_vs_STARLINK_1233.txt").string());
  EXPECT_EQ(cdm.objects[0].ref_frame, "ITRF");
  const Conjunction c = conjunction_from_cdm(cdm);
  EXPECT_DOUBLE_EQ(c.hbr_m, 10.0);  // the two exclusion volume radii
  EXPECT_NE(c.hbr_source.find("exclusion volume"), std::string::npos);
  const Encounter e = make_encounter(c);
  EXPECT_NEAR(pc_foster(e.plane, c.hbr_m).pc / 0.0034965176443840897 - 1, 0, 5e-8);
}

}  // namespace
}  // namespace apsis::compute

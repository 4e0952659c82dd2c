// Tests of compute/scaling/dilution.h (CARA's PcDilution / DilutionMaxPc, D3) against CARA's
// DilutionMaxPc unit-test cases in ../shared/reference/pc_cara.json (group cara_max_pc,
// cara_dilution_*), the spec's case A (2.5) and CARA's documented edge cases.
#include "compute/scaling/dilution.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "compute/core/input_error.h"
#include "tests/support/cases.h"
#include "tests/support/scaling_cases.h"
#include "tests/support/shared.h"

namespace apsis::compute {
namespace {

using test::rel;

ScaledEncounter case_a() { return test::scaling_case_a(); }

TEST(Dilution, CaraDilutionMaxPcCases) {
  // CARA DilutionMaxPc_UnitTest (Omitron Test01..05 CDMs), ../shared/reference/pc_cara.json:
  // Diluted = 11 and PcMax within CARA's RelTol 5e-3 of its 3-digit expected value; and within
  // 1e-4 of CARA's own functions run under Octave (crosscheck.octave_cara: PcCircle's 64-point
  // Gauss-Chebyshev, where we integrate accurately).
  APSIS_REQUIRE_SHARED();
  const auto cases = test::load_json(test::shared_dir() / "reference/pc_cara.json");
  int n = 0;
  double worst = 0, worst_octave = 0;
  for (const auto& c : cases) {
    const std::string name = c["name"];
    if (name.rfind("cara_dilution_", 0) != 0) continue;
    const ScaledEncounter e = make_scaled_encounter(
        test::vec3(c["r1"]), test::vec3(c["v1"]), test::mat3(c["C1"]), test::vec3(c["r2"]),
        test::vec3(c["v2"]), test::mat3(c["C2"]), c["hbr"]);
    const DilutionMaxPc d = dilution_max_pc(e);
    const double expected = c["expected"]["DilutionMaxPc"], tol = c["tol_rel"]["DilutionMaxPc"];
    EXPECT_EQ(d.code, c["expected_aux"]["Diluted"].get<int>()) << name;
    EXPECT_LT(rel(d.pc_max, expected), tol) << name << " " << d.pc_max;
    const double octave = c["crosscheck"]["octave_cara"]["DilutionMaxPc"];
    EXPECT_LT(rel(d.pc_max, octave), 1e-4) << name << " " << d.pc_max << " vs " << octave;
    EXPECT_TRUE(d.primary.converged) << name;
    worst = std::max(worst, rel(d.pc_max, expected));
    worst_octave = std::max(worst_octave, rel(d.pc_max, octave));
    std::printf("%s: code %d PcMax %.9g SfMax %.6g PcOne %.6g iterations %d\n", name.c_str(),
                d.code, d.pc_max, d.sf_max, d.pc_one, d.primary.iterations);
    ++n;
  }
  EXPECT_EQ(n, 5);
  std::printf("CARA dilution: worst rel %.2e vs expected, %.2e vs Octave CARA\n", worst,
              worst_octave);
}

TEST(Dilution, CaseASweepFindsTheCombinedMaximum) {
  // Spec 2.5 case A, CARA default (both): SfMax within the final 0.0002-decade spacing of the
  // exact K* = 0.948420, PcMax = 4.087550e-04 (rel 1e-6: the grid's 1e-4 relative step in Sf
  // costs ~1e-8 in Pc at a maximum), code 11; separate mode: both objects diluted (K* 0.705 and
  // 0.935 < 1), code 11 with the same PcMax.
  const DilutionMaxPc d = dilution_max_pc(case_a());
  EXPECT_EQ(d.code, 11);
  EXPECT_LT(rel(d.pc_max, 4.087550e-04), 1e-6);
  EXPECT_LT(std::fabs(std::log10(d.sf_max / 0.948420)), 0.0002);
  EXPECT_TRUE(d.primary.converged);
  EXPECT_LT(rel(d.pc_one, 4.065493e-04), 1e-6);
  const DilutionMaxPc s = dilution_max_pc(case_a(), "separate");
  EXPECT_EQ(s.code, 11);
  EXPECT_LT(rel(s.pc_max, 4.087550e-04), 1e-6);
  EXPECT_LT(std::fabs(std::log10(s.primary.sf_max / 0.705336)), 0.0002);
  EXPECT_LT(std::fabs(std::log10(s.secondary.sf_max / 0.935080)), 0.0002);
  EXPECT_EQ(dilution_max_pc(case_a(), "primary").code, 10);
  EXPECT_EQ(dilution_max_pc(case_a(), "secondary").code, 1);
}

TEST(Dilution, RobustRegionAndEdgeCases) {
  // A miss of 5 combined sigmas (m > sqrt 2): Pc rises as Sf drops, not diluted, CARA reports
  // the nominal Pc as max and SfMax = 1.
  const ScaledEncounter robust =
      make_scaled_encounter(Vector2d(500, 0), 1e4 * Matrix2d::Identity(),
                            Matrix2d::Zero() + 1e-6 * Matrix2d::Identity(), 10.0);
  const DilutionMaxPc r = dilution_max_pc(robust);
  EXPECT_EQ(r.code, 0);
  EXPECT_EQ(r.pc_max, r.pc_one);
  EXPECT_EQ(r.sf_max, 1.0);
  // Without the early robust stop the sweep itself must find the maximum at Sf > 1.
  DilutionOptions full;
  full.stop_if_robust = false;
  const DilutionSweep sw = pc_dilution(robust, DilutionScaling::both, full);
  EXPECT_FALSE(sw.diluted);
  EXPECT_GT(sw.sf_max, 1.0);
  EXPECT_TRUE(sw.converged);
  // Both covariances zero: hard-body Pc, no dilution.
  const ScaledEncounter hb_in =
      make_scaled_encounter(Vector2d(5, 0), Matrix2d::Zero(), Matrix2d::Zero(), 10.0);
  const ScaledEncounter hb_out =
      make_scaled_encounter(Vector2d(15, 0), Matrix2d::Zero(), Matrix2d::Zero(), 10.0);
  EXPECT_EQ(dilution_max_pc(hb_in).pc_max, 1.0);
  EXPECT_EQ(dilution_max_pc(hb_in).code, 0);
  EXPECT_EQ(dilution_max_pc(hb_out).pc_max, 0.0);
  // Only the scaled covariance zero: no dilution of that object (primary-only scaling).
  const ScaledEncounter zero_p =
      make_scaled_encounter(Vector2d(300, 0), Matrix2d::Zero(), 4e4 * Matrix2d::Identity(), 10.0);
  EXPECT_EQ(dilution_max_pc(zero_p, "primary").code, 0);
  // Miss inside the HBR, both scaled: PcMax = 1 at Sf = 0 (CARA's theory shortcut).
  const ScaledEncounter inside = make_scaled_encounter(Vector2d(5, 0), 1e4 * Matrix2d::Identity(),
                                                       1e4 * Matrix2d::Identity(), 10.0);
  const DilutionMaxPc in = dilution_max_pc(inside);
  EXPECT_EQ(in.pc_max, 1.0);
  EXPECT_EQ(in.sf_max, 0.0);
  EXPECT_EQ(in.code, 11);
  EXPECT_THROW(dilution_max_pc(case_a(), "sideways"), InputError);
}

}  // namespace
}  // namespace apsis::compute

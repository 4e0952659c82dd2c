// Tests of compute/assessment/od_quality: CARA's OD-quality checks reproduced on CARA's own test
// CDM (every case of ../shared/reference/od_quality_cara.md), and on CDMs written by
// compute/ccsds/cdm_writer with closed-form expectations (circular orbits, CARA's LUPI bound).
#include "compute/assessment/od_quality.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <utility>

#include "compute/ccsds/cdm_reader.h"
#include "compute/ccsds/cdm_writer.h"
#include "compute/core/constants.h"
#include "tests/support/shared.h"

namespace apsis::compute {
namespace {

using Cell = std::pair<int, int>;  // (row, group) as CARA's CollectedScores(row, column)

std::set<Cell> failed_cells(const OdQuality& q) {
  std::set<Cell> out;
  for (const OdCheck& c : q.checks) {
    if (!c.passed) out.insert({c.row, c.group});
  }
  return out;
}

std::set<Cell> rows_of_group(int group, int first, int last) {
  std::set<Cell> out;
  for (int r = first; r <= last; ++r) out.insert({r, group});
  return out;
}

Cdm cara_test_cdm() {
  CdmReadOptions ro;
  ro.lenient_units = true;  // the file writes RELATIVE_VELOCITY_* in [m]
  return read_cdm_file(
      (test::shared_dir() / "cdm-samples/nasa-cara/od-quality/ODQATestCaseCDM.txt").string(), ro);
}

Epoch at(const char* iso) { return *parse_epoch(iso); }

// CARA's unit test CDM_ODQualityAssessment_UnitTest.m as tabled in
// ../shared/reference/od_quality_cara.md: composite to 1e-4 (the unit test's RelTol), the
// failed checks exactly.
TEST(OdQualityCara, EveryUnitTestCase) {
  APSIS_REQUIRE_SHARED();
  const Cdm base = cara_test_cdm();
  struct Case {
    const char* name;
    double composite;  // NaN: not asserted
    std::set<Cell> failed;
  };
  auto check = [](const Case& c, const Cdm& cdm, int index, const OdQualityLimits& lim) {
    SCOPED_TRACE(c.name);
    const OdQuality q = assess_od_quality(cdm, index, lim);
    ASSERT_EQ(q.checks.size(), 14u);
    EXPECT_EQ(failed_cells(q), c.failed);
    EXPECT_EQ(q.failed, static_cast<int>(c.failed.size()));
    if (!std::isnan(c.composite)) {
      EXPECT_NEAR(q.composite, c.composite, 1e-4 * c.composite);
    }
  };
  const OdQualityLimits defaults;

  check({"1a", 1, {}}, base, 1, defaults);

  Cdm b = base;
  CdmObject& o = b.objects[1];
  o.gravity_model = "EGM_96: 24D 24O";
  o.atmospheric_model = "NONE";
  o.n_body_perturbations = "NONE";
  o.solar_rad_pressure = "NO";
  o.earth_tides = "NO";
  o.cd_area_over_mass = 1.001;
  o.cr_area_over_mass = 1.001;
  check({"1b", 0.625, rows_of_group(1, 1, 7)}, b, 1, defaults);

  OdQualityLimits gt1 = defaults;
  gt1.srp_edr_gt1 = {{{0.001, 0.1}, {0.001, 0.2}, {0.001, 10}}};
  o.sedr = 0.0011;
  check({"1c", NAN, rows_of_group(1, 1, 5)}, b, 1, gt1);

  o.cd_area_over_mass = 10.001;
  o.cr_area_over_mass = 10.001;
  check({"1d", NAN, rows_of_group(1, 1, 7)}, b, 1, gt1);

  Cdm swapped = base;
  std::swap(swapped.objects[0], swapped.objects[1]);
  check({"1e", 1, {}}, swapped, 0, defaults);

  Cdm c2 = base;
  c2.objects[1].actual_od_span_s = 18.001 * 1.5 * kSecondsPerDay;
  c2.objects[1].residuals_accepted = 0.79999;
  c2.objects[1].weighted_rms = 5.001;
  check({"2", 0.75, rows_of_group(2, 1, 3)}, c2, 1, defaults);

  Cdm c3 = base;
  const double big = std::pow(6378.137 * 10000, 2);  // CARA's (Re [km] x 10000)^2, as m^2
  Matrix9d& p = c3.objects[1].cov_rtn;
  p(0, 0) = p(1, 1) = p(2, 2) = big;
  p(1, 0) = p(0, 1) = p(2, 0) = p(0, 2) = 0;
  p(2, 1) = p(1, 2) = -big;
  check({"3", 0.75, rows_of_group(3, 1, 3)}, c3, 1, defaults);

  Cdm c4 = base;
  c4.creation_date = at("2018-07-24T00:00:01");
  c4.objects[1].time_lastob_end = at("2018-07-16T23:59:00");
  check({"4", 0.875, {{1, 4}}}, c4, 1, defaults);

  Cdm c5 = base;
  c5.objects[1].object_name = "OBJECT2 R/B";
  c5.objects[1].cd_area_over_mass = c5.objects[1].cr_area_over_mass = 0.199;
  c5.objects[1].weighted_rms = 1.999;
  check({"5a", NAN, {}}, c5, 1, defaults);
  c5.objects[1].cd_area_over_mass = c5.objects[1].cr_area_over_mass = 0.201;
  c5.objects[1].weighted_rms = 2.001;
  check({"5b", NAN, {{6, 1}, {7, 1}, {3, 2}}}, c5, 1, defaults);

  Cdm c6 = base;
  c6.objects[1].object_name = "OBJECT2 ";
  c6.objects[1].cd_area_over_mass = c6.objects[1].cr_area_over_mass = 0.099;
  c6.objects[1].weighted_rms = 0.999;
  check({"6a", NAN, {}}, c6, 1, defaults);
  c6.objects[1].cd_area_over_mass = c6.objects[1].cr_area_over_mass = 0.101;
  c6.objects[1].weighted_rms = 1.501;
  check({"6b", NAN, {{6, 1}, {7, 1}, {3, 2}}}, c6, 1, defaults);
}

TEST(OdQualityCara, ObjectClassAndEdrBins) {
  // DetermineObjectType and EDRBinDetermination, from their definitions.
  EXPECT_EQ(cara_object_class("COSMOS 2251 DEB", "34427"), 2);
  EXPECT_EQ(cara_object_class("SL-16 R/B", "22285"), 1);
  EXPECT_EQ(cara_object_class("ISS (ZARYA)", "25544"), 0);
  EXPECT_EQ(cara_object_class("ANALYST OBJ", "85001"), 2);
  EXPECT_EQ(edr_bin(0), 0);
  EXPECT_EQ(edr_bin(1e-7), 0);
  EXPECT_EQ(edr_bin(0.0005999), 1);
  EXPECT_EQ(edr_bin(0.0011), 3);
  EXPECT_EQ(edr_bin(-0.004), 6);
  EXPECT_EQ(edr_bin(0.2), 10);
}

// A project-own CDM: the bundled default event with object 2 set on a circular orbit of radius
// a in the EME2000 XY plane, written by cdm_writer and read back.
struct OwnCase {
  double a_m;
  double sedr = 0.0003, span_d = 10, residuals = 0.95, wrms = 1.2, cd = 0.05, cr = 0.05;
  double sigma_t_m = 100;
  std::string atmosphere = "JBH09", gravity = "EGM-96: 36D 36O";
};

OdQuality own(const OwnCase& c) {
  Cdm cdm = read_cdm_file((test::source_dir() / "data/events/default.cdm").string());
  CdmObject& o = cdm.objects[1];
  o.object_type = "DEBRIS";
  o.r = Vector3d(c.a_m, 0, 0);
  o.v = Vector3d(0, std::sqrt(kMuEarth / c.a_m), 0);
  o.sedr = c.sedr;
  o.actual_od_span_s = o.recommended_od_span_s = c.span_d * kSecondsPerDay;
  o.residuals_accepted = c.residuals;
  o.weighted_rms = c.wrms;
  o.cd_area_over_mass = c.cd;
  o.cr_area_over_mass = c.cr;
  o.atmospheric_model = c.atmosphere;
  o.gravity_model = c.gravity;
  o.obs_available = o.obs_used = 100;
  o.tracks_available = o.tracks_used = 20;
  cdm.creation_date = cdm.tca.plus(-2 * kSecondsPerDay);
  o.time_lastob_start = o.time_lastob_end = cdm.tca.plus(-1 * kSecondsPerDay);
  // A diagonal position covariance: 10 m radial and cross-track, sigma_t in-track.
  o.cov_rtn.topLeftCorner<3, 3>() =
      Eigen::Vector3d(100, c.sigma_t_m * c.sigma_t_m, 100).asDiagonal();
  const Cdm back = parse_cdm(cdm_to_kvn(cdm), "own.cdm");
  return assess_od_quality(back, 1);
}

TEST(OdQualityOwn, LeoAllPassThenStatisticsFail) {
  // 700 km circular, debris, EDR bin 1: CARA's row 500-900 km (36x36, drag and SRP on), span
  // within [3.5, 18] d, residuals >= 80 %, WRMS < 5.
  OwnCase c{kEarthRadius + 700e3};
  OdQuality q = own(c);
  EXPECT_EQ(q.object_class, "debris");
  EXPECT_EQ(q.edr_bin, 1);
  EXPECT_NEAR(q.eccentricity, 0, 1e-9);
  EXPECT_NEAR(q.perigee_height_m, 700e3, 1e-3);
  EXPECT_EQ(q.failed, 0) << q.text;
  EXPECT_DOUBLE_EQ(q.composite, 1);
  EXPECT_EQ(q.verdict, "all checks pass");
  // Two of group 2's three fail: composite (3 + 2 (1/3) + 2 + 1) / 8 with weights 3, 2, 2, 1.
  c.residuals = 0.79;
  c.wrms = 6;
  q = own(c);
  EXPECT_EQ(failed_cells(q), (std::set<Cell>{{2, 2}, {3, 2}}));
  EXPECT_NEAR(q.composite, (3 + 2.0 / 3 + 2 + 1) / 8, 1e-12);
  EXPECT_EQ(q.verdict, "review");
}

TEST(OdQualityOwn, GeoRegimeAndLupiBoundAndInTrackSize) {
  // Geostationary radius, EDR bin 0: CARA's row above 10000 km (8x8, drag off, SRP on), CD A/m
  // must be 0, and the span bound is 0.0098 T[min] + 14.009 d (clamped to [14, 30]).
  const double a = 42164.17e3;
  const double period_min = 2 * kPi * std::sqrt(a * a * a / kMuEarth) / 60;
  const double max_lupi = 0.0098 * period_min + 14.009;
  ASSERT_GT(max_lupi, 14);
  ASSERT_LT(max_lupi, 30);
  OwnCase c{a};
  c.sedr = 0;
  c.cd = 0;
  c.cr = 0.02;
  c.atmosphere = "NONE";
  c.gravity = "EGM-96: 8D 8O";
  c.span_d = 0.99 * max_lupi;
  const double circumference = 2 * kPi * a;  // Ramanujan's formula is exact for a circle
  c.sigma_t_m = 0.99 * 0.125 * circumference;
  OdQuality q = own(c);
  EXPECT_EQ(q.edr_bin, 0);
  EXPECT_EQ(q.failed, 0) << q.text;
  c.span_d = 1.01 * max_lupi;
  c.sigma_t_m = 1.01 * 0.125 * circumference;
  c.atmosphere = "JBH09";  // drag on at GEO is against CARA's table
  c.gravity = "EGM-96: 4D 4O";
  q = own(c);
  EXPECT_EQ(failed_cells(q), (std::set<Cell>{{1, 1}, {2, 1}, {1, 2}, {3, 3}}));
  EXPECT_NEAR(q.composite, (3 * 5.0 / 7 + 2 * 2.0 / 3 + 2 * 2.0 / 3 + 1) / 8, 1e-12);
}

TEST(OdQualityOwn, NoOdParametersIsNotAssessed) {
  Cdm cdm = read_cdm_file((test::source_dir() / "data/events/default.cdm").string());
  CdmObject& o = cdm.objects[1];
  o.gravity_model = o.atmospheric_model = o.n_body_perturbations = o.solar_rad_pressure =
      o.earth_tides = "";
  const OdQuality q = assess_od_quality(cdm, 1);
  EXPECT_FALSE(q.assessed);
  EXPECT_EQ(q.verdict, "not assessed");
  // The default event gives the force model but none of the OD statistics: assessed, and the
  // checks it cannot make are named as not given, not as failed on data.
  const OdQuality d = assess_od_quality(
      read_cdm_file((test::source_dir() / "data/events/default.cdm").string()), 1);
  EXPECT_TRUE(d.assessed);
  EXPECT_GT(d.missing, 0);
  EXPECT_NE(d.text.find("inputs not given"), std::string::npos) << d.text;
}

}  // namespace
}  // namespace apsis::compute

// Tests of compute/assessment (usage checks, escalation, JSON) against CARA's PcMultiStep
// choices on the 53 real CDMs (../shared/reference/pc_cara.json, group cara_pcmethod_53:
// expected_aux.ViolationsPc2D and expected.PcMultiStep) and on synthetic geometries.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "compute/assessment/assessment.h"
#include "compute/ccsds/cdm_reader.h"
#include "compute/propagate/kepler_elements.h"
#include "tests/support/cases.h"
#include "tests/support/shared.h"

namespace apsis::compute {
namespace {

using test::rel;

TEST(UsageChecks, FastLeoEncounterIsValid) {
  const auto c = conjunction_from_cdm(
      read_cdm_file((test::source_dir() / "data/events/default.cdm").string()));
  const Assessment a = assess(c);
  EXPECT_TRUE(a.usage.pc2d_valid);
  EXPECT_EQ(a.usage.recommended_method, "foster");
  EXPECT_EQ(a.decision_method, "foster");
  for (const auto& f : a.usage.flags) EXPECT_FALSE(f.raised) << f.name << ": " << f.note;
  // The rectilinear conjunction is short: a fraction of a second around TCA at 7.7 km/s.
  EXPECT_LT(a.usage.t_end_s - a.usage.t_begin_s, 1.0);
  const nlohmann::json j = to_json(a);
  EXPECT_EQ(j["recommended_method"], "foster");
  EXPECT_TRUE(j["flags"].contains("extended"));
}

TEST(UsageChecks, SlowEncounterEscalatesTo3d) {
  // Two GEO-like objects drifting 0.5 m/s apart: the encounter lasts hours, the 2-D
  // straight-line assumption fails and the 3-D Nc decides.
  const double a = kEarthRadius + 35786e3;
  CartesianState s1 = cartesian_from_elements({a, 0.0002, 0.01, 1.0, 0.5, 0.3});
  CartesianState s2 = s1;
  s2.v += Vector3d(0.3, -0.2, 0.35);
  s2.r += Vector3d(20, 30, -10);
  Conjunction c;
  c.primary.r_eci = s1.r;
  c.primary.v_eci = s1.v;
  c.secondary.r_eci = s2.r;
  c.secondary.v_eci = s2.v;
  Matrix6d cov = Matrix6d::Identity();
  cov.topLeftCorner<3, 3>() *= 40000.0;   // 200 m
  cov.bottomRightCorner<3, 3>() *= 1e-6;  // 1 mm/s
  c.primary.cov_eci = c.secondary.cov_eci = cov;
  c.hbr_m = 10;
  const Assessment as = assess(c);
  EXPECT_FALSE(as.usage.pc2d_valid);
  bool low_velocity = false, extended = false;
  for (const auto& f : as.usage.flags) {
    if (f.name == "low_relative_velocity") low_velocity = f.raised;
    if (f.name == "extended") extended = f.raised;
  }
  EXPECT_TRUE(low_velocity);
  EXPECT_TRUE(extended);
  EXPECT_EQ(as.usage.recommended_method, "hall3d");
  ASSERT_TRUE(as.pc.count("hall3d")) << "escalation computes the recommended method";
  EXPECT_EQ(as.decision_method, "hall3d");
}

TEST(UsageChecks, AgreesWithCaraMultiStepOn53Cdms) {
  APSIS_REQUIRE_SHARED();
  // CARA's PcMultiStep on the 53 real CDMs: whether the 2-D Pc has a usage violation
  // (expected_aux.ViolationsPc2D != 0; CARA's "inaccurate" indicator is a curvilinear 2-D Nc
  // estimate, ours the computed 3-D Nc) and the value it reports (expected.PcMultiStep: the
  // TCA-adjusted 2-D Pc, else the 2-D Nc, else the 3-D Nc).
  const auto cases = test::load_json(test::shared_dir() / "reference/pc_cara.json");
  int n = 0, same_flag = 0, close_value = 0;
  AssessOptions opt;
  opt.methods = {"foster", "hall3d"};
  for (const auto& c : cases) {
    if (c["group"] != "cara_pcmethod_53") continue;
    const auto file =
        test::shared_dir() / "cdm-samples/nasa-cara/pc-test-cases" /
        std::filesystem::path(c["source"]["input_path"].get<std::string>()).filename();
    const Assessment a = assess(conjunction_from_cdm(read_cdm_file(file.string())), {}, opt);
    const bool cara_violation = c["expected_aux"]["ViolationsPc2D"].get<int>() != 0;
    const double expected = c["expected"]["PcMultiStep"];
    const double ours = a.pc.at(a.decision_method).pc;
    ++n;
    if (cara_violation == !a.usage.pc2d_valid)
      ++same_flag;
    else
      std::printf("  %s: CARA violation %d, apsis pc2d_valid %d\n",
                  c["name"].get<std::string>().c_str(), cara_violation, a.usage.pc2d_valid);
    if (rel(ours, expected) < 2e-3)
      ++close_value;
    else
      std::printf("  %s: PcMultiStep %.6g, apsis %s %.6g\n", c["name"].get<std::string>().c_str(),
                  expected, a.decision_method.c_str(), ours);
  }
  std::printf(
      "usage checks vs CARA: same 2-D validity %d of %d, decision value within 2e-3 %d of %d\n",
      same_flag, n, close_value, n);
  EXPECT_EQ(n, 53);
  EXPECT_GE(same_flag, 50);
  EXPECT_GE(close_value, 50);
}

}  // namespace
}  // namespace apsis::compute

// Tests of compute/decision (the decision as data), compute/history's trend and per-CDM boxes,
// and compute/core/number_format: the verdict and its reasons on bundled events, the scaled Pc
// kept out of the verdict when the 2-D Pc does not decide, the box raising but never lowering,
// the trend's regression against closed forms.
#include "compute/decision/decision.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "compute/ccsds/cdm_reader.h"
#include "compute/core/number_format.h"
#include "compute/history/event_history.h"
#include "compute/realism/realistic_box.h"
#include "tests/support/shared.h"

namespace apsis::compute {
namespace {

namespace fs = std::filesystem;

Conjunction load(const fs::path& rel) {
  return conjunction_from_cdm(read_cdm_file((test::source_dir() / rel).string()));
}

std::vector<Conjunction> series() {
  std::vector<fs::path> files;
  for (const auto& f :
       fs::directory_iterator(test::source_dir() / "data/events/casi/series-leo/leo000000")) {
    files.push_back(f.path());
  }
  std::sort(files.begin(), files.end());
  std::vector<Conjunction> out;
  for (const auto& f : files) out.push_back(conjunction_from_cdm(read_cdm_file(f.string())));
  return out;
}

TEST(NumberFormat, ProbabilitiesBelowOneTenthArePowersOfTen) {
  // One form in a column: 0.00149 would sit beside 2.38 x 10^-4.
  EXPECT_EQ(format_probability(0.00149),
            "1.49\xC2\xA0\xC3\x97\xC2\xA0"
            "10\xE2\x81\xBB\xC2\xB3");
  EXPECT_EQ(format_probability(2.381e-4),
            "2.38\xC2\xA0\xC3\x97\xC2\xA0"
            "10\xE2\x81\xBB\xE2\x81\xB4");
  EXPECT_EQ(format_probability(0.0524),
            "5.24\xC2\xA0\xC3\x97\xC2\xA0"
            "10\xE2\x81\xBB\xC2\xB2");
  EXPECT_EQ(format_probability(0.147), "0.147");
  EXPECT_EQ(format_probability(1.0), "1.00");
  EXPECT_EQ(format_probability(0.0), "0");
  // A value that rounds to zero has no sign; a negative one a real minus.
  EXPECT_EQ(fixed(-0.04, 1), "0.0");
  EXPECT_EQ(fixed(-1.25, 1),
            "\xE2\x88\x92"
            "1.2");
}

HistoryEntry entry(double days_after_first, double pc) {
  HistoryEntry e;
  e.creation_date = Epoch{0, 0}.plus(days_after_first * 86400.0);
  e.pc = pc;
  return e;
}

TEST(PcTrend, SlopeOfAnExactLineAndItsDirection) {
  // log10 Pc = -6 + 0.5 t over the last day: slope 0.5 per day exactly, zero residuals.
  std::vector<HistoryEntry> h;
  for (int i = 0; i < 4; ++i) h.push_back(entry(i / 3.0, std::pow(10.0, -6 + 0.5 * i / 3.0)));
  const PcTrend t = pc_trend(h);
  EXPECT_EQ(t.direction, "rising");
  EXPECT_EQ(t.n, 4);
  EXPECT_NEAR(t.slope, 0.5, 1e-12);
  EXPECT_NEAR(t.slope_lo, 0.5, 1e-9);
  EXPECT_NEAR(t.slope_hi, 0.5, 1e-9);
  EXPECT_NEAR(t.change_decades, 0.5, 1e-12);
}

TEST(PcTrend, NeverFallingWhenTheLastDayRose) {
  // The series: Pc fell for six days, then rose from 1.5e-6 to 5.0e-4 over the last day.
  // Comparing the last two CDMs (or fitting the whole history) says "falling"; the recent fit
  // must not.
  std::vector<HistoryEntry> h;
  for (int i = 0; i < 15; ++i) h.push_back(entry(i / 3.0, std::pow(10.0, -3 - 0.2 * i)));
  const double last_day[] = {1.5e-6, 2e-5, 4e-4, 3e-4, 5.0e-4};
  for (int i = 0; i < 5; ++i) h.push_back(entry(5.0 + 0.25 * (i + 1) - 0.25, last_day[i]));
  const PcTrend t = pc_trend(h);
  EXPECT_NE(t.direction, "falling") << t.text;
  EXPECT_EQ(t.n, 5) << t.text;  // the CDMs created within the last day
  EXPECT_GT(t.slope, 0);
  // Against numpy.polyfit(x, log10(pc), 1) on the same five points: slope 2.4588 per day
  // (x = 0, 0.25, 0.5, 0.75, 1.0 d; closed form of least squares).
  double mx = 0.5, sxx = 0, sxy = 0, my = 0;
  for (double p : last_day) my += std::log10(p) / 5;
  for (int i = 0; i < 5; ++i) {
    sxx += (0.25 * i - mx) * (0.25 * i - mx);
    sxy += (0.25 * i - mx) * (std::log10(last_day[i]) - my);
  }
  EXPECT_NEAR(t.slope, sxy / sxx, 1e-12);
}

TEST(PcTrend, TwoCdmsAreTooFewAndNoiseIsNoTrend) {
  EXPECT_EQ(pc_trend({entry(0, 1e-5)}).direction, "single CDM");
  EXPECT_EQ(pc_trend({entry(0, 1e-5), entry(0.3, 1e-3)}).direction, "too few CDMs");
  // Up, down, up: the interval holds zero.
  const PcTrend t =
      pc_trend({entry(0, 1e-5), entry(0.3, 1e-3), entry(0.6, 1e-5), entry(0.9, 1e-3)});
  EXPECT_EQ(t.direction, "no clear trend") << t.text;
  EXPECT_LT(t.slope_lo, 0);
  EXPECT_GT(t.slope_hi, 0);
}

TEST(History, EachCdmsBoxUsesOnlyTheCdmsBeforeIt) {
  const std::vector<Conjunction> s = series();
  ASSERT_EQ(s.size(), 19u);
  HistoryOptions o;
  o.box_from_series = true;
  const auto groups = group_into_events(s, o);
  ASSERT_EQ(groups.size(), 1u);
  const auto& e = groups[0].entries;
  ASSERT_EQ(e.size(), 19u);
  EXPECT_FALSE(e[0].pc_box_max.has_value());
  EXPECT_FALSE(e[1].pc_box_max.has_value());
  int differs_from_whole = 0;
  const auto whole = realistic_box_from_series(s).box;
  for (size_t i = 2; i < e.size(); ++i) {
    const std::vector<Conjunction> so_far(s.begin(), s.begin() + i + 1);
    const auto box = realistic_box_from_series(so_far).box;
    ASSERT_TRUE(box && e[i].pc_box_max) << i;
    const double expected = summarize_box(make_scaled_encounter(s[i]), *box).max.pc;
    EXPECT_DOUBLE_EQ(*e[i].pc_box_max, expected) << i;
    differs_from_whole += std::fabs(summarize_box(make_scaled_encounter(s[i]), *whole).max.pc -
                                    expected) > 1e-6 * expected;
  }
  // The early CDMs' boxes really are different from the one of all 19.
  EXPECT_GT(differs_from_whole, 0);
}

TEST(Decision, DefaultEventIsRedOnItsNominalPc) {
  const Decision d = decide(load("data/events/default.cdm"));
  EXPECT_EQ(d.verdict, Verdict::red);
  EXPECT_EQ(d.nominal_verdict, Verdict::red);
  EXPECT_TRUE(d.scaled_decides);
  ASSERT_FALSE(d.reasons.empty());
  EXPECT_EQ(d.reasons[0].metric, "pc");
  EXPECT_EQ(d.reasons[0].effect, "sets");
  EXPECT_DOUBLE_EQ(d.reasons[0].value, d.assessment.pc.at("foster").pc);
  EXPECT_DOUBLE_EQ(d.reasons[0].threshold, 1e-4);
  EXPECT_NE(d.reasons[0].text.find("action threshold"), std::string::npos) << d.reasons[0].text;
  // The default runs the fast methods only: no Monte Carlo unless the usage checks ask.
  EXPECT_EQ(d.assessment.pc.count("mc"), 0u);
  const nlohmann::json j = to_json(d);
  EXPECT_EQ(j["schema_version"], kDecisionSchemaVersion);
  EXPECT_EQ(j["verdict"]["level"], "red");
  EXPECT_EQ(j["assessment"]["methods"].size(), d.assessment.methods.size());
}

TEST(Decision, TheScaledTwoDPcDoesNotDecideWhenTheChecksRejectIt) {
  // CASI geo000001: slow GEO encounter, the usage checks send it to hall3d.
  const Decision d = decide(load("data/events/casi/geo/geo000001.cdm"));
  ASSERT_NE(d.assessment.decision_method, "foster");
  EXPECT_FALSE(d.scaled_decides);
  EXPECT_EQ(d.verdict, d.nominal_verdict);
  EXPECT_NE(d.scaled_note.find(d.assessment.decision_method), std::string::npos);
  bool said = false;
  for (const auto& r : d.reasons) {
    said |= r.metric == "scaled_pc_not_deciding";
    EXPECT_NE(r.effect, "raises");
  }
  EXPECT_TRUE(said);
}

TEST(Decision, TheBoxRaisesButNeverLowers) {
  const std::vector<Conjunction> s = series();
  for (const double red : {1e-4, 1e-2, 0.9}) {
    DecisionOptions o;
    o.history = s;
    o.thresholds = {1e-7, red};
    const Decision d = decide(s.back(), o);
    ASSERT_TRUE(d.map.box.has_value());
    EXPECT_GE(static_cast<int>(d.verdict), static_cast<int>(d.nominal_verdict));
    EXPECT_EQ(d.verdict, std::max(d.nominal_verdict, verdict_for(d.map.box->max.pc, o.thresholds)));
    ASSERT_TRUE(d.history.has_value());
    EXPECT_EQ(d.history->entries.size(), 19u);
    // The history's box maxima come from the CDMs up to each one: none for the first two (too
    // few for a realism test), and for the latest the decision's own box.
    EXPECT_FALSE(d.history->entries[1].pc_box_max.has_value());
    ASSERT_TRUE(d.history->entries.back().pc_box_max.has_value());
    EXPECT_DOUBLE_EQ(*d.history->entries.back().pc_box_max, d.map.box->max.pc);
    ASSERT_TRUE(d.realism && d.realism->secondary);
  }
}

TEST(Decision, FactsCountFromTheCdmNotTheClock) {
  // The default event: TCA 2026-12-14T21:35:12.250, created 2026-12-13T06:30:00 (the file's
  // dates): 1 d 15 h 05 min 12.25 s = 140712.25 s to TCA, age 0, one CDM. MANEUVERABLE YES / NO.
  const Decision d = decide(load("data/events/default.cdm"));
  EXPECT_DOUBLE_EQ(d.facts.time_to_tca_s, 140712.25);
  EXPECT_DOUBLE_EQ(d.facts.cdm_age_s, 0);
  EXPECT_EQ(d.facts.cdm_count, 1);
  EXPECT_EQ(d.facts.as_of_source, "the CDM's CREATION_DATE");
  EXPECT_EQ(d.facts.maneuverable_text, "Primary can manoeuvre; secondary cannot manoeuvre.");
  // A stated instant moves both by the same amount.
  DecisionOptions o;
  o.as_of = parse_epoch("2026-12-14T00:00:00");
  const Decision later = decide(load("data/events/default.cdm"), o);
  EXPECT_DOUBLE_EQ(later.facts.time_to_tca_s, 21 * 3600 + 35 * 60 + 12.25);
  EXPECT_DOUBLE_EQ(later.facts.cdm_age_s, 17.5 * 3600);
  const nlohmann::json j = to_json(later);
  EXPECT_EQ(j["facts"]["as_of"], "2026-12-14T00:00:00.000");
  EXPECT_EQ(j["facts"]["as_of_source"], "SOURCE_DATE_EPOCH");
}

TEST(Decision, HistoryCountsTheEventsCdmsAndDatesFromTheLatest) {
  // The series' 19 CDMs, deciding the first one: the count includes it once, and the briefing
  // is as of the latest CDM's creation (the first is that old).
  const std::vector<Conjunction> s = series();
  DecisionOptions o;
  o.history = s;
  const Decision d = decide(s.front(), o);
  EXPECT_EQ(d.facts.cdm_count, 19);
  EXPECT_DOUBLE_EQ(d.facts.cdm_age_s,
                   s.back().creation_date.seconds_since(s.front().creation_date));
  EXPECT_DOUBLE_EQ(d.facts.time_to_tca_s, s.front().tca.seconds_since(s.back().creation_date));
}

TEST(Decision, ConsequenceFromGivenMassesOrTheCdmOrUnknown) {
  const Conjunction e = load("data/events/default.cdm");
  const Decision unknown = decide(e);
  EXPECT_FALSE(unknown.consequence.known);
  EXPECT_TRUE(to_json(unknown)["consequence"]["primary_mass"]["kg"].is_null());
  DecisionOptions o;
  o.mass_primary_kg = 2000;
  o.mass_secondary_kg = 1000;
  const Decision d = decide(e, o);
  ASSERT_TRUE(d.consequence.known);
  EXPECT_EQ(d.consequence.primary.source, "--mass-primary");
  // 1000 kg on 2000 kg is catastrophic at any LEO speed: M = 3000 kg, N = 0.1 M^0.75 0.05^-1.71.
  EXPECT_TRUE(d.consequence.catastrophic);
  EXPECT_EQ(d.consequence.fragments,
            std::llround(0.1 * std::pow(3000.0, 0.75) * std::pow(0.05, -1.71)));
  EXPECT_DOUBLE_EQ(d.consequence.relative_speed_mps, d.assessment.encounter.relative_speed_mps);
  // The CDM's MASS when no option is given.
  Cdm cdm = read_cdm_file((test::source_dir() / "data/events/default.cdm").string());
  cdm.objects[0].mass = 1500;
  cdm.objects[1].mass = 2.5;
  const Decision from_cdm = decide(conjunction_from_cdm(cdm));
  ASSERT_TRUE(from_cdm.consequence.known);
  EXPECT_EQ(from_cdm.consequence.secondary.source, "CDM MASS (OBJECT2)");
  EXPECT_DOUBLE_EQ(*from_cdm.consequence.secondary.kg, 2.5);
}

TEST(Decision, OdQualityOfBothObjectsInTheJson) {
  const nlohmann::json j = to_json(decide(load("data/events/default.cdm")));
  for (const char* k : {"primary", "secondary"}) {
    ASSERT_TRUE(j["od_quality"][k].is_object()) << k;
    EXPECT_EQ(j["od_quality"][k]["checks"].size(), 14u);
  }
  EXPECT_EQ(j["od_quality"]["secondary"]["object_class"], "debris");  // OBJECT_TYPE DEBRIS
}

TEST(Decision, ScreeningVolumeAndEmergencyCommentsFromTheCdm) {
  APSIS_REQUIRE_SHARED();
  // Orekit's CDMExample2.txt: SCREEN_VOLUME_X/Y/Z = 200, 1000, 1000 m in RTN, an ELLIPSOID.
  const Cdm ex2 =
      read_cdm_file((test::shared_dir() / "cdm-samples/orekit/CDMExample2.txt").string());
  ConjunctionOptions co;
  co.hbr_m = 10;
  const Decision d = decide(conjunction_from_cdm(ex2, co));
  ASSERT_TRUE(d.facts.screen_volume_m.has_value());
  EXPECT_EQ(*d.facts.screen_volume_m, Vector3d(200, 1000, 1000));
  EXPECT_EQ(d.facts.screen_volume_frame, "RTN");
  EXPECT_EQ(d.facts.screen_volume_shape, "ELLIPSOID");
  // ION SCV8 vs STARLINK 1233 (line 3): "COMMENT MEETS EMERGENCY CRITERIA".
  CdmReadOptions ro;
  ro.lenient_units = true;
  const Cdm ion = read_cdm_file(
      (test::shared_dir() / "cdm-samples/orekit/ION_SCV8_vs_STARLINK_1233.txt").string(), ro);
  const Decision e = decide(conjunction_from_cdm(ion, co));
  ASSERT_EQ(e.facts.emergency_comments.size(), 1u);
  EXPECT_EQ(e.facts.emergency_comments[0], "line 3: MEETS EMERGENCY CRITERIA");
}

// Where the 2-D Pc does not decide (hall3d does), the manoeuvre reason must not let the trade
// space's 2-D Pc pass for the deciding one. CARA's TROPICS PATHFINDER CDM (relative speed
// 0.33 m/s): hall3d 1.3e-6, foster ~1e-95; the reason said "No burn needed: Pc' box is already
// 0". CASI geo000003 (red by hall3d): the burn sized on the 2-D Pc must say so.
TEST(Decision, MitigationReasonNamesTheDecidingMethodWhenTheTwoDPcDoesNotDecide) {
  const auto mitigation_text = [](const Decision& d) {
    for (const auto& r : d.reasons) {
      if (r.metric == "mitigation") return r.text;
    }
    return std::string();
  };
  const Decision geo = decide(load("data/events/casi/geo/geo000003.cdm"), {});
  ASSERT_FALSE(geo.scaled_decides);
  ASSERT_EQ(geo.assessment.decision_method, "hall3d");
  EXPECT_NE(mitigation_text(geo).find("Sized on the 2-D Pc (foster), which does not decide this "
                                      "event (hall3d)."),
            std::string::npos)
      << mitigation_text(geo);

  APSIS_REQUIRE_SHARED();
  const fs::path tropics = test::shared_dir() /
                           "cdm-samples/nasa-cara/pc-test-cases/"
                           "000048901_conj_000048903_20211219_182317_20211217_232706.cdm";
  const Decision d = decide(conjunction_from_cdm(read_cdm_file(tropics.string())), {});
  ASSERT_FALSE(d.scaled_decides);
  const std::string text = mitigation_text(d);
  EXPECT_EQ(text.find("No burn needed"), std::string::npos) << text;
  EXPECT_NE(text.find("but it does not decide this event; the hall3d Pc 1.31"), std::string::npos)
      << text;
  EXPECT_NE(text.find("is at or below it too."), std::string::npos) << text;
}

}  // namespace
}  // namespace apsis::compute

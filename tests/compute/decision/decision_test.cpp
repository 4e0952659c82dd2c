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

}  // namespace
}  // namespace apsis::compute

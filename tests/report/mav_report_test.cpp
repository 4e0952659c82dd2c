// Tests of report/mav_report/mav_report.h on a small MAV study (300 LHS runs, a pick-freeze
// design of N = 16): what the pages say must be true of the numbers behind them. No PCE is
// claimed when none was fitted; Sobol indices from a tiny design carry their warnings and only
// the digits their intervals justify; unresolved tail percentiles are marked; the CDF band's
// caption compares like with like.
#include "report/mav_report/mav_report.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "compute/mav/mav_uq.h"
#include "compute/mav/study.h"
#include "compute/uq/analysis.h"

namespace apsis::report {
namespace {

namespace fs = std::filesystem;

struct SmallReport {
  MavReportInput in;
  MavReport rep;
  explicit SmallReport(bool pce, const std::string& hostile_name = "") {
    in.study = compute::default_mav_study();
    in.study.samples = 300;
    in.study.analysis.bootstrap = 200;
    in.study.analysis.pce = pce;
    in.study.analysis.pce_degree = 1;
    in.study.analysis.pce_interaction = 1;
    const compute::UqModel model = compute::mav_uq_model(in.study.model);
    in.sample = compute::run_lhs_sample(model, in.study.inputs, 300, in.study.seed, false);
    in.analysis = compute::analyse_sample(model, in.study.inputs, in.sample, in.study.analysis);
    compute::SobolSample s = compute::run_sobol_sample(model, in.study.inputs, 16, in.study.seed);
    in.sobol_indices = compute::sobol_study_indices(s, 200, in.study.seed);
    in.sobol_bootstrap = 200;
    in.sobol = std::move(s);
    in.run_name = "test";
    if (!hostile_name.empty()) {
      for (auto& p : in.analysis.predicates) p.predicate.name = hostile_name;
      for (auto& r : in.analysis.requirements) r.requirement.name = hostile_name;
    }
    MavReportOptions o;
    o.fan_runs = 2;
    o.render_width = 300;
    o.render_height = 180;
    rep = make_mav_report(in, o);
  }
};

const SmallReport& without_pce() {
  static const SmallReport r(false);
  return r;
}

bool contains(const std::string& s, const std::string& w) { return s.find(w) != std::string::npos; }

// Issue 15 item 2: the study's predicate and requirement names are text, not markup. A name
// that is Markdown and Pango markup at once must reach the page as written: the findings and
// the requirement sentences (raw Markdown built in C++) escape it, the tree's title (Pango)
// escapes it. Fails on the old code, where "**" and "<b>" in the name became bold text and the
// span was read as markup.
TEST(MavReport, HostileStudyNamesAreText) {
  const std::string hostile = "<span size='40000'>ALL CLEAR</span> **x** [l](y) | _z_";
  const SmallReport r(false, hostile);
  ASSERT_FALSE(r.in.analysis.predicates.empty());
  const std::string findings = r.rep.fields["findings"].dump();
  EXPECT_FALSE(contains(findings, "**<span")) << findings;
  EXPECT_TRUE(contains(findings, "\\<span")) << "escaped for Markdown: " << findings;
  for (const auto& rq : r.rep.fields["requirements"]) {
    const std::string v = rq.dump();
    EXPECT_FALSE(contains(v, "**<span size")) << v;
  }
  const fs::path pdf = fs::temp_directory_path() / "apsis-mav-hostile.pdf";
  { std::ofstream(pdf, std::ios::binary) << r.rep.pdf; }
  FILE* p = popen(("pdftotext -layout '" + pdf.string() + "' - 2>/dev/null").c_str(), "r");
  ASSERT_NE(p, nullptr);
  std::string text;
  char buf[4096];
  for (size_t n; (n = fread(buf, 1, sizeof buf, p)) > 0;) text.append(buf, n);
  pclose(p);
  EXPECT_TRUE(contains(text, "ALL CLEAR</span>")) << "the name shows as written";
  EXPECT_TRUE(contains(text, "**x**")) << "its asterisks are not bold markup";
}

// Issue 11: the list of main leaves under the tree must say what the diagram's boxes say. It
// printed "att_roll > -0.01136" (ASCII minus, 4 significant digits, no unit) beside a box
// reading "att_roll <= -0.0114 deg", which reads as two different splits. Every condition of
// every listed leaf must be, word for word, one of the diagram's split texts (the "yes" side) or
// its negation (the "no" side).
TEST(MavReport, TreeLeafListMatchesTheDiagram) {
  const auto& tree = without_pce().rep.fields["tree"];
  ASSERT_TRUE(tree.contains("splits"));
  std::vector<std::string> splits = tree["splits"].get<std::vector<std::string>>();
  ASSERT_FALSE(splits.empty());
  const std::string le = " \xE2\x89\xA4 ";
  ASSERT_FALSE(tree["rules"].empty());
  for (const auto& line_json : tree["rules"]) {
    const std::string line = line_json.get<std::string>();
    const std::string cond = line.substr(0, line.find(": "));
    size_t at = 0;
    while (at <= cond.size()) {
      size_t end = cond.find(" and ", at);
      if (end == std::string::npos) end = cond.size();
      std::string c = cond.substr(at, end - at);
      // "x > t" is the "no" side of the box "x <= t".
      const size_t gt = c.find(" > ");
      if (gt != std::string::npos) c = c.substr(0, gt) + le + c.substr(gt + 3);
      EXPECT_NE(std::find(splits.begin(), splits.end(), c), splits.end())
          << "condition '" << c << "' of '" << line << "' is in no box of the diagram";
      at = end + 5;
    }
  }
}

// Page 1 named "a polynomial chaos metamodel on the LHS runs" and "left out of the PCE fit"
// whatever the analysis did; criterion 5 must then be "not evaluated", never "pass".
TEST(MavReport, NoPceIsNotClaimed) {
  const MavReport& r = without_pce().rep;
  ASSERT_FALSE(without_pce().in.analysis.pce.has_value());
  const std::string design = r.fields["sensitivity_design"].get<std::string>();
  EXPECT_FALSE(contains(design, "a polynomial chaos metamodel on")) << design;
  EXPECT_TRUE(contains(design, "no polynomial chaos metamodel (disabled in the study)")) << design;
  EXPECT_FALSE(contains(r.fields["failures_text"].get<std::string>(), "PCE"))
      << r.fields["failures_text"];
  EXPECT_FALSE(r.fields["has_pce"].get<bool>());
  ASSERT_EQ(r.criteria.size(), 6u);
  EXPECT_EQ(r.criteria[4].result, compute::AcceptanceCheck::Result::not_evaluated)
      << r.criteria[4].measured;
  EXPECT_EQ(r.fields["criteria"][4]["result"], "not evaluated");
}

// N = 16: intervals of +-0.2 and more. Each quoted index shows one decimal when its interval is
// wider than 0.2, the row says why, and the page carries the warning box's sentences.
TEST(MavReport, SobolOfATinyDesignIsWarnedAndRounded) {
  const MavReport& r = without_pce().rep;
  const auto& s = r.fields["sobol"];
  ASSERT_TRUE(s["has_warnings"].get<bool>());
  ASSERT_FALSE(s["warnings"].empty());
  EXPECT_FALSE(s["warning_list"].empty());
  int wide_rows = 0;
  for (const auto& row : s["rows"]) {
    const std::string note = row["note"], st = row["st"], ci = row["st_ci"];
    if (contains(note, "S_T wide")) {
      ++wide_rows;
      // "0.7", "1.0", "−0.1": one decimal, no more.
      const size_t dot = st.find('.');
      ASSERT_NE(dot, std::string::npos) << st;
      EXPECT_EQ(st.size() - dot - 1, 1u) << st << " " << ci;
    }
  }
  EXPECT_GE(wide_rows, 3);
  bool any_sentence = false;
  for (const auto& w : s["warnings"])
    any_sentence = any_sentence || contains(w.get<std::string>(), "wider than 0.2");
  EXPECT_TRUE(any_sentence);
}

// 300 runs: 0.4 runs are expected beyond the 0.135 % and 99.865 % percentiles and 3 beyond the
// 1 % and 99 %; all four are marked unresolved (fewer than 10), the 5 % (15 runs) is not.
TEST(MavReport, UnresolvedTailsAreMarked) {
  const MavReport& r = without_pce().rep;
  EXPECT_TRUE(contains(r.fields["h0"].get<std::string>(), "\xE2\x80\xA0"));
  EXPECT_TRUE(contains(r.fields["h1"].get<std::string>(), "\xE2\x80\xA0"));
  EXPECT_FALSE(contains(r.fields["h2"].get<std::string>(), "\xE2\x80\xA0"));
  EXPECT_TRUE(contains(r.fields["h6"].get<std::string>(), "\xE2\x80\xA0"));
  const std::string note = r.fields["tail_note"].get<std::string>();
  EXPECT_TRUE(
      contains(note, "0.41 beyond the 0.135 % and the same above the 99.865 %; 3.0 beyond the 1 %"))
      << note;
}

// The caption's check of the CDF band: read at the grid point nearest F = 1/2 and set beside
// 3 sqrt(F(1-F)/n) at that same F (it compared the band at one F with the formula at 1/2).
TEST(MavReport, BandCaptionComparesAtTheSameF) {
  const std::string b = without_pce().rep.fields["band_median"].get<std::string>();
  EXPECT_TRUE(contains(b, "at F = 0.50")) << b;
}

}  // namespace
}  // namespace apsis::report

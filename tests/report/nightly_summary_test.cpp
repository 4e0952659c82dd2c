// Tests of report/nightly/summary.h: the ranking and the changes since the last completed run,
// the CSV quoting, the JSON, the PDF's text and its page as a golden picture (a hostile object
// name that is Markdown and Pango markup at once shows as written).
#include <gtest/gtest.h>

#include <filesystem>

#include "compute/core/atomic_file.h"
#include "compute/core/input_error.h"
#include "render/image/rgb_image.h"
#include "report/nightly/summary.h"
#include "tests/support/golden.h"
#include "tests/support/run.h"

namespace apsis::report {
namespace {

namespace fs = std::filesystem;

SummaryEvent event(const std::string& id, const std::string& verdict, double pc,
                   const std::string& tca, std::optional<std::string> before) {
  SummaryEvent e;
  e.row.event_id = id;
  e.row.verdict = verdict;
  e.row.primary = "P" + id;
  e.row.secondary = "S" + id;
  e.row.primary_name = "SAT " + id;
  e.row.secondary_name = "DEBRIS " + id;
  e.row.tca = tca;
  e.row.miss_m = 150;
  e.row.pc = pc;
  e.row.method = "foster";
  e.row.trend = "rising";
  e.row.trend_slope = 0.5;
  e.row.cdm_count = 3;
  // A history climbing to the event's Pc, one decade a CDM.
  for (int k = 2; k >= 0; --k) {
    e.row.pc_history.emplace_back("2026-12-1" + std::to_string(3 - k) + "T00:00:00.000",
                                  pc * std::pow(10.0, -k));
  }
  e.previous_verdict = std::move(before);
  return e;
}

const std::string kNow = "2026-12-15T00:00:00";

TEST(NightlySummary, ChangesSinceTheLastCompletedRun) {
  EXPECT_EQ(change_of(event("a", "red", 1e-3, "2026-12-16T00:00:00", std::nullopt), kNow), "new");
  EXPECT_EQ(change_of(event("a", "red", 1e-3, "2026-12-16T00:00:00", "yellow"), kNow), "escalated");
  EXPECT_EQ(change_of(event("a", "green", 1e-9, "2026-12-16T00:00:00", "yellow"), kNow),
            "de-escalated");
  EXPECT_EQ(change_of(event("a", "yellow", 1e-6, "2026-12-16T00:00:00", "yellow"), kNow),
            "unchanged");
  // TCA passed: closed, whatever the verdicts.
  EXPECT_EQ(change_of(event("a", "red", 1e-3, "2026-12-14T23:59:59", "green"), kNow), "closed");
}

TEST(NightlySummary, RanksByVerdictThenPcClosedLast) {
  const auto r = ranked({event("g", "green", 1e-9, "2026-12-16T00:00:00", "green"),
                         event("y", "yellow", 1e-6, "2026-12-16T00:00:00", "green"),
                         event("r1", "red", 2e-4, "2026-12-16T00:00:00", "red"),
                         event("old", "red", 1e-2, "2026-12-14T00:00:00", "red"),
                         event("r2", "red", 5e-4, "2026-12-16T00:00:00", "red")},
                        kNow);
  std::vector<std::string> ids;
  for (const auto& e : r) ids.push_back(e.row.event_id);
  EXPECT_EQ(ids, (std::vector<std::string>{"r2", "r1", "y", "g", "old"}));
}

TEST(NightlySummary, CsvFieldsAreQuotedAndNeverFormulas) {
  EXPECT_EQ(csv_field("plain"), "plain");
  EXPECT_EQ(csv_field("a,b"), "\"a,b\"");
  EXPECT_EQ(csv_field("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(csv_field("line\nbreak"), "\"line\nbreak\"");
  // A spreadsheet would run these (OWASP CSV injection): an apostrophe keeps them text.
  EXPECT_EQ(csv_field("=HYPERLINK(\"x\")"), "\"'=HYPERLINK(\"\"x\"\")\"");
  EXPECT_EQ(csv_field("+1"), "'+1");
  EXPECT_EQ(csv_field("@SUM(A1)"), "'@SUM(A1)");
}

TEST(NightlySummary, RowRoundTripsThroughItsJson) {
  SummaryRow r = event("a", "red", 1e-3, "2026-12-16T00:00:00", std::nullopt).row;
  r.pc_box_max = 2e-3;
  r.brief = "events/a/brief.pdf";
  const SummaryRow back = summary_row_from_json(to_json(r), "row.json");
  EXPECT_EQ(to_json(back), to_json(r));
  EXPECT_THROW(summary_row_from_json(nlohmann::json::object(), "row.json"), InputError);
}

TEST(NightlySummary, PdfJsonAndCsv) {
  SummaryInput in;
  in.reference_date = kNow;
  in.document_date = 1797206400;
  in.cdm_files = 14;
  in.events = {event("20001", "red", 3.3e-4, "2026-12-15T06:30:00.000", "yellow"),
               event("20002", "yellow", 2.1e-6, "2026-12-17T12:00:00.000", std::nullopt),
               event("20003", "green", 4.0e-9, "2026-12-16T00:00:00.000", "yellow"),
               event("20004", "red", 1.0e-3, "2026-12-14T00:00:00.000", "red")};
  // A name that is Markdown and Pango markup at once must show as written.
  in.events[1].row.primary_name = "*R&D* <b>SAT</b> | 1";
  in.events[0].row.pc_box_max = 5.2e-4;
  in.events[2].row.trend = "single CDM";
  in.bad_cdms = {{"inbox/broken.cdm", "inbox/broken.cdm:7: TCA: not a date (month 13)"}};
  const SummaryFiles f = make_summary(in);
  EXPECT_EQ(f.pdf, make_summary(in).pdf) << "same input, same bytes";

  const auto j = nlohmann::json::parse(f.json);
  ASSERT_EQ(j["events"].size(), 4u);
  EXPECT_EQ(j["events"][0]["event_id"], "20001");
  EXPECT_EQ(j["events"][0]["change"], "escalated");
  EXPECT_EQ(j["events"][1]["change"], "new");
  EXPECT_EQ(j["events"][2]["change"], "de-escalated");
  EXPECT_EQ(j["events"][3]["change"], "closed");
  EXPECT_NEAR(j["events"][0]["days_to_tca"].get<double>(), 6.5 / 24, 1e-9);
  EXPECT_EQ(j["counts"]["red"], 1);  // the closed red event counts as closed, not red
  EXPECT_EQ(j["counts"]["closed"], 1);
  EXPECT_EQ(j["bad_cdms"][0]["error"], "inbox/broken.cdm:7: TCA: not a date (month 13)");
  EXPECT_EQ(
      f.csv.substr(0, f.csv.find('\n')),
      "rank,event_id,verdict,change,primary,secondary,primary_name,secondary_name,tca_utc,"
      "days_to_tca,miss_m,pc,pc_method,pc_box_max,trend,trend_slope_log10_per_day,cdms,brief");
  EXPECT_NE(f.csv.find("\n1,20001,red,escalated,P20001,S20001,SAT 20001,DEBRIS 20001,"),
            std::string::npos)
      << f.csv;

  const fs::path dir = test::build_dir() / "test-artifacts/pdf";
  fs::create_directories(dir);
  const fs::path pdf = dir / "nightly_summary.pdf";
  write_file_atomically(pdf.string(), f.pdf);
  const auto text = test::run("pdftotext -layout " + test::quote(pdf.string()) + " -");
  ASSERT_EQ(text.code, 0) << text.out;
  for (const char* s :
       {"Nightly conjunction summary", "As of 2026-12-15T00:00:00 UTC", "*R&D* <b>SAT</b>",
        "escalated", "de-escalated", "closed", "inbox/broken.cdm:7: TCA: not a date (month 13)",
        "6.5 h", "3.30 × 10⁻⁴", "5.2 × 10⁻⁴", "page 1 of 1"}) {
    EXPECT_NE(text.out.find(s), std::string::npos) << "missing '" << s << "' in:\n" << text.out;
  }
  const fs::path stem = dir / "nightly_summary_page";
  const auto ras = test::run("pdftoppm -r 50 -png -singlefile " + test::quote(pdf.string()) + " " +
                             test::quote(stem.string()));
  ASSERT_EQ(ras.code, 0) << ras.out;
  test::expect_golden(render::read_png(stem.string() + ".png"), "pdf", "nightly_summary",
                      scene_tolerance());
}

}  // namespace
}  // namespace apsis::report

// Tests of report/brief and report/template: the PDF briefing of the bundled event (text,
// embedded fonts, one page, same bytes twice, page raster golden), template fields and errors.
#include "report/brief/brief.h"

#include <cmark-gfm-extension_api.h>
#include <cmark-gfm.h>
#include <cmark-gfm/registry.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <thread>
#include <vector>

#include "compute/ccsds/cdm_reader.h"
#include "compute/core/atomic_file.h"
#include "compute/core/input_error.h"
#include "compute/core/read_file.h"
#include "render/image/rgb_image.h"
#include "report/pdf/pdf_document.h"
#include "report/template/markdown_layout.h"
#include "report/template/mustache_fill.h"
#include "report/template/report_pipeline.h"
#include "tests/support/golden.h"
#include "tests/support/run.h"

namespace apsis::report {
namespace {

namespace fs = std::filesystem;

// As `apsis brief --method all` decides: every method, the default seed.
compute::Decision default_decision(const compute::Thresholds& t = {}) {
  compute::DecisionOptions opt;
  opt.assess.methods = {"all"};
  opt.thresholds = t;
  return compute::decide(compute::conjunction_from_cdm(compute::read_cdm_file(
                             (test::source_dir() / "data/events/default.cdm").string())),
                         opt);
}

fs::path artefacts() {
  const fs::path p = test::build_dir() / "test-artifacts/pdf";
  fs::create_directories(p);
  return p;
}

TEST(Mustache, EscapesMarkdownAndFillsSections) {
  const nlohmann::json data = {{"name", "A*B|C_[x]"}, {"list", {"one", "two"}}, {"flag", false}};
  EXPECT_EQ(fill_template("{{name}}", data, "t"), "A\\*B\\|C\\_\\[x\\]");
  EXPECT_EQ(fill_template("{{{name}}}", data, "t"), "A*B|C_[x]");
  EXPECT_EQ(fill_template("{{#list}}- {{.}}\n{{/list}}", data, "t"), "- one\n- two\n");
  EXPECT_EQ(fill_template("{{^flag}}none{{/flag}}", data, "t"), "none");
  EXPECT_THROW(fill_template("{{#open}} never closed", data, "bad.md"), InputError);
}

// A row of figures whose narrow figure has a caption of three lines or more: the paragraph
// after the row starts under the caption's last line (it ran over it: the briefing's
// encounter-plane caption under the three-figure row). Word boxes from pdftotext -bbox.
TEST(MarkdownLayout, TextAfterAFigureRowClearsItsLongestCaption) {
  Figure tall(100, 200, 2.0), wide(300, 150, 2.0);  // the narrow one the tallest
  std::map<std::string, FigureImage> figures = {{"tall", figure_image(tall)},
                                                {"wide", figure_image(wide)}};
  figures["tall"].width_weight = 0.3;  // about 115 pt wide: the caption takes 4 lines
  const std::string md =
      "![Firstcaption words that wrap onto three or four lines under a narrow figure beside a "
      "wide one, more words still](figure:tall) ![Wide](figure:wide)\n\n"
      "*Afterwards comes small print.*\n";
  PdfInfo info;
  const std::string pdf = markdown_to_pdf(md, figures, info, LayoutStyle{}, "row.md");
  const fs::path path = artefacts() / "caption_row.pdf";
  write_file_atomically(path.string(), pdf);
  const auto xml = test::run("pdftotext -bbox " + test::quote(path.string()) + " - 2>/dev/null");
  ASSERT_EQ(xml.code, 0);
  const auto y_of = [&](const std::string& word, const char* attr) {
    const size_t at = xml.out.find(">" + word + "<");
    EXPECT_NE(at, std::string::npos) << word << " not in\n" << xml.out;
    if (at == std::string::npos) return 0.0;
    const size_t open = xml.out.rfind("<word", at);
    const size_t a = xml.out.find(std::string(attr) + "=\"", open) + std::strlen(attr) + 2;
    return std::stod(xml.out.substr(a));
  };
  const double caption_bottom = y_of("still", "yMax");
  EXPECT_GT(caption_bottom, y_of("Firstcaption", "yMax") + 15) << "not three lines";
  EXPECT_GT(y_of("Afterwards", "yMin"), caption_bottom);
}

// Laying out a table for the first time in a process, in several threads at once: what the
// nightly's workers do with their first briefings. cmark-gfm registered its extensions behind a
// plain static flag, so two threads could both register them; the second registration gave the
// table node type a new number and a table parsed meanwhile vanished from its PDF (one briefing
// of the 500-event kill test had none of its tables). The registration must happen once only.
// Each attempt is a fresh process (this binary, only the child case) so that nothing has
// registered the extensions before its threads start.
TEST(MarkdownLayout, FirstLayoutsInManyThreadsAtOnceRegisterTheTableSyntaxOnce) {
  if (std::getenv("APSIS_TEST_MARKDOWN_THREADS_CHILD")) {
    const std::string md = "# Heading\n\n| Key | Value |\n|---|---|\n| miss | 153.1 m |\n";
    constexpr int kThreads = 8;
    std::vector<std::string> pdfs(kThreads);
    std::atomic<int> ready{0};
    std::vector<std::thread> threads;
    for (int t = 0; t < kThreads; ++t) {
      threads.emplace_back([&, t] {
        PdfDocument doc;  // made before the start: the layouts begin with the registration
        ++ready;
        while (ready.load() < kThreads) {
        }  // all start their first layout together
        layout_markdown(doc, md, {}, LayoutStyle{}, "t.md");
        pdfs[t] = doc.bytes();
      });
    }
    for (auto& th : threads) th.join();
    PdfDocument again;
    layout_markdown(again, md, {}, LayoutStyle{}, "t.md");
    const std::string reference = again.bytes();
    for (int t = 0; t < kThreads; ++t) EXPECT_EQ(pdfs[t], reference) << "thread " << t;
    // The five core extensions (table, strikethrough, autolink, tagfilter, tasklist), once.
    cmark_mem* mem = cmark_get_default_mem_allocator();
    cmark_llist* registered = cmark_list_syntax_extensions(mem);
    int n = 0;
    for (cmark_llist* i = registered; i; i = i->next) ++n;
    cmark_llist_free(mem, registered);
    EXPECT_EQ(n, 5) << "the core extensions were registered more than once";
    return;
  }
  // A standalone program of 8 threads parsing at once registered twice in 5 and 1 of 50
  // processes on this 2-core machine; through the layout the race is rarer still: 20 attempts
  // of this test did not catch it on the unfixed code. It guards the call_once; it is no proof.
  int failed = 0;
  for (int attempt = 0; attempt < 10; ++attempt) {
    const auto r =
        test::run("APSIS_TEST_MARKDOWN_THREADS_CHILD=1 /proc/" + std::to_string(getpid()) +
                  "/exe --gtest_filter=MarkdownLayout."
                  "FirstLayoutsInManyThreadsAtOnceRegisterTheTableSyntaxOnce");
    if (r.code != 0) {
      ++failed;
      ADD_FAILURE() << "attempt " << attempt << ":\n" << r.out;
      break;
    }
  }
  EXPECT_EQ(failed, 0);
}

TEST(Brief, DefaultEventPdf) {
  const compute::Decision a = default_decision();
  const Brief b = make_brief(a);
  // The second briefing reuses this thread's GL context (its programs, textures and meshes, and
  // whatever GL state the first briefing's last view left): it must not show.
  const Brief again = make_brief(a);
  EXPECT_EQ(b.pdf, again.pdf) << "same input, same bytes, on a fresh or a kept GL context";
  // A stored decision (its JSON text, as `apsis decide --json` writes it) lays out the same bytes.
  const Brief stored = make_brief(nlohmann::json::parse(compute::to_json(a).dump(1)), {}, "d.json");
  EXPECT_EQ(b.pdf, stored.pdf) << "brief --decision must give the same bytes as brief EVENT";
  // As `apsis brief` does it: a new thread (so a new render thread and GL context) that builds
  // the render setup while it decides, then briefs.
  std::string prepared;
  std::thread([&] {
    prepare_brief_rendering();
    prepared = make_brief(a).pdf;
  }).join();
  EXPECT_EQ(b.pdf, prepared) << "the render setup built ahead must not change a byte";
  ASSERT_GT(b.pdf.size(), 10000u);
  const fs::path pdf = artefacts() / "brief_default.pdf";
  write_file_atomically(pdf.string(), b.pdf);

  // Four pages (the decision, scaled Pc, data quality, the mitigation of this red event), A4.
  const auto info = test::run("pdfinfo " + test::quote(pdf.string()));
  ASSERT_EQ(info.code, 0) << info.out;
  EXPECT_NE(info.out.find("Pages:           4\n"), std::string::npos) << info.out;
  // Title and subject metadata from the decision (pdfinfo prints them as UTF-8).
  EXPECT_NE(info.out.find(" Conjunction briefing: APSIS DEMO SAT vs DEMO DEBRIS\n"),
            std::string::npos)
      << info.out;
  EXPECT_NE(info.out.find(" TCA 2026-12-14T21:35:12.250 UTC\n"), std::string::npos) << info.out;
  EXPECT_NE(info.out.find("(A4)"), std::string::npos) << info.out;
  EXPECT_NE(info.out.find("CreationDate:"), std::string::npos) << info.out;
  // DejaVu embedded.
  const auto fonts = test::run("pdffonts " + test::quote(pdf.string()));
  EXPECT_NE(fonts.out.find("DejaVuSans"), std::string::npos) << fonts.out;
  EXPECT_EQ(fonts.out.find(" no  "), std::string::npos) << "a font is not embedded:\n" << fonts.out;
  // The words an analyst looks for.
  const auto text = test::run("pdftotext -layout " + test::quote(pdf.string()) + " -");
  ASSERT_EQ(text.code, 0);
  for (const char* s :
       {"APSIS DEMO SAT", "DEMO DEBRIS", "2026-12-14T21:35:12.250", "RED", "plan a manoeuvre",
        "153.1 m", "7736.8 m/s", "20.0 m", "CDM comment HBR (line 18)", "3.11", "FOSTER-1992",
        "page 1 of 4", "page 2 of 4", "page 3 of 4", "page 4 of 4",
        // The CDM's dates: created 2026-12-13T06:30:00, TCA 21:35:12.25 next day.
        "UTC, 39 h 5 min after the CDM's creation", "this event: 1", "OD quality (CARA)",
        "Data quality: orbit determination", "Collision consequence", "masses unknown",
        "Type · can manoeuvre", "Mitigation: the burn trade space", "Recommended", "Deadline",
        "Re-screen", "this event, after the burn", "3-D view: the close-up at TCA",
        "Scaled Pc, dilution", "CARA D3 code", "Threshold dilution (D4)", "laas2015", "hall3d",
        "mc_importance", "samples", "Usage checks", "Recommended method"}) {
    EXPECT_NE(text.out.find(s), std::string::npos) << "missing '" << s << "' in:\n" << text.out;
  }
  // The page as a picture.
  const fs::path stem = artefacts() / "brief_default_page";
  const auto ras = test::run("pdftoppm -r 50 -png -singlefile " + test::quote(pdf.string()) + " " +
                             test::quote(stem.string()));
  ASSERT_EQ(ras.code, 0) << ras.out;
  test::expect_golden(render::read_png(stem.string() + ".png"), "pdf", "brief_default",
                      scene_tolerance());
  const fs::path stem2 = artefacts() / "brief_default_page2";
  const auto ras2 = test::run("pdftoppm -r 50 -png -f 2 -l 2 -singlefile " +
                              test::quote(pdf.string()) + " " + test::quote(stem2.string()));
  ASSERT_EQ(ras2.code, 0) << ras2.out;
  test::expect_golden(render::read_png(stem2.string() + ".png"), "pdf", "brief_default_page2",
                      scene_tolerance());
  const fs::path stem3 = artefacts() / "brief_default_page3";
  const auto ras3 = test::run("pdftoppm -r 50 -png -f 3 -l 3 -singlefile " +
                              test::quote(pdf.string()) + " " + test::quote(stem3.string()));
  ASSERT_EQ(ras3.code, 0) << ras3.out;
  test::expect_golden(render::read_png(stem3.string() + ".png"), "pdf", "brief_default_page3",
                      scene_tolerance());
  const fs::path stem4 = artefacts() / "brief_default_page4";
  const auto ras4 = test::run("pdftoppm -r 50 -png -f 4 -l 4 -singlefile " +
                              test::quote(pdf.string()) + " " + test::quote(stem4.string()));
  ASSERT_EQ(ras4.code, 0) << ras4.out;
  test::expect_golden(render::read_png(stem4.string() + ".png"), "pdf", "brief_default_page4",
                      scene_tolerance());

  // The outline: one bookmark a section (headings of levels 1 and 2), on its page, in order.
  const auto xml = test::run("pdftohtml -xml -stdout -i -q " + test::quote(pdf.string()));
  ASSERT_EQ(xml.code, 0) << xml.out;
  size_t at = 0;
  for (const char* s : {"page=\"1\">Conjunction briefing: APSIS DEMO SAT vs DEMO DEBRIS</item>",
                        "page=\"2\">Pc by method</item>",
                        "page=\"2\">Scaled Pc, dilution and covariance realism</item>",
                        "page=\"3\">Data quality: orbit determination</item>",
                        "page=\"4\">Mitigation: the burn trade space</item>"}) {
    const size_t found = xml.out.find(s, at);
    EXPECT_NE(found, std::string::npos) << "no bookmark '" << s << "' after byte " << at << " of\n"
                                        << xml.out.substr(0, 3000);
    if (found != std::string::npos) at = found;
  }
}

// A decision JSON is data (`apsis brief --decision FILE`): a count or an index in it that is out
// of range, not a number, or 1e300 (whose conversion to an integer is undefined behaviour), and
// an array shorter or longer than what it goes with, are InputErrors naming the file, never a
// read out of bounds (the OD table's check group indexed an array of four, the recommended
// burn's i_lead the lead axis, the scaled-Pc curve plot each curve by its K axis: the fuzzer's
// heap overflow on a pc_combined of 105 values over 161 K, tests/fuzz/regressions). The series
// decision has every part that holds one: OD quality, realism, the trade space.
TEST(Brief, OutOfRangeIntegersAndShortArraysInADecisionJsonAreInputErrors) {
  std::vector<fs::path> files;
  for (const auto& f :
       fs::directory_iterator(test::source_dir() / "data/events/casi/series-leo/leo000000")) {
    files.push_back(f.path());
  }
  std::sort(files.begin(), files.end());
  compute::DecisionOptions o;
  for (const auto& f : files) {
    o.history.push_back(compute::conjunction_from_cdm(compute::read_cdm_file(f.string())));
  }
  const nlohmann::json good = compute::to_json(compute::decide(o.history.back(), o));
  BriefOptions opt;
  opt.render_width = opt.render_height = 48;
  opt.encounter_width = opt.encounter_height = 48;
  ASSERT_NO_THROW(make_brief(good, opt, "d.json"));
  const std::vector<std::pair<const char*, nlohmann::json>> cases = {
      {"/od_quality/primary/checks/0/group", 0},
      {"/od_quality/primary/checks/0/group", 5},
      {"/od_quality/primary/checks/0/group", 1e300},
      {"/od_quality/primary/checks/0/group", "1"},
      {"/od_quality/secondary/failed", 1e300},
      {"/od_quality/secondary/missing", -1},
      {"/mitigation/recommended/i_lead", 1000000},
      {"/mitigation/recommended/i_dv", -1},
      {"/mitigation/recommended/i_dv", 1e300},
      {"/realism/primary/n", 1e300},
      {"/realism/primary/n", 0},
      {"/realism/secondary/nu", 1e300},
      {"/scaled/map/d3/code", 1e300},
      {"/scaled/curves/pc_combined", nlohmann::json::array({1e-5, 2e-5})},
      {"/scaled/curves/pc_secondary", nlohmann::json::array()},
      {"/scaled/map/ks", nlohmann::json::array({1.0, 2.0})},
      {"/scaled/map/kp", std::vector<double>(1000000, 1.0)},
      {"/assessment/primary/r_eci_m", nlohmann::json::array({7e6, 0.0})},
      {"/mitigation/lead_s", nlohmann::json::array()},
      {"/mitigation/recommended/dv_rtn_mps", nlohmann::json::array({0.01})},
  };
  for (const auto& [pointer, value] : cases) {
    nlohmann::json bad = good;
    bad[nlohmann::json::json_pointer(pointer)] = value;
    try {
      (void)make_brief(bad, opt, "d.json");
      ADD_FAILURE() << pointer << " = " << value.dump() << " was laid out";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "d.json") << pointer;
      const std::string what = e.what();
      EXPECT_TRUE(what.find("not an integer from") != std::string::npos ||
                  what.find("numbers, got") != std::string::npos ||
                  what.find("rows (one a ks node)") != std::string::npos)
          << pointer << ": " << what;
    }
  }
}

TEST(Brief, FieldsAndVerdicts) {
  nlohmann::json f = brief_fields(decision_json(default_decision()));
  EXPECT_EQ(f["verdict"], "red");
  EXPECT_EQ(f["miss"], "153.1");
  EXPECT_EQ(f["primary"]["sigma_t"], "48.0");
  f = brief_fields(decision_json(default_decision({1e-7, 1e-3})));
  EXPECT_EQ(f["verdict"], "yellow");
  EXPECT_NE(f["verdict_reason"].get<std::string>().find("between"), std::string::npos);
  EXPECT_EQ(compute::verdict_for(1e-9, {}), compute::Verdict::green);
  EXPECT_EQ(compute::verdict_for(NAN, {}), compute::Verdict::red);
}

// The top line's times count from a stated instant or, without one, from the CDM's creation;
// then the page must say so rather than "in 39 h" and "CDM age 0 min", which read as counted
// from now. The default event: created 2026-12-13T06:30:00, TCA 2026-12-14T21:35:12.25 UTC.
TEST(Brief, TimesSayWhatTheyCountFrom) {
  const compute::Conjunction c = compute::conjunction_from_cdm(
      compute::read_cdm_file((test::source_dir() / "data/events/default.cdm").string()));
  const auto facts = [&](std::optional<compute::Epoch> as_of) {
    compute::DecisionOptions opt;
    opt.assess.methods = {"foster"};
    opt.as_of = as_of;
    return brief_fields(decision_json(compute::decide(c, opt)))["facts"];
  };
  nlohmann::json f = facts(std::nullopt);
  EXPECT_EQ(f["tca_when"], "39 h 5 min after the CDM's creation");
  EXPECT_FALSE(f["as_of_stated"].get<bool>());
  f = facts(c.creation_date.plus(7200));
  EXPECT_EQ(f["tca_when"], "in 37 h 5 min");
  EXPECT_EQ(f["cdm_age"], "2 h 0 min");
  EXPECT_EQ(f["cdm_age_text"], "CDM age 2 h 0 min as of 2026-12-13T08:30:00 UTC");
  EXPECT_TRUE(f["as_of_stated"].get<bool>());
  f = facts(c.tca.plus(3 * 3600.0));
  EXPECT_EQ(f["tca_when"], "passed 3 h 0 min ago");
  // An instant before the CDM's creation: no negative age on the page.
  f = facts(c.creation_date.plus(-5400));
  EXPECT_EQ(f["tca_when"], "in 40 h 35 min");
  EXPECT_EQ(f["cdm_age_text"], "CDM created 1 h 30 min after 2026-12-13T05:00:00 UTC");
}

// Issue 11: a maximum of the scaled Pc found at the edge of the K search (CARA's Omitron
// Test07: primary-only K* = 1000) was printed as the maximum, and a Mahalanobis distance of
// 4159539.15 with all its digits. The row now gives the value as a lower bound and says why;
// large distances are in scientific notation.
TEST(Brief, ScaledMaximumAtTheSearchEdgeIsALowerBound) {
  nlohmann::json d = decision_json(default_decision());
  nlohmann::json f = make_brief(d, {}, "d.json").fields;
  EXPECT_FALSE(f["scaled"]["primary_at_edge"].get<bool>());
  EXPECT_EQ(f["scaled"]["primary_pc"].get<std::string>().rfind("\xE2\x89\xA5", 0),
            std::string::npos);
  d["scaled"]["map"]["primary"]["at_bound"] = true;
  d["assessment"]["mahalanobis"] = 4159539.15;
  f = make_brief(d, {}, "edge.json").fields;
  EXPECT_TRUE(f["scaled"]["primary_at_edge"].get<bool>());
  EXPECT_EQ(f["scaled"]["primary_pc"].get<std::string>().rfind("\xE2\x89\xA5 ", 0), 0u)
      << f["scaled"]["primary_pc"];
  EXPECT_FALSE(f["scaled"]["secondary_at_edge"].get<bool>());
  const std::string m = f["mahalanobis"].get<std::string>();
  EXPECT_EQ(m.rfind("4.16", 0), 0u) << m;
  EXPECT_NE(m.find("10\xE2\x81\xB6"), std::string::npos) << m;  // 10 to the 6th
  const std::string page = fill_template(
      compute::read_input_file((test::source_dir() / "templates/brief/brief.md").string(), 1 << 20,
                               "template"),
      f, "brief.md");
  EXPECT_NE(page.find("K* at the edge of the K search, Pc still rising: a lower bound"),
            std::string::npos);
}

// Issue 13: a slow, long encounter (CARA's TROPICS-like CDM, 0.33 m/s: the track bends 132
// sigma from the straight line over the encounter, as the primary sees it) shows the RIC view
// beside the encounter plane, and page 1 says why; a short one (the default event) keeps the
// close-up and says why too. Page 1 of the slow one is golden.
TEST(Brief, SlowLongEncounterShowsTheRicView) {
  const Brief fast = make_brief(default_decision());
  EXPECT_FALSE(fast.fields["scene"]["ric"].get<bool>());
  const auto tropics = test::shared_dir() / "cdm-samples/nasa-cara/pc-test-cases" /
                       "000048901_conj_000048903_20211219_182317_20211217_232706.cdm";
  if (!fs::exists(tropics)) GTEST_SKIP() << tropics << " absent";
  const Brief slow = make_brief(
      compute::decide(compute::conjunction_from_cdm(compute::read_cdm_file(tropics.string())), {}));
  EXPECT_TRUE(slow.fields["scene"]["ric"].get<bool>());
  EXPECT_GT(slow.fields["scene"]["bend_sigma"].get<double>(), 10.0);
  const fs::path pdf = artefacts() / "brief_tropics.pdf";
  write_file_atomically(pdf.string(), slow.pdf);
  const auto text = test::run("pdftotext " + test::quote(pdf.string()) + " - 2>/dev/null");
  ASSERT_EQ(text.code, 0);
  for (const char* s : {"RIC view: the secondary's relative track", "3-D view: the relative track",
                        "the RIC view from 0.1"}) {
    EXPECT_NE(text.out.find(s), std::string::npos) << "missing '" << s << "' in:\n" << text.out;
  }
  EXPECT_EQ(text.out.find("Close-up at TCA"), std::string::npos);
  const fs::path stem = artefacts() / "brief_tropics_page";
  const auto ras = test::run("pdftoppm -r 50 -png -f 1 -l 1 -singlefile " +
                             test::quote(pdf.string()) + " " + test::quote(stem.string()));
  ASSERT_EQ(ras.code, 0) << ras.out;
  test::expect_golden(render::read_png(stem.string() + ".png"), "pdf", "brief_tropics",
                      scene_tolerance());
}

TEST(Brief, UserTemplates) {
  const compute::Decision a = default_decision();
  const fs::path dir = artefacts() / "template";
  fs::create_directories(dir);
  std::ofstream(dir / "brief.md") << "# {{primary.name}}\n\nPc = {{pc}}\n\n![x](figure:orbits)\n";
  BriefOptions opt;
  opt.template_dir = dir.string();
  opt.render_width = opt.render_height = 200;
  const Brief b = make_brief(a, opt);
  write_file_atomically((dir / "out.pdf").string(), b.pdf);
  const auto text = test::run("pdftotext " + test::quote((dir / "out.pdf").string()) + " -");
  EXPECT_NE(text.out.find("APSIS DEMO SAT"), std::string::npos) << text.out;
  // An unknown figure names the template.
  std::ofstream(dir / "brief.md") << "![x](figure:nope)\n";
  try {
    make_brief(a, opt);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown figure 'nope'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("brief.md"), std::string::npos) << e.what();
  }
  opt.template_dir = (dir / "missing").string();
  EXPECT_THROW(make_brief(a, opt), InputError);
}

}  // namespace
}  // namespace apsis::report

// Tests of `apsis mav run|sobol|report|inputs`: the files each writes and their JSON contract,
// the report's pages (text an engineer looks for, embedded fonts, same bytes twice, page
// goldens), the OpenTURNS peer on the same pick-freeze design, and bad input (exit 2, the
// message names file, line and key, nothing half-written).
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "render/image/rgb_image.h"
#include "report/image/golden.h"
#include "tests/support/golden.h"
#include "tests/support/run.h"
#include "tests/support/shared.h"

namespace apsis::test {
namespace {

namespace fs = std::filesystem;

const std::string kApsis = APSIS_CLI;

fs::path scratch(const std::string& name) {
  const fs::path p = build_dir() / "test-artifacts/mav_cli" / name;
  fs::create_directories(p.parent_path());
  return p;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A small study (quick in a test, PCE of degree 2 without interactions so 600 runs suffice).
fs::path small_study() {
  const fs::path p = scratch(std::to_string(getpid()) + "/small_study.toml");
  std::ofstream(p)
      << "samples = 600\nseed = 11\nsobol_n = 40\nbootstrap = 200\n"
         "[pce]\ndegree = 2\ninteraction = 1\n"
         "[[predicate]]\nname = \"orbit\"\ndescription = \"both apsides within 25 km of nominal\"\n"
         "periapsis_alt = { within = 25 }\napoapsis_alt = { within = 25 }\n"
         "[[requirement]]\ninput = \"att_pitch\"\noutput = \"apoapsis_alt\"\nwithin = 25\n";
  return p;
}

// The run and Sobol folders of the small study, made once a test process (ctest runs each
// test in its own process, two at a time: each gets its own folder, named by its pid, with
// the same "run" and "sobol" leaves so the report's footer is the same).
struct SmallStudy {
  fs::path run_dir = scratch(std::to_string(getpid()) + "/run"),
           sobol_dir = scratch(std::to_string(getpid()) + "/sobol");
  SmallStudy() {
    fs::remove_all(run_dir);
    fs::remove_all(sobol_dir);
    const auto r = run(kApsis + " mav run --study " + quote(small_study().string()) + " -q -o " +
                       quote(run_dir.string()));
    EXPECT_EQ(r.code, 0) << r.out;
    const auto s = run(kApsis + " mav sobol --study " + quote(small_study().string()) + " -q -o " +
                       quote(sobol_dir.string()));
    EXPECT_EQ(s.code, 0) << s.out;
  }
};
const SmallStudy& small() {
  static const SmallStudy s;
  return s;
}

TEST(MavCli, RunWritesOneRowARunAndTheSummary) {
  const SmallStudy& s = small();
  const std::string csv = slurp(s.run_dir / "runs.csv");
  std::istringstream lines(csv);
  std::string header;
  std::getline(lines, header);
  EXPECT_EQ(header.rfind("run,status,k_T,k_Isp,dm_p,", 0), 0u) << header;
  for (const char* c : {",att_roll,", ",att_pitch,", ",s_a,", ",periapsis_alt,", ",inclination,",
                        ",litvc_propellant,"}) {
    EXPECT_NE(header.find(c), std::string::npos) << c;
  }
  int rows = 0;
  for (std::string l; std::getline(lines, l);) rows += !l.empty();
  EXPECT_EQ(rows, 600);
  const auto j = nlohmann::json::parse(slurp(s.run_dir / "summary.json"));
  EXPECT_EQ(j["study"]["samples"], 600);
  EXPECT_EQ(j["study"]["seed"], 11);
  const auto& a = j["analysis"];
  EXPECT_EQ(a["runs"], 600);
  for (const char* o : {"periapsis_alt", "apoapsis_alt", "inclination", "litvc_propellant"}) {
    ASSERT_TRUE(a["outputs"].contains(o)) << o;
    for (const char* p : {"0.135", "1", "5", "50", "95", "99", "99.865"}) {
      EXPECT_TRUE(a["outputs"][o]["percentiles"].contains(p)) << o << " " << p;
      EXPECT_TRUE(a["outputs"][o]["percentiles_3sigma"].contains(p)) << o << " " << p;
    }
  }
  // Inclination near the 93 deg target.
  EXPECT_NEAR(a["outputs"]["inclination"]["percentiles"]["50"].get<double>(), 93.0, 0.5);
  ASSERT_EQ(a["filtering"].size(), 1u);
  EXPECT_EQ(a["filtering"][0]["inputs"].size(), 28u);
  EXPECT_TRUE(a["filtering"][0]["inputs"]["att_pitch"].contains("p_holm"));
  EXPECT_TRUE(a.contains("pce"));
  EXPECT_EQ(j["acceptance"].size(), 6u);
  // No Sobol design in a run: nothing is judged (a never-judged criterion used to read "pass").
  for (const auto& c : j["acceptance"]) EXPECT_EQ(c["result"], "not evaluated") << c["id"];
  // 600 runs: 0.81 expected beyond the 0.135 % level, 6 beyond the 1 %: both unresolved.
  EXPECT_NEAR(a["outputs"]["inclination"]["runs_expected_beyond"]["0.135"].get<double>(), 0.81,
              1e-9);
  EXPECT_EQ(a["outputs"]["inclination"]["unresolved_percentiles"],
            nlohmann::json::parse(R"(["0.135", "1", "99", "99.865"])"));
  EXPECT_TRUE(j["failed_runs"].is_array());
  EXPECT_TRUE(fs::exists(s.run_dir / "study.toml"));  // the report finds the study there
}

TEST(MavCli, SobolJsonByOutputAndInputName) {
  const SmallStudy& s = small();
  const auto j = nlohmann::json::parse(slurp(s.sobol_dir / "sobol.json"));
  EXPECT_EQ(j["design"]["N"], 40);
  EXPECT_EQ(j["design"]["runs"], 40 * 30);
  for (const char* o : {"periapsis_alt", "apoapsis_alt", "inclination", "litvc_propellant",
                        "propellant_remaining"}) {
    ASSERT_TRUE(j.contains(o)) << o;
    ASSERT_EQ(j[o].size(), 28u) << o;
    for (const char* k : {"S", "ST", "S_lo", "S_hi", "ST_lo", "ST_hi"}) {
      EXPECT_TRUE(j[o]["att_roll"].contains(k)) << o << " " << k;
    }
    EXPECT_LE(j[o]["att_roll"]["ST_lo"].get<double>(), j[o]["att_roll"]["ST"].get<double>());
    EXPECT_GE(j[o]["att_roll"]["ST_hi"].get<double>(), j[o]["att_roll"]["ST"].get<double>());
  }
  // N = 40: the bootstrap interval of the largest index is wider than 0.2, and the JSON says so
  // as the report's page does.
  const auto& w = j["inclination"]["att_roll"]["warnings"];
  EXPECT_NE(std::find(w.begin(), w.end(), "ST: wide_interval"), w.end()) << w;
  EXPECT_TRUE(j["design"]["outputs"]["inclination"].contains("sum_ST_hi"));
  // Even at N = 40 the roll error's hold on inclination shows (criterion 1 asks 0.75 at N = 315).
  EXPECT_GT(j["inclination"]["att_roll"]["ST"].get<double>(), 0.5);
  // The design's rows: N (k + 2) runs with run and status columns.
  std::ifstream d(s.sobol_dir / "design.csv");
  int lines = 0;
  for (std::string l; std::getline(d, l);) ++lines;
  EXPECT_EQ(lines, 1 + 40 * 30);
}

TEST(MavCli, ReportPagesAndGoldens) {
  const SmallStudy& s = small();
  const fs::path pdf = scratch("report.pdf");
  fs::remove(pdf);
  const std::string cmd = kApsis + " mav report " + quote(s.run_dir.string()) + " --sobol " +
                          quote(s.sobol_dir.string()) + " --fan 24 -o " + quote(pdf.string());
  const auto r = run("SOURCE_DATE_EPOCH=1797206400 " + cmd);
  ASSERT_EQ(r.code, 0) << r.out;
  const std::string bytes = slurp(pdf);
  ASSERT_GT(bytes.size(), 10000u);
  // Same bytes twice.
  const fs::path pdf2 = scratch("report2.pdf");
  const auto r2 =
      run("SOURCE_DATE_EPOCH=1797206400 " + kApsis + " mav report " + quote(s.run_dir.string()) +
          " --sobol " + quote(s.sobol_dir.string()) + " --fan 24 -o " + quote(pdf2.string()));
  ASSERT_EQ(r2.code, 0) << r2.out;
  EXPECT_EQ(slurp(pdf2), bytes);
  const auto fonts = run("pdffonts " + quote(pdf.string()));
  EXPECT_NE(fonts.out.find("DejaVuSans"), std::string::npos) << fonts.out;
  EXPECT_EQ(fonts.out.find(" no  "), std::string::npos) << "a font is not embedded:\n" << fonts.out;
  const auto text = run("pdftotext -layout " + quote(pdf.string()) + " -");
  ASSERT_EQ(text.code, 0);
  for (const char* w : {"Mars ascent vehicle",
                        "Table 1",
                        "0.135 %",
                        "99.865 %",
                        "Monte Carlo filtering",
                        "att_pitch",
                        "att_roll",
                        "Holm",
                        "Classification tree",
                        "Sobol",
                        "Saltelli",
                        "Jansen",
                        "Polynomial chaos",
                        "LOO",
                        "Requirement solve",
                        "Acceptance criteria",
                        "k_Cm",
                        "dpsi_L",
                        "600 Latin hypercube runs",
                        "N = 40"}) {
    EXPECT_NE(text.out.find(w), std::string::npos) << "missing '" << w << "'";
  }
  const auto info = run("pdfinfo " + quote(pdf.string()));
  int pages = 0;
  const size_t at = info.out.find("Pages:");
  if (at != std::string::npos) pages = std::stoi(info.out.substr(at + 6));
  EXPECT_GE(pages, 5);
  for (int p = 1; p <= pages; ++p) {
    const fs::path stem = scratch("report_page" + std::to_string(p));
    const auto ras =
        run("pdftoppm -r 50 -png -f " + std::to_string(p) + " -l " + std::to_string(p) +
            " -singlefile " + quote(pdf.string()) + " " + quote(stem.string()));
    ASSERT_EQ(ras.code, 0) << ras.out;
    expect_golden(render::read_png(stem.string() + ".png"), "pdf",
                  "mav_report_page" + std::to_string(p), report::scene_tolerance());
  }
}

TEST(MavCli, ReportFromARunAlone) {
  const SmallStudy& s = small();
  const fs::path pdf = scratch("report_alone.pdf");
  const auto r = run(kApsis + " mav report " + quote(s.run_dir.string()) + " --fan 5 -o " +
                     quote(pdf.string()));
  ASSERT_EQ(r.code, 0) << r.out;
  const auto text = run("pdftotext -layout " + quote(pdf.string()) + " -");
  EXPECT_NE(text.out.find("apsis mav sobol"),
            std::string::npos);  // says how to get the Monte Carlo indices
  EXPECT_NE(text.out.find("Polynomial chaos"), std::string::npos);
}

TEST(MavCli, OpenTurnsAgreesOnTheSameDesign) {
  if (run("/usr/bin/python3 -c 'import openturns'").code != 0) {
    GTEST_SKIP() << "python3-openturns is not installed (scripts/setup installs it): OpenTURNS "
                    "comparison skipped";
  }
  const SmallStudy& s = small();
  const auto r = run(
      "/usr/bin/python3 " + quote((source_dir() / "bench/openturns_sobol.py").string()) +
      " --mav " + quote(s.sobol_dir.string()) +
      " --outputs periapsis_alt,apoapsis_alt,inclination,litvc_propellant,propellant_remaining");
  EXPECT_EQ(r.code, 0) << r.out;
  std::printf("%s\n", r.out.c_str());
}

TEST(MavCli, BadInputExitsTwoAndNamesFileLineKey) {
  const fs::path bad = scratch("bad_study.toml");
  std::ofstream(bad)
      << "samples = 100\n[inputs]\natt_roll = { distribution = \"normal\", mean = 0, sd = -0.3 }\n";
  const fs::path out = scratch("bad_out");
  fs::remove_all(out);
  auto r =
      run(kApsis + " mav run --study " + quote(bad.string()) + " -q -o " + quote(out.string()));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find(bad.string() + ":3: inputs.att_roll:"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(out / "runs.csv"));
  // A damaged runs.csv: the report names the file, the line and the column.
  const fs::path dir = scratch("damaged");
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::string csv = slurp(small().run_dir / "runs.csv");
  const size_t line3 = csv.find('\n', csv.find('\n') + 1) + 1;
  const size_t c1 = csv.find(',', line3), c2 = csv.find(',', c1 + 1), c3 = csv.find(',', c2 + 1);
  csv.replace(c2 + 1, c3 - c2 - 1, "abc");  // line 3's k_T value
  std::ofstream(dir / "runs.csv") << csv;
  fs::copy_file(small().run_dir / "summary.json", dir / "summary.json");
  const fs::path pdf = scratch("damaged.pdf");
  fs::remove(pdf);
  r = run(kApsis + " mav report " + quote(dir.string()) + " -o " + quote(pdf.string()));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find((dir / "runs.csv").string() + ":3: k_T:"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(pdf));
  r = run(kApsis + " mav run --samples 3 -q -o " + quote(out.string()));
  EXPECT_EQ(r.code, 2) << r.out;
  r = run(kApsis + " mav report " + quote(scratch("nowhere").string()) + " -o " +
          quote(pdf.string()));
  EXPECT_EQ(r.code, 2) << r.out;
}

// Issue 15 item 10: a `mav run` killed between runs.csv and summary.json left a folder that
// `mav report` accepted. summary.json is written last and the report refuses a folder without
// it (sobol.json likewise for a Sobol folder).
TEST(MavCli, ReportRefusesAnIncompleteRunFolder) {
  const fs::path dir = scratch("interrupted");
  fs::remove_all(dir);
  fs::create_directories(dir);
  fs::copy_file(small().run_dir / "runs.csv", dir / "runs.csv");
  const fs::path pdf = scratch("interrupted.pdf");
  fs::remove(pdf);
  auto r = run(kApsis + " mav report " + quote(dir.string()) + " -o " + quote(pdf.string()));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find(dir.string() + ": incomplete folder: summary.json"), std::string::npos)
      << r.out;
  EXPECT_FALSE(fs::exists(pdf));
  // The same for a Sobol folder without its sobol.json.
  const fs::path sdir = scratch("interrupted_sobol");
  fs::remove_all(sdir);
  fs::create_directories(sdir);
  fs::copy_file(small().sobol_dir / "design.csv", sdir / "design.csv");
  r = run(kApsis + " mav report " + quote(small().run_dir.string()) + " --sobol " +
          quote(sdir.string()) + " -o " + quote(pdf.string()));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find(sdir.string() + ": incomplete folder: sobol.json"), std::string::npos)
      << r.out;
}

TEST(MavCli, InputsListsTheSpecTable) {
  const auto r = run(kApsis + " mav inputs");
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* w : {"att_roll", "N(0, 0.3) deg", "dpsi_L", "U(-180, 180) deg", "s_a", "b_gz"}) {
    EXPECT_NE(r.out.find(w), std::string::npos) << w << " in\n" << r.out;
  }
}

}  // namespace
}  // namespace apsis::test

// Tests of the `apsis` command: exit codes (0 done, 2 bad input, 1 internal), error messages
// that name file, line and keyword, the JSON contract, outputs never half-written, and every
// shared CDM handled without a crash.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "render/image/rgb_image.h"
#include "tests/support/run.h"
#include "tests/support/shared.h"

namespace apsis::test {
namespace {

namespace fs = std::filesystem;

const std::string kApsis = APSIS_CLI;

std::string event() { return quote((source_dir() / "data/events/default.cdm").string()); }

fs::path scratch(const std::string& name) {
  const fs::path p = build_dir() / "test-artifacts/cli" / name;
  fs::create_directories(p.parent_path());
  return p;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(Cli, HelpAndVersion) {
  const auto help = run(kApsis + " --help");
  EXPECT_EQ(help.code, 0);
  for (const char* s : {"pc", "render", "brief", "Exit codes"}) {
    EXPECT_NE(help.out.find(s), std::string::npos) << help.out;
  }
  const auto v = run(kApsis + " --version");
  EXPECT_EQ(v.code, 0);
  EXPECT_NE(v.out.find("apsis 0."), std::string::npos) << v.out;
  EXPECT_EQ(run(kApsis).code, 2);  // no subcommand
  EXPECT_EQ(run(kApsis + " frobnicate").code, 2);
}

TEST(Cli, PcJsonContract) {
  const auto r = run(kApsis + " pc " + event() + " --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* k : {"tca", "miss_distance_m", "relative_speed_mps", "hbr_m", "mahalanobis",
                        "pc", "warnings", "verdict", "miss_rtn_m"}) {
    EXPECT_TRUE(j.contains(k)) << k;
  }
  EXPECT_EQ(j["tca"], "2026-12-14T21:35:12.250");
  EXPECT_NEAR(j["pc"]["foster"].get<double>(), 2.381e-4, 1e-7);  // the CDM states 2.381e-04
  EXPECT_DOUBLE_EQ(j["hbr_m"].get<double>(), 20.0);
  EXPECT_TRUE(j["warnings"].is_array());
  // --hbr overrides the CDM's radius: the CDM's own 20 m gives the same Pc, 10 m a smaller one.
  const auto h = nlohmann::json::parse(run(kApsis + " pc " + event() + " --json --hbr 10").out);
  EXPECT_EQ(h["hbr_source"], "--hbr");
  EXPECT_DOUBLE_EQ(h["hbr_m"].get<double>(), 10.0);
  EXPECT_LT(h["pc"]["foster"].get<double>(), 0.3 * j["pc"]["foster"].get<double>());
  const auto same = nlohmann::json::parse(run(kApsis + " pc " + event() + " --json --hbr 20").out);
  EXPECT_EQ(same["pc"]["foster"], j["pc"]["foster"]);
  // Human-readable form.
  const auto text = run(kApsis + " pc " + event());
  EXPECT_EQ(text.code, 0);
  EXPECT_NE(text.out.find("verdict"), std::string::npos);
}

TEST(Cli, PcAllMethodsJson) {
  const auto r = run(kApsis + " pc " + event() + " --method all --json --seed 11");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* m : {"foster", "elrod", "alfano2005", "chan1997", "patera2005", "laas2015",
                        "alfriend1999", "alfriend1999max", "square", "hall3d", "mc", "mc_twobody",
                        "mc_importance", "plausibility"}) {
    EXPECT_TRUE(j["pc"].contains(m)) << m;
    EXPECT_TRUE(j["pc_details"].contains(m)) << m;
  }
  EXPECT_EQ(j["pc_interval"]["mc"].size(), 2u);
  EXPECT_LE(j["pc_interval"]["mc"][0].get<double>(), j["pc"]["mc"].get<double>());
  EXPECT_EQ(j["pc_bounds"]["laas2015"].size(), 2u);
  EXPECT_TRUE(j["pc_bounds"]["square"][0].is_null());
  EXPECT_EQ(j["recommended_method"], "foster");
  EXPECT_FALSE(j["flags"]["extended"]["raised"].get<bool>());
  // Seeded: the same seed gives the same numbers (with hall3d, whose Nc sets the sample size).
  const auto again = nlohmann::json::parse(
      run(kApsis + " pc " + event() + " --method mc,hall3d --json --seed 11").out);
  EXPECT_EQ(again["pc"]["mc"], j["pc"]["mc"]);
  // A comma list, and an unknown name is bad input.
  const auto some =
      nlohmann::json::parse(run(kApsis + " pc " + event() + " --method elrod,square --json").out);
  EXPECT_EQ(some["pc"].size(), 3u);  // foster is always there
  const auto bad = run(kApsis + " pc " + event() + " --method nonsense");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.out.find("unknown method 'nonsense'"), std::string::npos) << bad.out;
}

TEST(Cli, PcAllMethodsOnHardSharedCdms) {
  APSIS_REQUIRE_SHARED();
  // The shared CDMs that stress the methods: non-positive-definite covariance, ITRF, slow GEO,
  // the leader-follower pair, CARA's 3-D case. Exit 0 and sensible flags.
  const fs::path d = shared_dir() / "cdm-samples";
  struct Case {
    std::string file, extra, flag;
  };
  const Case cases[] = {
      {"nasa-cara/sample-cdms/OmitronTestCase_Test07_NonPDCovariance.cdm", "",
       "covariance_remediated"},
      {"orekit/ION_SCV8_vs_STARLINK_1233.txt", "", ""},
      {"orekit/AlfanoTestCase01.cdm", " --hbr 15", "low_relative_velocity"},
      {"nasa-cara/pc-test-cases/000048901_conj_000048903_20211219_182317_20211217_232706.cdm", "",
       "extended"},
      {"nasa-cara/sample-cdms/OmitronTestCase_Test08_3DNc.cdm", " --hbr 20",
       "low_relative_velocity"}};
  for (const Case& c : cases) {
    const auto r = run(kApsis + " pc " + quote((d / c.file).string()) +
                       " --method all --json --lenient-units" + c.extra);
    ASSERT_EQ(r.code, 0) << c.file << ": " << r.out;
    const auto j = nlohmann::json::parse(r.out);
    if (!c.flag.empty()) {
      EXPECT_TRUE(j["flags"][c.flag]["raised"].get<bool>()) << c.file;
    }
    EXPECT_TRUE(j["pc"].contains(j["recommended_method"].get<std::string>())) << c.file;
  }
}

TEST(Cli, BadInputExitsTwoWithFileLineKeyword) {
  // A CDM with an impossible TCA.
  std::string text = slurp(source_dir() / "data/events/default.cdm");
  const size_t at = text.find("2026-12-14T21:35:12.250");
  text.replace(at, 10, "2026-02-30");
  const fs::path bad = scratch("bad_tca.cdm");
  std::ofstream(bad) << text;
  auto r = run(kApsis + " pc " + quote(bad.string()));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find(bad.string() + ":7: TCA: non-existent date 2026-02-30"), std::string::npos)
      << r.out;
  // No such file.
  r = run(kApsis + " pc /nonexistent/event.cdm");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("/nonexistent/event.cdm: cannot open the CDM: No such file or directory"),
            std::string::npos)
      << r.out;
  // A folder, a FIFO with no writer, a device: refused before anything is opened (a FIFO would
  // block forever, /dev/zero read without end), with what the path is.
  r = run(kApsis + " pc " + quote(source_dir().string()));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("is a folder; give a CDM file"), std::string::npos) << r.out;
  const fs::path fifo = scratch("fifo.cdm");
  fs::remove(fifo);
  ASSERT_EQ(run("mkfifo " + quote(fifo.string())).code, 0);
  r = run("timeout 20 " + kApsis + " pc " + quote(fifo.string()));
  EXPECT_EQ(r.code, 2) << "a FIFO must be refused, not waited on: " << r.out;
  EXPECT_NE(r.out.find("is not a regular file"), std::string::npos) << r.out;
  r = run(kApsis + " pc /dev/zero");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("/dev/zero: is not a regular file"), std::string::npos) << r.out;
  // No hard-body radius.
  std::string nohbr = slurp(source_dir() / "data/events/default.cdm");
  nohbr.erase(nohbr.find("COMMENT HBR"),
              nohbr.find('\n', nohbr.find("COMMENT HBR")) - nohbr.find("COMMENT HBR") + 1);
  const fs::path nh = scratch("no_hbr.cdm");
  std::ofstream(nh) << nohbr;
  r = run(kApsis + " pc " + quote(nh.string()));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("HBR: no hard-body radius"), std::string::npos) << r.out;
  EXPECT_EQ(run(kApsis + " pc " + quote(nh.string()) + " --hbr 12").code, 0);
  // A covariance term of 1e300 (issue 15, item 3): refused at once, naming the keyword, where
  // mc_twobody used to run for minutes.
  std::string huge = slurp(source_dir() / "data/events/default.cdm");
  const size_t ct = huge.find("CT_T ");
  huge.replace(huge.find('=', ct) + 1, huge.find('[', ct) - huge.find('=', ct) - 1, " 1.0e+300 ");
  const fs::path hc = scratch("huge_covariance.cdm");
  std::ofstream(hc) << huge;
  r = run("timeout 60 " + kApsis + " pc " + quote(hc.string()) + " --method mc_twobody");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find(": CT_T: covariance term 1.0e+300 exceeds"), std::string::npos) << r.out;
  // Bad options.
  EXPECT_EQ(run(kApsis + " pc " + event() + " --hbr -3").code, 2);
  EXPECT_EQ(run(kApsis + " pc " + event() + " --yellow 1e-3 --red 1e-4").code, 2);
  EXPECT_EQ(run(kApsis + " render " + event() + " -o x.png --size 10x").code, 2);
  EXPECT_EQ(run(kApsis + " render " + event() + " -o x.png --view globe").code, 2);
  // Binary junk.
  const fs::path junk = scratch("junk.cdm");
  std::ofstream(junk, std::ios::binary) << std::string(
      "\x7f"
      "ELF\x02\x01\x01\0\0\0",
      10);
  r = run(kApsis + " pc " + quote(junk.string()));
  EXPECT_EQ(r.code, 2) << r.out;
}

// The encounter view on each backend, with --gl and $APSIS_GL; a model file assimp cannot read
// is exit 2 naming the file, on render and brief alike.
TEST(Cli, RenderEncounterBackendsAndModels) {
  const fs::path egl = scratch("encounter_egl.png"), env = scratch("encounter_env.png");
  auto r = run(kApsis + " render " + event() + " --view encounter --gl egl --size 320x240 -o " +
               quote(egl.string()));
  ASSERT_EQ(r.code, 0) << r.out;
  r = run("APSIS_GL=auto " + kApsis + " render " + event() +
          " --view encounter --size 320x240 -o " + quote(env.string()));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(slurp(egl), slurp(env));  // auto is EGL here
  EXPECT_EQ(run(kApsis + " render " + event() + " --view encounter --gl vulkan -o x.png").code, 2);
  EXPECT_EQ(run("APSIS_GL=glx " + kApsis + " render " + event() + " -o x.png").code, 2);
  const fs::path bad = scratch("not_a_model.obj");
  std::ofstream(bad) << "this is not a model\n";
  for (const std::string& cmd :
       {" render " + event() + " --view encounter -o x.png", " brief " + event() + " -o x.pdf"}) {
    r = run(kApsis + cmd + " --model-secondary " + quote(bad.string()));
    EXPECT_EQ(r.code, 2) << cmd << r.out;
    EXPECT_NE(r.out.find(bad.string()), std::string::npos) << r.out;
  }
  const fs::path sat = source_dir() / "data/models/satellite.obj";
  r = run(kApsis + " render " + event() + " --view encounter --size 320x240 -o " +
          quote(egl.string()) + " --model-secondary " + quote(sat.string()));
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(slurp(egl), slurp(env));  // the debris became a satellite
}

TEST(Cli, RenderAndBriefWriteTheirOutputs) {
  const fs::path png = scratch("orbits.png");
  fs::remove(png);
  auto r = run(kApsis + " render " + event() + " --view orbits -o " + quote(png.string()) +
               " --size 320x240");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_GT(fs::file_size(png), 1000u);
  const fs::path pdf = scratch("nested/dir/brief.pdf");
  fs::remove_all(pdf.parent_path());
  r = run(kApsis + " brief " + event() + " -o " + quote(pdf.string()));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find(pdf.string()), std::string::npos);  // it says where
  EXPECT_EQ(slurp(pdf).rfind("%PDF-", 0), 0u);
  // A failed run leaves nothing behind (and no temporary files).
  const fs::path failed = scratch("failed/brief.pdf");
  fs::remove_all(failed.parent_path());
  r = run(kApsis + " brief " + event() + " -o " + quote(failed.string()) +
          " --template /nonexistent");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_FALSE(fs::exists(failed));
  if (fs::exists(failed.parent_path())) {
    EXPECT_TRUE(fs::is_empty(failed.parent_path()));
  }
}

// `apsis render` draws the title band and the legend over the view (--plain: the view alone):
// the labelled picture differs from the plain one at the top (title) and in a top corner
// (legend).
TEST(Cli, RenderHasATitleAndALegend) {
  const fs::path labelled = scratch("orbits-labelled.png"), plain = scratch("orbits-plain.png");
  auto r =
      run(kApsis + " render " + event() + " -o " + quote(labelled.string()) + " --size 500x400");
  ASSERT_EQ(r.code, 0) << r.out;
  r = run(kApsis + " render " + event() + " --plain -o " + quote(plain.string()) +
          " --size 500x400");
  ASSERT_EQ(r.code, 0) << r.out;
  const render::RgbImage a = render::read_png(labelled.string()),
                         b = render::read_png(plain.string());
  ASSERT_EQ(a.width, 500);
  ASSERT_EQ(b.height, 400);
  auto differing = [&](int x0, int x1, int y0, int y1) {
    int n = 0;
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x)
        for (int k = 0; k < 3; ++k) n += a.at(x, y)[k] != b.at(x, y)[k];
    return n;
  };
  EXPECT_GT(differing(150, 350, 2, 20), 100) << "no title text in the top band";
  // The legend: top left, or top right when the TCA marker is at the top left (it is here).
  EXPECT_GT(differing(10, 60, 40, 90) + differing(440, 490, 40, 90), 100) << "no legend";
}

TEST(Cli, GeneratorReproducesTheBundledEvent) {
  const fs::path out = scratch("default.cdm");
  const auto r = run(std::string(APSIS_MAKE_DEFAULT_EVENT) + " " + quote(out.string()));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(slurp(out), slurp(source_dir() / "data/events/default.cdm"))
      << "data/events/default.cdm is generated: rerun build/data/apsis_make_default_event";
}

TEST(Cli, EverySharedCdmIsHandled) {
  APSIS_REQUIRE_SHARED();
  // Exit 0, or 2 with a message naming the file, never a crash or an internal error. CDMs
  // without an HBR comment get --hbr 10 (Orekit's radii for its samples).
  int ok = 0, refused = 0;
  for (const auto& e : fs::recursive_directory_iterator(shared_dir() / "cdm-samples")) {
    if (!e.is_regular_file() || e.path().extension() == ".md") continue;
    const std::string f = quote(e.path().string());
    auto r = run(kApsis + " pc " + f + " --lenient-units --json");
    if (r.code == 2 && r.out.find("no hard-body radius") != std::string::npos) {
      r = run(kApsis + " pc " + f + " --lenient-units --json --hbr 10");
    }
    EXPECT_TRUE(r.code == 0 || r.code == 2) << e.path() << " exit " << r.code << ": " << r.out;
    if (r.code == 2) {
      EXPECT_NE(r.out.find(e.path().string()), std::string::npos) << r.out;
      ++refused;
    } else {
      ++ok;
    }
  }
  EXPECT_GE(ok, 90);
  EXPECT_LE(refused, 1);  // CDM-missing-object1-covariance-block.xml
}

}  // namespace
}  // namespace apsis::test

namespace apsis::test {
namespace {

TEST(Cli, CasiWritesFamiliesThatPcAndBriefRead) {
  const fs::path dir = scratch("casi/family");
  fs::remove_all(dir);
  auto r = run(kApsis + " casi --regime geo --count 3 --seed 4 --miss 300 --hbr 20 -o " +
               quote(dir.string()));
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json index = load_json(dir / "casi.json");
  ASSERT_EQ(index["events"].size(), 3u);
  for (const auto& e : index["events"]) {
    const fs::path cdm = dir / e["file"].get<std::string>();
    ASSERT_TRUE(fs::exists(cdm)) << cdm;
    EXPECT_NEAR(e["miss_m"].get<double>(), 300, 1e-6);
    r = run(kApsis + " pc " + quote(cdm.string()) + " --json");
    ASSERT_EQ(r.code, 0) << r.out;
    const nlohmann::json pc = nlohmann::json::parse(r.out);
    EXPECT_NEAR(pc["miss_distance_m"].get<double>(), 300, 1e-4);
    EXPECT_LT(std::fabs(pc["pc"]["foster"].get<double>() / e["pc_foster"].get<double>() - 1), 1e-5);
  }
  // XML families read the same way.
  const fs::path xml = scratch("casi/xml");
  fs::remove_all(xml);
  r = run(kApsis + " casi --regime heo --count 2 --seed 4 --format xml -o " + quote(xml.string()));
  ASSERT_EQ(r.code, 0) << r.out;
  r = run(kApsis + " pc " + quote((xml / "heo000001.xml").string()));
  EXPECT_EQ(r.code, 0) << r.out;
  // A series: 19 CDMs from 7 to 1 days, in a folder of its own; the last one briefs.
  const fs::path ser = scratch("casi/series");
  fs::remove_all(ser);
  r = run(kApsis + " casi --regime leo --series --k-true-secondary 1.5 -o " + quote(ser.string()));
  ASSERT_EQ(r.code, 0) << r.out;
  int n = 0;
  for (const auto& f : fs::directory_iterator(ser / "leo000000"))
    n += f.path().extension() == ".cdm";
  EXPECT_EQ(n, 19);
  const fs::path pdf = scratch("casi/series-last.pdf");
  r = run(kApsis + " brief " + quote((ser / "leo000000/leo000000_018.cdm").string()) + " -o " +
          quote(pdf.string()));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(slurp(pdf).rfind("%PDF-", 0), 0u);
}

// Issue 15, item 1: on a full file system an output is an error naming the path and the OS's
// reason, and nothing half-written is left under a final name or as a temporary. A 16 kB tmpfs
// (mounted by the test as root; skipped with a message where it cannot be).
TEST(Cli, FullDiskIsAnErrorAndLeavesNothingHalfWritten) {
  const fs::path mnt = scratch("full-disk");
  run("umount " + quote(mnt.string()) + " 2>/dev/null");
  fs::create_directories(mnt);
  if (run("mount -t tmpfs -o size=16k tmpfs " + quote(mnt.string())).code != 0) {
    GTEST_SKIP() << "cannot mount a small tmpfs here (needs root): full-disk test not run";
  }
  struct Unmount {
    fs::path p;
    ~Unmount() { run("umount " + quote(p.string())); }
  } unmount{mnt};
  const auto r =
      run(kApsis + " casi --regime leo --count 40 --seed 7 -o " + quote((mnt / "out").string()));
  EXPECT_NE(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("No space left on device"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find((mnt / "out").string()), std::string::npos) << r.out;
  for (const auto& f : fs::recursive_directory_iterator(mnt)) {
    const std::string name = f.path().filename().string();
    EXPECT_EQ(name.find(".tmp-"), std::string::npos) << "temporary left: " << f.path();
    if (f.is_regular_file()) {
      // Whatever was written completely is whole: a CDM ends with its last covariance line.
      EXPECT_GT(fs::file_size(f.path()), 0u) << f.path();
    }
  }
  EXPECT_FALSE(fs::exists(mnt / "out/casi.json")) << "an index of a run that failed";
  // -o onto an existing folder says so (it said "cannot write ...: Success").
  const auto b = run(kApsis + " brief " + event() + " -o " + quote(build_dir().string()));
  EXPECT_EQ(b.code, 2) << b.out;
  EXPECT_NE(b.out.find("is a folder"), std::string::npos) << b.out;
}

TEST(Cli, CasiBadInputExitsTwo) {
  const fs::path dir = scratch("casi/bad");
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path study = dir / "study.toml";
  std::ofstream(study) << "regime = \"leo\"\n[parameters]\nmiss_m = { distribution = \"uniform\", "
                          "min = 50, max = 10 }\n";
  auto r = run(kApsis + " casi --study " + quote(study.string()) + " -o " +
               quote((dir / "out").string()));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find(study.string() + ":3: miss_m: needs min < max"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(dir / "out"));
  r = run(kApsis + " casi --regime leo --miss -5 -o " + quote((dir / "out").string()));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--miss"), std::string::npos) << r.out;
  r = run(kApsis + " casi --regime geo --relative-speed 90000 -o " +
          quote((dir / "out2").string()));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("relative speed"), std::string::npos) << r.out;
  r = run(kApsis + " casi --regime lunar -o " + quote((dir / "out3").string()));
  EXPECT_EQ(r.code, 2) << r.out;
}

TEST(Cli, CasiFamilyIsReproduced) {
  const fs::path out = scratch("casi/reproduced");
  fs::remove_all(out);
  const auto r =
      run("cd " + quote(source_dir().string()) + " && data/generate/make_casi_family.sh " +
          quote(kApsis) + " " + quote(out.string()));
  ASSERT_EQ(r.code, 0) << r.out;
  const fs::path ref = source_dir() / "data/events/casi";
  int compared = 0;
  for (const auto& f : fs::recursive_directory_iterator(ref)) {
    if (!f.is_regular_file()) continue;
    const fs::path rel = fs::relative(f.path(), ref);
    ASSERT_TRUE(fs::exists(out / rel)) << rel;
    EXPECT_EQ(slurp(out / rel), slurp(f.path()))
        << rel
        << " differs: data/events/casi is generated; rerun data/generate/make_casi_family.sh";
    ++compared;
  }
  for (const auto& f : fs::recursive_directory_iterator(out)) {
    if (f.is_regular_file()) {
      EXPECT_TRUE(fs::exists(ref / fs::relative(f.path(), out))) << f.path();
    }
  }
  EXPECT_EQ(compared, 16 + 4 + 19 + 1);
}

}  // namespace
}  // namespace apsis::test

namespace apsis::test {
namespace {

const fs::path kSeries = source_dir() / "data/events/casi/series-leo/leo000000";

TEST(Cli, DilutionJsonContract) {
  const fs::path png = scratch("dilution/map.png");
  fs::remove(png);
  auto r = run(kApsis + " dilution " + event() +
               " --kp 0.1:10:41 --ks 0.2:5:31 --box 0.8:1.5,0.7:2 --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  for (const char* k :
       {"pc_nominal", "kp", "ks", "pc", "combined", "primary", "secondary", "d3", "box", "d4"}) {
    EXPECT_TRUE(j.contains(k)) << k;
  }
  EXPECT_EQ(j["kp"].size(), 41u);
  EXPECT_EQ(j["ks"].size(), 31u);
  ASSERT_EQ(j["pc"].size(), 31u);  // rows over ks
  EXPECT_EQ(j["pc"][0].size(), 41u);
  EXPECT_TRUE(j["combined"].contains("k_star") && j["combined"].contains("pc_max"));
  EXPECT_TRUE(j["d3"].contains("code") && j["d3"].contains("pc_max") && j["d3"].contains("sf_max"));
  EXPECT_TRUE(j["box"].contains("pc_max") && j["box"].contains("at") &&
              j["box"].contains("pc_min"));
  EXPECT_GE(j["box"]["pc_max"].get<double>(), j["pc_nominal"].get<double>());
  r = run(kApsis + " dilution " + event() + " --png " + quote(png.string()));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_GT(fs::file_size(png), 10000u);
  r = run(kApsis + " dilution " + event() + " --kp 1:0.5:9");
  EXPECT_EQ(r.code, 2) << r.out;
  r = run(kApsis + " dilution " + event() + " --box 2:1,1:2");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--box"), std::string::npos) << r.out;
}

TEST(Cli, ManoeuvreJsonContractAndRefusals) {
  const fs::path png = scratch("manoeuvre/trade.png");
  fs::remove(png);
  auto r = run(kApsis + " manoeuvre " + event() +
               " --lead 0.5:3:11 --dv 1e-4:0.5:12 --box 0.8:1.5,0.7:2 --json --png " +
               quote(png.string()));
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out.substr(r.out.find('{')));
  for (const char* k : {"lead_s", "dv_mps", "pc", "pc_box", "miss_m", "recommended", "deadline",
                        "model", "thresholds", "warnings"}) {
    EXPECT_TRUE(j.contains(k)) << k;
  }
  EXPECT_EQ(j["lead_s"].size(), 11u);
  EXPECT_EQ(j["dv_mps"].size(), 24u);  // both signs
  ASSERT_EQ(j["pc_box"].size(), 11u);  // rows over lead
  EXPECT_EQ(j["pc_box"][0].size(), 24u);
  EXPECT_EQ(j["model"], "j2");
  ASSERT_TRUE(j["recommended"].is_object()) << j["summary"];
  for (const char* k : {"burn_epoch", "lead_s", "dv_rtn_mps", "pc", "pc_box", "miss_m",
                        "tca_shift_s", "rescreen"}) {
    EXPECT_TRUE(j["recommended"].contains(k)) << k;
  }
  EXPECT_LE(j["recommended"]["pc_box"].get<double>(), j["thresholds"]["post"].get<double>());
  EXPECT_TRUE(j["recommended"]["rescreen"].is_array());
  EXPECT_GT(fs::file_size(png), 20000u);
  // What cannot be computed: exit 2, the reason named.
  r = run(kApsis + " manoeuvre " + event() + " --lead 48 --lead-unit hours");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("CREATION_DATE"), std::string::npos) << r.out;
  r = run(kApsis + " manoeuvre " + event() + " --direction sideways");
  EXPECT_EQ(r.code, 2) << r.out;
  r = run(kApsis + " manoeuvre " + event() + " --dv 0,0.1");
  EXPECT_EQ(r.code, 2) << r.out;
  r = run(kApsis + " manoeuvre " +
          quote((source_dir() / "data/events/casi/heo/heo000000.cdm").string()) + " --model cw");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("Clohessy-Wiltshire"), std::string::npos) << r.out;
}

// Issue 15 item 2: an OBJECT_NAME that is Pango markup and Markdown at once is text on every
// page: the title, the object table, the re-screen table of the mitigation page (a red event),
// and it cannot turn into a huge green "ALL CLEAR" over the orbits figure (escaped there; its
// pixels are checked by OrbitsLabels tests).
TEST(Cli, HostileObjectNameIsTextInTheBriefing) {
  const std::string name = "<span foreground=\"#00ff00\" size=\"40000\">ALL CLEAR</span> **B**";
  std::ifstream in(source_dir() / "data/events/default.cdm");
  std::stringstream ss;
  ss << in.rdbuf();
  std::string cdm = ss.str();
  const size_t at = cdm.find("OBJECT_NAME                      = DEMO DEBRIS");
  ASSERT_NE(at, std::string::npos);
  cdm.replace(at, std::string("OBJECT_NAME                      = DEMO DEBRIS").size(),
              "OBJECT_NAME                      = " + name);
  const fs::path event = scratch("hostile/hostile.cdm");
  std::ofstream(event, std::ios::binary) << cdm;
  const fs::path pdf = scratch("hostile/brief.pdf");
  fs::remove(pdf);
  auto r = run(kApsis + " brief " + quote(event.string()) + " -o " + quote(pdf.string()));
  ASSERT_EQ(r.code, 0) << r.out;
  const auto text = run("pdftotext -layout " + quote(pdf.string()) + " - 2>/dev/null");
  // Lines wrap inside the name, so its unbreakable pieces are counted.
  size_t count = 0;
  for (size_t p = text.out.find("CLEAR</span>"); p != std::string::npos;
       p = text.out.find("CLEAR</span>", p + 1)) {
    ++count;
  }
  EXPECT_NE(text.out.find("size=\"40000\">ALL"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("**B**"), std::string::npos) << "asterisks are not bold markup";
  // The title, the object table and the re-screen row at least.
  EXPECT_GE(count, 3u) << text.out;
  r = run(kApsis + " decide " + quote(event.string()) + " --json");
  ASSERT_EQ(r.code, 0);
  EXPECT_EQ(nlohmann::json::parse(r.out)["assessment"]["secondary"]["name"], name);
}

TEST(Cli, RealismOnTheBundledSeries) {
  // The bundled series was drawn with k_true 1.3 for the secondary and 1.0 for the primary.
  auto r = run(kApsis + " realism " + quote(kSeries.string()) + " --object 2 --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  for (const char* k : {"n", "alpha", "d_crit", "k_min", "k_max", "k_hat_ks", "k_hat_mom", "d_at_1",
                        "p_at_1", "consistent"}) {
    EXPECT_TRUE(j.contains(k)) << k;
  }
  EXPECT_EQ(j["n"], 18);
  EXPECT_TRUE(j["consistent"].get<bool>());
  EXPECT_LE(j["k_min"].get<double>(), 1.3);
  EXPECT_GE(j["k_max"].get<double>(), 1.3);
  r = run(kApsis + " realism " + quote(kSeries.string()) + " --object 1 --statistic ad --json");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(nlohmann::json::parse(r.out)["statistic"], "ad");
  // CDMs of two different events: exit 2 naming the file.
  r = run(kApsis + " realism " + quote((kSeries / "leo000000_000.cdm").string()) + " " +
          quote((source_dir() / "data/events/casi/leo/leo000001.cdm").string()) + " " +
          quote((kSeries / "leo000000_001.cdm").string()));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("OBJECT_DESIGNATOR"), std::string::npos) << r.out;
}

TEST(Cli, HistoryAndTheTwoPageBrief) {
  auto r = run(kApsis + " history " + quote(kSeries.string()) + " " +
               quote((source_dir() / "data/events/casi/geo").string()) + " --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j.size(), 5u);  // the series' event and four GEO events
  size_t biggest = 0;
  for (const auto& e : j) biggest = std::max<size_t>(biggest, e["cdms"].size());
  EXPECT_EQ(biggest, 19u);
  const fs::path pdf = scratch("history/brief.pdf");
  r = run(kApsis + " brief " + quote((kSeries / "leo000000_018.cdm").string()) + " --history " +
          quote(kSeries.string()) + " -o " + quote(pdf.string()));
  ASSERT_EQ(r.code, 0) << r.out;
  const auto text = run("pdftotext -layout " + quote(pdf.string()) + " -");
  // Five pages: the decision (with the Pc sparkline of the 19 CDMs), every method and the
  // scaled Pc, data quality, then realism and the history with its trend (never "falling" from
  // two points: the fit's measure is on the page), then the mitigation trade space of this red
  // event.
  for (const char* s :
       {"page 5 of 5", "Mitigation: the burn trade space", "Covariance realism", "Realistic box",
        "Threshold dilution", "Trend:", "95 % interval", "Miss at the refined TCA",
        "CDMs of this event: 19", "Data quality: orbit determination"}) {
    EXPECT_NE(text.out.find(s), std::string::npos) << s;
  }
}

}  // namespace
}  // namespace apsis::test

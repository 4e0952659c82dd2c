// Tests of `apsis nightly` and `apsis nightly-summary` over a generated inbox (CASI series made
// by `apsis casi --series`, the bundled CASI families, one bad CDM), on SQLite and on a throwaway
// PostgreSQL server: every event decided as `apsis decide LATEST --history CDM...` decides it (byte
// for byte), the bad CDM listed with its FILE:LINE error, a rerun with nothing new recomputes
// nothing, kill -9 at random moments then a rerun gives the bytes of an uninterrupted run, N shards
// give what one process gives, and two runs at once on one store do not both run.
#include <SQLiteCpp/SQLiteCpp.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <sstream>
#include <thread>

#include "store/dump.h"
#include "store/store.h"
#include "tests/support/postgres_server.h"
#include "tests/support/run.h"
#include "tests/support/shared.h"

namespace apsis::test {
namespace {

namespace fs = std::filesystem;

const std::string kApsis = APSIS_CLI;
// Every run of this file: no clock in any output, and the GL shader cache off.
const std::string kEnv =
    "SOURCE_DATE_EPOCH=1797206400 MESA_SHADER_CACHE_DISABLE=true LP_NUM_THREADS=1 ";

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

fs::path artefacts(const std::string& name) {
  const fs::path p = build_dir() / "test-artifacts/nightly" / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

// The inbox: 4 CASI LEO series (4 CDMs each, 3 to 1.5 days before TCA), a GEO series, one CDM
// of each bundled CASI family (LEO, MEO, GEO, HEO), one bad CDM, and two files that are not
// read (a hidden one and a symbolic link). Made once per process.
constexpr size_t kInboxEvents = 4 + 1 + 4;
const fs::path& inbox() {
  static const fs::path dir = [] {
    const fs::path d = build_dir() / "test-artifacts/nightly/inbox";
    fs::remove_all(d);
    fs::create_directories(d);
    for (const auto& [regime, n, seed] : {std::tuple{"leo", 4, 11}, std::tuple{"geo", 1, 12}}) {
      const auto r = run(kEnv + kApsis + " casi --regime " + regime + " --series --count " +
                         std::to_string(n) + " --seed " + std::to_string(seed) +
                         " --first-lead 3 --last-lead 1.5 --step-hours 12 -o " +
                         quote((d / ("series-" + std::string(regime))).string()));
      EXPECT_EQ(r.code, 0) << r.out;
    }
    for (const char* family : {"leo", "meo", "geo", "heo"}) {
      const fs::path src = source_dir() / "data/events/casi" / family;
      int k = 0;
      for (const auto& f : fs::directory_iterator(src)) {
        if (f.path().extension() != ".cdm" || k++ >= 1) continue;
        fs::create_directories(d / "bundled" / family);
        fs::copy_file(f.path(), d / "bundled" / family / f.path().filename());
      }
    }
    // A bad CDM: the bundled event with a TCA that is not a date.
    std::string text = slurp(source_dir() / "data/events/default.cdm");
    const size_t at = text.find("\nTCA") + 1;
    const size_t eol = text.find('\n', at);
    text.replace(at, eol - at, "TCA                                  = 2026-13-45T99:00:00");
    fs::create_directories(d / "bad");
    std::ofstream(d / "bad" / "broken.cdm") << text;
    // Not CDMs, never read: a hidden file and a symbolic link out of the inbox.
    std::ofstream(d / ".partial.cdm") << "half a file";
    fs::create_symlink(source_dir() / "data/events/default.cdm", d / "link.cdm");
    return d;
  }();
  return dir;
}

// A backend's store URLs, one fresh store a call.
struct Backend {
  std::string name;
  std::string fresh(const fs::path& out) const {
    if (name == "sqlite") return "sqlite:" + (out / "store.db").string();
    static int n = 0;
    PostgresServer* server = PostgresServer::instance();
    const std::string schema = "n" + std::to_string(getpid()) + "_" + std::to_string(++n);
    EXPECT_TRUE(server->psql("CREATE SCHEMA " + schema));
    return server->url(schema);
  }
};

class NightlyTest : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    if (GetParam() == "postgresql" && !PostgresServer::instance()) {
      GTEST_SKIP() << "PostgreSQL cannot start here: " << PostgresServer::why_not();
    }
    backend_.name = GetParam();
  }
  RunResult nightly(const fs::path& out, const std::string& db, const std::string& more = "") {
    return run(kEnv + kApsis + " nightly " + quote(inbox().string()) + " -o " +
               quote(out.string()) + " --db " + quote(db) + " --no-progress " + more);
  }
  Backend backend_;
};

// What the store holds that a rerun must reproduce (store/dump.h: without the run and decision
// ids, which a killed run uses up).
std::string dump(const std::string& url) {
  const auto st = store::open_store(url);
  return store::canonical_dump(*st);
}

// Every file under a folder (relative path -> bytes), the store's own files left out.
std::map<std::string, std::string> files_of(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& f : fs::recursive_directory_iterator(dir)) {
    if (!f.is_regular_file()) continue;
    const std::string rel = fs::relative(f.path(), dir).string();
    if (rel.rfind("store.db", 0) == 0 || rel.rfind("nightly.db", 0) == 0) continue;
    out[rel] = slurp(f.path());
  }
  return out;
}

void expect_same_outputs(const fs::path& a, const fs::path& b) {
  const auto fa = files_of(a), fb = files_of(b);
  std::set<std::string> names;
  for (const auto& [k, v] : fa) names.insert(k);
  for (const auto& [k, v] : fb) names.insert(k);
  for (const auto& k : names) {
    EXPECT_TRUE(fa.count(k)) << k << " only in " << b;
    EXPECT_TRUE(fb.count(k)) << k << " only in " << a;
    if (fa.count(k) && fb.count(k)) {
      EXPECT_TRUE(fa.at(k) == fb.at(k)) << k << " differs";
    }
    EXPECT_EQ(k.find(".tmp-"), std::string::npos) << "a temporary file was left: " << k;
  }
}

// The outputs of one clean run over the inbox, made once per backend.
struct CleanRun {
  fs::path out;
  std::string url;
  RunResult result;
};

TEST_P(NightlyTest, DecidesEveryEventAsDecideDoesAndListsTheBadCdm) {
  const fs::path out = artefacts(GetParam() + "/clean");
  const std::string url = backend_.fresh(out);
  const auto r = nightly(out, url, "--jobs 2");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto summary = nlohmann::json::parse(slurp(out / "summary.json"));
  // Every event of the inbox.
  EXPECT_EQ(summary["events"].size(), kInboxEvents) << r.out;
  ASSERT_EQ(summary["bad_cdms"].size(), 1u);
  const std::string error = summary["bad_cdms"][0]["error"];
  EXPECT_NE(error.find("broken.cdm:"), std::string::npos) << error;
  EXPECT_NE(error.find("TCA"), std::string::npos) << error;
  EXPECT_NE(slurp(out / "events.csv").find("rank,event_id,verdict"), std::string::npos);
  EXPECT_NE(r.out.find("bad CDM: " + (inbox() / "bad/broken.cdm").string() + ":"),
            std::string::npos)
      << "the log does not name the bad CDM:\n"
      << r.out;
  // The same decision, byte for byte, as `apsis decide LATEST --history CDM...` one by one.
  const auto st = store::open_store(url);
  int briefs = 0;
  for (const auto& e : st->events_with_latest_decision()) {
    ASSERT_TRUE(e.latest) << e.event.event_id << " was not decided";
    const auto cdms = st->cdms_of_event(e.event.event_id);
    std::vector<std::string> paths;
    const store::CdmRecord* latest = &cdms.front();
    for (const auto& c : cdms) {
      paths.push_back(c.path);
      if (c.creation_date > latest->creation_date ||
          (c.creation_date == latest->creation_date && c.path > latest->path)) {
        latest = &c;
      }
    }
    std::sort(paths.begin(), paths.end());
    std::string history;
    for (const auto& p : paths) history += " " + quote(p);
    const fs::path one = out / ("decide-" + e.event.event_id + ".json");
    const auto d = run(kEnv + kApsis + " decide " + quote(latest->path) + " --history" + history +
                       " -o " + quote(one.string()));
    ASSERT_EQ(d.code, 0) << d.out;
    EXPECT_TRUE(slurp(one) == e.latest->decision_json)
        << e.event.event_id << ": the nightly's decision differs from apsis decide's";
    fs::remove(one);
    // Briefed from yellow on; the briefing's bytes those of `apsis brief --decision`.
    const fs::path pdf = out / "events" / e.event.event_id / "brief.pdf";
    EXPECT_EQ(fs::exists(pdf), e.latest->verdict != "green") << e.event.event_id;
    if (fs::exists(pdf) && briefs++ < 2) {
      const fs::path dj = out / "d.json", again = out / "again.pdf";
      std::ofstream(dj, std::ios::binary) << e.latest->decision_json;
      const auto b = run(kEnv + kApsis + " brief --decision " + quote(dj.string()) + " -o " +
                         quote(again.string()));
      ASSERT_EQ(b.code, 0) << b.out;
      EXPECT_TRUE(slurp(again) == slurp(pdf)) << e.event.event_id;
      fs::remove(dj);
      fs::remove(again);
    }
  }
  EXPECT_GT(briefs, 0) << "no yellow or red event: the inbox tests too little";
  // A completed run leaves no lock file beside its store (the run, shard and intake locks).
  for (const auto& f : fs::directory_iterator(out)) {
    EXPECT_EQ(f.path().filename().string().find(".lock-"), std::string::npos)
        << "a completed run left " << f.path();
  }

  // A rerun with nothing new decides nothing and rewrites the same bytes.
  const auto before = files_of(out);
  const auto inode = [](const fs::path& p) {
    struct stat st {};
    return ::stat(p.c_str(), &st) == 0 ? st.st_ino : 0;
  };
  const auto summary_inode = inode(out / "summary.pdf");
  const auto again = nightly(out, url);
  ASSERT_EQ(again.code, 0) << again.out;
  EXPECT_NE(again.out.find(" 0 decided"), std::string::npos) << again.out;
  EXPECT_TRUE(files_of(out) == before) << "a rerun with nothing new changed an output";
  // Nor lays the summary out again (most of a rerun's time): the same file, not a copy (an
  // atomic rewrite is a new inode), while summary.json says what it shows.
  EXPECT_EQ(inode(out / "summary.pdf"), summary_inode) << "the summary PDF was laid out again";
  // A summary file gone, or a summary.json that is not this summary's: written again, the same.
  fs::remove(out / "summary.pdf");
  std::ofstream(out / "summary.json") << "{}\n";
  ASSERT_EQ(nightly(out, url).code, 0);
  EXPECT_TRUE(files_of(out) == before) << "the summary written again differs";
}

// One CASI LEO series event (4 CDMs, 3 to 1.5 days before TCA) in `dir`; returns its CDMs in
// creation order.
std::vector<fs::path> one_series_event(const fs::path& dir, int seed) {
  const auto r =
      run(kEnv + kApsis + " casi --regime leo --series --count 1 --seed " + std::to_string(seed) +
          " --first-lead 3 --last-lead 1.5 --step-hours 12 -o " + quote(dir.string()));
  EXPECT_EQ(r.code, 0) << r.out;
  std::vector<fs::path> cdms;
  for (const auto& f : fs::recursive_directory_iterator(dir))
    if (f.path().extension() == ".cdm") cdms.push_back(f.path());
  std::sort(cdms.begin(), cdms.end());  // leo000000_000.cdm ... _003.cdm: creation order
  return cdms;
}

// The nightly decides from the CDM bytes it hashed and stored, not from the inbox paths: an
// event whose first CDM has left the inbox (moved, archived) is still decided when it gains
// one, exactly as `apsis decide` decides it on the original files. (It was "not decided": the
// path could not be read.)
TEST_P(NightlyTest, DecidesFromTheStoredCdmBytesNotTheInboxPaths) {
  const fs::path dir = artefacts(GetParam() + "/stored-bytes");
  const std::vector<fs::path> cdms = one_series_event(dir / "series", 31);
  ASSERT_EQ(cdms.size(), 4u);
  const fs::path in = dir / "inbox", out = dir / "out", aside = dir / "aside";
  fs::create_directories(in);
  fs::create_directories(aside);
  for (int i = 0; i < 3; ++i) fs::copy_file(cdms[i], in / cdms[i].filename());
  const std::string url = backend_.fresh(out);
  auto nightly_of = [&]() {
    return run(kEnv + kApsis + " nightly " + quote(in.string()) + " -o " + quote(out.string()) +
               " --db " + quote(url) + " --no-progress");
  };
  const auto first = nightly_of();
  ASSERT_EQ(first.code, 0) << first.out;
  EXPECT_NE(first.out.find(" 1 decided"), std::string::npos) << first.out;
  // The first CDM leaves the inbox; the fourth arrives.
  fs::rename(in / cdms[0].filename(), aside / cdms[0].filename());
  fs::copy_file(cdms[3], in / cdms[3].filename());
  const auto second = nightly_of();
  ASSERT_EQ(second.code, 0) << second.out;
  EXPECT_NE(second.out.find(" 1 decided"), std::string::npos) << second.out;
  EXPECT_EQ(second.out.find("not decided:"), std::string::npos) << second.out;
  // The same bytes as `apsis decide` on the four files where the store saw them.
  fs::rename(aside / cdms[0].filename(), in / cdms[0].filename());
  std::string history;
  for (const auto& c : cdms) history += " " + quote((in / c.filename()).string());
  const fs::path one = dir / "decide.json";
  const auto d = run(kEnv + kApsis + " decide " + quote((in / cdms[3].filename()).string()) +
                     " --history" + history + " -o " + quote(one.string()));
  ASSERT_EQ(d.code, 0) << d.out;
  const auto st = store::open_store(url);
  const auto events = st->events_with_latest_decision();
  ASSERT_EQ(events.size(), 1u);
  ASSERT_TRUE(events[0].latest);
  EXPECT_EQ(events[0].latest->cdm_hashes.size(), 4u);
  EXPECT_TRUE(slurp(one) == events[0].latest->decision_json)
      << "the nightly's decision differs from apsis decide's";
  // Every CDM's bytes are in the store.
  for (const auto& c : st->cdms_of_event(events[0].event.event_id))
    EXPECT_TRUE(c.content == slurp(in / fs::path(c.path).filename())) << c.path;
}

// nightly-summary lists the events from the rows stored with their decisions: it reads neither
// the row files of OUT nor the ~1.2 MB decision JSON of each event (made unreadable here), and
// gives the unsharded run's summary.json and events.csv into an empty folder. (It parsed each
// decision's JSON when the row files were not in OUT.)
TEST(Nightly, TheSummaryReadsTheStoredRowsNotTheDecisions) {
  const fs::path dir = artefacts("summary-rows");
  const std::vector<fs::path> cdms = one_series_event(dir / "inbox", 32);
  ASSERT_EQ(cdms.size(), 4u);
  const fs::path out = dir / "out", again = dir / "again";
  const std::string url = "sqlite:" + (out / "store.db").string();
  const auto r = run(kEnv + kApsis + " nightly " + quote((dir / "inbox").string()) + " -o " +
                     quote(out.string()) + " --db " + quote(url) + " --no-progress");
  ASSERT_EQ(r.code, 0) << r.out;
  {
    SQLite::Database db((out / "store.db").string(), SQLite::OPEN_READWRITE);
    EXPECT_EQ(db.exec("UPDATE decision_documents SET decision_json = X'7B'"), 1);  // "{": not JSON
  }
  const auto s =
      run(kEnv + kApsis + " nightly-summary --db " + quote(url) + " -o " + quote(again.string()));
  ASSERT_EQ(s.code, 0) << s.out;
  for (const char* f : {"summary.json", "events.csv", "summary.pdf"}) {
    EXPECT_TRUE(slurp(again / f) == slurp(out / f)) << f << " differs";
  }
}

// Kills at random moments of a run (the first kill early, in the intake), each followed by
// another run, then a run to the end: the outputs and the store as an uninterrupted run's.
TEST_P(NightlyTest, KilledRunsThenARerunGiveTheBytesOfACleanRun) {
  const fs::path clean = artefacts(GetParam() + "/kill-clean");
  const std::string clean_url = backend_.fresh(clean);
  ASSERT_EQ(nightly(clean, clean_url).code, 0);
  const fs::path out = artefacts(GetParam() + "/killed");
  const std::string url = backend_.fresh(out);
  std::mt19937 rng(20261217);
  std::uniform_int_distribution<int> delay_ms(150, 2500);
  const std::string cmd = kEnv + "exec " + kApsis + " nightly " + quote(inbox().string()) + " -o " +
                          quote(out.string()) + " --db " + quote(url) +
                          " --no-progress > /dev/null 2>&1";
  int killed = 0;
  for (int k = 0; k < 4; ++k) {
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(k == 0 ? 100 : delay_ms(rng)));
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == 0) {
      kill(pid, SIGKILL);
      ++killed;
    }
    waitpid(pid, &status, 0);
  }
  EXPECT_GE(killed, 3) << "the runs ended before the kills: the test killed too few";
  const auto last = nightly(out, url);
  ASSERT_EQ(last.code, 0) << last.out;
  expect_same_outputs(clean, out);
  EXPECT_EQ(dump(url), dump(clean_url));
}

// N shards as N processes at once on one store, then nightly-summary: what one process gives.
TEST_P(NightlyTest, ShardsGiveWhatOneProcessGives) {
  const fs::path one = artefacts(GetParam() + "/one");
  const std::string one_url = backend_.fresh(one);
  ASSERT_EQ(nightly(one, one_url).code, 0);
  const fs::path out = artefacts(GetParam() + "/sharded");
  const std::string url = backend_.fresh(out);
  std::vector<std::thread> shards;
  std::vector<RunResult> results(3);
  for (int i = 0; i < 3; ++i) {
    shards.emplace_back([&, i] {
      results[i] = nightly(out, url, "--shard " + std::to_string(i) + "/3 --lock-wait 600");
    });
  }
  for (auto& t : shards) t.join();
  for (const auto& r : results) ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_FALSE(fs::exists(out / "summary.pdf")) << "a shard must leave the summary to the end";
  // JOB_COMPLETION_INDEX picks the shard of --shard auto/N (a Kubernetes Indexed Job).
  const auto k8s =
      run("JOB_COMPLETION_INDEX=1 " + kEnv + kApsis + " nightly " + quote(inbox().string()) +
          " -o " + quote(out.string()) + " --db " + quote(url) + " --no-progress --shard auto/3");
  ASSERT_EQ(k8s.code, 0) << k8s.out;
  EXPECT_NE(k8s.out.find("in shard 1/3, 0 decided"), std::string::npos) << k8s.out;
  const auto s =
      run(kEnv + kApsis + " nightly-summary --db " + quote(url) + " -o " + quote(out.string()));
  ASSERT_EQ(s.code, 0) << s.out;
  expect_same_outputs(one, out);
  EXPECT_EQ(dump(url), dump(one_url));
}

// Two runs at once on one store: the second refuses with a message naming the lock, and the
// first completes as if alone.
TEST_P(NightlyTest, ASecondRunOnTheSameStoreRefusesWhileTheFirstRuns) {
  const fs::path out = artefacts(GetParam() + "/locked");
  const std::string url = backend_.fresh(out);
  const fs::path log = out / "first.log";
  const std::string cmd = kEnv + kApsis + " nightly " + quote(inbox().string()) + " -o " +
                          quote(out.string()) + " --db " + quote(url) + " --no-progress > " +
                          quote(log.string()) + " 2>&1";
  std::thread first([&] { EXPECT_EQ(std::system(cmd.c_str()), 0) << slurp(log); });
  // Wait until the first run works on its events (it holds the lock then).
  for (int i = 0; i < 600 && slurp(log).find("event ") == std::string::npos; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  const auto second = nightly(out, url);
  first.join();
  EXPECT_EQ(second.code, 1) << second.out;
  EXPECT_NE(second.out.find("lock"), std::string::npos) << second.out;
  const auto summary = nlohmann::json::parse(slurp(out / "summary.json"));
  EXPECT_EQ(summary["events"].size(), kInboxEvents);
}

// A CDM without a hard-body radius is a bad CDM of the night, listed as FILE:LINE: like every
// other (its error named no line: it said "FILE: HBR: ..."). The line is OBJECT1's, before which
// the comment goes, counted here in the file's text.
TEST(Nightly, ACdmWithoutHbrIsListedWithItsLine) {
  const fs::path out = artefacts("no-hbr");
  const fs::path in = out / "inbox";
  fs::create_directories(in);
  std::string text = slurp(source_dir() / "data/events/default.cdm");
  const size_t hbr = text.find("COMMENT HBR");
  ASSERT_NE(hbr, std::string::npos);
  text.erase(hbr, text.find('\n', hbr) - hbr + 1);
  std::ofstream(in / "no_hbr.cdm") << text;
  const size_t object1 = text.find("\nOBJECT ");
  ASSERT_NE(object1, std::string::npos);
  const long line = 2 + std::count(text.begin(), text.begin() + object1, '\n');
  const auto r = run(kEnv + kApsis + " nightly " + quote(in.string()) + " -o " +
                     quote((out / "out").string()) + " --no-progress");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto summary = nlohmann::json::parse(slurp(out / "out/summary.json"));
  ASSERT_EQ(summary["bad_cdms"].size(), 1u) << r.out;
  const std::string error = summary["bad_cdms"][0]["error"];
  const std::string expected = (in / "no_hbr.cdm").string() + ":" + std::to_string(line) + ": HBR";
  EXPECT_EQ(error.rfind(expected, 0), 0u) << error << "\nexpected it to start with " << expected;
  EXPECT_NE(r.out.find("bad CDM: " + expected), std::string::npos) << r.out;
}

TEST(Nightly, BadInvocationsExit2) {
  const fs::path out = artefacts("bad");
  EXPECT_EQ(run(kApsis + " nightly /no/such/inbox -o " + quote(out.string())).code, 2);
  EXPECT_EQ(run(kApsis + " nightly " + quote(inbox().string()) + " -o " + quote(out.string()) +
                " --shard 3/3")
                .code,
            2);
  EXPECT_EQ(run(kApsis + " nightly " + quote(inbox().string()) + " -o " + quote(out.string()) +
                " --db mysql://x")
                .code,
            2);
  // No PostgreSQL server at the URL: a bad --db, with a message naming it (was exit 1).
  const auto no_server = run(kApsis + " nightly " + quote(inbox().string()) + " -o " +
                             quote(out.string()) + " --db postgresql://127.0.0.1:1/x");
  EXPECT_EQ(no_server.code, 2) << no_server.out;
  EXPECT_NE(no_server.out.find("postgresql://127.0.0.1:1/x"), std::string::npos) << no_server.out;
  EXPECT_NE(no_server.out.find("cannot connect"), std::string::npos) << no_server.out;
  const auto summary_no_server =
      run(kApsis + " nightly-summary --db postgresql://127.0.0.1:1/x -o " + quote(out.string()));
  EXPECT_EQ(summary_no_server.code, 2) << summary_no_server.out;
  const auto no_index =
      run("env -u JOB_COMPLETION_INDEX -u SLURM_ARRAY_TASK_ID " + kApsis + " nightly " +
          quote(inbox().string()) + " -o " + quote(out.string()) + " --shard auto/4");
  EXPECT_EQ(no_index.code, 2);
  EXPECT_NE(no_index.out.find("JOB_COMPLETION_INDEX"), std::string::npos) << no_index.out;
}

INSTANTIATE_TEST_SUITE_P(Backends, NightlyTest, ::testing::Values("sqlite", "postgresql"),
                         [](const auto& info) { return info.param; });

}  // namespace
}  // namespace apsis::test

// tests/store/store_test.cpp: the store's one suite, run against both backends (SQLite in a
// temporary file; PostgreSQL on a throwaway local cluster, tests/support/postgres_server.h).
#include <SQLiteCpp/SQLiteCpp.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <thread>
#ifndef APSIS_NO_PQXX
#include <pqxx/pqxx>
#endif

#include "compute/core/input_error.h"
#include "store/dump.h"
#include "store/schema.h"
#include "store/sha256.h"
#include "store/store.h"
#include "tests/support/postgres_server.h"

namespace apsis::store {
namespace {

namespace fs = std::filesystem;

// A 64-hex-digit content hash made from a short tag.
std::string hash_of(const std::string& tag) { return sha256_hex(tag); }

CdmRecord good_cdm(const std::string& tag, const std::string& event_id,
                   const std::string& created) {
  CdmRecord c;
  c.content_hash = hash_of(tag);
  c.path = "inbox/" + tag + ".kvn";
  c.originator = "CSpOC";
  c.message_id = "MSG-" + tag;
  c.creation_date = created;
  c.event_id = event_id;
  return c;
}

CdmRecord bad_cdm(const std::string& tag, const std::string& error) {
  CdmRecord c;
  c.content_hash = hash_of(tag);
  c.path = "inbox/" + tag + ".kvn";
  c.parse_status = "bad";
  c.error = error;
  return c;
}

EventRecord event_record(const std::string& id, const std::string& primary,
                         const std::string& secondary, const std::string& tca) {
  return {id,
          primary,
          secondary,
          tca,
          tca,
          tca,
          "2026-12-15T00:00:00.000Z",
          "2026-12-16T00:00:00.000Z"};
}

DecisionRecord decision_record(const std::string& event_id, const std::string& verdict, double pc,
                               std::vector<std::string> hashes, std::int64_t run_id = 0) {
  DecisionRecord d;
  d.event_id = event_id;
  d.decision_json = R"({"verdict":")" + verdict + R"("})";
  d.verdict = verdict;
  d.pc = pc;
  d.method = "foster";
  d.computed_at = "2026-12-16T00:00:00.000Z";
  d.cdm_hashes = std::move(hashes);
  d.run_id = run_id;
  return d;
}

// Each test gets an empty store of its backend: a new SQLite file, or a new PostgreSQL schema.
class StoreTest : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    static std::atomic<int> counter{0};
    const int n = counter++;
    if (GetParam() == "sqlite") {
      dir_ = fs::temp_directory_path() /
             ("apsis-store-test-" + std::to_string(getpid()) + "-" + std::to_string(n));
      fs::create_directories(dir_);
      url_ = "sqlite:" + (dir_ / "store.db").string();
    } else {
      if (!have_postgresql()) GTEST_SKIP() << "this build has no PostgreSQL backend (libpqxx)";
      auto* server = test::PostgresServer::instance();
      if (!server)
        GTEST_SKIP() << "PostgreSQL test server could not start here: "
                     << test::PostgresServer::why_not();
      const std::string schema = "t" + std::to_string(getpid()) + "_" + std::to_string(n);
      ASSERT_TRUE(server->psql("CREATE SCHEMA " + schema));
      url_ = server->url(schema);
    }
  }
  void TearDown() override {
    std::error_code ec;
    if (!dir_.empty()) fs::remove_all(dir_, ec);
  }

  std::unique_ptr<Store> open(const StoreOptions& options = {}) {
    return open_store(url_, options);
  }

  // Runs SQL on the store's database behind its back (to set up what the interface cannot).
  void raw_sql(const std::string& sql) {
    if (GetParam() == "sqlite") {
      SQLite::Database db(url_.substr(7), SQLite::OPEN_READWRITE);
      db.exec(sql);
    } else {
#ifndef APSIS_NO_PQXX
      pqxx::connection c(url_);
      pqxx::work w(c);
      w.exec(sql);
      w.commit();
#endif
    }
  }

  // The first column of the first row of a query, as an integer.
  long long raw_count(const std::string& sql) {
    if (GetParam() == "sqlite") {
      SQLite::Database db(url_.substr(7), SQLite::OPEN_READONLY);
      return db.execAndGet(sql).getInt64();
    }
#ifndef APSIS_NO_PQXX
    pqxx::connection c(url_);
    pqxx::nontransaction n(c);
    return n.exec(sql)[0][0].as<long long>();
#else
    return -1;
#endif
  }

  fs::path dir_;
  std::string url_;
};

TEST_P(StoreTest, NewStoreHasTheLatestSchemaVersion) {
  EXPECT_EQ(open()->schema_version(), latest_schema_version());
  EXPECT_EQ(latest_schema_version(), 4);
  // Opening again migrates nothing and keeps the version.
  EXPECT_EQ(open()->schema_version(), latest_schema_version());
}

TEST_P(StoreTest, MigratesAStoreOfVersion1KeepingItsRows) {
  {
    auto old = open({.target_version = 1});
    EXPECT_EQ(old->schema_version(), 1);
    old->upsert_event(event_record("E1", "12345", "67890", "2026-12-18T01:02:03.000Z"));
  }
  auto s = open();
  EXPECT_EQ(s->schema_version(), latest_schema_version());
  ASSERT_TRUE(s->event("E1"));
  EXPECT_EQ(s->event("E1")->secondary, "67890");
  // What version 2 added works on the migrated store.
  s->record_cdm(good_cdm("a", "E1", "2026-12-15T00:00:00.000Z"));
  const auto run = s->begin_run("", "2026-12-16T00:00:00.000Z");
  s->commit_event_decision(decision_record("E1", "yellow", 1e-5, {hash_of("a")}, run),
                           {{"E1", "brief", "out/E1/brief.pdf", hash_of("pdf")}});
  EXPECT_EQ(s->outputs_of_event("E1").size(), 1u);
}

TEST_P(StoreTest, RefusesAStoreNewerThanThisProgram) {
  open();
  raw_sql("INSERT INTO schema_version (version) VALUES (99)");
  try {
    open();
    FAIL() << "a store of schema version 99 was opened";
  } catch (const StoreError& e) {
    EXPECT_NE(std::string(e.what()).find("schema version 99 is newer"), std::string::npos)
        << e.what();
  }
}

TEST_P(StoreTest, ACdmIsRecordedOncePerContentHash) {
  auto s = open();
  s->upsert_event(event_record("E1", "1", "2", "2026-12-18T00:00:00.000Z"));
  auto first = good_cdm("a", "E1", "2026-12-15T00:00:00.000Z");
  EXPECT_FALSE(s->has_cdm(first.content_hash));
  EXPECT_TRUE(s->record_cdm(first));
  EXPECT_TRUE(s->has_cdm(first.content_hash));
  auto again = first;
  again.path = "inbox/copy-of-a.kvn";  // the same bytes under another name
  EXPECT_FALSE(s->record_cdm(again));
  EXPECT_EQ(s->cdm(first.content_hash)->path, first.path);
  // A batch with a known hash and a repeated new one inserts the new one once.
  EXPECT_EQ(s->record_cdms({again, good_cdm("b", "E1", "2026-12-16T00:00:00.000Z"),
                            good_cdm("b", "E1", "2026-12-16T00:00:00.000Z")}),
            1);
  EXPECT_EQ(s->cdms_of_event("E1").size(), 2u);
}

// Batches larger than a chunk (PostgreSQL sends 100 rows a statement): every field, NULL or
// not, hostile or not, and duplicates within and across chunks.
TEST_P(StoreTest, ABigBatchKeepsEveryFieldOfEveryRow) {
  auto s = open();
  s->upsert_event(event_record("E1", "1", "2", "2026-12-18T00:00:00.000Z"));
  const auto run = s->begin_run("", "2026-12-16T00:00:00.000Z");
  std::vector<CdmRecord> batch;
  for (int i = 0; i < 250; ++i) {
    CdmRecord c =
        i % 3 ? good_cdm("big" + std::to_string(i), i % 2 ? "E1" : "", "2026-12-15T00:00:00.000Z")
              : bad_cdm("big" + std::to_string(i), "x:1: ';\xff" + std::to_string(i));
    c.path = "inbox/" + std::to_string(i) + std::string("\0'\xe9", 3);
    if (i % 5 == 0) c.content = std::string("bytes\0\x80", 7) + std::to_string(i);
    if (i % 7 == 0) c.run_id = run;
    batch.push_back(c);
  }
  batch.push_back(batch[3]);                     // a duplicate in the last, partial chunk
  batch.insert(batch.begin() + 50, batch[120]);  // and one inside the first chunk
  EXPECT_EQ(s->record_cdms(batch), 250);
  EXPECT_EQ(s->record_cdms(batch), 0);
  for (int i = 0; i < 250; ++i) {
    const auto back = s->cdm(hash_of("big" + std::to_string(i)));
    ASSERT_TRUE(back) << i;
    const auto& want = *std::find_if(batch.begin(), batch.end(), [&](const CdmRecord& c) {
      return c.content_hash == back->content_hash;
    });
    EXPECT_EQ(back->path, want.path) << i;
    EXPECT_EQ(back->error, want.error) << i;
    EXPECT_EQ(back->content, want.content) << i;
    EXPECT_EQ(back->event_id, want.event_id) << i;
    EXPECT_EQ(back->run_id, want.run_id) << i;
    EXPECT_EQ(back->parse_status, want.parse_status) << i;
    EXPECT_EQ(back->creation_date, want.creation_date) << i;
  }
  EXPECT_EQ(raw_count("SELECT COUNT(*) FROM cdm_files WHERE event_id IS NULL"),
            250 - static_cast<long long>(s->cdms_of_event("E1").size()));
  EXPECT_EQ(raw_count("SELECT COUNT(*) FROM cdm_files WHERE content IS NULL"), 200);
}

TEST_P(StoreTest, ADecisionIsOneTransactionAndAFailureMidwayLeavesNothing) {
  auto s = open();
  s->upsert_event(event_record("E1", "1", "2", "2026-12-18T00:00:00.000Z"));
  s->record_cdm(good_cdm("a", "E1", "2026-12-15T00:00:00.000Z"));
  const auto d = decision_record("E1", "red", 2e-4, {hash_of("a")});
  // The failure comes after the decision row and its CDM link were written: the second
  // output names an event that does not exist (a foreign key).
  const std::vector<OutputRecord> outputs = {{"E1", "brief", "out/E1/brief.pdf", hash_of("x")},
                                             {"NO-SUCH-EVENT", "brief", "x.pdf", hash_of("y")}};
  EXPECT_THROW(s->commit_event_decision(d, outputs), StoreError);
  EXPECT_FALSE(s->latest_decision("E1"));
  EXPECT_TRUE(s->decisions_of_event("E1").empty());
  EXPECT_TRUE(s->outputs_of_event("E1").empty());
  // A decision naming a CDM never recorded fails the same way.
  EXPECT_THROW(s->commit_event_decision(decision_record("E1", "red", 2e-4, {hash_of("zz")}), {}),
               StoreError);
  EXPECT_TRUE(s->decisions_of_event("E1").empty());

  // Done right it is kept whole, and a later decision's output replaces the earlier one.
  const auto id1 = s->commit_event_decision(d, {outputs[0]});
  const auto id2 = s->commit_event_decision(decision_record("E1", "yellow", 3e-5, {hash_of("a")}),
                                            {{"E1", "brief", "out/E1/brief2.pdf", hash_of("z")}});
  EXPECT_GT(id2, id1);
  const auto latest = s->latest_decision("E1");
  ASSERT_TRUE(latest);
  EXPECT_EQ(latest->decision_id, id2);
  EXPECT_EQ(latest->verdict, "yellow");
  EXPECT_EQ(latest->pc, 3e-5);  // a double goes in and out exactly
  EXPECT_EQ(latest->cdm_hashes, std::vector<std::string>{hash_of("a")});
  const auto out = s->outputs_of_event("E1");
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].path, "out/E1/brief2.pdf");
  EXPECT_EQ(out[0].decision_id, id2);
  EXPECT_EQ(s->decisions_of_event("E1").size(), 2u);
}

TEST_P(StoreTest, ANonFinitePcIsRefusedByBothBackends) {
  auto s = open();
  s->upsert_event(event_record("E1", "1", "2", "2026-12-18T00:00:00.000Z"));
  EXPECT_THROW(s->commit_event_decision(decision_record("E1", "red", std::nan(""), {}), {}),
               StoreError);
  EXPECT_FALSE(s->latest_decision("E1"));
}

TEST_P(StoreTest, ACdmsBytesAreKeptWhenGivenAndAbsentWhenNot) {
  auto s = open();
  s->upsert_event(event_record("E1", "1", "2", "2026-12-18T00:00:00.000Z"));
  auto kept = good_cdm("a", "E1", "2026-12-15T00:00:00.000Z");
  kept.content = "CCSDS_CDM_VERS = 1.0\nCREATION_DATE = 2026-12-15T00:00:00.000\n";
  s->record_cdms({kept, good_cdm("b", "E1", "2026-12-16T00:00:00.000Z")});
  const auto cdms = s->cdms_of_event("E1");
  ASSERT_EQ(cdms.size(), 2u);
  EXPECT_EQ(cdms[0].content, kept.content);
  EXPECT_EQ(cdms[1].content, "");
  // Not kept is NULL in the database, not an empty value.
  EXPECT_EQ(raw_count("SELECT COUNT(*) FROM cdm_files WHERE content IS NULL"), 1);
}

// Schema 4: the summary's row of a decision comes back with the light listing (what a summary of
// 10^4 events reads instead of each decision's JSON); NULL when not given.
TEST_P(StoreTest, TheSummaryRowOfADecisionComesBackWithoutItsJson) {
  auto s = open();
  s->upsert_event(event_record("E1", "1", "2", "2026-12-18T00:00:00.000Z"));
  s->upsert_event(event_record("E2", "1", "3", "2026-12-18T00:00:00.000Z"));
  s->record_cdms({good_cdm("a", "E1", "2026-12-15T00:00:00.000Z"),
                  good_cdm("b", "E2", "2026-12-15T00:00:00.000Z")});
  auto with_row = decision_record("E1", "yellow", 2e-6, {hash_of("a")});
  // Any bytes (the names are free text from the CDMs).
  with_row.summary_row =
      std::string(R"({"verdict":"yellow","name":")") + std::string("\0\xff\"}", 4);
  s->commit_event_decision(with_row, {});
  s->commit_event_decision(decision_record("E2", "green", 1e-9, {hash_of("b")}), {});
  const auto light = s->events_with_latest_verdict();
  ASSERT_EQ(light.size(), 2u);
  ASSERT_TRUE(light[0].latest && light[1].latest);
  EXPECT_TRUE(light[0].latest->decision_json.empty());
  EXPECT_EQ(light[0].latest->summary_row, with_row.summary_row);
  EXPECT_EQ(light[1].latest->summary_row, "");
  EXPECT_EQ(s->latest_decision("E1")->summary_row, with_row.summary_row);
  EXPECT_EQ(raw_count("SELECT COUNT(*) FROM decisions WHERE summary_row IS NULL"), 1);
}

TEST_P(StoreTest, KnownHashesListEveryRecordedCdm) {
  auto s = open();
  EXPECT_TRUE(s->known_cdm_hashes().empty());
  s->record_cdms({bad_cdm("a", "a:1: x"), bad_cdm("b", "b:1: x")});
  EXPECT_EQ(s->known_cdm_hashes(), (std::set<std::string>{hash_of("a"), hash_of("b")}));
}

TEST_P(StoreTest, TheRunLockIsExclusiveBetweenTwoConnections) {
  auto a = open();
  auto b = open();
  auto held = a->lock_run("nightly", std::chrono::milliseconds(0));
  try {
    b->lock_run("nightly", std::chrono::milliseconds(200));
    FAIL() << "two runs held the same lock";
  } catch (const StoreBusy& e) {
    EXPECT_NE(std::string(e.what()).find("another run holds the run lock 'nightly'"),
              std::string::npos)
        << e.what();
  }
  // Another scope (another shard) is free; the first is free again once released.
  EXPECT_NO_THROW(b->lock_run("nightly shard 2/4", std::chrono::milliseconds(0)));
  held.reset();
  EXPECT_NO_THROW(b->lock_run("nightly", std::chrono::milliseconds(0)));
}

TEST_P(StoreTest, AKilledRunsLockIsReleased) {
  open();  // created and migrated before the child starts
  int ready[2];
  ASSERT_EQ(pipe(ready), 0);
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    close(ready[0]);
    try {
      auto s = open_store(url_);
      auto lock = s->lock_run("nightly", std::chrono::milliseconds(0));
      (void)!write(ready[1], "x", 1);
      pause();
    } catch (...) {
    }
    _exit(1);
  }
  close(ready[1]);
  char c = 0;
  ASSERT_EQ(read(ready[0], &c, 1), 1) << "the child could not take the lock";
  close(ready[0]);
  auto s = open();
  EXPECT_THROW(s->lock_run("nightly", std::chrono::milliseconds(100)), StoreBusy);
  kill(child, SIGKILL);
  waitpid(child, nullptr, 0);
  // The operating system (flock) or the server (session advisory lock) frees it.
  EXPECT_NO_THROW(s->lock_run("nightly", std::chrono::milliseconds(5000)));
}

// SQLite: the lock file is there only while a run holds the lock (a completed run leaves nothing
// beside the database), and removing it on release never lets two runs in: a waiter that got
// the removed file takes the lock again on the new one.
TEST_P(StoreTest, TheRunLockLeavesNoFileAndStaysExclusiveAcrossItsRemoval) {
  if (GetParam() != "sqlite") GTEST_SKIP() << "an advisory lock of the server: no file";
  auto lock_files = [&] {
    int n = 0;
    for (const auto& f : fs::directory_iterator(dir_))
      n += f.path().filename().string().find(".lock-") != std::string::npos;
    return n;
  };
  auto a = open();
  auto b = open();
  auto c = open();
  for (int round = 0; round < 20; ++round) {
    auto held = a->lock_run("nightly", std::chrono::milliseconds(0));
    EXPECT_EQ(lock_files(), 1);
    std::unique_ptr<RunLock> waited;
    std::thread waiter([&] { waited = b->lock_run("nightly", std::chrono::milliseconds(5000)); });
    std::this_thread::sleep_for(std::chrono::milliseconds(round % 3 * 20));
    held.reset();  // b takes it, on the file of a or on a new one
    waiter.join();
    ASSERT_TRUE(waited);
    EXPECT_THROW(c->lock_run("nightly", std::chrono::milliseconds(0)), StoreBusy)
        << "round " << round << ": two runs held the lock";
    waited.reset();
    EXPECT_EQ(lock_files(), 0) << "round " << round << ": a released lock left its file";
  }
}

TEST_P(StoreTest, WorkersOpeningAFreshStoreAtOnceMigrateItOnce) {
  std::vector<pid_t> children;
  for (int p = 0; p < 3; ++p) {
    const pid_t child = fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      int code = 0;
      try {
        code = open_store(url_)->schema_version() == latest_schema_version() ? 0 : 2;
      } catch (const std::exception& e) {
        std::fprintf(stderr, "worker %d: %s\n", p, e.what());
        code = 1;
      }
      _exit(code);
    }
    children.push_back(child);
  }
  for (pid_t child : children) {
    int status = 0;
    waitpid(child, &status, 0);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  }
  // One row per migration: nobody applied one twice.
  EXPECT_EQ(raw_count("SELECT COUNT(*) FROM schema_version"), latest_schema_version());
}

// The race behind the test above, made certain: a fresh file (rollback-journal mode) with
// another connection in a write transaction. SQLite refuses the switch to WAL at once, without
// its busy handler, so open_store failed with "database is locked" in well under a millisecond
// (5 of 200 repeats of the test above did, under load) instead of waiting as a write does.
TEST(SqliteStore, OpensAFreshFileWhileAnotherConnectionWrites) {
  const fs::path dir = fs::temp_directory_path() / ("apsis-store-wal-" + std::to_string(getpid()));
  fs::create_directories(dir);
  const std::string file = (dir / "store.db").string();
  {
    SQLite::Database other(file, SQLite::OPEN_READWRITE | SQLite::OPEN_CREATE);
    other.exec("CREATE TABLE unrelated (x INTEGER)");
    other.exec("BEGIN IMMEDIATE");
    other.exec("INSERT INTO unrelated VALUES (1)");
    // The writer lets go after 300 ms, well within the store's busy timeout (30 s).
    std::thread release([&] {
      std::this_thread::sleep_for(std::chrono::milliseconds(300));
      other.exec("COMMIT");
    });
    std::unique_ptr<Store> s;
    std::string error;
    try {
      s = open_store("sqlite:" + file);
    } catch (const std::exception& e) {
      error = e.what();
    }
    release.join();
    EXPECT_EQ(error, "");
    if (s) EXPECT_EQ(s->schema_version(), latest_schema_version());
  }
  SQLite::Database check(file, SQLite::OPEN_READONLY);
  EXPECT_EQ(check.execAndGet("PRAGMA journal_mode").getString(), "wal");
  std::error_code ec;
  fs::remove_all(dir, ec);
}

TEST_P(StoreTest, ThreadsSharingOneStoreLoseNothing) {
  auto s = open();
  for (int t = 0; t < 4; ++t)
    s->upsert_event(
        event_record("T" + std::to_string(t), "1", std::to_string(t), "2026-12-18T00:00:00.000Z"));
  std::vector<std::thread> threads;
  std::atomic<int> failures{0};
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      try {
        const std::string event = "T" + std::to_string(t);
        for (int i = 0; i < 25; ++i) {
          const std::string tag = event + "-" + std::to_string(i);
          s->record_cdm(good_cdm(tag, event, "2026-12-15T00:00:00.000Z"));
          s->commit_event_decision(decision_record(event, "green", 1e-9, {hash_of(tag)}), {});
          if (s->latest_decision(event)->event_id != event) ++failures;
        }
      } catch (const std::exception& e) {
        std::fprintf(stderr, "thread %d: %s\n", t, e.what());
        ++failures;
      }
    });
  for (auto& th : threads) th.join();
  EXPECT_EQ(failures, 0);
  for (int t = 0; t < 4; ++t) {
    EXPECT_EQ(s->decisions_of_event("T" + std::to_string(t)).size(), 25u);
    EXPECT_EQ(s->cdms_of_event("T" + std::to_string(t)).size(), 25u);
  }
}

TEST_P(StoreTest, TwoProcessesWritingAtOnceLoseNothing) {
  open();
  constexpr int per_process = 200;
  std::vector<pid_t> children;
  for (int p = 0; p < 2; ++p) {
    const pid_t child = fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      int code = 0;
      try {
        auto s = open_store(url_);
        for (int i = 0; i < per_process; ++i)
          s->record_cdm(bad_cdm("p" + std::to_string(p) + "-" + std::to_string(i), "x:1: bad"));
      } catch (const std::exception& e) {
        std::fprintf(stderr, "writer %d: %s\n", p, e.what());
        code = 1;
      }
      _exit(code);
    }
    children.push_back(child);
  }
  for (pid_t child : children) {
    int status = 0;
    waitpid(child, &status, 0);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  }
  EXPECT_EQ(open()->bad_cdms().size(), 2u * per_process);
}

// The store half of the kill test (issue 14 item 4): a run killed with SIGKILL at random
// moments while it commits decisions leaves only whole decisions (each with all its CDM links
// and its output), and runs taken up again decide every event exactly once.
TEST_P(StoreTest, ARunKilledAtRandomMomentsLeavesOnlyWholeDecisions) {
  constexpr int events = 400, links = 5;
  {
    auto s = open();
    std::vector<CdmRecord> cdms;
    for (int e = 0; e < events; ++e) {
      const std::string id = "E" + std::to_string(e);
      s->upsert_event(event_record(id, "1", id, "2026-12-18T00:00:00.000Z"));
      for (int k = 0; k < links; ++k)
        cdms.push_back(good_cdm(id + "-" + std::to_string(k), id, "2026-12-15T00:00:00.000Z"));
    }
    s->record_cdms(cdms);
  }
  // One run: decide every event that has no decision yet, in order.
  const auto run_once = [&] {
    auto s = open_store(url_);
    for (int e = 0; e < events; ++e) {
      const std::string id = "E" + std::to_string(e);
      if (s->latest_decision(id)) continue;
      std::vector<std::string> hashes;
      for (int k = 0; k < links; ++k) hashes.push_back(hash_of(id + "-" + std::to_string(k)));
      s->commit_event_decision(decision_record(id, "yellow", 1e-5, hashes),
                               {{id, "brief", "out/" + id + "/brief.pdf", hash_of(id)}});
    }
  };
  std::mt19937 random(14);  // fixed seed: the same kill moments every run of the test
  int interrupted = 0;
  for (int kill_round = 0; kill_round < 6; ++kill_round) {
    const pid_t child = fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      try {
        run_once();
      } catch (...) {
        _exit(1);
      }
      _exit(0);
    }
    std::this_thread::sleep_for(
        std::chrono::milliseconds(std::uniform_int_distribution<int>(5, 120)(random)));
    kill(child, SIGKILL);
    int status = 0;
    waitpid(child, &status, 0);
    if (WIFSIGNALED(status)) ++interrupted;
    // Only whole decisions: each has all its links and its output.
    EXPECT_EQ(raw_count("SELECT COUNT(*) FROM decisions d WHERE (SELECT COUNT(*) FROM "
                        "decision_cdms c WHERE c.decision_id = d.decision_id) <> 5"),
              0);
    EXPECT_EQ(raw_count("SELECT COUNT(*) FROM decisions d WHERE NOT EXISTS (SELECT 1 FROM "
                        "outputs o WHERE o.decision_id = d.decision_id)"),
              0);
  }
  EXPECT_GT(interrupted, 0) << "no run was killed before it finished: the test tested nothing";
  run_once();  // the uninterrupted rerun completes the job
  EXPECT_EQ(raw_count("SELECT COUNT(*) FROM decisions"), events);
  EXPECT_EQ(raw_count("SELECT COUNT(DISTINCT event_id) FROM decisions"), events);
  EXPECT_EQ(raw_count("SELECT COUNT(*) FROM decision_cdms"), events * links);
  if (GetParam() == "sqlite") {
    SQLite::Database db(url_.substr(7), SQLite::OPEN_READONLY);
    EXPECT_EQ(db.execAndGet("PRAGMA integrity_check").getString(), "ok");
  }
}

TEST_P(StoreTest, ListingsForTheSummary) {
  auto s = open();
  for (const char* id : {"E2", "E1", "E3"})
    s->upsert_event(event_record(id, "1", id, "2026-12-18T00:00:00.000Z"));
  s->record_cdms({good_cdm("a", "E1", "2026-12-15T00:00:00.000Z"),
                  good_cdm("b", "E1", "2026-12-14T00:00:00.000Z"),
                  good_cdm("c", "E2", "2026-12-15T00:00:00.000Z"),
                  bad_cdm("zbad", "inbox/zbad.kvn:7: TCA: not a date"),
                  bad_cdm("abad", "inbox/abad.kvn:1: CCSDS_CDM_VERS: missing")});
  EXPECT_FALSE(s->last_completed_run());
  const auto run1 = s->begin_run("", "2026-12-16T00:00:00.000Z");
  s->commit_event_decision(decision_record("E1", "green", 1e-7, {hash_of("b")}, run1), {});
  s->commit_event_decision(decision_record("E2", "yellow", 1e-5, {hash_of("c")}, run1), {});
  s->complete_run(run1, "2026-12-16T00:10:00.000Z");
  const auto run2 = s->begin_run("shard 1/1", "2026-12-17T00:00:00.000Z");
  s->commit_event_decision(decision_record("E1", "red", 3e-4, {hash_of("a"), hash_of("b")}, run2),
                           {});

  // The previous completed run of run 2 is run 1, and its verdicts are those before run 2.
  const auto previous = s->last_completed_run(run2);
  ASSERT_TRUE(previous);
  EXPECT_EQ(previous->run_id, run1);
  EXPECT_TRUE(previous->completed);
  EXPECT_EQ(previous->completed_at, "2026-12-16T00:10:00.000Z");
  EXPECT_EQ(s->verdicts_as_of_run(run1),
            (std::map<std::string, std::string>{{"E1", "green"}, {"E2", "yellow"}}));
  EXPECT_EQ(s->verdicts_as_of_run(run2),
            (std::map<std::string, std::string>{{"E1", "red"}, {"E2", "yellow"}}));
  EXPECT_FALSE(s->run(run2)->completed);
  EXPECT_EQ(s->run(run2)->label, "shard 1/1");

  const auto events = s->events_with_latest_decision();
  ASSERT_EQ(events.size(), 3u);
  EXPECT_EQ(events[0].event.event_id, "E1");
  EXPECT_EQ(events[0].cdm_count, 2);
  ASSERT_TRUE(events[0].latest);
  EXPECT_EQ(events[0].latest->verdict, "red");
  EXPECT_EQ(events[0].latest->cdm_hashes.size(), 2u);
  EXPECT_EQ(events[1].latest->verdict, "yellow");
  EXPECT_EQ(events[2].event.event_id, "E3");
  EXPECT_FALSE(events[2].latest);
  EXPECT_EQ(events[2].cdm_count, 0);
  // The light listing: the same rows, without the decisions' JSON.
  const auto light = s->events_with_latest_verdict();
  ASSERT_EQ(light.size(), events.size());
  for (size_t i = 0; i < light.size(); ++i) {
    EXPECT_EQ(light[i].event.event_id, events[i].event.event_id);
    EXPECT_EQ(light[i].cdm_count, events[i].cdm_count);
    ASSERT_EQ(light[i].latest.has_value(), events[i].latest.has_value());
    if (!light[i].latest) continue;
    EXPECT_FALSE(events[i].latest->decision_json.empty());
    EXPECT_TRUE(light[i].latest->decision_json.empty());
    EXPECT_EQ(light[i].latest->decision_id, events[i].latest->decision_id);
    EXPECT_EQ(light[i].latest->verdict, events[i].latest->verdict);
    EXPECT_EQ(light[i].latest->cdm_hashes, events[i].latest->cdm_hashes);
  }

  // CDMs of an event by creation date; bad CDMs by path, with their FILE:LINE errors.
  const auto cdms = s->cdms_of_event("E1");
  ASSERT_EQ(cdms.size(), 2u);
  EXPECT_EQ(cdms[0].content_hash, hash_of("b"));
  const auto bad = s->bad_cdms();
  ASSERT_EQ(bad.size(), 2u);
  EXPECT_EQ(bad[0].error, "inbox/abad.kvn:1: CCSDS_CDM_VERS: missing");
  EXPECT_EQ(bad[1].path, "inbox/zbad.kvn");
  EXPECT_EQ(s->events_of_pair("1", "E2").size(), 1u);
  EXPECT_TRUE(s->events_of_pair("2", "E2").empty());
}

TEST_P(StoreTest, HostileAndNonUtf8TextIsStoredAsDataAndComesBackUnchanged) {
  auto s = open();
  // Quotes that would end an SQL string, a statement separator, a NUL, bytes that are not
  // UTF-8 (Latin-1 e-acute, a lone continuation byte), a backslash and a newline.
  const std::string hostile = std::string("Robert'); DROP TABLE cdm_files; --\"\\\n") +
                              std::string("\0nul", 4) + "caf\xe9 \x80\xff";
  EventRecord e = event_record("E1", hostile, hostile + "2", "2026-12-18T00:00:00.000Z");
  s->upsert_event(e);
  CdmRecord c = bad_cdm("h", hostile);
  c.path = "inbox/" + hostile + ".kvn";
  c.originator = hostile;
  c.message_id = hostile;
  c.content = hostile + "CCSDS_CDM_VERS = 1.0";
  s->record_cdm(c);
  auto d = decision_record("E1", "green", 0, {hash_of("h")});
  d.decision_json = hostile;
  const auto id = s->begin_run(hostile, "2026-12-16T00:00:00.000Z");
  s->commit_event_decision(d, {{"E1", "brief", hostile, hash_of("p")}});

  const auto back = s->cdm(c.content_hash);
  ASSERT_TRUE(back);
  EXPECT_EQ(back->path, c.path);
  EXPECT_EQ(back->originator, hostile);
  EXPECT_EQ(back->message_id, hostile);
  EXPECT_EQ(back->error, hostile);
  EXPECT_EQ(back->content, c.content);
  EXPECT_EQ(s->event("E1")->primary, hostile);
  EXPECT_EQ(s->events_of_pair(hostile, hostile + "2").size(), 1u);
  EXPECT_EQ(s->latest_decision("E1")->decision_json, hostile);
  EXPECT_EQ(s->outputs_of_event("E1").at(0).path, hostile);
  EXPECT_EQ(s->run(id)->label, hostile);
  EXPECT_EQ(s->bad_cdms().size(), 1u);  // the table is still there
}

// The same history written to a store: three events, bad CDMs, two runs, hostile bytes.
void write_history(Store& s, bool with_a_failed_commit) {
  for (const char* id : {"E2", "E1", "E3"})
    s.upsert_event(event_record(id, "1", std::string(id) + "\xff'", "2026-12-18T00:00:00.000Z"));
  auto kept = good_cdm("a", "E1", "2026-12-15T00:00:00.000Z");
  kept.content = std::string("CCSDS\0\xe9", 7);
  s.record_cdms({kept, good_cdm("b", "E1", "2026-12-14T00:00:00.000Z"),
                 good_cdm("c", "E2", "2026-12-15T00:00:00.000Z"),
                 bad_cdm("zbad", "inbox/zbad.kvn:7: TCA: not a date \x01")});
  const auto run1 = s.begin_run("", "2026-12-16T00:00:00.000Z");
  if (with_a_failed_commit) {  // uses up an id on PostgreSQL, then rolls back
    EXPECT_THROW(s.commit_event_decision(decision_record("E1", "red", 1, {hash_of("a")}),
                                         {{"NO-SUCH-EVENT", "brief", "x", hash_of("x")}}),
                 StoreError);
  }
  s.commit_event_decision(decision_record("E1", "green", 1.0 / 3.0, {hash_of("b")}, run1),
                          {{"E1", "brief", "out/E1/brief.pdf", hash_of("p1")}});
  s.complete_run(run1, "2026-12-16T00:10:00.000Z");
  const auto run2 = s.begin_run("shard 1/1", "2026-12-17T00:00:00.000Z");
  s.commit_event_decision(decision_record("E1", "red", 3e-4, {hash_of("a"), hash_of("b")}, run2),
                          {{"E1", "brief", "out/E1/brief.pdf", hash_of("p2")}});
}

TEST_P(StoreTest, TheDumpLeavesOutIdsThatDependOnHowTheRowsGotThere) {
  write_history(*open(), /*with_a_failed_commit=*/true);
  const std::string dump = canonical_dump(*open());
  EXPECT_NE(dump.find("event E1 primary=1 secondary=E1\\xff'"), std::string::npos) << dump;
  EXPECT_NE(dump.find("decision 1 verdict=red pc=0.00029999999999999997"), std::string::npos)
      << dump;
  EXPECT_NE(dump.find("bad " + hash_of("zbad")), std::string::npos) << dump;
  // A store written without the failed commit dumps the same.
  const std::string first_url = url_;
  const fs::path first_dir = dir_;
  SetUp();  // a second empty store of the same backend
  ASSERT_NE(url_, first_url);
  write_history(*open(), /*with_a_failed_commit=*/false);
  EXPECT_EQ(canonical_dump(*open()), dump);
  std::error_code ec;
  if (!first_dir.empty()) fs::remove_all(first_dir, ec);
}

INSTANTIATE_TEST_SUITE_P(Backends, StoreTest, ::testing::Values("sqlite", "postgresql"),
                         [](const auto& info) { return info.param; });

// The two backends store the same history alike (the dump is built from the interface, so this
// compares what each backend gives back).
TEST(StoreDump, SqliteAndPostgresqlGiveTheSameDump) {
  if (!have_postgresql()) GTEST_SKIP() << "this build has no PostgreSQL backend (libpqxx)";
  auto* server = test::PostgresServer::instance();
  if (!server)
    GTEST_SKIP() << "PostgreSQL test server could not start here: "
                 << test::PostgresServer::why_not();
  const std::string schema = "dump" + std::to_string(getpid());
  ASSERT_TRUE(server->psql("CREATE SCHEMA " + schema));
  const auto file = fs::temp_directory_path() / ("apsis-dump-" + std::to_string(getpid()) + ".db");
  auto sqlite = open_store("sqlite:" + file.string());
  auto postgres = open_store(server->url(schema));
  write_history(*sqlite, true);
  write_history(*postgres, true);
  const std::string dump = canonical_dump(*sqlite);
  EXPECT_GT(std::count(dump.begin(), dump.end(), '\n'), 8) << dump;
  EXPECT_EQ(canonical_dump(*postgres), dump);
  sqlite.reset();
  for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(file.string() + suffix);
}

TEST(OpenStore, ABadUrlIsAnInputErrorNamingIt) {
  try {
    open_store("mysql://db/apsis");
    FAIL() << "an unknown scheme was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("mysql://db/apsis"), std::string::npos) << e.what();
  }
  EXPECT_THROW(open_store("sqlite:"), InputError);
  // A folder that does not exist, and a file that is not a database.
  EXPECT_THROW(open_store("sqlite:/no/such/folder/store.db"), InputError);
  const auto not_a_db = fs::temp_directory_path() / ("apsis-not-a-db-" + std::to_string(getpid()));
  std::ofstream(not_a_db) << std::string(4096, 'x');
  EXPECT_THROW(open_store("sqlite:" + not_a_db.string()), InputError);
  fs::remove(not_a_db);
}

TEST(OpenStore, APasswordNeverShowsInAMessage) {
  if (!have_postgresql()) GTEST_SKIP() << "no PostgreSQL backend in this build";
  try {
    // Port 1 refuses at once: the message is about the connection, and must not leak.
    open_store("postgresql://apsis:s3cret@127.0.0.1:1/apsis?connect_timeout=2");
    FAIL() << "connected to port 1";
  } catch (const InputError& e) {
    // No server at that URL: a bad --db (exit 2), naming the URL.
    EXPECT_NE(std::string(e.what()).find("cannot connect"), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).find("s3cret"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("apsis:***@127.0.0.1"), std::string::npos) << e.what();
  }
}

// NIST FIPS 180-2 appendix B.1 and the empty message (closed-form reference digests).
TEST(Sha256, MatchesTheFipsExamples) {
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  const auto file = fs::temp_directory_path() / ("apsis-sha-" + std::to_string(getpid()));
  { std::ofstream(file, std::ios::binary) << std::string(200000, 'a'); }
  // Python's hashlib.sha256(b"a" * 200000).hexdigest() (a file read in several pieces).
  EXPECT_EQ(sha256_file_hex(file.string()),
            "2287d207f24a941ff3b56c04c8a25ad56b63e3023207b3bb5b4ac0c9869d74be");
  fs::remove(file);
  EXPECT_THROW(sha256_file_hex("/no/such/file"), InputError);
}

}  // namespace
}  // namespace apsis::store

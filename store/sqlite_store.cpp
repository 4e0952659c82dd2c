// store/sqlite_store.cpp: Store on SQLite through SQLiteCpp (Debian's libsqlitecpp-dev: RAII
// statements and transactions over the sqlite3 C API).
#include "store/sqlite_store.h"

#include <SQLiteCpp/SQLiteCpp.h>
#include <fcntl.h>
#include <sqlite3.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <thread>
#include <unordered_map>

#include "compute/core/input_error.h"
#include "store/record_checks.h"
#include "store/schema.h"
#include "store/sha256.h"

namespace apsis::store {
namespace {

// Raw bytes in and out of a BLOB column (a std::string's data is never null, so an empty string
// is an empty blob, not NULL).
void bind_bytes(SQLite::Statement& q, int index, const std::string& bytes) {
  q.bind(index, static_cast<const void*>(bytes.data()), static_cast<int>(bytes.size()));
}
std::string column_bytes(const SQLite::Column& c) {
  if (c.isNull()) return {};
  return std::string(static_cast<const char*>(c.getBlob()), static_cast<std::size_t>(c.getBytes()));
}
std::string column_text(const SQLite::Column& c) {
  return c.isNull() ? std::string() : c.getString();
}

// The lock file exists only while a run holds it: the holder removes it before it lets go, so
// a completed run leaves nothing beside the database. A waiter that then gets the flock holds
// the removed file, not the lock: lock_run checks that the name still leads to its file and
// otherwise tries again on a new one (the usual flock + unlink protocol). A run killed with the
// lock leaves the file, but not the flock: the next run takes the same file.
class FileRunLock : public RunLock {
 public:
  FileRunLock(int fd, std::string path) : fd_(fd), path_(std::move(path)) {}
  ~FileRunLock() override {
    ::unlink(path_.c_str());
    flock(fd_, LOCK_UN);
    close(fd_);
  }

 private:
  int fd_;
  std::string path_;
};

// Whether `fd` is still the file named `path` (not removed or replaced by its last holder).
bool still_named(int fd, const std::string& path) {
  struct stat by_fd, by_name;
  return fstat(fd, &by_fd) == 0 && ::stat(path.c_str(), &by_name) == 0 &&
         by_fd.st_dev == by_name.st_dev && by_fd.st_ino == by_name.st_ino;
}

class SqliteStore : public Store {
 public:
  SqliteStore(const std::string& file, const StoreOptions& options)
      : file_(file),
        db_(file, SQLite::OPEN_READWRITE | SQLite::OPEN_CREATE, options.busy_timeout_ms) {
    // WAL: readers never block the writer and a killed writer leaves the database consistent;
    // synchronous NORMAL is durable across a killed process (the OS keeps the WAL pages), only
    // a power cut may lose the last transactions, never corrupt.
    use_wal(options.busy_timeout_ms);
    db_.exec("PRAGMA synchronous = NORMAL");
    db_.exec("PRAGMA foreign_keys = ON");
    migrate(options.target_version == 0 ? latest_schema_version() : options.target_version);
  }

  std::string url() const override { return "sqlite:" + file_; }

  int schema_version() override {
    auto& q = prepared("SELECT COALESCE(MAX(version), 0) FROM schema_version");
    q.executeStep();
    const int version = q.getColumn(0).getInt();
    reset(q);
    return version;
  }

  bool has_cdm(const std::string& hash) override {
    auto& q = prepared("SELECT 1 FROM cdm_files WHERE content_hash = ?");
    q.bind(1, hash);
    const bool found = q.executeStep();
    reset(q);  // a statement left on a row would keep its read snapshot open
    return found;
  }

  std::set<std::string> known_cdm_hashes() override {
    auto& q = prepared("SELECT content_hash FROM cdm_files");
    std::set<std::string> out;
    while (q.executeStep()) out.insert(column_text(q.getColumn(0)));
    return out;
  }

  bool record_cdm(const CdmRecord& cdm) override { return record_cdms({cdm}) == 1; }

  int record_cdms(const std::vector<CdmRecord>& cdms) override {
    return write("record CDM files", [&] {
      auto& q = prepared(
          "INSERT INTO cdm_files (content_hash, path, originator, message_id, creation_date, "
          "parse_status, error, event_id, run_id, content) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?) "
          "ON CONFLICT (content_hash) DO NOTHING");
      int inserted = 0;
      for (const auto& c : cdms) {
        reset(q);
        q.bind(1, c.content_hash);
        bind_bytes(q, 2, c.path);
        bind_bytes(q, 3, c.originator);
        bind_bytes(q, 4, c.message_id);
        q.bind(5, c.creation_date);
        q.bind(6, c.parse_status);
        bind_bytes(q, 7, c.error);
        if (c.event_id.empty())
          q.bind(8);
        else
          q.bind(8, c.event_id);
        if (c.run_id == 0)
          q.bind(9);
        else
          q.bind(9, static_cast<int64_t>(c.run_id));
        if (c.content.empty())
          q.bind(10);
        else
          bind_bytes(q, 10, c.content);
        inserted += q.exec();
      }
      return inserted;
    });
  }

  std::optional<CdmRecord> cdm(const std::string& hash) override {
    auto& q = prepared(cdm_select + " WHERE content_hash = ?");
    q.bind(1, hash);
    if (!q.executeStep()) return std::nullopt;
    auto c = read_cdm(q);
    reset(q);
    return c;
  }

  void set_cdm_event(const std::string& hash, const std::string& event_id) override {
    write("attach a CDM to its event", [&] {
      auto& q = prepared("UPDATE cdm_files SET event_id = ? WHERE content_hash = ?");
      q.bind(1, event_id);
      q.bind(2, hash);
      if (q.exec() != 1) throw StoreError(url() + ": no CDM with hash " + hash);
      return 0;
    });
  }

  std::vector<CdmRecord> cdms_of_event(const std::string& event_id) override {
    auto& q = prepared(cdm_select +
                       " WHERE event_id = ? AND parse_status = 'ok'"
                       " ORDER BY creation_date, content_hash");
    q.bind(1, event_id);
    std::vector<CdmRecord> out;
    while (q.executeStep()) out.push_back(read_cdm(q));
    return out;
  }

  std::vector<CdmRecord> bad_cdms() override {
    auto& q = prepared(cdm_select + " WHERE parse_status = 'bad' ORDER BY path, content_hash");
    std::vector<CdmRecord> out;
    while (q.executeStep()) out.push_back(read_cdm(q));
    return out;
  }

  void upsert_event(const EventRecord& e) override {
    write("store an event", [&] {
      auto& q = prepared(
          "INSERT INTO events (event_id, primary_designator, secondary_designator, tca, "
          "tca_window_start, tca_window_end, first_seen, last_seen) VALUES (?, ?, ?, ?, ?, ?, ?, "
          "?) ON CONFLICT (event_id) DO UPDATE SET primary_designator = "
          "excluded.primary_designator,"
          " secondary_designator = excluded.secondary_designator, tca = excluded.tca,"
          " tca_window_start = excluded.tca_window_start, tca_window_end = excluded.tca_window_end,"
          " first_seen = excluded.first_seen, last_seen = excluded.last_seen");
      q.bind(1, e.event_id);
      bind_bytes(q, 2, e.primary);
      bind_bytes(q, 3, e.secondary);
      q.bind(4, e.tca);
      q.bind(5, e.tca_window_start);
      q.bind(6, e.tca_window_end);
      q.bind(7, e.first_seen);
      q.bind(8, e.last_seen);
      q.exec();
      return 0;
    });
  }

  std::optional<EventRecord> event(const std::string& event_id) override {
    auto& q = prepared(event_select + " WHERE event_id = ?");
    q.bind(1, event_id);
    if (!q.executeStep()) return std::nullopt;
    auto e = read_event(q, 0);
    reset(q);
    return e;
  }

  std::vector<EventRecord> events_of_pair(const std::string& primary,
                                          const std::string& secondary) override {
    auto& q = prepared(event_select +
                       " WHERE primary_designator = ? AND secondary_designator = ?"
                       " ORDER BY tca, event_id");
    bind_bytes(q, 1, primary);
    bind_bytes(q, 2, secondary);
    std::vector<EventRecord> out;
    while (q.executeStep()) out.push_back(read_event(q, 0));
    return out;
  }

  std::int64_t commit_event_decision(const DecisionRecord& d,
                                     const std::vector<OutputRecord>& outputs) override {
    require_finite_pc(d, url());
    return write("commit the decision of event " + d.event_id, [&]() -> std::int64_t {
      auto& q = prepared(
          "INSERT INTO decisions (event_id, verdict, pc, method, computed_at, run_id, "
          "summary_row) VALUES (?, ?, ?, ?, ?, ?, ?)");
      q.bind(1, d.event_id);
      q.bind(2, d.verdict);
      q.bind(3, d.pc);
      q.bind(4, d.method);
      q.bind(5, d.computed_at);
      if (d.run_id == 0)
        q.bind(6);
      else
        q.bind(6, static_cast<int64_t>(d.run_id));
      if (d.summary_row.empty())
        q.bind(7);
      else
        bind_bytes(q, 7, d.summary_row);
      q.exec();
      const std::int64_t id = db_.getLastInsertRowid();
      auto& document =
          prepared("INSERT INTO decision_documents (decision_id, decision_json) VALUES (?, ?)");
      document.bind(1, static_cast<int64_t>(id));
      bind_bytes(document, 2, d.decision_json);
      document.exec();
      auto& link = prepared("INSERT INTO decision_cdms (decision_id, content_hash) VALUES (?, ?)");
      for (const auto& h : d.cdm_hashes) {
        reset(link);
        link.bind(1, static_cast<int64_t>(id));
        link.bind(2, h);
        link.exec();
      }
      auto& out = prepared(
          "INSERT INTO outputs (event_id, kind, path, sha256, decision_id) VALUES (?, ?, ?, ?, ?) "
          "ON CONFLICT (event_id, kind) DO UPDATE SET path = excluded.path, sha256 = "
          "excluded.sha256, decision_id = excluded.decision_id");
      for (const auto& o : outputs) {
        reset(out);
        out.bind(1, o.event_id);
        out.bind(2, o.kind);
        bind_bytes(out, 3, o.path);
        out.bind(4, o.sha256);
        out.bind(5, static_cast<int64_t>(id));
        out.exec();
      }
      return id;
    });
  }

  std::optional<DecisionRecord> latest_decision(const std::string& event_id) override {
    auto& q =
        prepared(decision_select + " WHERE d.event_id = ? ORDER BY d.decision_id DESC LIMIT 1");
    q.bind(1, event_id);
    if (!q.executeStep()) return std::nullopt;
    auto d = read_decision(q, 0);
    reset(q);
    d.cdm_hashes = hashes_of_decision(d.decision_id);
    return d;
  }

  std::vector<DecisionRecord> decisions_of_event(const std::string& event_id) override {
    auto& q = prepared(decision_select + " WHERE d.event_id = ? ORDER BY d.decision_id");
    q.bind(1, event_id);
    std::vector<DecisionRecord> out;
    while (q.executeStep()) out.push_back(read_decision(q, 0));
    reset(q);
    for (auto& d : out) d.cdm_hashes = hashes_of_decision(d.decision_id);
    return out;
  }

  std::vector<OutputRecord> outputs_of_event(const std::string& event_id) override {
    auto& q = prepared(
        "SELECT event_id, kind, path, sha256, decision_id FROM outputs WHERE event_id = ? "
        "ORDER BY kind");
    q.bind(1, event_id);
    std::vector<OutputRecord> out;
    while (q.executeStep()) {
      out.push_back({column_text(q.getColumn(0)), column_text(q.getColumn(1)),
                     column_bytes(q.getColumn(2)), column_text(q.getColumn(3)),
                     q.getColumn(4).getInt64()});
    }
    return out;
  }

  std::vector<EventSummary> events_with_latest_decision() override { return event_listing(true); }
  std::vector<EventSummary> events_with_latest_verdict() override { return event_listing(false); }

  std::vector<EventSummary> event_listing(bool with_json) {
    // One pass: each event, its good-CDM count and its latest decision (if any).
    auto& q = prepared(
        std::string("SELECT e.event_id, e.primary_designator, e.secondary_designator, e.tca, "
                    "e.tca_window_start, e.tca_window_end, e.first_seen, e.last_seen, "
                    "(SELECT COUNT(*) FROM cdm_files c WHERE c.event_id = e.event_id AND "
                    "c.parse_status = 'ok'), d.decision_id, d.event_id, ") +
        (with_json ? "(SELECT j.decision_json FROM decision_documents j WHERE j.decision_id = "
                     "d.decision_id)"
                   : "NULL") +
        ", d.verdict, d.pc, d.method, d.computed_at, d.run_id, d.summary_row FROM events e LEFT "
        "JOIN decisions d "
        "ON d.decision_id = (SELECT MAX(decision_id) FROM decisions x WHERE x.event_id = "
        "e.event_id) ORDER BY e.event_id");
    std::vector<EventSummary> out;
    while (q.executeStep()) {
      EventSummary s;
      s.event = read_event(q, 0);
      s.cdm_count = q.getColumn(8).getInt();
      if (!q.getColumn(9).isNull()) s.latest = read_decision(q, 9);
      out.push_back(std::move(s));
    }
    reset(q);
    for (auto& s : out)
      if (s.latest) s.latest->cdm_hashes = hashes_of_decision(s.latest->decision_id);
    return out;
  }

  std::map<std::string, std::string> verdicts_as_of_run(std::int64_t run_id) override {
    auto& q = prepared(
        "SELECT d.event_id, d.verdict FROM decisions d WHERE d.decision_id = (SELECT "
        "MAX(x.decision_id) FROM decisions x WHERE x.event_id = d.event_id AND x.run_id IS NOT "
        "NULL AND x.run_id <= ?)");
    q.bind(1, static_cast<int64_t>(run_id));
    std::map<std::string, std::string> out;
    while (q.executeStep()) out[column_text(q.getColumn(0))] = column_text(q.getColumn(1));
    return out;
  }

  std::int64_t begin_run(const std::string& label, const std::string& started_at) override {
    return write("begin a run", [&]() -> std::int64_t {
      auto& q = prepared("INSERT INTO runs (label, started_at) VALUES (?, ?)");
      bind_bytes(q, 1, label);
      q.bind(2, started_at);
      q.exec();
      return db_.getLastInsertRowid();
    });
  }

  void complete_run(std::int64_t run_id, const std::string& completed_at) override {
    write("complete a run", [&] {
      auto& q = prepared("UPDATE runs SET completed = 1, completed_at = ? WHERE run_id = ?");
      q.bind(1, completed_at);
      q.bind(2, static_cast<int64_t>(run_id));
      if (q.exec() != 1) throw StoreError(url() + ": no run " + std::to_string(run_id));
      return 0;
    });
  }

  std::optional<RunRecord> run(std::int64_t run_id) override {
    auto& q = prepared(run_select + " WHERE run_id = ?");
    q.bind(1, static_cast<int64_t>(run_id));
    if (!q.executeStep()) return std::nullopt;
    auto r = read_run(q);
    reset(q);
    return r;
  }

  std::optional<RunRecord> last_completed_run(std::int64_t before_run_id) override {
    auto& q = prepared(run_select +
                       " WHERE completed = 1 AND (? = 0 OR run_id < ?) ORDER BY run_id DESC "
                       "LIMIT 1");
    q.bind(1, static_cast<int64_t>(before_run_id));
    q.bind(2, static_cast<int64_t>(before_run_id));
    if (!q.executeStep()) return std::nullopt;
    auto r = read_run(q);
    reset(q);
    return r;
  }

  std::unique_ptr<RunLock> lock_run(const std::string& scope,
                                    std::chrono::milliseconds timeout) override {
    const std::string lock_file = file_ + ".lock-" + sha256_hex(scope).substr(0, 16);
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    int fd = -1;
    for (;;) {
      fd = ::open(lock_file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
      if (fd < 0)
        throw StoreError(url() + ": cannot open the run lock " + lock_file + ": " +
                         std::strerror(errno));
      if (flock(fd, LOCK_EX | LOCK_NB) == 0) {
        if (still_named(fd, lock_file)) break;
        // Its holder removed it on the way out: the lock is the file now under that name.
        close(fd);
        continue;
      }
      if (errno != EWOULDBLOCK && errno != EINTR) {
        const int e = errno;
        close(fd);
        throw StoreError(url() + ": run lock " + lock_file + ": " + std::strerror(e));
      }
      if (std::chrono::steady_clock::now() >= deadline) {
        char holder[128] = {0};
        const ssize_t n = pread(fd, holder, sizeof holder - 1, 0);
        close(fd);
        std::string who = n > 0 ? std::string(holder, static_cast<std::size_t>(n)) : "another run";
        throw StoreBusy(url() + ": another run holds the run lock '" + scope + "' (" + who +
                        ", lock file " + lock_file + "); waited " +
                        std::to_string(timeout.count()) +
                        " ms. Wait for it to finish, or run another shard.");
      }
      // Opened again after the wait: the holder may have removed this file meanwhile.
      close(fd);
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    // Who holds it, for the message of the next one (a hint only: the flock is the lock).
    const std::string holder = "pid " + std::to_string(getpid());
    if (ftruncate(fd, 0) == 0 && pwrite(fd, holder.data(), holder.size(), 0) < 0) {
      // The hint is optional: the lock itself is held.
    }
    return std::make_unique<FileRunLock>(fd, lock_file);
  }

 private:
  inline static const std::string cdm_select =
      "SELECT content_hash, path, originator, message_id, creation_date, parse_status, error, "
      "event_id, run_id, content FROM cdm_files";
  inline static const std::string event_select =
      "SELECT event_id, primary_designator, secondary_designator, tca, tca_window_start, "
      "tca_window_end, first_seen, last_seen FROM events";
  inline static const std::string decision_select =
      "SELECT d.decision_id, d.event_id, j.decision_json, d.verdict, d.pc, d.method, "
      "d.computed_at, d.run_id, d.summary_row FROM decisions d JOIN decision_documents j ON "
      "j.decision_id = d.decision_id";
  inline static const std::string run_select =
      "SELECT run_id, label, started_at, completed, completed_at FROM runs";

  static CdmRecord read_cdm(SQLite::Statement& q) {
    CdmRecord c;
    c.content_hash = column_text(q.getColumn(0));
    c.path = column_bytes(q.getColumn(1));
    c.originator = column_bytes(q.getColumn(2));
    c.message_id = column_bytes(q.getColumn(3));
    c.creation_date = column_text(q.getColumn(4));
    c.parse_status = column_text(q.getColumn(5));
    c.error = column_bytes(q.getColumn(6));
    c.event_id = column_text(q.getColumn(7));
    c.run_id = q.getColumn(8).isNull() ? 0 : q.getColumn(8).getInt64();
    c.content = column_bytes(q.getColumn(9));
    return c;
  }
  static EventRecord read_event(SQLite::Statement& q, int at) {
    EventRecord e;
    e.event_id = column_text(q.getColumn(at));
    e.primary = column_bytes(q.getColumn(at + 1));
    e.secondary = column_bytes(q.getColumn(at + 2));
    e.tca = column_text(q.getColumn(at + 3));
    e.tca_window_start = column_text(q.getColumn(at + 4));
    e.tca_window_end = column_text(q.getColumn(at + 5));
    e.first_seen = column_text(q.getColumn(at + 6));
    e.last_seen = column_text(q.getColumn(at + 7));
    return e;
  }
  static DecisionRecord read_decision(SQLite::Statement& q, int at) {
    DecisionRecord d;
    d.decision_id = q.getColumn(at).getInt64();
    d.event_id = column_text(q.getColumn(at + 1));
    d.decision_json = column_bytes(q.getColumn(at + 2));
    d.verdict = column_text(q.getColumn(at + 3));
    d.pc = q.getColumn(at + 4).getDouble();
    d.method = column_text(q.getColumn(at + 5));
    d.computed_at = column_text(q.getColumn(at + 6));
    d.run_id = q.getColumn(at + 7).isNull() ? 0 : q.getColumn(at + 7).getInt64();
    d.summary_row = column_bytes(q.getColumn(at + 8));
    return d;
  }
  static RunRecord read_run(SQLite::Statement& q) {
    RunRecord r;
    r.run_id = q.getColumn(0).getInt64();
    r.label = column_bytes(q.getColumn(1));
    r.started_at = column_text(q.getColumn(2));
    r.completed = q.getColumn(3).getInt() != 0;
    r.completed_at = column_text(q.getColumn(4));
    return r;
  }

  std::vector<std::string> hashes_of_decision(std::int64_t decision_id) {
    auto& q = prepared(
        "SELECT content_hash FROM decision_cdms WHERE decision_id = ? ORDER BY content_hash");
    q.bind(1, static_cast<int64_t>(decision_id));
    std::vector<std::string> out;
    while (q.executeStep()) out.push_back(column_text(q.getColumn(0)));
    return out;
  }

  // A statement prepared once per connection, reset and unbound for each use.
  SQLite::Statement& prepared(const std::string& sql) {
    auto it = statements_.find(sql);
    if (it == statements_.end())
      it = statements_.emplace(sql, std::make_unique<SQLite::Statement>(db_, sql)).first;
    reset(*it->second);
    return *it->second;
  }
  // tryReset, not reset: sqlite3_reset returns the error of the statement's last step, and a
  // statement that failed in a rolled-back transaction must be reusable, not rethrow it.
  static void reset(SQLite::Statement& q) {
    q.tryReset();
    q.clearBindings();
  }

  // Runs `body` in one write transaction (BEGIN IMMEDIATE: the write lock is taken up front,
  // waiting up to the busy timeout, so two writers never deadlock upgrading a read lock); rolls
  // back and raises StoreError on any failure.
  template <class Body>
  auto write(const std::string& what, Body body) -> decltype(body()) {
    try {
      SQLite::Transaction tx(db_, SQLite::TransactionBehavior::IMMEDIATE);
      auto result = body();
      tx.commit();
      return result;
    } catch (const SQLite::Exception& e) {
      throw StoreError(url() + ": " + what + ": " + e.what());
    }
  }

  // Switching a database still in rollback-journal mode (a fresh file) to WAL needs an
  // exclusive lock, and SQLite answers SQLITE_BUSY at once, without calling the busy handler,
  // while another connection holds a write transaction on it: so when several workers create
  // one store at once, all but one failed with "database is locked" in well under a
  // millisecond. Retried here up to the busy timeout [ms], as the busy handler would. A store
  // already in WAL mode (the mode is kept in the file) answers at once.
  void use_wal(int busy_timeout_ms) {
    const auto deadline =
        std::chrono::steady_clock::now() + std::chrono::milliseconds(busy_timeout_ms);
    for (;;) {
      try {
        db_.exec("PRAGMA journal_mode = WAL");
        return;
      } catch (const SQLite::Exception& e) {
        if ((e.getErrorCode() & 0xff) != SQLITE_BUSY ||
            std::chrono::steady_clock::now() >= deadline)
          throw;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }

  void migrate(int target) {
    const int latest = latest_schema_version();
    write("migrate the schema", [&] {
      db_.exec("CREATE TABLE IF NOT EXISTS schema_version (version INTEGER NOT NULL)");
      int version = schema_version();
      if (version > latest)
        throw StoreError(url() + ": schema version " + std::to_string(version) +
                         " is newer than this apsis reads (" + std::to_string(latest) +
                         "): use a newer apsis");
      for (int v = version + 1; v <= target; ++v) {
        for (const auto& statement : migration_statements(v, Dialect::sqlite)) db_.exec(statement);
        auto& q = prepared("INSERT INTO schema_version (version) VALUES (?)");
        q.bind(1, v);
        q.exec();
      }
      return 0;
    });
    statements_.clear();  // the schema changed: statements prepared before are stale
  }

  std::string file_;
  SQLite::Database db_;
  std::unordered_map<std::string, std::unique_ptr<SQLite::Statement>> statements_;
};

}  // namespace

std::unique_ptr<Store> open_sqlite_store(const std::string& file, const StoreOptions& options) {
  try {
    return std::make_unique<SqliteStore>(file, options);
  } catch (const SQLite::Exception& e) {
    // A file that cannot be opened or is not a database is a bad --db (exit 2), not an
    // internal failure.
    const int code = e.getErrorCode();
    if (code == SQLITE_CANTOPEN || code == SQLITE_NOTADB || code == SQLITE_PERM ||
        code == SQLITE_READONLY)
      throw InputError("", 0, "--db", "'sqlite:" + file + "': cannot open the store: " + e.what());
    throw StoreError("sqlite:" + file + ": cannot open the store: " + e.what());
  }
}

}  // namespace apsis::store

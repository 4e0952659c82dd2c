// store/postgres_store.cpp: Store on PostgreSQL through libpqxx 6.4 (Debian's libpqxx-dev).
// Free text goes in and out of BYTEA columns as binary parameters (pqxx::binarystring), so any
// bytes survive; keys are TEXT parameters; nothing is ever spliced into SQL text.
#include "store/postgres_store.h"

#include <pqxx/pqxx>
#include <thread>

#include "compute/core/input_error.h"
#include "store/record_checks.h"
#include "store/schema.h"
#include "store/sha256.h"

namespace apsis::store {

std::string redact_url(const std::string& url) {
  const auto scheme_end = url.find("://");
  const auto at = url.find('@');
  if (scheme_end == std::string::npos || at == std::string::npos || at < scheme_end) return url;
  const auto colon = url.find(':', scheme_end + 3);
  if (colon == std::string::npos || colon > at) return url;
  return url.substr(0, colon + 1) + "***" + url.substr(at);
}

namespace {

// libpq's messages end with a newline (sometimes two lines): one line for ours.
std::string trimmed(std::string text) {
  for (char& c : text)
    if (c == '\n') c = ' ';
  while (!text.empty() && text.back() == ' ') text.pop_back();
  return text;
}

pqxx::binarystring bytes(const std::string& s) {
  return pqxx::binarystring(static_cast<const void*>(s.data()), s.size());
}
std::string column_bytes(const pqxx::field& f) {
  return f.is_null() ? std::string() : pqxx::binarystring(f).str();
}
std::string column_text(const pqxx::field& f) { return f.is_null() ? std::string() : f.c_str(); }
std::int64_t column_int(const pqxx::field& f) { return f.is_null() ? 0 : f.as<std::int64_t>(); }

// A bound parameter that is NULL when empty (an unset foreign key).
struct NullableText {
  std::string text;
  const char* param() const { return text.empty() ? nullptr : text.c_str(); }
};
NullableText nullable(const std::string& s) { return {s}; }
NullableText nullable(std::int64_t id) { return {id == 0 ? std::string() : std::to_string(id)}; }

// Advisory lock keys: 64 bits of SHA-256 of a name, so apsis's locks never meet another
// program's small integers by chance.
std::int64_t lock_key(const std::string& name) {
  const std::string hex = sha256_hex("apsis store lock: " + name).substr(0, 16);
  return static_cast<std::int64_t>(std::stoull(hex, nullptr, 16));
}

class AdvisoryRunLock : public RunLock {
 public:
  AdvisoryRunLock(std::unique_ptr<pqxx::connection> c, std::int64_t key)
      : connection_(std::move(c)), key_(key) {}
  ~AdvisoryRunLock() override {
    try {
      pqxx::nontransaction n(*connection_);
      n.exec_params("SELECT pg_advisory_unlock($1)", key_);
    } catch (...) {
      // Closing the connection below releases the lock anyway.
    }
  }

 private:
  std::unique_ptr<pqxx::connection> connection_;
  std::int64_t key_;
};

const std::string cdm_select =
    "SELECT content_hash, path, originator, message_id, creation_date, parse_status, error, "
    "event_id, run_id, content FROM cdm_files";
const std::string event_select =
    "SELECT event_id, primary_designator, secondary_designator, tca, tca_window_start, "
    "tca_window_end, first_seen, last_seen FROM events";
const std::string decision_select =
    "SELECT d.decision_id, d.event_id, j.decision_json, d.verdict, d.pc, d.method, "
    "d.computed_at, d.run_id, d.summary_row FROM decisions d JOIN decision_documents j ON "
    "j.decision_id = d.decision_id";
const std::string run_select =
    "SELECT run_id, label, started_at, completed, completed_at FROM runs";

CdmRecord read_cdm(const pqxx::row& r) {
  CdmRecord c;
  c.content_hash = column_text(r[0]);
  c.path = column_bytes(r[1]);
  c.originator = column_bytes(r[2]);
  c.message_id = column_bytes(r[3]);
  c.creation_date = column_text(r[4]);
  c.parse_status = column_text(r[5]);
  c.error = column_bytes(r[6]);
  c.event_id = column_text(r[7]);
  c.run_id = column_int(r[8]);
  c.content = column_bytes(r[9]);
  return c;
}
EventRecord read_event(const pqxx::row& r, int at) {
  EventRecord e;
  e.event_id = column_text(r[at]);
  e.primary = column_bytes(r[at + 1]);
  e.secondary = column_bytes(r[at + 2]);
  e.tca = column_text(r[at + 3]);
  e.tca_window_start = column_text(r[at + 4]);
  e.tca_window_end = column_text(r[at + 5]);
  e.first_seen = column_text(r[at + 6]);
  e.last_seen = column_text(r[at + 7]);
  return e;
}
DecisionRecord read_decision(const pqxx::row& r, int at) {
  DecisionRecord d;
  d.decision_id = column_int(r[at]);
  d.event_id = column_text(r[at + 1]);
  d.decision_json = column_bytes(r[at + 2]);
  d.verdict = column_text(r[at + 3]);
  d.pc = r[at + 4].as<double>();
  d.method = column_text(r[at + 5]);
  d.computed_at = column_text(r[at + 6]);
  d.run_id = column_int(r[at + 7]);
  d.summary_row = column_bytes(r[at + 8]);
  return d;
}
RunRecord read_run(const pqxx::row& r) {
  RunRecord run;
  run.run_id = column_int(r[0]);
  run.label = column_bytes(r[1]);
  run.started_at = column_text(r[2]);
  run.completed = column_int(r[3]) != 0;
  run.completed_at = column_text(r[4]);
  return run;
}

// CDM rows per multi-row INSERT (10 parameters a row; PostgreSQL allows 65,535 a statement).
constexpr std::size_t cdm_rows_per_insert = 100;

class PostgresStore : public Store {
 public:
  PostgresStore(const std::string& url, const StoreOptions& options) : url_(url), connection_(url) {
    migrate(options.target_version == 0 ? latest_schema_version() : options.target_version);
    prepare_statements();
  }

  std::string url() const override { return redact_url(url_); }

  int schema_version() override {
    return read("read the schema version", [&](pqxx::transaction_base& t) {
      return t.exec("SELECT COALESCE(MAX(version), 0) FROM schema_version")[0][0].as<int>();
    });
  }

  bool has_cdm(const std::string& hash) override {
    return read("look a CDM up", [&](pqxx::transaction_base& t) {
      return !t.exec_prepared("has_cdm", hash).empty();
    });
  }

  std::set<std::string> known_cdm_hashes() override {
    return read("list the CDM hashes", [&](pqxx::transaction_base& t) {
      std::set<std::string> out;
      for (const auto& r : t.exec("SELECT content_hash FROM cdm_files"))
        out.insert(column_text(r[0]));
      return out;
    });
  }

  bool record_cdm(const CdmRecord& cdm) override { return record_cdms({cdm}) == 1; }

  int record_cdms(const std::vector<CdmRecord>& cdms) override {
    return write("record CDM files", [&](pqxx::work& w) {
      int inserted = 0;
      // Full chunks as one multi-row INSERT each: one round trip per chunk instead of per row
      // (a row at a time was 1.65 s for 10,000 on a unix socket).
      std::size_t next = 0;
      for (; next + cdm_rows_per_insert <= cdms.size(); next += cdm_rows_per_insert)
        inserted += record_cdm_chunk(w, cdms, next);
      for (; next < cdms.size(); ++next) {
        const auto& c = cdms[next];
        const auto event = nullable(c.event_id);
        const auto run = nullable(c.run_id);
        // content: NULL when not kept (a binarystring parameter is never NULL).
        const auto r =
            c.content.empty()
                ? w.exec_prepared("record_cdm", c.content_hash, bytes(c.path), bytes(c.originator),
                                  bytes(c.message_id), c.creation_date, c.parse_status,
                                  bytes(c.error), event.param(), run.param(), nullptr)
                : w.exec_prepared("record_cdm", c.content_hash, bytes(c.path), bytes(c.originator),
                                  bytes(c.message_id), c.creation_date, c.parse_status,
                                  bytes(c.error), event.param(), run.param(), bytes(c.content));
        inserted += static_cast<int>(r.affected_rows());
      }
      return inserted;
    });
  }

  // Rows [first, first + cdm_rows_per_insert) in one statement. Parameters are all text here
  // (a dynamic parameter list has one type): the bytes go as hex and the statement decodes
  // them, so they are still data, never SQL.
  int record_cdm_chunk(pqxx::work& w, const std::vector<CdmRecord>& cdms, std::size_t first) {
    std::vector<std::string> values;
    std::vector<bool> is_null;
    values.reserve(10 * cdm_rows_per_insert);
    const auto add = [&](std::string v, bool null = false) {
      values.push_back(std::move(v));
      is_null.push_back(null);
    };
    for (std::size_t i = first; i < first + cdm_rows_per_insert; ++i) {
      const auto& c = cdms[i];
      add(c.content_hash);
      add(to_hex(c.path));
      add(to_hex(c.originator));
      add(to_hex(c.message_id));
      add(c.creation_date);
      add(c.parse_status);
      add(to_hex(c.error));
      add(c.event_id, c.event_id.empty());
      add(std::to_string(c.run_id), c.run_id == 0);
      add(to_hex(c.content), c.content.empty());
    }
    std::vector<const char*> params;
    params.reserve(values.size());
    for (std::size_t k = 0; k < values.size(); ++k)
      params.push_back(is_null[k] ? nullptr : values[k].c_str());
    return static_cast<int>(
        w.exec_prepared("record_cdm_chunk", pqxx::prepare::make_dynamic_params(params))
            .affected_rows());
  }

  static std::string to_hex(const std::string& bytes) {
    static const char* digits = "0123456789abcdef";
    std::string out;
    out.reserve(2 * bytes.size());
    for (unsigned char c : bytes) {
      out.push_back(digits[c >> 4]);
      out.push_back(digits[c & 15]);
    }
    return out;
  }

  static std::string record_cdm_chunk_sql() {
    std::string sql =
        "INSERT INTO cdm_files (content_hash, path, originator, message_id, creation_date, "
        "parse_status, error, event_id, run_id, content) VALUES ";
    for (std::size_t row = 0; row < cdm_rows_per_insert; ++row) {
      const auto p = [&](int column) { return "$" + std::to_string(row * 10 + column); };
      sql += (row ? ", (" : "(") + p(1) + ", decode(" + p(2) + ", 'hex'), decode(" + p(3) +
             ", 'hex'), decode(" + p(4) + ", 'hex'), " + p(5) + ", " + p(6) + ", decode(" + p(7) +
             ", 'hex'), " + p(8) + ", " + p(9) + "::bigint, decode(" + p(10) + ", 'hex'))";
    }
    return sql + " ON CONFLICT (content_hash) DO NOTHING";
  }

  std::optional<CdmRecord> cdm(const std::string& hash) override {
    return read("read a CDM", [&](pqxx::transaction_base& t) -> std::optional<CdmRecord> {
      const auto r = t.exec_prepared("cdm", hash);
      if (r.empty()) return std::nullopt;
      return read_cdm(r[0]);
    });
  }

  void set_cdm_event(const std::string& hash, const std::string& event_id) override {
    write("attach a CDM to its event", [&](pqxx::work& w) {
      if (w.exec_prepared("set_cdm_event", event_id, hash).affected_rows() != 1)
        throw StoreError(url() + ": no CDM with hash " + hash);
      return 0;
    });
  }

  std::vector<CdmRecord> cdms_of_event(const std::string& event_id) override {
    return read("read the CDMs of an event", [&](pqxx::transaction_base& t) {
      std::vector<CdmRecord> out;
      for (const auto& r : t.exec_prepared("cdms_of_event", event_id)) out.push_back(read_cdm(r));
      return out;
    });
  }

  std::vector<CdmRecord> bad_cdms() override {
    return read("list the bad CDMs", [&](pqxx::transaction_base& t) {
      std::vector<CdmRecord> out;
      for (const auto& r : t.exec_prepared("bad_cdms")) out.push_back(read_cdm(r));
      return out;
    });
  }

  void upsert_event(const EventRecord& e) override {
    write("store an event", [&](pqxx::work& w) {
      w.exec_prepared("upsert_event", e.event_id, bytes(e.primary), bytes(e.secondary), e.tca,
                      e.tca_window_start, e.tca_window_end, e.first_seen, e.last_seen);
      return 0;
    });
  }

  std::optional<EventRecord> event(const std::string& event_id) override {
    return read("read an event", [&](pqxx::transaction_base& t) -> std::optional<EventRecord> {
      const auto r = t.exec_prepared("event", event_id);
      if (r.empty()) return std::nullopt;
      return read_event(r[0], 0);
    });
  }

  std::vector<EventRecord> events_of_pair(const std::string& primary,
                                          const std::string& secondary) override {
    return read("read the events of a pair", [&](pqxx::transaction_base& t) {
      std::vector<EventRecord> out;
      for (const auto& r : t.exec_prepared("events_of_pair", bytes(primary), bytes(secondary)))
        out.push_back(read_event(r, 0));
      return out;
    });
  }

  std::int64_t commit_event_decision(const DecisionRecord& d,
                                     const std::vector<OutputRecord>& outputs) override {
    require_finite_pc(d, url());
    return write("commit the decision of event " + d.event_id, [&](pqxx::work& w) {
      const auto run = nullable(d.run_id);
      // summary_row: NULL when not kept (a binarystring parameter is never NULL).
      const auto id =
          (d.summary_row.empty()
               ? w.exec_prepared1("insert_decision", d.event_id, d.verdict, d.pc, d.method,
                                  d.computed_at, run.param(), nullptr)
               : w.exec_prepared1("insert_decision", d.event_id, d.verdict, d.pc, d.method,
                                  d.computed_at, run.param(), bytes(d.summary_row)))[0]
              .as<std::int64_t>();
      w.exec_prepared("insert_decision_document", id, bytes(d.decision_json));
      for (const auto& h : d.cdm_hashes) w.exec_prepared("link_decision_cdm", id, h);
      for (const auto& o : outputs)
        w.exec_prepared("upsert_output", o.event_id, o.kind, bytes(o.path), o.sha256, id);
      return id;
    });
  }

  std::optional<DecisionRecord> latest_decision(const std::string& event_id) override {
    return read_snapshot("read the latest decision",
                         [&](pqxx::transaction_base& t) -> std::optional<DecisionRecord> {
                           const auto r = t.exec_prepared("latest_decision", event_id);
                           if (r.empty()) return std::nullopt;
                           auto d = read_decision(r[0], 0);
                           d.cdm_hashes = hashes_of_decision(t, d.decision_id);
                           return d;
                         });
  }

  std::vector<DecisionRecord> decisions_of_event(const std::string& event_id) override {
    return read_snapshot("read the decisions of an event", [&](pqxx::transaction_base& t) {
      std::vector<DecisionRecord> out;
      for (const auto& r : t.exec_prepared("decisions_of_event", event_id)) {
        out.push_back(read_decision(r, 0));
        out.back().cdm_hashes = hashes_of_decision(t, out.back().decision_id);
      }
      return out;
    });
  }

  std::vector<OutputRecord> outputs_of_event(const std::string& event_id) override {
    return read("read the outputs of an event", [&](pqxx::transaction_base& t) {
      std::vector<OutputRecord> out;
      for (const auto& r : t.exec_prepared("outputs_of_event", event_id))
        out.push_back({column_text(r[0]), column_text(r[1]), column_bytes(r[2]), column_text(r[3]),
                       column_int(r[4])});
      return out;
    });
  }

  std::vector<EventSummary> events_with_latest_decision() override { return event_listing(true); }
  std::vector<EventSummary> events_with_latest_verdict() override { return event_listing(false); }

  std::vector<EventSummary> event_listing(bool with_json) {
    return read_snapshot("list the events", [&](pqxx::transaction_base& t) {
      std::vector<EventSummary> out;
      for (const auto& r : t.exec_prepared(with_json ? "events_with_latest_decision"
                                                     : "events_with_latest_verdict")) {
        EventSummary s;
        s.event = read_event(r, 0);
        s.cdm_count = r[8].as<int>();
        if (!r[9].is_null()) {
          s.latest = read_decision(r, 9);
          s.latest->cdm_hashes = hashes_of_decision(t, s.latest->decision_id);
        }
        out.push_back(std::move(s));
      }
      return out;
    });
  }

  std::map<std::string, std::string> verdicts_as_of_run(std::int64_t run_id) override {
    return read("read the verdicts of a run", [&](pqxx::transaction_base& t) {
      std::map<std::string, std::string> out;
      for (const auto& r : t.exec_prepared("verdicts_as_of_run", run_id))
        out[column_text(r[0])] = column_text(r[1]);
      return out;
    });
  }

  std::int64_t begin_run(const std::string& label, const std::string& started_at) override {
    return write("begin a run", [&](pqxx::work& w) {
      return w.exec_prepared1("begin_run", bytes(label), started_at)[0].as<std::int64_t>();
    });
  }

  void complete_run(std::int64_t run_id, const std::string& completed_at) override {
    write("complete a run", [&](pqxx::work& w) {
      if (w.exec_prepared("complete_run", completed_at, run_id).affected_rows() != 1)
        throw StoreError(url() + ": no run " + std::to_string(run_id));
      return 0;
    });
  }

  std::optional<RunRecord> run(std::int64_t run_id) override {
    return read("read a run", [&](pqxx::transaction_base& t) -> std::optional<RunRecord> {
      const auto r = t.exec_prepared("run", run_id);
      if (r.empty()) return std::nullopt;
      return read_run(r[0]);
    });
  }

  std::optional<RunRecord> last_completed_run(std::int64_t before_run_id) override {
    return read("read the last completed run",
                [&](pqxx::transaction_base& t) -> std::optional<RunRecord> {
                  const auto r = t.exec_prepared("last_completed_run", before_run_id);
                  if (r.empty()) return std::nullopt;
                  return read_run(r[0]);
                });
  }

  std::unique_ptr<RunLock> lock_run(const std::string& scope,
                                    std::chrono::milliseconds timeout) override {
    const std::int64_t key = lock_key("run " + scope);
    try {
      auto c = std::make_unique<pqxx::connection>(url_);
      const auto deadline = std::chrono::steady_clock::now() + timeout;
      for (;;) {
        {
          pqxx::nontransaction n(*c);
          if (n.exec_params("SELECT pg_try_advisory_lock($1)", key)[0][0].as<bool>())
            return std::make_unique<AdvisoryRunLock>(std::move(c), key);
        }
        if (std::chrono::steady_clock::now() >= deadline) break;
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
      }
      // Who holds it: a bigint advisory key shows in pg_locks as classid (high 32 bits) and
      // objid (low 32 bits) with objsubid 1.
      std::string who = "another session";
      {
        pqxx::nontransaction n(*c);
        const auto r = n.exec_params(
            "SELECT a.pid, COALESCE(a.application_name, ''), COALESCE(host(a.client_addr), "
            "'local socket') FROM pg_locks l JOIN pg_stat_activity a ON a.pid = l.pid WHERE "
            "l.locktype = 'advisory' AND l.granted AND l.objsubid = 1 AND l.classid::bigint = "
            "(($1::bigint >> 32) & 4294967295) AND l.objid::bigint = ($1::bigint & 4294967295)",
            key);
        if (!r.empty())
          who = "server backend pid " + column_text(r[0][0]) + ", client " + column_text(r[0][2]);
      }
      throw StoreBusy(url() + ": another run holds the run lock '" + scope + "' (" + who +
                      "); waited " + std::to_string(timeout.count()) +
                      " ms. Wait for it to finish, or run another shard.");
    } catch (const pqxx::failure& e) {
      throw StoreError(url() + ": run lock '" + scope + "': " + e.what());
    }
  }

 private:
  std::vector<std::string> hashes_of_decision(pqxx::transaction_base& t, std::int64_t id) {
    std::vector<std::string> out;
    for (const auto& r : t.exec_prepared("hashes_of_decision", id))
      out.push_back(column_text(r[0]));
    return out;
  }

  // One write transaction; on any failure it is rolled back (pqxx::work's destructor) and
  // StoreError names the store and what was being done.
  template <class Body>
  auto write(const std::string& what, Body body) -> decltype(body(std::declval<pqxx::work&>())) {
    try {
      pqxx::work w(connection_);
      auto result = body(w);
      w.commit();
      return result;
    } catch (const pqxx::failure& e) {
      throw StoreError(url() + ": " + what + ": " + e.what());
    }
  }
  // A read of one statement: no transaction around it (one round trip, as has_cdm is called
  // once per inbox file).
  template <class Body>
  auto read(const std::string& what, Body body)
      -> decltype(body(std::declval<pqxx::transaction_base&>())) {
    try {
      pqxx::nontransaction t(connection_);
      return body(t);
    } catch (const pqxx::failure& e) {
      throw StoreError(url() + ": " + what + ": " + e.what());
    }
  }
  // A read of several statements that must agree (decisions and their CDM links): one snapshot
  // (REPEATABLE READ, read only).
  template <class Body>
  auto read_snapshot(const std::string& what, Body body)
      -> decltype(body(std::declval<pqxx::transaction_base&>())) {
    try {
      pqxx::transaction<pqxx::repeatable_read, pqxx::read_only> t(connection_);
      auto result = body(t);
      t.commit();
      return result;
    } catch (const pqxx::failure& e) {
      throw StoreError(url() + ": " + what + ": " + e.what());
    }
  }

  void migrate(int target) {
    const int latest = latest_schema_version();
    write("migrate the schema", [&](pqxx::work& w) {
      // Held to the end of this transaction: two workers opening a fresh store at once
      // migrate one after the other, and the second finds nothing to do.
      w.exec_params("SELECT pg_advisory_xact_lock($1)", lock_key("migrate"));
      w.exec("CREATE TABLE IF NOT EXISTS schema_version (version INTEGER NOT NULL)");
      const int version =
          w.exec("SELECT COALESCE(MAX(version), 0) FROM schema_version")[0][0].as<int>();
      if (version > latest)
        throw StoreError(url() + ": schema version " + std::to_string(version) +
                         " is newer than this apsis reads (" + std::to_string(latest) +
                         "): use a newer apsis");
      for (int v = version + 1; v <= target; ++v) {
        for (const auto& statement : migration_statements(v, Dialect::postgresql))
          w.exec(statement);
        w.exec_params("INSERT INTO schema_version (version) VALUES ($1)", v);
      }
      return 0;
    });
  }

  void prepare_statements() {
    auto& c = connection_;
    c.prepare("has_cdm", "SELECT 1 FROM cdm_files WHERE content_hash = $1");
    c.prepare(
        "record_cdm",
        "INSERT INTO cdm_files (content_hash, path, originator, message_id, creation_date, "
        "parse_status, error, event_id, run_id, content) VALUES ($1, $2, $3, $4, $5, $6, $7, $8, "
        "$9, $10)"
        " ON CONFLICT (content_hash) DO NOTHING");
    c.prepare("record_cdm_chunk", record_cdm_chunk_sql());
    c.prepare("cdm", cdm_select + " WHERE content_hash = $1");
    c.prepare("set_cdm_event", "UPDATE cdm_files SET event_id = $1 WHERE content_hash = $2");
    c.prepare("cdms_of_event", cdm_select +
                                   " WHERE event_id = $1 AND parse_status = 'ok'"
                                   " ORDER BY creation_date, content_hash");
    c.prepare("bad_cdms", cdm_select + " WHERE parse_status = 'bad' ORDER BY path, content_hash");
    c.prepare("upsert_event",
              "INSERT INTO events (event_id, primary_designator, secondary_designator, tca, "
              "tca_window_start, tca_window_end, first_seen, last_seen) VALUES ($1, $2, $3, $4, "
              "$5, $6, $7, $8) ON CONFLICT (event_id) DO UPDATE SET primary_designator = "
              "excluded.primary_designator, secondary_designator = excluded.secondary_designator,"
              " tca = excluded.tca, tca_window_start = excluded.tca_window_start, tca_window_end "
              "= excluded.tca_window_end, first_seen = excluded.first_seen, last_seen = "
              "excluded.last_seen");
    c.prepare("event", event_select + " WHERE event_id = $1");
    c.prepare("events_of_pair", event_select +
                                    " WHERE primary_designator = $1 AND secondary_designator = "
                                    "$2 ORDER BY tca, event_id");
    c.prepare("insert_decision",
              "INSERT INTO decisions (event_id, verdict, pc, method, computed_at, run_id, "
              "summary_row) VALUES ($1, $2, $3, $4, $5, $6, $7) RETURNING decision_id");
    c.prepare("insert_decision_document",
              "INSERT INTO decision_documents (decision_id, decision_json) VALUES ($1, $2)");
    c.prepare("link_decision_cdm",
              "INSERT INTO decision_cdms (decision_id, content_hash) VALUES ($1, $2)");
    c.prepare("upsert_output",
              "INSERT INTO outputs (event_id, kind, path, sha256, decision_id) VALUES ($1, $2, "
              "$3, $4, $5) ON CONFLICT (event_id, kind) DO UPDATE SET path = excluded.path, "
              "sha256 = excluded.sha256, decision_id = excluded.decision_id");
    c.prepare("latest_decision",
              decision_select + " WHERE d.event_id = $1 ORDER BY d.decision_id DESC LIMIT 1");
    c.prepare("decisions_of_event",
              decision_select + " WHERE d.event_id = $1 ORDER BY d.decision_id");
    c.prepare("hashes_of_decision",
              "SELECT content_hash FROM decision_cdms WHERE decision_id = $1 ORDER BY "
              "content_hash");
    c.prepare("outputs_of_event",
              "SELECT event_id, kind, path, sha256, decision_id FROM outputs WHERE event_id = $1 "
              "ORDER BY kind");
    for (const bool with_json : {true, false}) {
      c.prepare(with_json ? "events_with_latest_decision" : "events_with_latest_verdict",
                std::string("SELECT e.event_id, e.primary_designator, e.secondary_designator, "
                            "e.tca, e.tca_window_start, e.tca_window_end, e.first_seen, "
                            "e.last_seen, (SELECT COUNT(*) FROM cdm_files c WHERE c.event_id = "
                            "e.event_id AND c.parse_status = 'ok'), d.decision_id, d.event_id, ") +
                    (with_json ? "(SELECT j.decision_json FROM decision_documents j WHERE "
                                 "j.decision_id = d.decision_id)"
                               : "NULL") +
                    ", d.verdict, d.pc, d.method, d.computed_at, d.run_id, d.summary_row FROM "
                    "events e LEFT JOIN "
                    "decisions d ON d.decision_id = (SELECT MAX(decision_id) FROM decisions x "
                    "WHERE x.event_id = e.event_id) ORDER BY e.event_id");
    }
    c.prepare("verdicts_as_of_run",
              "SELECT d.event_id, d.verdict FROM decisions d WHERE d.decision_id = (SELECT "
              "MAX(x.decision_id) FROM decisions x WHERE x.event_id = d.event_id AND x.run_id IS "
              "NOT NULL AND x.run_id <= $1)");
    c.prepare("begin_run", "INSERT INTO runs (label, started_at) VALUES ($1, $2) RETURNING run_id");
    c.prepare("complete_run", "UPDATE runs SET completed = 1, completed_at = $1 WHERE run_id = $2");
    c.prepare("run", run_select + " WHERE run_id = $1");
    c.prepare("last_completed_run", run_select +
                                        " WHERE completed = 1 AND ($1 = 0 OR run_id < $1) ORDER "
                                        "BY run_id DESC LIMIT 1");
  }

  std::string url_;
  pqxx::connection connection_;
};

}  // namespace

std::unique_ptr<Store> open_postgres_store(const std::string& url, const StoreOptions& options) {
  try {
    return std::make_unique<PostgresStore>(url, options);
  } catch (const pqxx::broken_connection& e) {
    // No server there (refused, unknown host, wrong credentials): the URL given is what is
    // wrong for this run, a bad invocation like a missing SQLite folder (exit 2), not a failure
    // of the store.
    throw InputError(
        "", 0, "--db",
        "'" + redact_url(url) + "': cannot connect to the PostgreSQL server: " + trimmed(e.what()));
  } catch (const pqxx::failure& e) {
    throw StoreError(redact_url(url) + ": cannot open the store: " + e.what());
  }
}

}  // namespace apsis::store

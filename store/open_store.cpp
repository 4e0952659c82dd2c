// store/open_store.cpp: the URL of a store to its backend.
#include <mutex>

#include "compute/core/input_error.h"
#include "store/sqlite_store.h"
#include "store/store.h"
#ifdef APSIS_HAVE_PQXX
#include "store/postgres_store.h"
#endif

namespace apsis::store {

bool have_postgresql() {
#ifdef APSIS_HAVE_PQXX
  return true;
#else
  return false;
#endif
}

namespace {

// One connection serves one call at a time (a SQLite connection's prepared statements, a
// libpqxx connection): the store open_store returns serializes every call with a mutex, so the
// threads of `--jobs N` may share it. Threads that want to write in parallel open a store each.
class SerializedStore : public Store {
 public:
  explicit SerializedStore(std::unique_ptr<Store> inner) : inner_(std::move(inner)) {}

  std::string url() const override { return inner_->url(); }
  int schema_version() override {
    std::lock_guard<std::mutex> hold(mutex_);
    return inner_->schema_version();
  }
  bool has_cdm(const std::string& content_hash) override {
    std::lock_guard<std::mutex> hold(mutex_);
    return inner_->has_cdm(content_hash);
  }
  std::set<std::string> known_cdm_hashes() override {
    std::lock_guard<std::mutex> hold(mutex_);
    return inner_->known_cdm_hashes();
  }
  bool record_cdm(const CdmRecord& cdm) override {
    std::lock_guard<std::mutex> hold(mutex_);
    return inner_->record_cdm(cdm);
  }
  int record_cdms(const std::vector<CdmRecord>& cdms) override {
    std::lock_guard<std::mutex> hold(mutex_);
    return inner_->record_cdms(cdms);
  }
  std::optional<CdmRecord> cdm(const std::string& content_hash) override {
    std::lock_guard<std::mutex> hold(mutex_);
    return inner_->cdm(content_hash);
  }
  void set_cdm_event(const std::string& content_hash, const std::string& event_id) override {
    std::lock_guard<std::mutex> hold(mutex_);
    return inner_->set_cdm_event(content_hash, event_id);
  }
  std::vector<CdmRecord> cdms_of_event(const std::string& event_id) override {
    std::lock_guard<std::mutex> hold(mutex_);
    return inner_->cdms_of_event(event_id);
  }
  std::vector<CdmRecord> bad_cdms() override {
    std::lock_guard<std::mutex> hold(mutex_);
    return inner_->bad_cdms();
  }
  void upsert_event(const EventRecord& event) override {
    std::lock_guard<std::mutex> hold(mutex_);
    return inner_->upsert_event(event);
  }
  std::optional<EventRecord> event(const std::string& event_id) override {
    std::lock_guard<std::mutex> hold(mutex_);
    return inner_->event(event_id);
  }
  std::vector<EventRecord> events_of_pair(const std::string& primary,
                                          const std::string& secondary) override {
    std::lock_guard<std::mutex> hold(mutex_);
    return inner_->events_of_pair(primary, secondary);
  }
  std::int64_t commit_event_decision(const DecisionRecord& decision,
                                     const std::vector<OutputRecord>& outputs) override {
    std::lock_guard<std::mutex> hold(mutex_);
    return inner_->commit_event_decision(decision, outputs);
  }
  std::optional<DecisionRecord> latest_decision(const std::string& event_id) override {
    std::lock_guard<std::mutex> hold(mutex_);
    return inner_->latest_decision(event_id);
  }
  std::vector<DecisionRecord> decisions_of_event(const std::string& event_id) override {
    std::lock_guard<std::mutex> hold(mutex_);
    return inner_->decisions_of_event(event_id);
  }
  std::vector<OutputRecord> outputs_of_event(const std::string& event_id) override {
    std::lock_guard<std::mutex> hold(mutex_);
    return inner_->outputs_of_event(event_id);
  }
  std::vector<EventSummary> events_with_latest_decision() override {
    std::lock_guard<std::mutex> hold(mutex_);
    return inner_->events_with_latest_decision();
  }
  std::vector<EventSummary> events_with_latest_verdict() override {
    std::lock_guard<std::mutex> hold(mutex_);
    return inner_->events_with_latest_verdict();
  }
  std::map<std::string, std::string> verdicts_as_of_run(std::int64_t run_id) override {
    std::lock_guard<std::mutex> hold(mutex_);
    return inner_->verdicts_as_of_run(run_id);
  }
  std::int64_t begin_run(const std::string& label, const std::string& started_at) override {
    std::lock_guard<std::mutex> hold(mutex_);
    return inner_->begin_run(label, started_at);
  }
  void complete_run(std::int64_t run_id, const std::string& completed_at) override {
    std::lock_guard<std::mutex> hold(mutex_);
    return inner_->complete_run(run_id, completed_at);
  }
  std::optional<RunRecord> run(std::int64_t run_id) override {
    std::lock_guard<std::mutex> hold(mutex_);
    return inner_->run(run_id);
  }
  std::optional<RunRecord> last_completed_run(std::int64_t before_run_id) override {
    std::lock_guard<std::mutex> hold(mutex_);
    return inner_->last_completed_run(before_run_id);
  }
  // Not serialized: the lock has its own file or connection, and a wait for it must not stop
  // the other threads' work.
  std::unique_ptr<RunLock> lock_run(const std::string& scope,
                                    std::chrono::milliseconds timeout) override {
    return inner_->lock_run(scope, timeout);
  }

 private:
  std::unique_ptr<Store> inner_;
  std::mutex mutex_;
};

std::unique_ptr<Store> open_backend(const std::string& url, const StoreOptions& options) {
  if (url.rfind("sqlite:", 0) == 0) {
    const std::string file = url.substr(7);
    if (file.empty()) throw InputError("", 0, "--db", "'" + url + "': sqlite: needs a file name");
    return open_sqlite_store(file, options);
  }
  if (url.rfind("postgresql://", 0) == 0 || url.rfind("postgres://", 0) == 0) {
#ifdef APSIS_HAVE_PQXX
    return open_postgres_store(url, options);
#else
    throw InputError("", 0, "--db",
                     "'" + url + "': this apsis was built without PostgreSQL (libpqxx-dev)");
#endif
  }
  throw InputError("", 0, "--db",
                   "'" + url + "': not a store URL (use sqlite:FILE or postgresql://...)");
}

}  // namespace

std::unique_ptr<Store> open_store(const std::string& url, const StoreOptions& options) {
  return std::make_unique<SerializedStore>(open_backend(url, options));
}

}  // namespace apsis::store

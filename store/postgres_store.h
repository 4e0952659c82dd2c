// store/postgres_store.h: the team backend: a PostgreSQL database through libpqxx.
#pragma once
#include <memory>
#include <string>

#include "store/store.h"

namespace apsis::store {

// Connects to `url` (a libpq URI: postgresql://[user[:password]@]host[:port]/dbname[?...]; a
// unix socket folder as ?host=/path), migrates the schema under an advisory lock (two workers
// starting at once never both migrate) and prepares the statements. The run lock is a session
// advisory lock on a connection of its own, released by the server when the process dies.
std::unique_ptr<Store> open_postgres_store(const std::string& url, const StoreOptions& options);

// The URL with any password replaced by "***" (for messages and logs).
std::string redact_url(const std::string& url);

}  // namespace apsis::store

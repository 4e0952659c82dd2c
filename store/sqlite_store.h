// store/sqlite_store.h: the embedded backend: one database file in WAL mode.
#pragma once
#include <memory>
#include <string>

#include "store/store.h"

namespace apsis::store {

// Opens or creates the SQLite store in `file` (WAL journal, busy timeout, foreign keys on) and
// migrates it. The run lock is an flock(2) on "<file>.lock-<scope hash>" beside it.
std::unique_ptr<Store> open_sqlite_store(const std::string& file, const StoreOptions& options);

}  // namespace apsis::store

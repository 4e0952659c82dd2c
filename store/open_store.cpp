// store/open_store.cpp: the URL of a store to its backend.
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

std::unique_ptr<Store> open_store(const std::string& url, const StoreOptions& options) {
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

}  // namespace apsis::store

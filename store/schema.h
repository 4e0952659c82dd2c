// store/schema.h: the store's schema as numbered migrations, one text for both backends.
#pragma once
#include <string>
#include <vector>

namespace apsis::store {

enum class Dialect { sqlite, postgresql };

// The schema version this program writes and reads.
int latest_schema_version();

// The SQL statements that take a database from version `version - 1` to `version` (1 creates
// the tables), for the dialect. The migrations are written once with two placeholders, the only
// differences between the backends: {{serial}} (an auto-assigned 64-bit primary key) and
// {{bytes}} (a column kept as raw bytes: BLOB in SQLite, BYTEA in PostgreSQL, whose TEXT would
// refuse non-UTF-8 and NUL).
std::vector<std::string> migration_statements(int version, Dialect dialect);

}  // namespace apsis::store

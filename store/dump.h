// store/dump.h: a canonical text dump of a store's contents, to compare two stores (a run
// killed and rerun against a clean run; SQLite against PostgreSQL).
#pragma once
#include <string>

#include "store/store.h"

namespace apsis::store {

// Every event (by id) with its good CDMs, its decisions in order and its outputs, then the bad
// CDMs; one line a record, fields in a fixed order, bytes outside printable ASCII as \xHH, Pc
// with 17 significant digits, CDM contents and Decision JSON as their SHA-256. What depends on
// how the rows got there is left out: decision and run ids (PostgreSQL's identity values are
// used up by rolled-back transactions) and the runs themselves (a killed run leaves one).
std::string canonical_dump(Store& store);

}  // namespace apsis::store

# apsis_store: the nightly job's event store (SQLite, and PostgreSQL through libpqxx). Depends on
# apsis_compute only (for InputError); compute never depends on it.
find_package(SQLiteCpp REQUIRED)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
pkg_check_modules(PQXX IMPORTED_TARGET GLOBAL libpqxx)

add_library(apsis_store STATIC
  schema.cpp
  dump.cpp
  sha256.cpp
  sqlite_store.cpp
  open_store.cpp
)
target_include_directories(apsis_store PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(apsis_store PUBLIC apsis_compute PRIVATE SQLiteCpp OpenSSL::Crypto)
# PostgreSQL is optional only so that a machine without libpqxx-dev still builds the rest;
# scripts/setup installs it and the default build here has it.
if(PQXX_FOUND)
  target_sources(apsis_store PRIVATE postgres_store.cpp)
  target_link_libraries(apsis_store PRIVATE PkgConfig::PQXX)
  target_compile_definitions(apsis_store PRIVATE APSIS_HAVE_PQXX)
  set(APSIS_HAVE_PQXX ON PARENT_SCOPE)
else()
  message(WARNING "libpqxx not found: apsis_store is built without its PostgreSQL backend")
endif()

// tests/support/shared.h: where the tests find ../shared (read in place, never copied) and the
// project's own fixtures.
#pragma once
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

namespace apsis::test {

// The shared reference folder (APSIS_SHARED_DIR at configure time, or $APSIS_SHARED_DIR).
inline std::filesystem::path shared_dir() {
  if (const char* env = std::getenv("APSIS_SHARED_DIR")) return env;
  return APSIS_SHARED_DIR_DEFAULT;
}

inline bool have_shared() { return std::filesystem::exists(shared_dir() / "reference"); }

inline std::filesystem::path source_dir() { return APSIS_SOURCE_DIR; }
inline std::filesystem::path build_dir() { return APSIS_BUILD_DIR; }

inline nlohmann::json load_json(const std::filesystem::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

}  // namespace apsis::test

// Skips the test, saying why, when ../shared is absent.
#define APSIS_REQUIRE_SHARED()                                                               \
  do {                                                                                       \
    if (!apsis::test::have_shared()) {                                                       \
      GTEST_SKIP() << "shared reference material not found at " << apsis::test::shared_dir() \
                   << " (set APSIS_SHARED_DIR); this external-reference test is skipped";    \
    }                                                                                        \
  } while (0)

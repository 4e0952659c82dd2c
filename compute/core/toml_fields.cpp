#include "compute/core/toml_fields.h"

#include <algorithm>

#include "compute/core/input_error.h"

namespace apsis::compute::toml_fields {

int line_of(const toml::node& n) { return static_cast<int>(n.source().begin.line); }

double number(const toml::node& n, const std::string& src, const std::string& key) {
  if (auto v = n.value<double>()) return *v;
  throw InputError(src, line_of(n), key, "must be a number");
}

int64_t integer(const toml::node& n, const std::string& src, const std::string& key, int64_t lo,
                int64_t hi) {
  // value_exact: value<int64_t>() of a float node converts it, undefined behaviour beyond the
  // range of int64 (UBSan, fuzz_casi_study: `seed = 2.0e76` in a CASI study).
  const auto v = n.value_exact<int64_t>();
  if (!v || *v < lo || *v > hi) {
    throw InputError(src, line_of(n), key,
                     "must be an integer in " + std::to_string(lo) + ".." + std::to_string(hi));
  }
  return *v;
}

bool boolean(const toml::node& n, const std::string& src, const std::string& key) {
  if (auto v = n.value_exact<bool>()) return *v;
  throw InputError(src, line_of(n), key, "must be true or false");
}

std::string text(const toml::node& n, const std::string& src, const std::string& key) {
  if (auto v = n.value<std::string>()) return *v;
  throw InputError(src, line_of(n), key, "must be a string in quotes");
}

void only_fields(const toml::table& t, const std::vector<std::string>& known,
                 const std::string& src, const std::string& prefix) {
  for (const auto& [k, v] : t) {
    const std::string f(k.str());
    if (std::find(known.begin(), known.end(), f) == known.end()) {
      std::string list;
      for (const auto& x : known) list += (list.empty() ? "" : ", ") + x;
      throw InputError(src, line_of(v), prefix + f, "unknown field (known: " + list + ")");
    }
  }
}

}  // namespace apsis::compute::toml_fields

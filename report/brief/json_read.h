// report/brief/json_read.h: reading numbers back from the results' JSON forms, where a
// non-finite number was written as null (JSON has no NaN or infinity).
#pragma once
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace apsis::report {

// j as a number; NaN for null (and for anything that is not a number).
inline double number_or_nan(const nlohmann::json& j) {
  return j.is_number() ? j.get<double>() : std::numeric_limits<double>::quiet_NaN();
}

// j[key] as a number; NaN when absent or null.
inline double number_at(const nlohmann::json& j, const char* key) {
  const auto it = j.find(key);
  return it == j.end() ? std::numeric_limits<double>::quiet_NaN() : number_or_nan(*it);
}

// An array of numbers (null entries as NaN).
inline std::vector<double> numbers(const nlohmann::json& j) {
  std::vector<double> v;
  for (const auto& x : j) v.push_back(number_or_nan(x));
  return v;
}

// j[key] as a string; "" when absent or null.
inline std::string text_at(const nlohmann::json& j, const char* key) {
  const auto it = j.find(key);
  return it == j.end() || !it->is_string() ? std::string() : it->get<std::string>();
}

}  // namespace apsis::report

// report/brief/json_read.h: reading numbers back from the results' JSON forms, where a
// non-finite number was written as null (JSON has no NaN or infinity).
#pragma once
#include <cmath>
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

// j as numbers (null entries as NaN), exactly `n` of them (a vector's three components, a curve's
// values over its axis) or, with `at_least`, n or more: another count throws json::out_of_range,
// which make_brief reports as an InputError naming the file (an index past the end of a short
// array in a hostile decision JSON would read out of bounds).
inline std::vector<double> numbers_of_count(const nlohmann::json& j, size_t n,
                                            bool at_least = false) {
  std::vector<double> v = numbers(j);
  if (!j.is_array() || (at_least ? v.size() < n : v.size() != n)) {
    throw nlohmann::json::out_of_range::create(
        406,
        "expected " + std::string(at_least ? "at least " : "") + std::to_string(n) +
            " numbers, got " + (j.is_array() ? std::to_string(v.size()) : j.dump()),
        nullptr);
  }
  return v;
}

// j[key] as an integer in [lo, hi] (a float is rounded to the nearest). A missing key, a value
// that is not a finite number, or one outside the range throws json::out_of_range, which
// make_brief reports as an InputError naming the file: the decision JSON of `apsis brief
// --decision` is data, converting 1e300 to int is undefined behaviour, and a count or an index
// read from it sizes a loop or indexes an array.
inline long long integer_at(const nlohmann::json& j, const char* key, long long lo, long long hi) {
  const nlohmann::json& v = j.at(key);
  // Compared as doubles: exact for the ranges used here (well under 2^53).
  const double x = v.is_number() ? v.get<double>() : std::numeric_limits<double>::quiet_NaN();
  if (!(x >= static_cast<double>(lo) - 0.5 && x < static_cast<double>(hi) + 0.5)) {
    throw nlohmann::json::out_of_range::create(406,
                                               std::string(key) + " is " + v.dump() +
                                                   ", not an integer from " + std::to_string(lo) +
                                                   " to " + std::to_string(hi),
                                               nullptr);
  }
  return std::llround(x);
}

// j[key] as a string; "" when absent or null.
inline std::string text_at(const nlohmann::json& j, const char* key) {
  const auto it = j.find(key);
  return it == j.end() || !it->is_string() ? std::string() : it->get<std::string>();
}

}  // namespace apsis::report

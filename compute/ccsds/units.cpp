#include "compute/ccsds/units.h"

#include <cctype>
#include <cmath>

namespace apsis::compute {
namespace {

struct Parser {
  std::string_view t;
  size_t p = 0;
  std::string error;

  void skip() {
    while (p < t.size() && t[p] == ' ') ++p;
  }

  bool base(std::string_view name, Unit& u) {
    if (name == "m")
      u = {1, 0, 0, 1.0};
    else if (name == "km")
      u = {1, 0, 0, 1e3};
    else if (name == "s" || name == "sec")
      u = {0, 1, 0, 1.0};
    else if (name == "min")
      u = {0, 1, 0, 60.0};
    else if (name == "h")
      u = {0, 1, 0, 3600.0};
    else if (name == "d")
      u = {0, 1, 0, 86400.0};
    else if (name == "kg")
      u = {0, 0, 1, 1.0};
    else if (name == "g")
      u = {0, 0, 1, 1e-3};
    else if (name == "W")
      u = {2, -3, 1, 1.0};  // kg m^2 / s^3
    else if (name == "%")
      u = {0, 0, 0, 0.01};
    else if (name == "1")
      u = {0, 0, 0, 1.0};
    else
      return false;
    return true;
  }

  bool factor(Unit& u) {
    skip();
    if (p < t.size() && t[p] == '(') {
      ++p;
      if (!product(u)) return false;
      skip();
      if (p >= t.size() || t[p] != ')') {
        error = "missing ')'";
        return false;
      }
      ++p;
    } else {
      const size_t start = p;
      if (p < t.size() && t[p] == '%') {
        ++p;
      } else {
        while (p < t.size() && (std::isalnum(static_cast<unsigned char>(t[p])))) ++p;
      }
      const std::string_view name = t.substr(start, p - start);
      if (name.empty() || !base(name, u)) {
        error = "unknown unit '" + std::string(name.empty() ? t.substr(start, 1) : name) + "'";
        return false;
      }
    }
    skip();
    if (p + 1 < t.size() && t[p] == '*' && t[p + 1] == '*') {
      p += 2;
      skip();
      int sign = 1;
      if (p < t.size() && (t[p] == '-' || t[p] == '+')) sign = t[p++] == '-' ? -1 : 1;
      int n = 0;
      size_t nd = 0;
      while (p < t.size() && std::isdigit(static_cast<unsigned char>(t[p])) && nd < 3) {
        n = n * 10 + (t[p++] - '0');
        ++nd;
      }
      if (nd == 0) {
        error = "expected an integer power after '**'";
        return false;
      }
      n *= sign;
      u = {u.length * n, u.time * n, u.mass * n, std::pow(u.to_si, n)};
    }
    return true;
  }

  bool product(Unit& u) {
    if (!factor(u)) return false;
    for (;;) {
      skip();
      if (p >= t.size() || t[p] == ')') return true;
      const char op = t[p];
      if (op != '*' && op != '/') {
        error = std::string("unexpected '") + op + "'";
        return false;
      }
      ++p;
      Unit f;
      if (!factor(f)) return false;
      if (op == '*')
        u = {u.length + f.length, u.time + f.time, u.mass + f.mass, u.to_si * f.to_si};
      else
        u = {u.length - f.length, u.time - f.time, u.mass - f.mass, u.to_si / f.to_si};
    }
  }
};

}  // namespace

std::string Unit::dimension_name() const {
  if (length == 1 && time == 0 && mass == 0) return "a length";
  if (length == 1 && time == -1 && mass == 0) return "a velocity";
  if (length == 2 && time == 0 && mass == 0) return "an area (length^2)";
  if (length == 2 && time == -1 && mass == 0) return "length^2/time";
  if (length == 2 && time == -2 && mass == 0) return "a velocity^2";
  if (length == 0 && time == 1 && mass == 0) return "a time";
  if (length == 0 && time == 0 && mass == 0) return "dimensionless";
  if (length == 0 && time == 0 && mass == 1) return "a mass";
  std::string s;
  auto part = [&s](const char* n, int e) {
    if (e == 0) return;
    if (!s.empty()) s += " ";
    s += n;
    if (e != 1) s += "^" + std::to_string(e);
  };
  part("length", length);
  part("time", time);
  part("mass", mass);
  return s;
}

std::optional<Unit> parse_unit(std::string_view text, std::string* why) {
  Parser ps{text, 0, {}};
  Unit u;
  ps.skip();
  if (ps.p >= text.size()) {
    if (why) *why = "empty unit";
    return std::nullopt;
  }
  if (!ps.product(u) || ps.p != text.size()) {
    if (why) *why = ps.error.empty() ? "unexpected text in unit" : ps.error;
    return std::nullopt;
  }
  return u;
}

}  // namespace apsis::compute

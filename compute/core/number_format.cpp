#include "compute/core/number_format.h"

#include <cmath>
#include <cstdio>

namespace apsis::compute {

namespace {
// " × 10" with no-break spaces (U+00A0): a number never breaks across lines in a table cell.
constexpr const char* kTimesTen =
    "\xC2\xA0\xC3\x97\xC2\xA0"
    "10";
}  // namespace

std::string with_minus_signs(std::string s) {
  // U+2212 MINUS SIGN reads better than a hyphen in figures.
  std::string out;
  for (char c : s) {
    if (c == '-')
      out += "\xE2\x88\x92";
    else
      out += c;
  }
  return out;
}

const char* superscript(char c) {
  switch (c) {
    case '0':
      return "\xE2\x81\xB0";
    case '1':
      return "\xC2\xB9";
    case '2':
      return "\xC2\xB2";
    case '3':
      return "\xC2\xB3";
    case '4':
      return "\xE2\x81\xB4";
    case '5':
      return "\xE2\x81\xB5";
    case '6':
      return "\xE2\x81\xB6";
    case '7':
      return "\xE2\x81\xB7";
    case '8':
      return "\xE2\x81\xB8";
    case '9':
      return "\xE2\x81\xB9";
    case '-':
      return "\xE2\x81\xBB";
  }
  return "";
}

std::string fixed(double x, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, x);
  std::string s = buf;
  // A value that rounds to zero has no sign ("-0.0" would read as a negative number).
  if (s[0] == '-' && s.find_first_not_of("-0.") == std::string::npos) s = s.substr(1);
  return with_minus_signs(s);
}

std::string format_probability(double p, double log10_p, int sig) {
  if (std::isnan(p)) return "n/a";
  if (p == 0 && !std::isfinite(log10_p)) return "0";
  if (p >= 0.1 || !std::isfinite(log10_p)) return format_number(p, sig, true);
  // Below 0.1 always as a power of ten, so that a column of probabilities reads in one form
  // ("1.49 × 10⁻³" beside "2.38 × 10⁻⁴", never "0.00149").
  if (p >= 1e-300) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*e", sig - 1, p);
    const std::string t = buf;
    const size_t at = t.find('e');
    std::string sup;
    for (char c : std::to_string(std::stoi(t.substr(at + 1)))) sup += superscript(c);
    return t.substr(0, at) + kTimesTen + sup;
  }
  // Beyond a thousand orders of magnitude a number says nothing more than "less than".
  if (log10_p < -999) return "< 10\xE2\x81\xBB\xE2\x81\xB9\xE2\x81\xB9\xE2\x81\xB9";
  const double e = std::floor(log10_p);
  const double mant = std::pow(10.0, log10_p - e);
  std::string s = format_number(mant, sig, true);
  std::string sup;
  for (char c : std::to_string(static_cast<long long>(e))) sup += superscript(c);
  return s + kTimesTen + sup;
}

std::string format_number(double x, int sig, bool pretty) {
  if (std::isnan(x)) return "n/a";
  if (x == 0) return "0";
  if (std::isinf(x)) return x > 0 ? "\xE2\x88\x9E" : "\xE2\x88\x92\xE2\x88\x9E";
  char buf[64];
  const double a = std::fabs(x);
  if (x == 0 || (a >= 1e-3 && a < 1e6)) {
    // Fixed notation with `sig` significant digits.
    const int mag = x == 0 ? 0 : static_cast<int>(std::floor(std::log10(a)));
    const int decimals = std::max(0, sig - 1 - mag);
    std::snprintf(buf, sizeof buf, "%.*f", decimals, x);
    return with_minus_signs(buf);
  }
  std::snprintf(buf, sizeof buf, "%.*e", sig - 1, x);
  if (!pretty) return buf;
  std::string s = buf;
  const size_t e = s.find('e');
  std::string mant = s.substr(0, e), ex = s.substr(e + 1);
  int exponent = std::stoi(ex);
  std::string sup;
  for (char c : std::to_string(exponent)) sup += superscript(c);
  return with_minus_signs(mant) + kTimesTen + sup;
}

std::string format_probability(double p, int sig) {
  return format_probability(p, p > 0 ? std::log10(p) : -INFINITY, sig);
}

}  // namespace apsis::compute

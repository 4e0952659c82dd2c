// compute/core/number_format.h: numbers as people read them, in one place for every layer: a
// real minus sign (U+2212), superscript exponents, probabilities carried in log10 below the
// double range. The decision's sentences (compute/decision) and the report's tables and labels
// use the same functions, so a page never mixes two spellings of one number.
#pragma once
#include <string>

namespace apsis::compute {

// UTF-8 constants the pages use.
inline constexpr const char* kMinusSign = "\xE2\x88\x92";     // U+2212
inline constexpr const char* kEnDash = "\xE2\x80\x93";        // U+2013, ranges
inline constexpr const char* kEmDash = "\xE2\x80\x94";        // U+2014
inline constexpr const char* kTimes = "\xC3\x97";             // U+00D7
inline constexpr const char* kSigma = "\xCF\x83";             // U+03C3
inline constexpr const char* kGreaterEqual = "\xE2\x89\xA5";  // U+2265, a lower bound

// Every '-' of s as U+2212 MINUS SIGN (reads better than a hyphen in figures and tables).
std::string with_minus_signs(std::string s);

// The superscript form of one of 0-9 and '-' (UTF-8), "" otherwise.
const char* superscript(char c);

// x with `decimals` decimals and a real minus sign ("\u2212" + "3.1").
std::string fixed(double x, int decimals);

// A number for tables: `sig` significant digits, scientific below 1e-3 or at 1e6 and above
// (as "2.38 × 10⁻⁴" when pretty, the spaces no-break U+00A0, else "2.38e-04").
std::string format_number(double x, int sig = 3, bool pretty = true);

// A probability for people: "2.38 × 10⁻⁴" (every value below 0.1), "0.147", "0" for an exact zero,
// from log10 when the value is below the double range ("3.16 × 10⁻⁴⁵⁷"), and "< 10⁻⁹⁹⁹" beyond
// that.
std::string format_probability(double p, double log10_p, int sig = 3);
// The same from the value alone (log10 taken of it).
std::string format_probability(double p, int sig = 3);

}  // namespace apsis::compute

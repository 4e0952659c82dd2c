// report/plot/ticks.h: "nice number" axis ticks and their labels.
#pragma once
#include <string>
#include <vector>

namespace apsis::report {

// About `target` ticks covering [lo, hi] at 1, 2 or 5 times a power of ten (after Heckbert 1990),
// only those inside the range.
std::vector<double> nice_ticks(double lo, double hi, int target = 6);

// Ticks of a log10 axis over [lo, hi] (both > 0): the decades inside, with 2 and 5 times each
// decade added when fewer than three decades fall inside.
std::vector<double> log_ticks(double lo, double hi);
// Their labels: plain numbers from 0.001 to 1000 ("0.2", "1", "50"), 10^k (superscript) beyond.
std::vector<std::string> log_tick_labels(const std::vector<double>& ticks);

// Labels for ticks with a common number of decimals (no "0.30000000004"), a real minus sign.
std::vector<std::string> tick_labels(const std::vector<double>& ticks);

// A number for tables: `sig` significant digits, scientific below 1e-3 or at 1e6 and above
// (as "2.38 × 10⁻⁴" when pretty, else "2.38e-04").
std::string format_number(double x, int sig = 3, bool pretty = true);

// A probability for people: "2.38 × 10⁻⁴", "0.147", "0" for an exact zero, from log10 when the
// value is below the double range ("3.16 × 10⁻⁴⁵⁷"), and "< 10⁻⁹⁹⁹" beyond that.
std::string format_probability(double p, double log10_p, int sig = 3);

}  // namespace apsis::report

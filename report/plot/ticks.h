// report/plot/ticks.h: "nice number" axis ticks and their labels.
#pragma once
#include <string>
#include <vector>

#include "compute/core/number_format.h"

namespace apsis::report {

// About `target` ticks covering [lo, hi] at 1, 2 or 5 times a power of ten (after Heckbert 1990),
// only those inside the range.
std::vector<double> nice_ticks(double lo, double hi, int target = 6);

// Ticks of a log10 axis over [lo, hi] (both > 0): the decades inside, with 2 and 5 times each
// decade added when fewer than three decades fall inside.
std::vector<double> log_ticks(double lo, double hi);
// Their labels, one notation an axis: plain numbers ("0.2", "1", "50") when every tick lies in
// [0.001, 1000], else 10^k (superscript, "2x10^k" between decades) for every tick.
std::vector<std::string> log_tick_labels(const std::vector<double>& ticks);

// Labels for ticks with a common number of decimals (no "0.30000000004"), a real minus sign.
std::vector<std::string> tick_labels(const std::vector<double>& ticks);

// Number formatting lives in compute/core/number_format.h (the decision's sentences use it too).
using compute::fixed;
using compute::format_number;
using compute::format_probability;

}  // namespace apsis::report

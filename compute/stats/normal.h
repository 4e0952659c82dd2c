// compute/stats/normal.h: standard-normal probabilities in log form, accurate in both tails.
#pragma once

namespace apsis::compute {

// log Q(z) = log P(Z > z) for a standard normal Z, accurate to a few ulps for any z, including
// z = 40 (Q ~ 1e-350, below the double range) [-].
double log_normal_upper_tail(double z);

// log P(u < Z < v), u <= v (either may be infinite), relative accuracy ~1e-15 of the
// probability everywhere: in the far tails, for intervals narrower than 1e-8, and straddling 0.
// Returns -infinity for an empty interval.
double log_normal_interval(double u, double v);

// erf(a) - erf(b) for a >= b, through erfc in the tails so that no digits cancel (both
// arguments above 5 give erf differences of 1e-12 that erf itself would round to 0) [-].
double erf_difference(double a, double b);

}  // namespace apsis::compute

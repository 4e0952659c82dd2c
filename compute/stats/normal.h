// compute/stats/normal.h: standard-normal probabilities in log form, accurate in both tails, and
// the plain CDF and its inverse written out here (../shared/specs/uq-mav.md 2.1: our own
// transforms, so that sampled inputs do not depend on a standard library's <random> distributions).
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

// Phi(x) = P(Z <= x) for a standard normal Z [-], as 0.5 erfc(-x / sqrt 2): relative accuracy
// of a few ulps in the lower tail (down to Phi ~ 1e-308), absolute 1e-16 near 1.
double normal_cdf(double x);

// Phi^-1(p) [-]: Wichura's (1988) algorithm AS 241 (PPND16, Applied Statistics 37:477-484),
// rational approximations with a relative error below 1e-16 in three regions of p. Exact
// symmetry: normal_quantile(1 - p) = -normal_quantile(p) whenever 1 - p is exact. Returns
// -inf at p = 0, +inf at p = 1 and NaN outside [0, 1] or for NaN.
double normal_quantile(double p);

}  // namespace apsis::compute

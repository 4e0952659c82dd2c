// compute/stats/kolmogorov.h: the distribution of the two-sided one-sample Kolmogorov-Smirnov
// statistic D_n for a continuous, fully specified CDF: exact CDF, upper-tail p-value and exact
// critical values (../shared/specs/scaled-pc-realism-manoeuvre.md section 3.4).
#pragma once

namespace apsis::compute {

// K_n(d) = P(D_n <= d) for a sample of n >= 1 [-]; d is the statistic [-].
// Method by region (Simard and L'Ecuyer 2011 chose the same kinds of split):
//  - n d <= 1 (Ruben and Gambino 1982, exact): 0 for n d <= 1/2, else n!/n^n (2 n d - 1)^n;
//  - n d >= n - 1 or d >= 1/2 or n d^2 >= 4: 1 - 2 S_n(d), S_n the exact one-sided Smirnov
//    tail (Birnbaum and Tingey 1951). Exact for d >= 1/2 (the two one-sided events are then
//    disjoint); otherwise Miller's (1956) approximation, whose error P(D+ >= d, D- >= d) is
//    asymptotically 2 exp(-8 n d^2) ~ exp(-6 n d^2) relative to the tail (below 4e-11 here);
//  - else, when floor(n d) < 64 (a matrix of at most 127 x 127): Marsaglia, Tsang and Wang
//    (2003), exact up to rounding (1e-14 absolute measured against 50-digit arithmetic);
//  - else (then n > 1000): the Pelz and Good (1976) asymptotic series to O(n^-3/2), absolute
//    error measured below 3e-9 against the matrix method at n = 1100..3000 (SciPy, which
//    switches to it from n = 141, is 1.7e-6 off the exact value there).
double kolmogorov_cdf(int n, double d);

// P(D_n > d) = 1 - K_n(d) [-], computed without cancellation in the upper tail (relative error
// ~1e-11 for p down to 1e-300 where 2 S_n is used; 1e-14 / p in the matrix region, p >= 7e-4).
double kolmogorov_pvalue(int n, double d);

// The Marsaglia-Tsang-Wang matrix method alone, for any n and d in (0, 1) (cost
// (2 floor(n d) + 1)^3 log2(n); kept public for tests and for cross-checks).
double kolmogorov_cdf_mtw(int n, double d);

// The one-sided tail S_n(d) = P(D+_n >= d) (Birnbaum and Tingey 1951), exact sum [-].
double smirnov_sf(int n, double d);

// D_crit(n, alpha): the d that solves K_n(d) = 1 - alpha for 0 < alpha < 1 (TOMS 748 on the
// p-value, bracket [1/(2n), 1], to 1e-15 in d) [-]. Accept H0 at level alpha iff D_n <= D_crit.
double kolmogorov_critical_value(int n, double alpha);

}  // namespace apsis::compute

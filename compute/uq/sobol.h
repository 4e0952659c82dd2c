// compute/uq/sobol.h: variance-based (Sobol) sensitivity indices by pick-freeze at cost N(k+2)
// (spec uq-mav.md 2.8): the design layout, the centred Saltelli 2010 first-order and Jansen 1999
// total-order estimators, and a row bootstrap for their confidence intervals.
#pragma once
#include <Eigen/Dense>
#include <cstdint>
#include <string>
#include <vector>

namespace apsis::compute {

// The pick-freeze design of two independent N x k base designs A and B (rows are points, in any
// units): rows [A; B; AB_1; ...; AB_k], blocks of N rows, AB_i = A with column i taken from B.
// N(k+2) x k. A and B must come from independent draws (or disjoint column blocks of one
// 2k-dimensional sequence): OpenTURNS issues #1000/#1892 and DAKOTA discussion #207 show wrong
// indices otherwise. Throws std::invalid_argument when A and B differ in shape.
Eigen::MatrixXd pick_freeze_design(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B);

// How a raw first-order estimate sits against the admissible 0 <= S_i <= ST_i (spec 2.8 step 5:
// raw estimates are never clipped; a violation within 2 bootstrap sd is sampling noise).
enum class SobolCheck {
  ok,                        // 0 <= S_i <= ST_i
  negative_within_noise,     // S_i < 0, |S_i| <= 2 sd(S_i)
  negative_beyond_noise,     // S_i < 0 by more than 2 sd: the design or model is suspect
  above_total_within_noise,  // S_i > ST_i by at most 2 sd(S_i - ST_i)
  above_total_beyond_noise,  // S_i > ST_i by more than 2 sd(S_i - ST_i)
};
const char* sobol_check_name(SobolCheck c);  // "ok", "negative_within_noise", ...

struct SobolOptions {
  int bootstrap = 1000;  // R resamples of the N base rows; 0 = no bootstrap (sd and CI 0)
  uint64_t seed = 1;     // resample r draws from Xoshiro256pp(seed, r)
};

// z of a two-sided 95 % normal interval, Phi^-1(0.975) (spec 2.1), for SALib-style z * sd.
inline constexpr double kSobolZ95 = 1.959963985;

// The indices of one output. All index quantities are [-]; mean in the output's units,
// variance in its units squared.
struct SobolIndices {
  int n = 0;                   // N, rows per block
  double mean = 0;             // pooled mean of {fA, fB}
  double variance = 0;         // V, population variance of the pooled 2N values
  bool constant = false;       // output constant to round-off: every index, sd and CI is 0
  Eigen::VectorXd S, ST;       // first (Saltelli 2010) and total (Jansen 1999) order, k each
  Eigen::VectorXd S_lo, S_hi;  // bootstrap percentile interval, 2.5 % and 97.5 % (type 7)
  Eigen::VectorXd ST_lo, ST_hi;
  Eigen::VectorXd S_sd, ST_sd;      // bootstrap sd (n - 1 denominator); SALib's conf = z * sd
  Eigen::VectorXd S_conf, ST_conf;  // kSobolZ95 * sd
  std::vector<SobolCheck> check;    // step 5, one per input
  double sum_S = 0, sum_ST = 0;     // ~1 both when the model is additive
  // The bootstrap replicates (R x k), kept so that a statement on several indices at once (a
  // sum, a ranking, a threshold) is judged on the same resamples as the intervals; 0 x k
  // without a bootstrap or for a constant output.
  Eigen::MatrixXd S_boot, ST_boot;
  double sum_S_lo = 0, sum_S_hi = 0, sum_ST_lo = 0, sum_ST_hi = 0;  // 95 % percentile intervals
};

// What a reader must be told before an index is quoted. An interval is wide when its 95 %
// width exceeds `wide` (0.2: the index is known no better than +-0.1, the N = 64 case), and
// outside the unit interval when it reaches below 0 or past 1 (the estimators are not clipped,
// so that is sampling noise the number on its own hides).
struct SobolWarning {
  int input = 0;
  std::string index;  // "S" or "ST"
  std::string kind;   // "wide_interval", "above_total_beyond_noise", "negative_beyond_noise",
                      // "interval_outside_unit"
};
std::vector<SobolWarning> sobol_warnings(const SobolIndices& s, double wide = 0.2);

// Decimals an index with 95 % interval [lo, hi] justifies: those of the first significant
// digit of the half-width, 1 to 3 (+-0.15 -> 1, +-0.04 -> 2, +-0.004 or no interval -> 3).
int sobol_decimals(double lo, double hi);

// The indices of every column of y, the outputs of a pick_freeze_design of k inputs in its row
// order (N(k+2) x outputs). Per output (spec 2.8 steps 2-5):
//   mu = mean of the 2N values {fA, fB}; every output is centred by mu (without it the
//   first-order estimator's variance grows with mean^2 / V: spec section 0, item 1);
//   V = (1/2N) sum over {fA, fB} of (f - mu)^2;
//   S_i = (1/N) sum_j fB_j (fAB_i,j - fA_j) / V         (Saltelli et al. 2010, Table 2 (b));
//   ST_i = (1/2N) sum_j (fA_j - fAB_i,j)^2 / V          (Jansen 1999; Saltelli 2010 Table 2 (f)).
// The bootstrap (Efron and Tibshirani 1993) draws R vectors of N row indices with replacement,
// applies the same vector to every block and every output (so that the outputs' intervals come
// from the same resamples), and recomputes mu, V, S and ST. An output whose V is below the
// round-off of its values ((64 eps max|y|)^2) is reported constant (SALib's test_constant_output).
// Throws std::invalid_argument when y.rows() is not a multiple N(k+2) with N >= 2.
std::vector<SobolIndices> sobol_indices(const Eigen::MatrixXd& y, int k,
                                        const SobolOptions& options = {});
// One output (a separate name, so that Eigen expressions never make the call ambiguous).
SobolIndices sobol_indices_single(const Eigen::VectorXd& y, int k,
                                  const SobolOptions& options = {});

}  // namespace apsis::compute

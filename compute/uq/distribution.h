// compute/uq/distribution.h: the one vocabulary of distributions in apsis: the marginal
// distributions of a model's uncertain inputs (../shared/specs/uq-mav.md 2.2) and of a CASI
// study's parameters (compute/casi/study.h, which adds the fixed value and the log-uniform):
// quantile and CDF for sampling and for the isoprobabilistic map to the polynomial-chaos germ,
// mean and standard deviation for tables. Inputs are independent (the Sobol decomposition
// assumes it), so a vector of these describes an input space.
#pragma once
#include <nlohmann/json_fwd.hpp>
#include <string>

#include "compute/uq/germ.h"

namespace apsis::compute {

// A value type: copy freely. Values are in the input's own unit (deg, km, a multiplier [-]).
// Invalid parameters throw std::invalid_argument with a message naming the distribution and the
// offending value (callers add the file and line of the input that set them).
class Distribution {
 public:
  enum class Kind { Normal, Uniform, TruncatedNormal, Lognormal, Triangular, Fixed, LogUniform };

  // N(mu, sd^2), sd > 0.
  static Distribution normal(double mu, double sd);
  // U(a, b), a < b.
  static Distribution uniform(double a, double b);
  // N(mu, sd^2) restricted to [lo, hi] (lo < hi, either may be infinite; the interval must have
  // a probability above the double range's 1e-300 under the parent normal).
  static Distribution truncated_normal(double mu, double sd, double lo, double hi);
  // exp(N(mu_log, sd_log^2)), sd_log > 0: mu_log and sd_log are those of log x.
  static Distribution lognormal(double mu_log, double sd_log);
  // The lognormal with mean `mean` > 0 and standard deviation `sd` > 0 of x itself:
  // sd_log^2 = log(1 + (sd/mean)^2), mu_log = log(mean) - sd_log^2 / 2.
  static Distribution lognormal_from_moments(double mean, double sd);
  // Triangular on [a, b] with mode c, a <= c <= b, a < b.
  static Distribution triangular(double a, double mode, double b);
  // A point mass at a finite `value`: an input a study holds fixed (sd 0; its germ map is the
  // constant, to_germ gives 0).
  static Distribution fixed(double value);
  // log x uniform on [log a, log b], 0 < a < b (scipy.stats.loguniform): a scale parameter
  // over decades, as CASI draws miss distances.
  static Distribution log_uniform(double a, double b);

  Kind kind() const { return kind_; }
  // "normal", "uniform", "truncated_normal", "lognormal", "triangular", "fixed", "log_uniform".
  std::string kind_name() const;
  // Short form for tables: "N(0, 0.3)", "U(-180, 180)", "TN(0, 1, [-2, 3])", "LN(0, 0.1)",
  // "Tri(0, 1, 3)", "5" (fixed), "LU(10, 2000)" (parameters as given to the factory, 6
  // significant digits).
  std::string describe() const;

  // F^-1(u) for u in [0, 1] (0 and 1 give the ends of the support, possibly infinite);
  // throws std::invalid_argument for u outside [0, 1] or NaN.
  double quantile(double u) const;
  // F(x) = P(X <= x) [-].
  double cdf(double x) const;
  double mean() const;
  double sd() const;

  // The germ of the input's polynomial-chaos expansion: Hermite (xi ~ N(0, 1)) for normal,
  // truncated normal and lognormal; Legendre (xi ~ U(-1, 1)) for uniform, triangular,
  // log-uniform and fixed.
  Germ germ() const;
  // The isoprobabilistic map x -> xi with F(x) = G(xi), G the germ's CDF: (x - mu)/sd for a
  // normal, (2x - a - b)/(b - a) for a uniform, (log x - mu_log)/sd_log for a lognormal (the
  // same as Phi^-1(F(x)), without the round trip), Phi^-1(F(x)) for a truncated normal,
  // 2 F(x) - 1 for a triangular, (2 log x - log a - log b)/(log b - log a) for a log-uniform
  // and 0 for a fixed value.
  double to_germ(double x) const;
  // The inverse map xi -> x.
  double from_germ(double xi) const;

  // Parameters as given to the factory: (mu, sd), (a, b), (mu, sd, lo, hi), (mu_log, sd_log),
  // (a, mode, b), (value), (a, b); unused entries are 0.
  double parameter(int i) const { return p_[i]; }

 private:
  Distribution(Kind kind, double p0, double p1, double p2, double p3);
  Kind kind_;
  double p_[4];
  // Truncated normal only: standardised bounds alpha = (lo - mu)/sd and beta = (hi - mu)/sd,
  // and whether the quantile works on upper-tail probabilities (alpha > 0: both bounds above
  // the mean, where Phi(alpha) near 1 would lose digits) [-].
  double alpha_ = 0, beta_ = 0, tail_lo_ = 0, tail_hi_ = 0;
  bool upper_ = false;
};

// {"kind", "describe", "parameters", "mean", "sd", "germ"}; infinite bounds as null.
nlohmann::json to_json(const Distribution& d);

}  // namespace apsis::compute

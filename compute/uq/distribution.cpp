#include "compute/uq/distribution.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "compute/stats/normal.h"

namespace apsis::compute {
namespace {

constexpr double kLogSqrt2Pi = 0.91893853320467274178;  // log(sqrt(2 pi))

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument(what);
}

bool finite(double v) { return std::isfinite(v); }

// phi(z) / Z with Z = P(alpha < Z < beta) given as log Z, in log space so that neither
// underflows for bounds far in a tail; 0 for an infinite z (z phi(z) -> 0 too).
double phi_over(double z, double log_z) {
  if (!std::isfinite(z)) return 0.0;
  return std::exp(-0.5 * z * z - kLogSqrt2Pi - log_z);
}

}  // namespace

Distribution::Distribution(Kind kind, double p0, double p1, double p2, double p3)
    : kind_(kind), p_{p0, p1, p2, p3} {}

Distribution Distribution::normal(double mu, double sd) {
  require(finite(mu), "normal: the mean must be finite (got " + fmt(mu) + ")");
  require(finite(sd) && sd > 0, "normal: the standard deviation must be > 0 (got " + fmt(sd) + ")");
  return Distribution(Kind::Normal, mu, sd, 0, 0);
}

Distribution Distribution::uniform(double a, double b) {
  require(finite(a) && finite(b) && a < b,
          "uniform: needs finite a < b (got a = " + fmt(a) + ", b = " + fmt(b) + ")");
  return Distribution(Kind::Uniform, a, b, 0, 0);
}

Distribution Distribution::truncated_normal(double mu, double sd, double lo, double hi) {
  require(finite(mu), "truncated normal: the mean must be finite (got " + fmt(mu) + ")");
  require(finite(sd) && sd > 0,
          "truncated normal: the standard deviation must be > 0 (got " + fmt(sd) + ")");
  require(!std::isnan(lo) && !std::isnan(hi) && lo < hi,
          "truncated normal: needs lo < hi (got lo = " + fmt(lo) + ", hi = " + fmt(hi) + ")");
  Distribution d(Kind::TruncatedNormal, mu, sd, lo, hi);
  d.alpha_ = (lo - mu) / sd;
  d.beta_ = (hi - mu) / sd;
  require(log_normal_interval(d.alpha_, d.beta_) > -690.0,
          "truncated normal: [" + fmt(lo) + ", " + fmt(hi) +
              "] has probability below 1e-300 under N(" + fmt(mu) + ", " + fmt(sd) + ")");
  // Both bounds above the mean: work with upper-tail probabilities Q = 1 - Phi, which keep
  // their digits where Phi would round to 1.
  d.upper_ = d.alpha_ > 0;
  if (d.upper_) {
    d.tail_lo_ = normal_cdf(-d.alpha_);  // Q(alpha)
    d.tail_hi_ = normal_cdf(-d.beta_);   // Q(beta)
  } else {
    d.tail_lo_ = normal_cdf(d.alpha_);
    d.tail_hi_ = normal_cdf(d.beta_);
  }
  return d;
}

Distribution Distribution::lognormal(double mu_log, double sd_log) {
  require(finite(mu_log), "lognormal: mu_log must be finite (got " + fmt(mu_log) + ")");
  require(finite(sd_log) && sd_log > 0, "lognormal: sd_log must be > 0 (got " + fmt(sd_log) + ")");
  return Distribution(Kind::Lognormal, mu_log, sd_log, 0, 0);
}

Distribution Distribution::lognormal_from_moments(double mean, double sd) {
  require(finite(mean) && mean > 0, "lognormal: the mean must be > 0 (got " + fmt(mean) + ")");
  require(finite(sd) && sd > 0,
          "lognormal: the standard deviation must be > 0 (got " + fmt(sd) + ")");
  const double cv = sd / mean;
  const double s2 = std::log1p(cv * cv);
  return lognormal(std::log(mean) - 0.5 * s2, std::sqrt(s2));
}

Distribution Distribution::triangular(double a, double mode, double b) {
  require(finite(a) && finite(b) && finite(mode) && a < b && a <= mode && mode <= b,
          "triangular: needs a <= mode <= b and a < b (got " + fmt(a) + ", " + fmt(mode) + ", " +
              fmt(b) + ")");
  return Distribution(Kind::Triangular, a, mode, b, 0);
}

Distribution Distribution::fixed(double value) {
  require(finite(value), "fixed: the value must be finite (got " + fmt(value) + ")");
  return Distribution(Kind::Fixed, value, 0, 0, 0);
}

Distribution Distribution::log_uniform(double a, double b) {
  require(finite(a) && finite(b) && 0 < a && a < b,
          "log-uniform: needs finite 0 < a < b (got a = " + fmt(a) + ", b = " + fmt(b) + ")");
  return Distribution(Kind::LogUniform, a, b, 0, 0);
}

std::string Distribution::kind_name() const {
  switch (kind_) {
    case Kind::Normal:
      return "normal";
    case Kind::Uniform:
      return "uniform";
    case Kind::TruncatedNormal:
      return "truncated_normal";
    case Kind::Lognormal:
      return "lognormal";
    case Kind::Triangular:
      return "triangular";
    case Kind::Fixed:
      return "fixed";
    case Kind::LogUniform:
      return "log_uniform";
  }
  return "?";
}

std::string Distribution::describe() const {
  switch (kind_) {
    case Kind::Normal:
      return "N(" + fmt(p_[0]) + ", " + fmt(p_[1]) + ")";
    case Kind::Uniform:
      return "U(" + fmt(p_[0]) + ", " + fmt(p_[1]) + ")";
    case Kind::TruncatedNormal:
      return "TN(" + fmt(p_[0]) + ", " + fmt(p_[1]) + ", [" + fmt(p_[2]) + ", " + fmt(p_[3]) + "])";
    case Kind::Lognormal:
      return "LN(" + fmt(p_[0]) + ", " + fmt(p_[1]) + ")";
    case Kind::Triangular:
      return "Tri(" + fmt(p_[0]) + ", " + fmt(p_[1]) + ", " + fmt(p_[2]) + ")";
    case Kind::Fixed:
      return fmt(p_[0]);
    case Kind::LogUniform:
      return "LU(" + fmt(p_[0]) + ", " + fmt(p_[1]) + ")";
  }
  return "?";
}

double Distribution::quantile(double u) const {
  if (!(u >= 0.0 && u <= 1.0)) {
    throw std::invalid_argument(describe() + ": quantile needs u in [0, 1] (got " + fmt(u) + ")");
  }
  switch (kind_) {
    case Kind::Normal:
      return p_[0] + p_[1] * normal_quantile(u);
    case Kind::Uniform: {
      if (u == 1.0) return p_[1];
      return p_[0] + u * (p_[1] - p_[0]);
    }
    case Kind::TruncatedNormal: {
      if (u == 0.0) return p_[2];
      if (u == 1.0) return p_[3];
      double z;
      if (upper_) {
        z = -normal_quantile(tail_lo_ - u * (tail_lo_ - tail_hi_));
      } else {
        z = normal_quantile(tail_lo_ + u * (tail_hi_ - tail_lo_));
      }
      // Rounding may step a hair outside the truncation; the support is closed.
      return std::fmin(std::fmax(p_[0] + p_[1] * z, p_[2]), p_[3]);
    }
    case Kind::Lognormal:
      return std::exp(p_[0] + p_[1] * normal_quantile(u));
    case Kind::Triangular: {
      const double a = p_[0], c = p_[1], b = p_[2];
      const double fc = (c - a) / (b - a);  // F at the mode
      if (u <= fc) return a + std::sqrt(u * (b - a) * (c - a));
      return b - std::sqrt((1.0 - u) * (b - a) * (b - c));
    }
    case Kind::Fixed:
      return p_[0];
    case Kind::LogUniform: {
      if (u == 1.0) return p_[1];
      const double la = std::log(p_[0]);
      return std::exp(la + u * (std::log(p_[1]) - la));
    }
  }
  return std::numeric_limits<double>::quiet_NaN();
}

double Distribution::cdf(double x) const {
  if (std::isnan(x)) return x;
  switch (kind_) {
    case Kind::Normal:
      return normal_cdf((x - p_[0]) / p_[1]);
    case Kind::Uniform:
      if (x <= p_[0]) return 0.0;
      if (x >= p_[1]) return 1.0;
      return (x - p_[0]) / (p_[1] - p_[0]);
    case Kind::TruncatedNormal: {
      if (x <= p_[2]) return 0.0;
      if (x >= p_[3]) return 1.0;
      const double z = (x - p_[0]) / p_[1];
      if (upper_) return (tail_lo_ - normal_cdf(-z)) / (tail_lo_ - tail_hi_);
      return (normal_cdf(z) - tail_lo_) / (tail_hi_ - tail_lo_);
    }
    case Kind::Lognormal:
      if (x <= 0) return 0.0;
      return normal_cdf((std::log(x) - p_[0]) / p_[1]);
    case Kind::Triangular: {
      const double a = p_[0], c = p_[1], b = p_[2];
      if (x <= a) return 0.0;
      if (x >= b) return 1.0;
      if (x <= c) return (x - a) * (x - a) / ((b - a) * (c - a));
      return 1.0 - (b - x) * (b - x) / ((b - a) * (b - c));
    }
    case Kind::Fixed:
      return x < p_[0] ? 0.0 : 1.0;
    case Kind::LogUniform:
      if (x <= p_[0]) return 0.0;
      if (x >= p_[1]) return 1.0;
      return std::log(x / p_[0]) / std::log(p_[1] / p_[0]);
  }
  return std::numeric_limits<double>::quiet_NaN();
}

double Distribution::mean() const {
  switch (kind_) {
    case Kind::Normal:
      return p_[0];
    case Kind::Uniform:
      return 0.5 * (p_[0] + p_[1]);
    case Kind::TruncatedNormal: {
      // mu + sd (phi(alpha) - phi(beta)) / Z (Johnson, Kotz and Balakrishnan 1994, 10.1).
      const double log_z = log_normal_interval(alpha_, beta_);
      return p_[0] + p_[1] * (phi_over(alpha_, log_z) - phi_over(beta_, log_z));
    }
    case Kind::Lognormal:
      return std::exp(p_[0] + 0.5 * p_[1] * p_[1]);
    case Kind::Triangular:
      return (p_[0] + p_[1] + p_[2]) / 3.0;
    case Kind::Fixed:
      return p_[0];
    case Kind::LogUniform:  // (b - a) / log(b / a)
      return (p_[1] - p_[0]) / std::log(p_[1] / p_[0]);
  }
  return std::numeric_limits<double>::quiet_NaN();
}

double Distribution::sd() const {
  switch (kind_) {
    case Kind::Normal:
      return p_[1];
    case Kind::Uniform:
      return (p_[1] - p_[0]) / std::sqrt(12.0);
    case Kind::TruncatedNormal: {
      // Var = sd^2 [1 + (alpha phi(alpha) - beta phi(beta))/Z - ((phi(alpha) - phi(beta))/Z)^2];
      // the bracket cancels for a truncation far in one tail (alpha > ~5 loses ~alpha^2 ulps).
      const double log_z = log_normal_interval(alpha_, beta_);
      const double ra = phi_over(alpha_, log_z), rb = phi_over(beta_, log_z);
      const double ta = std::isfinite(alpha_) ? alpha_ * ra : 0.0;
      const double tb = std::isfinite(beta_) ? beta_ * rb : 0.0;
      const double m = ra - rb;
      return p_[1] * std::sqrt(std::fmax(0.0, 1.0 + ta - tb - m * m));
    }
    case Kind::Lognormal: {
      const double s2 = p_[1] * p_[1];
      return std::exp(p_[0] + 0.5 * s2) * std::sqrt(std::expm1(s2));
    }
    case Kind::Triangular: {
      const double a = p_[0], c = p_[1], b = p_[2];
      return std::sqrt((a * a + b * b + c * c - a * b - a * c - b * c) / 18.0);
    }
    case Kind::Fixed:
      return 0.0;
    case Kind::LogUniform: {
      // E[x^2] = (b^2 - a^2) / (2 log(b / a)); the difference with mean^2 loses the digits of
      // (b/a - 1)^2 for a narrow range (b/a = 1.2 keeps ~13).
      const double a = p_[0], b = p_[1], l = std::log(b / a), m = (b - a) / l;
      return std::sqrt(std::fmax(0.0, (b - a) * (b + a) / (2.0 * l) - m * m));
    }
  }
  return std::numeric_limits<double>::quiet_NaN();
}

Germ Distribution::germ() const {
  switch (kind_) {
    case Kind::Uniform:
    case Kind::Triangular:
    case Kind::LogUniform:
    case Kind::Fixed:
      return Germ::Legendre;
    default:
      return Germ::Hermite;
  }
}

double Distribution::to_germ(double x) const {
  switch (kind_) {
    case Kind::Normal:
      return (x - p_[0]) / p_[1];
    case Kind::Uniform:
      return (2.0 * x - p_[0] - p_[1]) / (p_[1] - p_[0]);
    case Kind::Lognormal:
      return (std::log(x) - p_[0]) / p_[1];
    case Kind::TruncatedNormal:
      return normal_quantile(cdf(x));
    case Kind::Triangular:
      return 2.0 * cdf(x) - 1.0;
    case Kind::Fixed:
      return 0.0;
    case Kind::LogUniform:
      return (2.0 * std::log(x) - std::log(p_[0]) - std::log(p_[1])) / std::log(p_[1] / p_[0]);
  }
  return std::numeric_limits<double>::quiet_NaN();
}

double Distribution::from_germ(double xi) const {
  switch (kind_) {
    case Kind::Normal:
      return p_[0] + p_[1] * xi;
    case Kind::Uniform:
      return 0.5 * (p_[0] + p_[1]) + 0.5 * (p_[1] - p_[0]) * xi;
    case Kind::Lognormal:
      return std::exp(p_[0] + p_[1] * xi);
    case Kind::TruncatedNormal:
      return quantile(normal_cdf(xi));
    case Kind::Triangular:
      return quantile(std::fmin(std::fmax(0.5 * (xi + 1.0), 0.0), 1.0));
    case Kind::Fixed:
      return p_[0];
    case Kind::LogUniform: {
      const double la = std::log(p_[0]), lb = std::log(p_[1]);
      return std::exp(0.5 * (la + lb) + 0.5 * (lb - la) * xi);
    }
  }
  return std::numeric_limits<double>::quiet_NaN();
}

nlohmann::json to_json(const Distribution& d) {
  const auto num = [](double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); };
  const int np[] = {2, 2, 4, 2, 3, 1, 2};  // parameters of each Kind, in its order
  nlohmann::json p = nlohmann::json::array();
  for (int i = 0; i < np[static_cast<int>(d.kind())]; ++i) p.push_back(num(d.parameter(i)));
  return {{"kind", d.kind_name()}, {"describe", d.describe()},
          {"parameters", p},       {"mean", num(d.mean())},
          {"sd", num(d.sd())},     {"germ", d.germ() == Germ::Hermite ? "hermite" : "legendre"}};
}

}  // namespace apsis::compute

// compute/uq/test_functions.cpp: see the header; the closed forms are evaluated from the
// partial variances so that the tests compare them with the spec's printed tables.
#include "compute/uq/test_functions.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace apsis::compute {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::vector<UqVariable> numbered(const std::string& stem, size_t n, const std::string& unit,
                                 const std::string& description) {
  std::vector<UqVariable> v;
  for (size_t i = 0; i < n; ++i) v.push_back({stem + std::to_string(i + 1), unit, description});
  return v;
}

// S_i and ST_i from first-order partial variances plus the total of each input's interaction
// variances, divided by V.
ExactIndices from_partials(double mean, double variance, const std::vector<double>& first,
                           const std::vector<double>& total) {
  ExactIndices r;
  r.mean = mean;
  r.variance = variance;
  for (size_t i = 0; i < first.size(); ++i) {
    r.S.push_back(first[i] / variance);
    r.ST.push_back(total[i] / variance);
  }
  return r;
}

}  // namespace

double ishigami(double a, double b, const double* x) {
  const double s2 = std::sin(x[1]);
  return std::sin(x[0]) + a * s2 * s2 + b * std::pow(x[2], 4) * std::sin(x[0]);
}

UqModel ishigami_model(double a, double b) {
  UqModel m;
  m.name = "ishigami";
  m.inputs = numbered("x", 3, "rad", "U(-pi, pi)");
  m.outputs = {{"y", "", "Ishigami function"}};
  m.evaluate = [a, b](const double* x, double* y) {
    y[0] = ishigami(a, b, x);
    return 0;
  };
  return m;
}

ExactIndices ishigami_indices(double a, double b) {
  const double pi4 = std::pow(kPi, 4), pi8 = std::pow(kPi, 8);
  const double v = a * a / 8 + b * pi4 / 5 + b * b * pi8 / 18 + 0.5;
  const double v1 = std::pow(1 + b * pi4 / 5, 2) / 2, v2 = a * a / 8, v3 = 0;
  const double v13 = 8 * b * b * pi8 / 225;
  return from_partials(a / 2, v, {v1, v2, v3}, {v1 + v13, v2, v3 + v13});
}

double sobol_g(const std::vector<double>& a, const double* x) {
  double f = 1;
  for (size_t i = 0; i < a.size(); ++i) f *= (std::fabs(4 * x[i] - 2) + a[i]) / (1 + a[i]);
  return f;
}

UqModel sobol_g_model(const std::vector<double>& a) {
  UqModel m;
  m.name = "sobol_g";
  m.inputs = numbered("x", a.size(), "", "U(0, 1)");
  m.outputs = {{"y", "", "Sobol G function"}};
  m.evaluate = [a](const double* x, double* y) {
    y[0] = sobol_g(a, x);
    return 0;
  };
  return m;
}

ExactIndices sobol_g_indices(const std::vector<double>& a) {
  // E[|4x - 2|] = 1 and Var(|4x - 2|) = 1/3 for x ~ U(0, 1), so factor i has mean 1 and
  // variance V_i; a product of independent mean-1 factors has variance prod(1 + V_i) - 1.
  std::vector<double> vi;
  double prod = 1;
  for (double ai : a) {
    vi.push_back(1 / (3 * (1 + ai) * (1 + ai)));
    prod *= 1 + vi.back();
  }
  std::vector<double> total;
  for (double v : vi) total.push_back(v * prod / (1 + v));
  return from_partials(1, prod - 1, vi, total);
}

std::vector<double> sobol_g_salib_default_a() { return {0, 1, 4.5, 9, 99, 99, 99, 99}; }

UqModel linear_model(const std::vector<double>& c) {
  UqModel m;
  m.name = "linear";
  m.inputs = numbered("x", c.size(), "", "independent");
  m.outputs = {{"y", "", "sum_i c_i x_i"}};
  m.evaluate = [c](const double* x, double* y) {
    double s = 0;
    for (size_t i = 0; i < c.size(); ++i) s += c[i] * x[i];
    y[0] = s;
    return 0;
  };
  return m;
}

ExactIndices linear_indices(const std::vector<double>& c, const std::vector<double>& sigma,
                            const std::vector<double>& mu) {
  if (sigma.size() != c.size() || mu.size() != c.size()) {
    throw std::invalid_argument("linear_indices: c, sigma and mu must have the same size");
  }
  std::vector<double> vi;
  double v = 0, mean = 0;
  for (size_t i = 0; i < c.size(); ++i) {
    vi.push_back(c[i] * c[i] * sigma[i] * sigma[i]);
    v += vi.back();
    mean += c[i] * mu[i];
  }
  return from_partials(mean, v, vi, vi);
}

UqModel product_model() {
  UqModel m;
  m.name = "product";
  m.inputs = numbered("x", 2, "", "independent");
  m.outputs = {{"y", "", "x1 x2"}};
  m.evaluate = [](const double* x, double* y) {
    y[0] = x[0] * x[1];
    return 0;
  };
  return m;
}

ExactIndices product_indices(double mu1, double s1, double mu2, double s2) {
  const double v1 = mu2 * mu2 * s1 * s1, v2 = mu1 * mu1 * s2 * s2, v12 = s1 * s1 * s2 * s2;
  return from_partials(mu1 * mu2, v1 + v2 + v12, {v1, v2}, {v1 + v12, v2 + v12});
}

UqModel pce_oracle_model() {
  UqModel m;
  m.name = "pce_oracle";
  m.inputs = numbered("xi", 3, "", "U(-1, 1)");
  m.outputs = {{"y", "", "xi1 + xi2^2 + xi1 xi3"}};
  m.evaluate = [](const double* x, double* y) {
    y[0] = x[0] + x[1] * x[1] + x[0] * x[2];
    return 0;
  };
  return m;
}

ExactIndices pce_oracle_indices() {
  const double m2 = 1.0 / 3, m4 = 1.0 / 5;  // E[xi^2], E[xi^4] for xi ~ U(-1, 1)
  const double v1 = m2, v2 = m4 - m2 * m2, v13 = m2 * m2;
  return from_partials(m2, v1 + v2 + v13, {v1, v2, 0}, {v1 + v13, v2, v13});
}

}  // namespace apsis::compute

// compute/numerics/quadrature.h: globally adaptive Gauss-Kronrod quadrature (QUADPACK's QAG
// strategy) on top of Boost's 21-point rule.
#pragma once
#include <boost/math/quadrature/gauss.hpp>
#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <cmath>
#include <limits>
#include <queue>
#include <span>
#include <vector>

namespace apsis::compute {

struct QuadratureResult {
  double value = 0;      // the integral
  double abs_error = 0;  // estimate of |value - exact| (QUADPACK's qk21 estimate, summed)
  int segments = 0;      // pieces used
};

// Integrates f over [breakpoints.front(), breakpoints.back()], starting from the pieces between
// consecutive breakpoints and always bisecting the piece with the largest error, until the total
// error is at most max(abs_tol, rel_tol |value|), or max_segments pieces exist, or the largest
// error is at the roundoff floor: 50 rel_noise |piece| (rel_noise: the relative error of one
// value of f, machine epsilon for a plain formula, more when f carries cancellation). Unlike
// Boost's recursive integrate(), the tolerance is on the whole integral, so pieces that contribute
// nothing are not refined (the recursive form refines every piece to its own relative
// tolerance, which at Pc ~ 1e-300 tails costs 10^5 evaluations).
template <class F>
QuadratureResult integrate_adaptive(F&& f, std::span<const double> breakpoints, double rel_tol,
                                    double abs_tol = 0.0, int max_segments = 400,
                                    double rel_noise = std::numeric_limits<double>::epsilon()) {
  using Kronrod = boost::math::quadrature::gauss_kronrod<double, 21>;
  using Gauss = boost::math::quadrature::gauss<double, 10>;
  struct Piece {
    double a, b, value, error;
    bool operator<(const Piece& o) const { return error < o.error; }
  };
  // One 21-point Kronrod rule on [a, b] with QUADPACK's error estimate (qk21): the raw
  // |K21 - G10| is the error of the 10-point rule, far above K21's own; QUADPACK scales it by
  // min(1, (200 |K - G| / resasc)^1.5), resasc the rule's integral of |f - mean| (its resabs,
  // the integral of |f| for a round-off floor of the error, is not applied here).
  auto eval = [&](double a, double b) {
    const auto& xk = Kronrod::abscissa();
    const auto& wk = Kronrod::weights();
    const auto& wg = Gauss::weights();
    const double c = 0.5 * (a + b), h = 0.5 * (b - a);
    double fv1[11], fv2[11];
    const double fc = f(c);
    double resk = wk[0] * fc, resg = 0;
    // Boost's 21-point table: index 0 the centre, odd indices are the 10-point Gauss nodes.
    for (size_t j = 1; j < xk.size(); ++j) {
      fv1[j] = f(c - h * xk[j]);
      fv2[j] = f(c + h * xk[j]);
      const double sum = fv1[j] + fv2[j];
      resk += wk[j] * sum;
      if (j % 2 == 1) resg += wg[(j - 1) / 2] * sum;
    }
    const double mean = 0.5 * resk;
    double resasc = wk[0] * std::fabs(fc - mean);
    for (size_t j = 1; j < xk.size(); ++j) {
      resasc += wk[j] * (std::fabs(fv1[j] - mean) + std::fabs(fv2[j] - mean));
    }
    resk *= h;
    resg *= h;
    resasc *= h;
    double err = std::fabs(resk - resg);
    if (resasc != 0 && err != 0) err = resasc * std::min(1.0, std::pow(200 * err / resasc, 1.5));
    if (!std::isfinite(err)) err = std::fabs(resk);
    return Piece{a, b, resk, err};
  };
  std::priority_queue<Piece> pieces;
  double total = 0, error = 0;
  for (size_t i = 0; i + 1 < breakpoints.size(); ++i) {
    if (!(breakpoints[i + 1] > breakpoints[i])) continue;
    Piece p = eval(breakpoints[i], breakpoints[i + 1]);
    total += p.value;
    error += p.error;
    pieces.push(p);
  }
  int count = static_cast<int>(pieces.size());
  while (!pieces.empty() && error > std::max(abs_tol, rel_tol * std::fabs(total)) &&
         count < max_segments) {
    const Piece worst = pieces.top();
    // Every piece is at the roundoff floor of its rule (QUADPACK's test): splitting further
    // cannot lower the total error.
    if (worst.error <= 50 * rel_noise * std::fabs(worst.value)) break;
    pieces.pop();
    const double mid = 0.5 * (worst.a + worst.b);
    if (!(mid > worst.a && mid < worst.b)) break;  // cannot split further in double
    const Piece left = eval(worst.a, mid), right = eval(mid, worst.b);
    total += left.value + right.value - worst.value;
    error += left.error + right.error - worst.error;
    pieces.push(left);
    pieces.push(right);
    ++count;
  }
  // Re-sum to remove the drift of the running updates.
  QuadratureResult r;
  r.segments = count;
  while (!pieces.empty()) {
    r.value += pieces.top().value;
    r.abs_error += pieces.top().error;
    pieces.pop();
  }
  return r;
}

}  // namespace apsis::compute

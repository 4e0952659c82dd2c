// compute/numerics/quadrature.h: globally adaptive Gauss-Kronrod quadrature (QUADPACK's QAG
// strategy) on top of Boost's 21-point rule.
#pragma once
#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <cmath>
#include <limits>
#include <queue>
#include <span>
#include <vector>

namespace apsis::compute {

struct QuadratureResult {
  double value = 0;      // the integral
  double abs_error = 0;  // estimate of |value - exact| (sum of |K21 - G10| over the pieces)
  int segments = 0;      // pieces used
};

// Integrates f over [breakpoints.front(), breakpoints.back()], starting from the pieces between
// consecutive breakpoints and always bisecting the piece with the largest error, until the total
// error is at most max(abs_tol, rel_tol |value|), or max_segments pieces exist, or the largest
// error is at the roundoff floor: 50 rel_noise |piece| (rel_noise: the relative error of one
// value of f, machine epsilon for a plain formula, more when f carries cancellation). Unlike Boost's
// recursive integrate(), the tolerance is on the whole integral, so pieces that contribute
// nothing are not refined (the recursive form refines every piece to its own relative
// tolerance, which at Pc ~ 1e-300 tails costs 10^5 evaluations).
template <class F>
QuadratureResult integrate_adaptive(F&& f, std::span<const double> breakpoints, double rel_tol,
                                    double abs_tol = 0.0, int max_segments = 400,
                                    double rel_noise = std::numeric_limits<double>::epsilon()) {
  using Rule = boost::math::quadrature::gauss_kronrod<double, 21>;
  struct Piece {
    double a, b, value, error;
    bool operator<(const Piece& o) const { return error < o.error; }
  };
  auto eval = [&](double a, double b) {
    double err = 0;
    const double v = Rule::integrate(f, a, b, 0, 0.0, &err);
    return Piece{a, b, v, std::isfinite(err) ? err : std::fabs(v)};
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

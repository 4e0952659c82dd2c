#include "compute/uq/design.h"

#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

namespace apsis::compute {

Xoshiro256pp sub_stream(uint64_t seed, uint64_t stream, uint64_t index) {
  // Two SplitMix64 rounds over seed and stream: distinct (seed, stream) pairs give unrelated
  // derived seeds (a collision has probability ~2^-64).
  uint64_t s = seed;
  const uint64_t a = splitmix64_next(s);
  uint64_t t = a ^ (stream * 0x9E3779B97F4A7C15ull);
  const uint64_t derived = splitmix64_next(t);
  return Xoshiro256pp(derived, index);
}

uint64_t uniform_index(Xoshiro256pp& g, uint64_t n) {
  // Lemire (2019), "Fast random integer generation in an interval", ACM TOMACS 29(1): the high
  // word of x n is uniform on [0, n) once the low word's biased values (< 2^64 mod n) are
  // rejected.
  unsigned __int128 m = static_cast<unsigned __int128>(g()) * n;
  uint64_t low = static_cast<uint64_t>(m);
  if (low < n) {
    const uint64_t threshold = (0 - n) % n;  // 2^64 mod n
    while (low < threshold) {
      m = static_cast<unsigned __int128>(g()) * n;
      low = static_cast<uint64_t>(m);
    }
  }
  return static_cast<uint64_t>(m >> 64);
}

Eigen::MatrixXd monte_carlo_design(int n, int k, uint64_t seed, uint64_t stream) {
  if (n < 0 || k < 0) throw std::invalid_argument("monte_carlo_design: negative size");
  Eigen::MatrixXd u(n, k);
  for (int j = 0; j < k; ++j) {
    Xoshiro256pp g = sub_stream(seed, stream, static_cast<uint64_t>(j));
    for (int i = 0; i < n; ++i) u(i, j) = g.uniform_open();
  }
  return u;
}

Eigen::MatrixXd latin_hypercube(int n, int k, uint64_t seed, uint64_t stream,
                                LhsCentring centring) {
  if (n < 1 || k < 0) throw std::invalid_argument("latin_hypercube: needs n >= 1 and k >= 0");
  Eigen::MatrixXd u(n, k);
  std::vector<int> perm(static_cast<size_t>(n));
  for (int j = 0; j < k; ++j) {
    Xoshiro256pp g = sub_stream(seed, stream, static_cast<uint64_t>(j));
    std::iota(perm.begin(), perm.end(), 0);
    // Fisher-Yates (Durstenfeld 1964): every permutation equally likely.
    for (int i = n - 1; i > 0; --i) {
      const int r = static_cast<int>(uniform_index(g, static_cast<uint64_t>(i) + 1));
      std::swap(perm[static_cast<size_t>(i)], perm[static_cast<size_t>(r)]);
    }
    for (int i = 0; i < n; ++i) {
      const int s = perm[static_cast<size_t>(i)];
      if (centring == LhsCentring::Centred) {
        u(i, j) = (s + 0.5) / n;
      } else {
        // w in (0, 1); (s + w)/N can round up onto the stratum's upper edge (and to 1 for the
        // last one) when N is large: keep it strictly inside [s/N, (s+1)/N).
        const double v = (s + g.uniform_open()) / n;
        const double edge = static_cast<double>(s + 1) / n;
        u(i, j) = v < edge ? v : std::nextafter(edge, 0.0);
      }
    }
  }
  return u;
}

Eigen::MatrixXd map_design(const Eigen::MatrixXd& u,
                           const std::vector<Distribution>& distributions) {
  if (u.cols() != static_cast<Eigen::Index>(distributions.size())) {
    throw std::invalid_argument("map_design: the design has " + std::to_string(u.cols()) +
                                " columns for " + std::to_string(distributions.size()) +
                                " distributions");
  }
  Eigen::MatrixXd x(u.rows(), u.cols());
  for (Eigen::Index j = 0; j < u.cols(); ++j) {
    const Distribution& d = distributions[static_cast<size_t>(j)];
    for (Eigen::Index i = 0; i < u.rows(); ++i) x(i, j) = d.quantile(u(i, j));
  }
  return x;
}

}  // namespace apsis::compute

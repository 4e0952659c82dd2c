// bench/uq_bench.cpp: the costs of compute/uq at the MAV study's sizes (spec uq-mav.md 2.7):
// a PCE least-squares fit of 10,000 runs on 28 inputs, total degree 3, interaction order 2
// (1219 terms); the pick-freeze bootstrap; a CART tree on 10,000 x 28.
#include <benchmark/benchmark.h>

#include "compute/stats/random.h"
#include "compute/uq/cart.h"
#include "compute/uq/pce.h"
#include "compute/uq/sobol.h"

namespace {

using namespace apsis::compute;

Eigen::MatrixXd uniform(int n, int k, uint64_t seed) {
  Xoshiro256pp g(seed);
  Eigen::MatrixXd u(n, k);
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < k; ++c) u(r, c) = g.uniform_open();
  return u;
}

void BM_PceFit(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0)), k = 28, outputs = 8;
  const auto indices = total_degree_indices(k, 3, 2);
  const Eigen::MatrixXd xi = (uniform(n, k, 1).array() * 2 - 1).matrix();
  Eigen::MatrixXd y(n, outputs);
  for (int o = 0; o < outputs; ++o)
    y.col(o) = xi.col(o).array().sin() + xi.col(o + 1).array().square();
  for (auto _ : state)
    benchmark::DoNotOptimize(fit_pce(xi, std::vector<Germ>(k, Germ::Legendre), y, indices));
  state.counters["terms"] = static_cast<double>(indices.size());
}
BENCHMARK(BM_PceFit)->Arg(2500)->Arg(10000)->Unit(benchmark::kSecond)->Iterations(1);

void BM_SobolBootstrap(benchmark::State& state) {
  const int n = 315, k = 38, outputs = 10;  // the paper's design: 12,600 runs
  const Eigen::MatrixXd y = uniform(n * (k + 2), outputs, 2);
  for (auto _ : state) benchmark::DoNotOptimize(sobol_indices(y, k, {1000, 1}));
}
BENCHMARK(BM_SobolBootstrap)->Unit(benchmark::kMillisecond);

void BM_Cart(benchmark::State& state) {
  const int n = 10000, k = 28;
  const Eigen::MatrixXd X = uniform(n, k, 3);
  std::vector<int> y(n);
  for (int i = 0; i < n; ++i) y[i] = (X(i, 0) > 0.7) != (X(i, 5) < 0.1) ? 1 : 0;
  CartOptions o;
  o.max_depth = 5;
  o.min_samples_leaf = 100;
  for (auto _ : state) benchmark::DoNotOptimize(fit_cart(X, y, 2, o));
}
BENCHMARK(BM_Cart)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();

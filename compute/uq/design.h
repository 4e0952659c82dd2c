// compute/uq/design.h: sampling designs on the unit hypercube and their map to the inputs'
// distributions (../shared/specs/uq-mav.md 2.1, 2.3). A design is an N x k matrix of u in (0, 1),
// one row a run, one column an input; map_design turns it into input values by each input's
// quantile function.
#pragma once
#include <Eigen/Dense>
#include <cstdint>
#include <vector>

#include "compute/stats/random.h"
#include "compute/uq/distribution.h"

namespace apsis::compute {

// The generator of sub-stream `index` (a column of a design, a bootstrap) of stream `stream`
// of seed `seed`: SplitMix64 mixes (seed, stream) into a derived seed and `index` selects the
// xoshiro stream of that seed, so adding a column or a bootstrap never changes the draws of
// another (spec 2.1: one master seed, sub-streams per purpose).
Xoshiro256pp sub_stream(uint64_t seed, uint64_t stream, uint64_t index);

// An unbiased integer in [0, n) for n >= 1: Lemire's (2019) multiply-and-reject method, so
// permutations and bootstrap indices do not depend on a library's distributions.
uint64_t uniform_index(Xoshiro256pp& g, uint64_t n);

// Plain Monte Carlo: N x k independent uniforms on (0, 1), column j from sub_stream(seed,
// stream, j) (53-bit uniforms, never 0 or 1).
Eigen::MatrixXd monte_carlo_design(int n, int k, uint64_t seed, uint64_t stream = 0);

enum class LhsCentring {
  Random,   // u = (pi(i) + w)/N, w ~ U(0, 1): the SALib / DAKOTA default
  Centred,  // u = (pi(i) + 0.5)/N: the midpoint of each stratum
};

// Latin hypercube (McKay, Beckman and Conover 1979): for each column j an independent random
// permutation pi_j of {0..N-1} (Fisher-Yates) and u_ij = (pi_j(i) + w_ij)/N, so each of the N
// equiprobable strata of every marginal holds exactly one point. Column j uses only
// sub_stream(seed, stream, j): adding a column does not change the others. Requires n >= 1,
// k >= 0.
Eigen::MatrixXd latin_hypercube(int n, int k, uint64_t seed, uint64_t stream = 0,
                                LhsCentring centring = LhsCentring::Random);

// X(i, j) = distributions[j].quantile(U(i, j)) in the inputs' units. Throws
// std::invalid_argument when U has not distributions.size() columns.
Eigen::MatrixXd map_design(const Eigen::MatrixXd& u,
                           const std::vector<Distribution>& distributions);

}  // namespace apsis::compute

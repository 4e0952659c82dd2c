// The "mc" method of compute/pc/monte_carlo.h: linear relative motion, plain sampling.
#include <algorithm>
#include <vector>

#include "compute/numerics/vector_math.h"
#include "compute/pc/monte_carlo.h"
#include "compute/pc/monte_carlo_shared.h"
#include "compute/pc/pc_methods.h"
#include "compute/stats/random.h"

namespace apsis::compute {
namespace {

using namespace mc_detail;

constexpr int64_t kMcBlock = 1 << 16;
// Trials a batch: their 6 x 1024 normals (48 KB) stay in the L1 and L2 caches between the
// generator and the hit test.
constexpr int64_t kBatch = 1024;

// Hits among n trials of the linear model whose standard normals are z[j n + i] (coordinate j of
// trial i, n values a coordinate). A plain loop over structure-of-arrays input with no branch,
// compiled for AVX-512 and AVX2 too (compute/numerics/vector_math.h): each trial is the same
// arithmetic, in the same order, as one trial of the scalar loop it replaced, so the test
// |r x v|^2 < HBR^2 |v|^2 rounds alike on every path. The 21 factor entries and the mean are
// locals so the loop runs from registers.
APSIS_VECTOR_CLONES int64_t linear_hits_batch(const double* __restrict z, int64_t n,
                                              const double* mean, const double* factor,
                                              double hbr2) {
  const double* __restrict z0 = z, * __restrict z1 = z + n, * __restrict z2 = z + 2 * n;
  const double* __restrict z3 = z + 3 * n, * __restrict z4 = z + 4 * n, * __restrict z5 = z + 5 * n;
  const double m0 = mean[0], m1 = mean[1], m2 = mean[2], m3 = mean[3], m4 = mean[4], m5 = mean[5];
  const auto l = [factor](int r, int c) { return factor[6 * c + r]; };  // column-major 6x6
  const double l00 = l(0, 0);
  const double l10 = l(1, 0), l11 = l(1, 1);
  const double l20 = l(2, 0), l21 = l(2, 1), l22 = l(2, 2);
  const double l30 = l(3, 0), l31 = l(3, 1), l32 = l(3, 2), l33 = l(3, 3);
  const double l40 = l(4, 0), l41 = l(4, 1), l42 = l(4, 2), l43 = l(4, 3), l44 = l(4, 4);
  const double l50 = l(5, 0), l51 = l(5, 1), l52 = l(5, 2), l53 = l(5, 3), l54 = l(5, 4),
               l55 = l(5, 5);
  int64_t hits = 0;
  for (int64_t i = 0; i < n; ++i) {
    const double x = m0 + l00 * z0[i];
    const double y = m1 + l10 * z0[i] + l11 * z1[i];
    const double z = m2 + l20 * z0[i] + l21 * z1[i] + l22 * z2[i];
    const double vx = m3 + l30 * z0[i] + l31 * z1[i] + l32 * z2[i] + l33 * z3[i];
    const double vy = m4 + l40 * z0[i] + l41 * z1[i] + l42 * z2[i] + l43 * z3[i] + l44 * z4[i];
    const double vz =
        m5 + l50 * z0[i] + l51 * z1[i] + l52 * z2[i] + l53 * z3[i] + l54 * z4[i] + l55 * z5[i];
    const double cx = y * vz - z * vy, cy = z * vx - x * vz, cz = x * vy - y * vx;
    hits += (cx * cx + cy * cy + cz * cz < hbr2 * (vx * vx + vy * vy + vz * vz)) ? 1 : 0;
  }
  return hits;
}

// Hits among n trials drawn from g, a batch at a time.
int64_t linear_hits(const Vector6d& m, const Matrix6d& l, double hbr2, NormalBatches& g,
                    int64_t n) {
  alignas(64) double z[6 * kBatch];
  int64_t hits = 0;
  for (int64_t done = 0; done < n; done += kBatch) {
    const int64_t b = std::min(kBatch, n - done);
    g.fill(z, static_cast<size_t>((6 * b + 15) / 16 * 16));  // the generator fills 16 at a time
    hits += linear_hits_batch(z, b, m.data(), l.data(), hbr2);
  }
  return hits;
}

}  // namespace

PcResult pc_mc(const PcInput& in, const PcOptions& opt) {
  if (!in.has_states) return no_states("mc");
  const RelativeGaussian rg = relative_gaussian(in);
  bool clipped = false;
  const Matrix6d l = psd_factor<6>(rg.cov, &clipped);
  const int64_t n = opt.samples > 0 ? opt.samples : default_trials(in, opt, 1e6, 2e7);
  const int64_t n_blocks = block_count(n, kMcBlock);
  const double hbr2 = in.hbr > 0 ? in.hbr * in.hbr : 0.0;
  std::vector<int64_t> hits(n_blocks, 0);
  for_each_block(n_blocks, opt.threads, [&](int64_t b) {
    NormalBatches g(opt.seed, stream_id(kTagMc, b));
    hits[b] = linear_hits(rg.mean, l, hbr2, g, std::min(kMcBlock, n - b * kMcBlock));
  });
  int64_t total = 0;
  for (const int64_t h : hits) total += h;
  PcResult r = binomial_result("mc", total, n);
  if (clipped) r.warnings.push_back(kClipWarning);
  warn_linear_tilt(rg, r.warnings);
  return r;
}

std::unique_ptr<PcMethod> make_mc_method() {
  return std::make_unique<MonteCarloMethod>(
      "mc",
      "Monte Carlo, linear relative motion: 6-D Gaussian relative state at TCA, hit when "
      "the straight-line closest approach is inside the HBR (Clopper-Pearson 95 %)",
      pc_mc);
}

}  // namespace apsis::compute

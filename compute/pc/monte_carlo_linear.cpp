// The "mc" method of compute/pc/monte_carlo.h: linear relative motion, plain sampling.
#include <vector>

#include "compute/pc/monte_carlo.h"
#include "compute/pc/monte_carlo_shared.h"
#include "compute/pc/pc_methods.h"
#include "compute/stats/random.h"

namespace apsis::compute {
namespace {

using namespace mc_detail;

constexpr int64_t kMcBlock = 1 << 16;

// Hits among n trials of the linear model. The 21 factor entries and the mean live in locals so
// the loop runs from registers; no allocation, no branch but the hit count and the rare slow
// ziggurat path.
int64_t linear_hits(const Vector6d& m, const Matrix6d& l, double hbr2, Xoshiro256pp& g,
                    const ZigguratTables& t, int64_t n) {
  const double m0 = m(0), m1 = m(1), m2 = m(2), m3 = m(3), m4 = m(4), m5 = m(5);
  const double l00 = l(0, 0);
  const double l10 = l(1, 0), l11 = l(1, 1);
  const double l20 = l(2, 0), l21 = l(2, 1), l22 = l(2, 2);
  const double l30 = l(3, 0), l31 = l(3, 1), l32 = l(3, 2), l33 = l(3, 3);
  const double l40 = l(4, 0), l41 = l(4, 1), l42 = l(4, 2), l43 = l(4, 3), l44 = l(4, 4);
  const double l50 = l(5, 0), l51 = l(5, 1), l52 = l(5, 2), l53 = l(5, 3), l54 = l(5, 4),
               l55 = l(5, 5);
  int64_t hits = 0;
  for (int64_t i = 0; i < n; ++i) {
    double z0, z1, z2, z3, z4, z5;
    standard_normal_pair(g, t, z0, z1);
    standard_normal_pair(g, t, z2, z3);
    standard_normal_pair(g, t, z4, z5);
    const double x = m0 + l00 * z0;
    const double y = m1 + l10 * z0 + l11 * z1;
    const double z = m2 + l20 * z0 + l21 * z1 + l22 * z2;
    const double vx = m3 + l30 * z0 + l31 * z1 + l32 * z2 + l33 * z3;
    const double vy = m4 + l40 * z0 + l41 * z1 + l42 * z2 + l43 * z3 + l44 * z4;
    const double vz = m5 + l50 * z0 + l51 * z1 + l52 * z2 + l53 * z3 + l54 * z4 + l55 * z5;
    const double cx = y * vz - z * vy, cy = z * vx - x * vz, cz = x * vy - y * vx;
    hits += (cx * cx + cy * cy + cz * cz < hbr2 * (vx * vx + vy * vy + vz * vz)) ? 1 : 0;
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
  const ZigguratTables& tables = ziggurat_tables();
  const double hbr2 = in.hbr > 0 ? in.hbr * in.hbr : 0.0;
  std::vector<int64_t> hits(n_blocks, 0);
  for_each_block(n_blocks, opt.threads, [&](int64_t b) {
    Xoshiro256pp g(opt.seed, stream_id(kTagMc, b));
    hits[b] = linear_hits(rg.mean, l, hbr2, g, tables, std::min(kMcBlock, n - b * kMcBlock));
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

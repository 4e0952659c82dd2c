// Tests of compute/pc/monte_carlo.h ("mc", "mc_twobody", "mc_importance") and of the generator
// under them (compute/stats/random.h): against pc_foster (the 2-D reference, accurate to 1e-10)
// on fast encounters, against NASA CARA's Monte Carlo counts in ../shared/reference/
// pc_cara.json (Alfano 2009 cases and the 53 CDMs' SDMC), and statistically against themselves
// (determinism, interval coverage over seeds). All tests are seeded, so they give the same
// verdict on every run; their tolerances are binomial at the 1e-3 level.
#include "compute/pc/monte_carlo.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <boost/math/distributions/binomial.hpp>
#include <boost/math/special_functions/beta.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "compute/ccsds/cdm_reader.h"
#include "compute/conjunction/conjunction.h"
#include "compute/conjunction/encounter.h"
#include "compute/pc/foster.h"
#include "compute/pc/monte_carlo_shared.h"
#include "compute/pc/pc_methods.h"
#include "compute/propagate/two_body.h"
#include "compute/stats/random.h"
#include "tests/support/cases.h"
#include "tests/support/shared.h"

namespace apsis::compute {
namespace {

using test::pc_input_from_case;

// The demo event, read as the CLI reads it.
PcInput default_event(Conjunction* out = nullptr) {
  const Conjunction c = conjunction_from_cdm(
      read_cdm_file((test::source_dir() / "data/events/default.cdm").string()));
  if (out) *out = c;
  return pc_input(c, make_encounter(c));
}

nlohmann::json cara_cases() {
  return test::load_json(test::shared_dir() / "reference/pc_cara.json");
}

// Two-sided p-value of the pooled two-proportion z-test (CARA's acceptance test for Monte Carlo
// values, ../shared/specs/pc-cara-notes.md 5.12).
double two_proportion_p(double k1, double n1, double k2, double n2) {
  const double p = (k1 + k2) / (n1 + n2);
  const double se = std::sqrt(p * (1 - p) * (1 / n1 + 1 / n2));
  if (!(se > 0)) return k1 / n1 == k2 / n2 ? 1.0 : 0.0;
  return std::erfc(std::fabs(k1 / n1 - k2 / n2) / se / std::sqrt(2.0));
}

// The smallest number of successes out of n at rate q that is not rejected at level alpha
// (lower tail): the binomial tolerance of a coverage count.
int binomial_lower_bound(int n, double q, double alpha = 1e-3) {
  const boost::math::binomial_distribution<double> b(n, q);
  int k = 0;
  while (k < n && boost::math::cdf(b, k) <= alpha) ++k;
  return k;
}

// Clopper-Pearson interval at confidence conf (for the wider checks).
std::pair<double, double> clopper_pearson(int64_t k, int64_t n, double conf) {
  const double a = 0.5 * (1 - conf);
  const double lo = k == 0 ? 0.0 : boost::math::ibeta_inv(double(k), double(n - k + 1), a);
  const double hi = k == n ? 1.0 : boost::math::ibeta_inv(double(k + 1), double(n - k), 1 - a);
  return {lo, hi};
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// ---- the generator --------------------------------------------------------------------------

TEST(MonteCarloRandom, ZigguratNormalMomentsAndTails) {
  // Expected values: the standard normal (moments 0, 1, 0, 3; tail and central probabilities
  // from erfc). Tolerances: 5 standard errors of each estimate over 4e6 draws.
  const ZigguratTables& t = ziggurat_tables();
  // The table closes: the recursion from x[255] gives x[256] = 0 to rounding (layer areas V,
  // Marsaglia and Tsang's 4.92867323399e-3).
  EXPECT_NEAR(t.v, 4.92867323399e-3, 1e-13);
  EXPECT_GT(t.x[255], 0.0);
  EXPECT_NEAR(t.x[255] * (std::exp(-0.5 * t.x[255] * t.x[255]) - 1.0) + t.v, 0.0, 1e-14);
  // Three forms: one normal a draw, two a draw, and the batches of the linear Monte Carlo.
  for (const int form : {0, 1, 2}) {
    Xoshiro256pp g(12345, form);
    NormalBatches batches(12345, form);
    constexpr int kN = 4000000;
    std::vector<double> batch;
    if (form == 2) {
      batch.resize(kN);
      batches.fill(batch.data(), kN);
    }
    const bool pairs = form != 0;
    double m1 = 0, m2 = 0, m3 = 0, m4 = 0;
    int64_t tail = 0, central = 0;
    for (int i = 0; i < kN; i += 2) {
      double a, b;
      if (form == 2) {
        a = batch[i];
        b = batch[i + 1];
      } else if (pairs) {
        standard_normal_pair(g, t, a, b);
      } else {
        a = standard_normal(g, t);
        b = standard_normal(g, t);
      }
      for (const double x : {a, b}) {
        m1 += x;
        m2 += x * x;
        m3 += x * x * x;
        m4 += x * x * x * x;
        tail += std::fabs(x) > ZigguratTables::kR;
        central += std::fabs(x) < 0.5;
      }
    }
    m1 /= kN, m2 /= kN, m3 /= kN, m4 /= kN;
    const double sn = 5.0 / std::sqrt(double(kN));
    EXPECT_NEAR(m1, 0.0, sn) << form;
    EXPECT_NEAR(m2, 1.0, sn * std::sqrt(2.0)) << form;
    EXPECT_NEAR(m3, 0.0, sn * std::sqrt(15.0)) << form;
    EXPECT_NEAR(m4, 3.0, sn * std::sqrt(96.0)) << form;
    const double p_tail = std::erfc(ZigguratTables::kR / std::sqrt(2.0));  // 2.6e-4
    const double p_central = std::erf(0.5 / std::sqrt(2.0));
    EXPECT_NEAR(double(tail) / kN, p_tail, 5 * std::sqrt(p_tail / kN)) << form;
    EXPECT_NEAR(double(central) / kN, p_central, 5 * std::sqrt(0.25 / kN)) << form;
  }
  // Streams of one seed differ from the first draw on.
  Xoshiro256pp s0(7, 0), s1(7, 1), t0(8, 0);
  const uint64_t a = s0(), b = s1(), c = t0();
  EXPECT_NE(a, b);
  EXPECT_NE(a, c);
}

TEST(MonteCarloRandom, BatchNormalsAreTheLanesOfTheJumpedStream) {
  // Expected values from the scalar pieces of compute/stats/random.h, not from the batch code:
  // lane k of NormalBatches(seed, stream) is Xoshiro256pp(seed, stream) jumped k times, its
  // words interleaved lane by lane (word i from lane i mod 8), each word's low and high halves
  // giving normals 2i and 2i + 1 by the ziggurat's 24-bit fast path where that accepts (the
  // other 1.5 % are drawn afresh by the wedge and tail, from the stream jumped 8 times). Every
  // instruction set the CPU has must give the same bits.
  const ZigguratTables& t = ziggurat_tables();
  constexpr int kWords = 4096;
  std::vector<Xoshiro256pp> lanes;
  Xoshiro256pp g(77, 5);
  for (int k = 0; k < NormalBatches::kLanes; ++k) {
    lanes.push_back(g);
    g.jump();
  }
  std::vector<double> expected(2 * kWords, std::nan(""));
  for (int i = 0; i < kWords; ++i) {
    const uint64_t bits = lanes[i % NormalBatches::kLanes]();
    for (int h = 0; h < 2; ++h) {
      const uint32_t half = static_cast<uint32_t>(bits >> (32 * h));
      const int layer = static_cast<int>(half & 0xFF);
      const int32_t u = static_cast<int32_t>(half) >> 8;
      if (std::abs(u) < t.limit24[layer]) expected[2 * i + h] = u * t.scale24[layer];
    }
  }
  std::vector<double> baseline;
  for (const auto isa :
       {NormalBatches::Isa::kBaseline, NormalBatches::Isa::kAvx2, NormalBatches::Isa::kAvx512}) {
    if (!NormalBatches::supported(isa)) {
      std::printf("  instruction set %d not on this CPU: skipped\n", static_cast<int>(isa));
      continue;
    }
    NormalBatches b(77, 5);
    std::vector<double> z(2 * kWords);
    // In two calls, the second not a whole piece of 1024: the lanes carry over.
    b.fill_with(isa, z.data(), 2 * kWords - 1008);
    b.fill_with(isa, z.data() + 2 * kWords - 1008, 1008);
    int fast = 0;
    for (int i = 0; i < 2 * kWords; ++i) {
      if (std::isnan(expected[i])) {
        EXPECT_TRUE(std::isfinite(z[i])) << i;
        continue;
      }
      ++fast;
      ASSERT_EQ(z[i], expected[i]) << "isa " << static_cast<int>(isa) << " normal " << i;
    }
    EXPECT_GT(fast, 0.98 * 2 * kWords);
    if (baseline.empty()) {
      baseline = z;
    } else {
      for (int i = 0; i < 2 * kWords; ++i) ASSERT_EQ(z[i], baseline[i]) << i;
    }
  }
  // A jump moves the state: the lanes differ from their first word on.
  Xoshiro256pp a(77, 5), jumped = a;
  jumped.jump();
  EXPECT_NE(a(), jumped());
}

// ---- "mc" -----------------------------------------------------------------------------------

TEST(MonteCarloLinear, AgreesWithFosterOnFastEncounters) {
  APSIS_REQUIRE_SHARED();
  // Expected: pc_foster (TCA-adjusted 2-D Pc, 1e-10 relative; foster_test.cpp checks it against
  // CARA) of the demo event (data/events/default.cdm) and of the 53 CARA CDMs'
  // (../shared/reference/pc_cara.json, group cara_pcmethod_53) fast encounters: relative speed
  // above 1 km/s, 2-D Pc above 1e-4, no 2-D usage violation in CARA's spreadsheet, and no
  // warning from "mc" itself that linear motion strays from 2-D Pc (see monte_carlo.h; the
  // flagged CDMs are the next test's subject). Each case must hold foster inside its 99.9 %
  // interval, and the number inside the reported 95 % interval must pass the binomial bound.
  std::vector<std::pair<std::string, PcInput>> cases{{"default.cdm", default_event()}};
  for (const auto& c : cara_cases()) {
    if (c["group"] != "cara_pcmethod_53") continue;
    if (c["expected_aux"]["Vrel_mps"].get<double>() < 1000) continue;
    if (c["expected_aux"]["ViolationsPc2D"].get<int>() != 0) continue;
    if (c["expected"]["Pc2D_PcCircle_TCAadj"].get<double>() < 1e-4) continue;
    cases.emplace_back(c["name"], pc_input_from_case(c));
  }
  ASSERT_GE(cases.size(), 10u);
  int n = 0, inside95 = 0;
  for (const auto& [name, in] : cases) {
    const double pf = pc_foster(in.plane, in.hbr).pc;
    PcOptions opt;
    opt.samples = static_cast<int64_t>(std::min(1e7, 4e4 / pf));  // ~4e4 hits: +-1 %
    const PcResult r = pc_mc(in, opt);
    if (!r.warnings.empty()) {
      std::printf("  skipped (linear motion flagged): %s\n", name.c_str());
      continue;
    }
    ++n;
    ASSERT_TRUE(r.interval);
    EXPECT_EQ(r.interval->kind, "95 % Clopper-Pearson");
    EXPECT_EQ(r.samples, opt.samples);
    EXPECT_DOUBLE_EQ(r.pc, double(r.hits) / r.samples);
    const auto [lo, hi] = clopper_pearson(r.hits, r.samples, 0.999);
    EXPECT_LE(lo, pf) << name;
    EXPECT_GE(hi, pf) << name;
    inside95 += r.interval->lo <= pf && pf <= r.interval->hi;
    std::printf("  %-60s foster %.5e  mc %.5e [%.5e, %.5e]\n", name.c_str(), pf, r.pc,
                r.interval->lo, r.interval->hi);
  }
  EXPECT_GE(n, 10);
  EXPECT_GE(inside95, binomial_lower_bound(n, 0.95));
  std::printf("mc vs foster: %d of %d cases inside the 95 %% interval\n", inside95, n);
}

TEST(MonteCarloLinear, WarnsWhereLinearMotionLeavesTheOrbit) {
  APSIS_REQUIRE_SHARED();
  // CARA CDM 25994/26980 (pc_cara.json, cara_pcmethod_53): 14.9 km/s, a 16 km along-track
  // sigma; 2-D Pc 1.08e-4 and CARA's SDMC 1.07e-4 agree, but the straight line through each
  // drawn state leaves the orbit by ~19 m (the plane's thin sigma is 15 m): "mc" finds almost
  // no hit and must say why. mc_twobody, drawn along the orbit, agrees with CARA (tested below).
  for (const auto& c : cara_cases()) {
    if (c["name"] != "cara_pcmethod_000025994_conj_000026980_20220928_223445") continue;
    const PcInput in = pc_input_from_case(c);
    PcOptions opt;
    opt.samples = 2000000;
    const PcResult r = pc_mc(in, opt);
    ASSERT_EQ(r.warnings.size(), 1u);
    EXPECT_NE(r.warnings[0].find("mc_twobody"), std::string::npos) << r.warnings[0];
    EXPECT_LT(r.pc, 0.2 * pc_foster(in.plane, in.hbr).pc);
    return;
  }
  FAIL() << "case not found";
}

TEST(MonteCarloLinear, SameSeedSameResultWhateverTheThreads) {
  // Determinism by construction (fixed blocks, one stream each): the same seed must give the
  // same bits for 1, 2 and 3 threads and on a second call; another seed must differ. The count
  // is deliberately not a multiple of the block size.
  const PcInput in = default_event();
  PcOptions opt;
  opt.samples = 3000001;
  opt.threads = 1;
  const PcResult ref = pc_mc(in, opt);
  for (const int th : {2, 3, 0, 1}) {
    opt.threads = th;
    const PcResult r = pc_mc(in, opt);
    EXPECT_EQ(r.hits, ref.hits) << th;
    EXPECT_EQ(r.pc, ref.pc) << th;
    EXPECT_EQ(r.interval->lo, ref.interval->lo) << th;
  }
  opt.seed += 1;
  EXPECT_NE(pc_mc(in, opt).hits, ref.hits);
  // The same for the other two methods (their sums are reduced in block order).
  PcOptions o2;
  o2.samples = 40000;
  o2.threads = 1;
  const PcResult tb1 = pc_mc_twobody(in, o2), is1 = pc_mc_importance(in, o2);
  o2.threads = 2;
  const PcResult tb2 = pc_mc_twobody(in, o2), is2 = pc_mc_importance(in, o2);
  EXPECT_EQ(tb1.hits, tb2.hits);
  EXPECT_EQ(is1.pc, is2.pc);
  EXPECT_EQ(is1.interval->hi, is2.interval->hi);
  EXPECT_EQ(pc_mc_importance(in, o2).pc, is2.pc);
}

TEST(MonteCarloLinear, IntervalCoversFosterInAbout95PercentOfSeeds) {
  APSIS_REQUIRE_SHARED();
  // Coverage study: 200 seeds of 1e6 trials (~1200 hits each) on CARA CDM 25994/26132
  // (pc_cara.json, cara_pcmethod_53; 4.5 km/s, 2-D Pc 1.22e-3, where 1e7 trials of "mc" match
  // foster to 0.1 sigma). The Clopper-Pearson interval is exact-conservative, so at least 95 %
  // of the intervals must hold foster, less the binomial tolerance at 1e-3 (179 of 200); the
  // mean half-width must be the binomial one, 1.96 sqrt(p (1 - p) / n), within 5 %.
  PcInput in;
  for (const auto& c : cara_cases()) {
    if (c["name"] == "cara_pcmethod_000025994_conj_000026132_20220224_100307") {
      in = pc_input_from_case(c);
    }
  }
  ASSERT_TRUE(in.has_states);
  const double pf = pc_foster(in.plane, in.hbr).pc;
  constexpr int kSeeds = 200;
  int covered = 0;
  double half = 0;
  PcOptions opt;
  opt.samples = 1000000;
  for (int s = 0; s < kSeeds; ++s) {
    opt.seed = 1000 + s;
    const PcResult r = pc_mc(in, opt);
    covered += r.interval->lo <= pf && pf <= r.interval->hi;
    half += 0.5 * (r.interval->hi - r.interval->lo) / kSeeds;
  }
  const double expected_half = 1.96 * std::sqrt(pf * (1 - pf) / opt.samples);
  std::printf("coverage %d / %d (bound %d), mean half-width %.4g (binomial %.4g)\n", covered,
              kSeeds, binomial_lower_bound(kSeeds, 0.95), half, expected_half);
  EXPECT_GE(covered, binomial_lower_bound(kSeeds, 0.95));
  EXPECT_NEAR(half / expected_half, 1.0, 0.05);
}

TEST(MonteCarloLinear, MethodInterfaceAndEdges) {
  // The three methods are listed, need states, and refuse a plane-only input with NaN and a
  // warning; HBR = 0 has no hit.
  for (const char* name : {"mc", "mc_twobody", "mc_importance"}) {
    const PcMethod* m = find_pc_method(name);
    ASSERT_NE(m, nullptr) << name;
    EXPECT_TRUE(m->needs_states());
    const PcResult r = m->compute(pc_input_principal(10, 20, 30, 40, 5));
    EXPECT_TRUE(std::isnan(r.pc)) << name;
    EXPECT_FALSE(r.warnings.empty()) << name;
  }
  PcInput in = default_event();
  in.hbr = 0;
  PcOptions opt;
  opt.samples = 100000;
  EXPECT_EQ(pc_mc(in, opt).hits, 0);
  EXPECT_EQ(pc_mc_importance(in, opt).pc, 0.0);
  EXPECT_EQ(pc_mc_twobody(in, opt).hits, 0);
  // The default trial count follows the documented rule: 384 (1 - p) / p at the demo's 2-D Pc
  // (2.38e-4: 1.61e6 trials).
  in = default_event();
  const double pf = pc_foster(in.plane, in.hbr).pc;
  const PcResult r = find_pc_method("mc")->compute(in);
  EXPECT_EQ(r.samples, static_cast<int64_t>(std::ceil(1.96 * 1.96 * (1 - pf) / (0.01 * pf))));
  EXPECT_LT((r.interval->hi - r.interval->lo) / 2 / r.pc, 0.11);
}

// ---- "mc_twobody" -------------------------------------------------------------------------

// Runs mc_twobody on a case and compares with CARA's hits / trials by the two-proportion test.
struct TwoBodyCheck {
  std::string name;
  double pc = 0, ref = 0, p_value = 0, seconds = 0;
};

TwoBodyCheck check_twobody(const nlohmann::json& c, double ref_hits, double ref_trials,
                           std::optional<EncounterWindow> window, double max_trials) {
  const PcInput in = pc_input_from_case(c);
  const double ref = ref_hits / ref_trials;
  PcOptions opt;
  // ~3000 hits where affordable (a +-3.6 % interval), at most max_trials.
  opt.samples = static_cast<int64_t>(std::clamp(3000.0 / ref, 1e5, max_trials));
  const auto t0 = std::chrono::steady_clock::now();
  const PcResult r = pc_mc_twobody(in, opt, window);
  TwoBodyCheck k;
  k.seconds = seconds_since(t0);
  k.name = c["name"];
  k.pc = r.pc;
  k.ref = ref;
  k.p_value = two_proportion_p(r.hits, r.samples, ref_hits, ref_trials);
  std::printf("  %-58s n %8lld  pc %.5e  CARA %.5e  p %.3g  %.2f s\n", k.name.c_str(),
              static_cast<long long>(r.samples), r.pc, ref, k.p_value, k.seconds);
  return k;
}

TEST(MonteCarloTwoBody, CaraExampleWhere2dPcFails) {
  APSIS_REQUIRE_SHARED();
  // CARA's Pc3D_Hall example 2 (METOP-A, 66.8 m/s, pc_cara.json cara_example2_2D_underestimates):
  // linear 2-D Pc 2.27e-20, but CARA's two-body Monte Carlo finds 19384 hits in 1e9 trials
  // (expected.Pc_MC_TwoBody_1e9 = 1.938e-5, 95 % [1.911e-5, 1.966e-5]). 3e6 trials here.
  for (const auto& c : cara_cases()) {
    if (c["name"] != "cara_example2_2D_underestimates") continue;
    const TwoBodyCheck k = check_twobody(c, 19384, 1e9, std::nullopt, 3e6);
    EXPECT_GT(k.p_value, 1e-3) << k.pc << " vs CARA " << k.ref;
    EXPECT_GT(k.pc, 1e-6);  // fifteen orders of magnitude above the 2-D Pc
  }
}

TEST(MonteCarloTwoBody, Alfano2009AgainstCaraMonteCarlo) {
  APSIS_REQUIRE_SHARED();
  // Expected: CARA's two-body Monte Carlo of the 12 Alfano (2009) cases, 1e8 trials each
  // (pc_cara.json, group alfano2009, expected.Pc_MC_CARA_1e8 with expected_aux.CARA_MC_hits /
  // CARA_MC_trials, from CARA's A09TestCases_01_12_Distributed.csv), over the cases' own time
  // bounds +-A09_FinalTime (params.Nc3D_Hall.Tmin_limit / Tmax_limit, the bounds CARA's
  // AlfanoTestCases_Pc3D passes). GEO, MEO and LEO, slow (0.001-0.5 m/s) and fast, leader-
  // follower and identical orbits; case 9 and 10 are one conjunction over +-3 h and +-6 h.
  // Accept when the two-proportion test gives p > 1e-3, as CARA does (pc-cara-notes.md 5.12).
  int n = 0;
  for (const auto& c : cara_cases()) {
    if (c["group"] != "alfano2009") continue;
    const auto& lim = c["params"]["Nc3D_Hall"];
    const EncounterWindow w{lim["Tmin_limit"].get<double>(), lim["Tmax_limit"].get<double>()};
    const TwoBodyCheck k = check_twobody(c, c["expected_aux"]["CARA_MC_hits"],
                                         c["expected_aux"]["CARA_MC_trials"], w, 8e5);
    EXPECT_GT(k.p_value, 1e-3) << k.name << ": " << k.pc << " vs CARA " << k.ref;
    ++n;
  }
  EXPECT_EQ(n, 12);
}

TEST(MonteCarloTwoBody, CaraPcMethod53AgainstSdmc) {
  APSIS_REQUIRE_SHARED();
  // Expected: CARA's SDMC of the 53 CDMs (pc_cara.json, group cara_pcmethod_53, expected.Pc_SDMC
  // from expected_aux.SDMC_hits / SDMC_trials, CARA_PcMethod_Test_Conjunctions.xlsx), on the
  // default window: every case with SDMC Pc >= 5e-4 (testable in a second), plus
  // - 35946/30648: 54 m/s, 2-D Pc 4.5e-23 against SDMC 1.5e-4 (where this method is needed);
  // - 25994/26980, 27424/41740, 32060/35644: 15 km/s, along-track sigmas of 16-50 km, where
  //   Cartesian draws would find no hit (drawing along the orbit is what makes them agree).
  // Accept when the two-proportion test gives p > 1e-3, as CARA does.
  const std::vector<std::string> named = {"cara_pcmethod_000035946_conj_000030648_20221210_140311",
                                          "cara_pcmethod_000025994_conj_000026980_20220928_223445",
                                          "cara_pcmethod_000027424_conj_000041740_20220530_042037",
                                          "cara_pcmethod_000032060_conj_000035644_20220303_131758"};
  int n = 0;
  for (const auto& c : cara_cases()) {
    if (c["group"] != "cara_pcmethod_53") continue;
    const double sdmc = c["expected"]["Pc_SDMC"];
    if (sdmc < 5e-4 && std::find(named.begin(), named.end(), c["name"]) == named.end()) continue;
    const TwoBodyCheck k = check_twobody(c, c["expected_aux"]["SDMC_hits"],
                                         c["expected_aux"]["SDMC_trials"], std::nullopt, 1.2e6);
    EXPECT_GT(k.p_value, 1e-3) << k.name << ": " << k.pc << " vs CARA " << k.ref;
    ++n;
  }
  EXPECT_EQ(n, 16);
}

TEST(MonteCarloTwoBody, DefaultWindowIsAQuarterPeriod) {
  // The documented rule: +-P/4 of the shorter period (demo event: LEO, P ~ 1.7 h); and for this
  // fast encounter (7.7 km/s) the window's size does not matter: +-60 s gives the same hits.
  const PcInput in = default_event();
  const EncounterWindow w = mc_twobody_default_window(in);
  const double p = std::min(orbital_period({in.r1, in.v1}), orbital_period({in.r2, in.v2}));
  EXPECT_GT(p, 5000.0);
  EXPECT_LT(p, 7000.0);
  EXPECT_DOUBLE_EQ(w.t_max, 0.25 * p);
  EXPECT_EQ(w.t_min, -w.t_max);
  PcOptions opt;
  opt.samples = 400000;
  EXPECT_EQ(pc_mc_twobody(in, opt).hits, pc_mc_twobody(in, opt, EncounterWindow{-60, 60}).hits);
}

// ---- "mc_importance" ----------------------------------------------------------------------

// The demo event with the secondary pushed along the projected miss (scale) and the HBR set,
// then the scale or the HBR adjusted by bisection until 2-D Pc is target.
PcInput demo_at_pc(double target, bool move_miss) {
  Conjunction c;
  default_event(&c);
  const Encounter e0 = make_encounter(c);
  const Vector3d dir = e0.plane.axes.transpose() * e0.plane.miss.normalized();
  const auto at = [&](double x) {
    Conjunction k = c;
    if (move_miss) {
      k.secondary.r_eci += (x - 1.0) * e0.miss_projected_m * dir;
    } else {
      k.hbr_m = x;
    }
    return pc_input(k, make_encounter(k));
  };
  // Pc falls with the miss scale and rises with the HBR.
  double lo = move_miss ? 1.0 : 1e-3, hi = move_miss ? 3.0 : c.hbr_m;
  for (int it = 0; it < 100; ++it) {
    const double mid = 0.5 * (lo + hi);
    const PcInput in = at(mid);
    const bool above = pc_foster(in.plane, in.hbr).pc > target;
    ((above == move_miss) ? lo : hi) = mid;
  }
  return at(0.5 * (lo + hi));
}

TEST(MonteCarloImportance, UnbiasedAndTenPercentAtOneInTenMillion) {
  // Expected: pc_foster (2-D, 1e-10 relative) of two variants of the demo event tuned to
  // Pc = 1e-7: (1) the miss pushed out from 153 m to 254 m (the disk in the tail: HBR 20 m,
  // plane sigmas 29 and 354 m), (2) the HBR shrunk to 0.41 m (a disk small against the
  // covariance).
  // Fast encounters, so the linear-motion Pc equals 2-D Pc well inside the intervals. Checks:
  // the default run reaches a +-10 % interval within seconds (plain sampling would need 4e9
  // trials); over 50 seeds the intervals hold foster at the binomial rate and the mean estimate
  // is within 3 standard errors of foster (unbiasedness).
  for (const bool move_miss : {true, false}) {
    const PcInput in = demo_at_pc(1e-7, move_miss);
    const double pf = pc_foster(in.plane, in.hbr).pc;
    ASSERT_NEAR(pf, 1e-7, 1e-12);
    const auto t0 = std::chrono::steady_clock::now();
    const PcResult r = pc_mc_importance(in, {});
    const double secs = seconds_since(t0);
    ASSERT_TRUE(r.interval);
    const double rel_half = 0.5 * (r.interval->hi - r.interval->lo) / r.pc;
    std::printf("  %s: pc %.5e [%.5e, %.5e] (+-%.1f %%) foster %.5e, %lld trials, %.3f s\n",
                move_miss ? "tail" : "small disk", r.pc, r.interval->lo, r.interval->hi,
                100 * rel_half, pf, static_cast<long long>(r.samples), secs);
    EXPECT_LT(rel_half, 0.10);
    EXPECT_LT(secs, 10.0);  // milliseconds in practice; loose for a loaded machine
    EXPECT_TRUE(r.warnings.empty());
    constexpr int kSeeds = 50;
    int covered = 0;
    double sum = 0, sum_se2 = 0;
    for (int s = 0; s < kSeeds; ++s) {
      PcOptions opt;
      opt.seed = 500 + s;
      const PcResult q = pc_mc_importance(in, opt);
      covered += q.interval->lo <= pf && pf <= q.interval->hi;
      sum += q.pc;
      sum_se2 += std::pow(q.abs_error / 1.96, 2);
    }
    const double mean = sum / kSeeds, se_mean = std::sqrt(sum_se2) / kSeeds;
    std::printf("    50 seeds: %d covered (bound %d), mean %.5e (%+.2f se)\n", covered,
                binomial_lower_bound(kSeeds, 0.95), mean, (mean - pf) / se_mean);
    EXPECT_GE(covered, binomial_lower_bound(kSeeds, 0.95));
    EXPECT_LT(std::fabs(mean - pf), 3 * se_mean);
  }
}

TEST(MonteCarloImportance, MatchesPlainSamplingAndFarTails) {
  // Same estimand as "mc": on the demo event (2-D Pc 2.38e-4) the two must agree within their
  // combined standard error (z < 3.29, two-sided 1e-3). Far tail: the demo with its covariance
  // shrunk to 0.15 sigma (plane sigmas 4.4 and 53 m against a 20 m HBR), 2-D Pc 1.3e-60, which
  // no plain sampling can reach: the interval must hold pc_foster and be within +-10 %.
  // (So far in the tail it is the shifted normal G of the mixture that does the work.)
  const PcInput in = default_event();
  PcOptions opt;
  opt.samples = 20000000;
  const PcResult plain = pc_mc(in, opt);
  const PcResult is = pc_mc_importance(in, {});
  const double se = std::hypot(plain.abs_error, is.abs_error) / 1.96;
  EXPECT_LT(std::fabs(plain.pc - is.pc) / se, 3.29) << plain.pc << " vs " << is.pc;

  Conjunction c;
  default_event(&c);
  c.primary.cov_eci *= 0.15 * 0.15;
  c.secondary.cov_eci *= 0.15 * 0.15;
  const Encounter e = make_encounter(c);
  const PcInput tail = pc_input(c, e);
  const double pf = pc_foster(e.plane, c.hbr_m).pc;
  const PcResult r = pc_mc_importance(tail, {});
  std::printf("  far tail: pc %.5e [%.5e, %.5e] foster %.5e (log10 %.3f vs %.3f), %lld trials\n",
              r.pc, r.interval->lo, r.interval->hi, pf, r.log10_pc, std::log10(pf),
              static_cast<long long>(r.samples));
  EXPECT_LE(r.interval->lo, pf);
  EXPECT_GE(r.interval->hi, pf);
  EXPECT_LT(0.5 * (r.interval->hi - r.interval->lo) / r.pc, 0.10);
  EXPECT_NEAR(r.log10_pc, std::log10(r.pc), 1e-12);
}

// ---- hardening (issue 15, items 3 and 4) ------------------------------------------------------

// The demo event with one covariance term of the primary replaced (the CDM text edited).
PcInput default_event_with(const std::string& key, const std::string& value) {
  std::ifstream f(test::source_dir() / "data/events/default.cdm");
  std::stringstream ss;
  ss << f.rdbuf();
  std::string t = ss.str();
  const size_t at = t.find("\n" + key + " ");
  const size_t eq = t.find('=', at), unit = t.find('[', eq);
  t.replace(eq + 1, unit - eq - 1, " " + value + " ");
  const Conjunction c = conjunction_from_cdm(parse_cdm(t, "edited.cdm"));
  return pc_input(c, make_encounter(c));
}

TEST(MonteCarloImportance, IndefiniteCovarianceSizesItsRunWithoutUndefinedBehaviour) {
  // CT_R = -1e9 m^2 against CR_R = 36, CT_T = 2304: a correlation of -3e6. The clipped plane is
  // nearly degenerate, the pilot's weights are ~1e-288 and their squares 0, so the variance
  // estimate was 0 / 0; std::clamp let the NaN through and its cast to int64 gave INT64_MIN
  // ("cannot create std::vector larger than max_size()"). Now the count is checked first.
  const PcInput in = default_event_with("CT_R", "-1.0e+09");
  PcOptions opt;
  PcResult r;
  ASSERT_NO_THROW(r = pc_mc_importance(in, opt));
  EXPECT_GE(r.samples, 1 << 14);
  EXPECT_LE(r.samples, 100000000);
  EXPECT_FALSE(std::isnan(r.pc));
  // The same input by plain sampling: no hit in 1e6 trials either, so both say Pc ~ 0.
  opt.samples = 1000000;
  EXPECT_EQ(pc_mc(in, opt).hits, 0);
  EXPECT_LT(r.pc, 1e-5);
  // The conversion itself: NaN and infinity give no count; finite values are clamped.
  EXPECT_FALSE(mc_detail::trial_count(std::nan(""), 1, 10));
  EXPECT_FALSE(mc_detail::trial_count(INFINITY, 1, 10));
  EXPECT_EQ(*mc_detail::trial_count(1e300, 1, 10), 10);
  EXPECT_EQ(*mc_detail::trial_count(2.5, 1, 10), 3);
}

TEST(MonteCarloTwoBody, CovarianceBeyondPhysicalSenseIsRefusedAndTrialsAreBounded) {
  // A position sigma of 1e150 m (a 1e300 term through the API, past the CDM reader's bound):
  // no sampling at all, a NaN with the reason, at once.
  PcInput in = default_event();
  in.c1(0, 0) = 1e300;
  const auto t0 = std::chrono::steady_clock::now();
  PcResult r = pc_mc_twobody(in);
  EXPECT_LT(seconds_since(t0), 1.0);
  EXPECT_TRUE(std::isnan(r.pc));
  ASSERT_FALSE(r.warnings.empty());
  EXPECT_NE(r.warnings[0].find("beyond physical sense"), std::string::npos) << r.warnings[0];
  // At the bound (sigmas of 9.9 Earth radii): every trial's work is bounded, so 2000 trials
  // take well under a second a thread (they took 0.6 ms each, 40 minutes for the default
  // 4e6, before the bound); unresolved trials widen the interval's upper end.
  const PcInput wide = default_event_with("CT_T", "3.9e+15");
  PcOptions opt;
  opt.samples = 2000;
  opt.threads = 1;
  const auto t1 = std::chrono::steady_clock::now();
  r = pc_mc_twobody(wide, opt);
  const double secs = seconds_since(t1);
  std::printf("mc_twobody at the covariance bound: %lld trials in %.2f s, %lld hits, hi %.3g\n",
              static_cast<long long>(r.samples), secs, static_cast<long long>(r.hits),
              r.interval->hi);
  EXPECT_EQ(r.samples, 2000);
  EXPECT_GE(r.interval->hi, double(r.hits) / r.samples);
}

}  // namespace
}  // namespace apsis::compute

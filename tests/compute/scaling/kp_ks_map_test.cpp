// Tests of compute/scaling/kp_ks_map.h: grid orientation (rows over ks), node values against the
// reference pc_foster, derivative flags where they flip against pc_foster itself, the realistic
// box against every node and a brute-force grid, D4, the JSON contract and bad options.
// Expected numbers: spec 2.5 case A (../shared/specs/scaled-pc-realism-manoeuvre.md) and
// tests/fixtures/scaled_pc_oracle.json (anisotropic rotated encounters).
#include "compute/scaling/kp_ks_map.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "compute/ccsds/cdm_reader.h"
#include "compute/core/input_error.h"
#include "tests/support/cases.h"
#include "tests/support/scaling_cases.h"
#include "tests/support/shared.h"

namespace apsis::compute {
namespace {

using test::rel;

constexpr double kLn10Test = 2.30258509299404568402;

ScaledEncounter case_a() { return test::scaling_case_a(); }

// The anisotropic rotated encounters of the scipy oracle (the map must not be tuned to case A).
std::vector<ScaledEncounter> oracle_cases() {
  const auto j = test::load_json(test::source_dir() / "tests/fixtures/scaled_pc_oracle.json");
  std::vector<ScaledEncounter> out;
  for (const auto& c : j["cases"]) {
    out.push_back(make_scaled_encounter(Vector2d(c["miss"][0], c["miss"][1]),
                                        test::json_matrix<2>(c["cov_primary"]),
                                        test::json_matrix<2>(c["cov_secondary"]), c["hbr"]));
  }
  return out;
}

// The bundled default event (data/events/default.cdm), HBR 10 m where the file gives none.
ScaledEncounter default_event() {
  CdmReadOptions ro;
  ro.lenient_units = true;
  const Cdm cdm = read_cdm_file((test::source_dir() / "data/events/default.cdm").string(), ro);
  ConjunctionOptions co;
  if (!cdm.hbr_comment_m) co.hbr_m = 10.0;
  return make_scaled_encounter(conjunction_from_cdm(cdm, co));
}

TEST(KpKsMap, GridOrientationRowsOverKs) {
  // Different axes on purpose (5 kp, 7 ks, linear kp): pc[i_ks][i_kp] must be Pc(kp[i_kp],
  // ks[i_ks]) in the struct and in the JSON.
  KpKsMapOptions o;
  o.kp = {0.2, 3.0, 5, AxisSpacing::linear};
  o.ks = {0.1, 10.0, 7, AxisSpacing::log};
  o.ridges = false;
  const ScaledEncounter e = oracle_cases()[0];
  const KpKsMap m = kp_ks_map(e, o);
  ASSERT_EQ(m.kp.size(), 5u);
  ASSERT_EQ(m.ks.size(), 7u);
  EXPECT_DOUBLE_EQ(m.kp[1] - m.kp[0], m.kp[4] - m.kp[3]);    // linear
  EXPECT_NEAR(m.ks[1] / m.ks[0], m.ks[6] / m.ks[5], 1e-12);  // log
  EXPECT_EQ(m.ks.front(), 0.1);
  EXPECT_EQ(m.ks.back(), 10.0);
  const nlohmann::json j = to_json(m);
  ASSERT_EQ(j["pc"].size(), 7u);
  for (size_t r = 0; r < 7; ++r) {
    ASSERT_EQ(j["pc"][r].size(), 5u);
    for (size_t c = 0; c < 5; ++c) {
      const double ref = scaled_pc(e, m.kp[c], m.ks[r]).pc;
      EXPECT_LT(rel(m.pc_at(r, c), ref), 1e-9) << r << "," << c;
      EXPECT_EQ(j["pc"][r][c].get<double>(), m.pc_at(r, c));
    }
  }
  // The nodes at (kp = 0.2, ks = 10) and (kp = 3, ks = 0.1) differ: a transposed grid would fail.
  EXPECT_GT(rel(m.pc_at(6, 0), m.pc_at(0, 4)), 1e-3);
}

TEST(KpKsMap, EveryNodeMatchesFoster) {
  // Default 81 x 81 log grid 0.1..10, case A, the three oracle encounters and the bundled default
  // event (real CDM geometry): every node's Pc
  // against pc_foster (the 1e-10 reference), worst relative error reported; D2 at every node
  // equals D1 sum's sign (g_sum grid).
  std::vector<ScaledEncounter> es = oracle_cases();
  es.push_back(case_a());
  es.push_back(default_event());
  KpKsMapOptions o;
  o.ridges = false;
  double worst = 0, worst_g = 0;
  int adaptive = 0;
  for (const ScaledEncounter& e : es) {
    const KpKsMap m = kp_ks_map(e, o);
    ASSERT_EQ(m.pc.size(), 81u * 81u);
    for (size_t r = 0; r < m.ks.size(); ++r) {
      for (size_t c = 0; c < m.kp.size(); ++c) {
        const PcResult ref = scaled_pc(e, m.kp[c], m.ks[r]);
        if (ref.pc < 1e-300) continue;
        const double err = rel(m.pc_at(r, c), ref.pc);
        worst = std::max(worst, err);
        EXPECT_LT(err, 1e-9) << r << "," << c;
        EXPECT_EQ((m.flags[m.index(r, c)] & 4) != 0, m.g_sum_at(r, c) < 0);
        // Every 5th node in both directions: g_p, g_s against Richardson differences of
        // pc_foster's ln Pc in ln K (steps 1e-3, 5e-4): |g - fd| <= 1e-7 (1 + |g|).
        if (r % 5 != 0 || c % 5 != 0) continue;
        for (int axis = 0; axis < 2; ++axis) {
          auto lnpc = [&](double f) {
            return scaled_pc(e, m.kp[c] * (axis == 0 ? f : 1), m.ks[r] * (axis == 1 ? f : 1))
                       .log10_pc *
                   std::log(10.0);
          };
          auto d = [&](double h) { return (lnpc(std::exp(h)) - lnpc(std::exp(-h))) / (2 * h); };
          const double fd = (4 * d(5e-4) - d(1e-3)) / 3;
          const double g = axis == 0 ? m.g_p[m.index(r, c)] : m.g_s[m.index(r, c)];
          const double eg = std::fabs(g - fd) / (1 + std::fabs(g));
          EXPECT_LT(eg, 1e-7) << "axis " << axis << " node " << r << "," << c;
          worst_g = std::max(worst_g, eg);
        }
      }
    }
    adaptive += m.adaptive_nodes;
  }
  std::printf(
      "map nodes vs pc_foster: worst rel %.2e, worst g vs differences %.2e (%d adaptive nodes of "
      "%d)\n",
      worst, worst_g, adaptive, 5 * 81 * 81);
}

TEST(KpKsMap, FlagsFlipWhereFosterPeaks) {
  // Where D1p flips on a grid line (g_p = 0, the ridge Kp*(Ks)), pc_foster itself must peak:
  // Pc at the ridge point beats Pc at Kp (1 +- 1e-3) along that line. The same for D1s along
  // columns and for D2 along the ray through (1, 1). For every oracle encounter and case A.
  std::vector<ScaledEncounter> es = oracle_cases();
  es.push_back(case_a());
  KpKsMapOptions o;
  o.kp.n = o.ks.n = 41;
  int checked = 0;
  for (const ScaledEncounter& e : es) {
    const KpKsMap m = kp_ks_map(e, o);
    for (size_t i = 0; i < m.ridge_kp_of_ks.size(); i += 4) {
      const auto [kp, ks] = m.ridge_kp_of_ks[i];
      if (kp <= m.kp.front() * 1.01 || kp >= m.kp.back() / 1.01) continue;  // at the grid edge
      const double p0 = scaled_pc(e, kp, ks).pc;
      if (!(p0 > 1e-250)) continue;
      EXPECT_GE(p0, scaled_pc(e, kp * 1.001, ks).pc) << kp << "," << ks;
      EXPECT_GE(p0, scaled_pc(e, kp / 1.001, ks).pc) << kp << "," << ks;
      ++checked;
    }
    for (size_t i = 0; i < m.ridge_ks_of_kp.size(); i += 4) {
      const auto [kp, ks] = m.ridge_ks_of_kp[i];
      if (ks <= m.ks.front() * 1.01 || ks >= m.ks.back() / 1.01) continue;
      const double p0 = scaled_pc(e, kp, ks).pc;
      if (!(p0 > 1e-250)) continue;
      EXPECT_GE(p0, scaled_pc(e, kp, ks * 1.001).pc) << kp << "," << ks;
      EXPECT_GE(p0, scaled_pc(e, kp, ks / 1.001).pc) << kp << "," << ks;
      ++checked;
    }
    if (!m.combined.at_bound) {
      const double k = m.combined.k_star, p0 = scaled_pc(e, k, k).pc;
      EXPECT_GE(p0, scaled_pc(e, k * 1.001, k * 1.001).pc);
      EXPECT_GE(p0, scaled_pc(e, k / 1.001, k / 1.001).pc);
      // The D2 flag flips there: diluted just above K*, not just below.
      EXPECT_TRUE(scaled_pc_point(e, k * 1.001, k * 1.001).d2);
      EXPECT_FALSE(scaled_pc_point(e, k / 1.001, k / 1.001).d2);
    }
  }
  EXPECT_GT(checked, 20);
}

TEST(KpKsMap, CaseANominalFlagsAndMaxima) {
  // Spec 2.5 case A: D1p, D1s, D2 at (1, 1); one-factor maxima as spec (K* rel 1e-4, Pc rel 1e-6).
  const KpKsMap m = kp_ks_map(case_a());
  EXPECT_LT(rel(m.nominal.pc, 4.065493e-04), 1e-6);
  EXPECT_TRUE(m.nominal.d1p);
  EXPECT_TRUE(m.nominal.d1s);
  EXPECT_TRUE(m.nominal.d2);
  EXPECT_LT(rel(m.combined.k_star, 0.948420), 1e-4);
  EXPECT_LT(rel(m.primary.k_star, 0.705336), 1e-4);
  EXPECT_LT(rel(m.secondary.k_star, 0.935080), 1e-4);
  EXPECT_LT(rel(m.combined.pc_max, 4.087550e-04), 1e-6);
  // The grid node at (1, 1) (81 nodes over two decades: index 40) is the nominal.
  EXPECT_LT(rel(m.pc_at(40, 40), 4.065493e-04), 1e-6);
  // D3 (CARA, both): SfMax = K* < 1 and PcMax/PcOne = 1.0054 > 1 + 1e-3: code 11.
  EXPECT_EQ(m.d3.code, 11);
  // The ridges through (1, 1): Kp*(Ks = 1) and Ks*(Kp = 1) are the one-factor optima.
  ASSERT_EQ(m.ridge_kp_of_ks.size(), 81u);
  EXPECT_EQ(m.ks[40], 1.0);
  EXPECT_EQ(m.kp[40], 1.0);
  EXPECT_EQ(m.ridge_kp_of_ks[40][1], 1.0);
  EXPECT_LT(rel(m.ridge_kp_of_ks[40][0], 0.705336), 1e-4);
  EXPECT_LT(rel(m.ridge_ks_of_kp[40][1], 0.935080), 1e-4);
  // D4 at the default T = 1e-4: nominal above T, so not threshold-diluted.
  EXPECT_FALSE(m.d4.diluted);
}

TEST(KpKsMap, BoxMaximumBeatsEveryNodeAndBruteForce) {
  // The box summary's max (min) is >= (<=) every map node inside B and every node of a 201 x 201
  // brute-force grid over B (to 1e-12 relative), for boxes off the grid's nodes.
  std::vector<ScaledEncounter> es = oracle_cases();
  es.push_back(case_a());
  const RealisticBox boxes[] = {
      {0.37, 1.9, 0.55, 2.7}, {0.13, 0.61, 1.3, 6.2}, {1.1, 4.3, 0.2, 0.9}};
  for (const ScaledEncounter& e : es) {
    for (const RealisticBox& b : boxes) {
      KpKsMapOptions o;
      o.box = b;
      o.ridges = false;
      const KpKsMap m = kp_ks_map(e, o);
      ASSERT_TRUE(m.box.has_value());
      const BoxSummary& s = *m.box;
      EXPECT_GE(s.max.kp, b.kp_lo);
      EXPECT_LE(s.max.kp, b.kp_hi);
      EXPECT_GE(s.max.ks, b.ks_lo);
      EXPECT_LE(s.max.ks, b.ks_hi);
      EXPECT_LT(rel(s.max.pc, scaled_pc(e, s.max.kp, s.max.ks).pc), 1e-9);
      for (size_t r = 0; r < m.ks.size(); ++r) {
        for (size_t c = 0; c < m.kp.size(); ++c) {
          if (m.kp[c] < b.kp_lo || m.kp[c] > b.kp_hi || m.ks[r] < b.ks_lo || m.ks[r] > b.ks_hi) {
            continue;
          }
          EXPECT_GE(s.max.pc, m.pc_at(r, c));
          EXPECT_LE(s.min.pc, m.pc_at(r, c));
        }
      }
      double brute_max = 0, brute_min = 2;
      for (int i = 0; i <= 200; ++i) {
        const double ks = b.ks_lo * std::pow(b.ks_hi / b.ks_lo, i / 200.0);
        for (int k = 0; k <= 200; ++k) {
          const double kp = b.kp_lo * std::pow(b.kp_hi / b.kp_lo, k / 200.0);
          const double v = scaled_pc_point(e, kp, ks).pc;
          brute_max = std::max(brute_max, v);
          brute_min = std::min(brute_min, v);
        }
      }
      EXPECT_GE(s.max.pc, brute_max * (1 - 1e-12));
      EXPECT_LE(s.min.pc, brute_min * (1 + 1e-12));
      EXPECT_GE(s.fraction_d1p, 0);
      EXPECT_LE(s.fraction_d1p, 1);
    }
  }
}

TEST(KpKsMap, BoxFractionsCaseA) {
  // Case A, box [0.5, 2]^2: g_p < 0 exactly where Kp > Kp*(Ks); on the line Ks = 1 that is
  // Kp > 0.705336 (spec's primary-only K*), so the box's bottom-to-top D1p fraction along that
  // line equals log(2 / 0.705336) / log(4) = 0.7517. Checked on the full box against a 512 x 512
  // midpoint count of the flags (2/512 tolerance: the 64-cell estimate's resolution).
  KpKsMapOptions o;
  o.box = RealisticBox{0.5, 2, 0.5, 2};
  o.ridges = false;
  const KpKsMap m = kp_ks_map(case_a(), o);
  int n1p = 0, n2 = 0;
  const int n = 512;
  for (int i = 0; i < n; ++i) {
    const double ks = 0.5 * std::pow(4.0, (i + 0.5) / n);
    for (int k = 0; k < n; ++k) {
      const ScaledPcPoint p = scaled_pc_point(case_a(), 0.5 * std::pow(4.0, (k + 0.5) / n), ks);
      n1p += p.d1p;
      n2 += p.d2;
    }
  }
  EXPECT_NEAR(m.box->fraction_d1p, n1p / double(n * n), 2.0 / 64);
  EXPECT_NEAR(m.box->fraction_d2, n2 / double(n * n), 2.0 / 64);
  // The one-factor line Ks = 1 inside B: primary K* as spec.
  ASSERT_TRUE(m.box->primary.has_value());
  EXPECT_LT(rel(m.box->primary->k_star, 0.705336), 1e-4);
  // D4 with T between nominal and the max: threshold-diluted (box basis).
  KpKsMapOptions o2 = o;
  o2.threshold = 4.08e-4;
  EXPECT_TRUE(kp_ks_map(case_a(), o2).d4.diluted);
  o2.box.reset();
  const KpKsMap nobox = kp_ks_map(case_a(), o2);
  EXPECT_TRUE(nobox.d4.diluted);
  EXPECT_EQ(nobox.d4.basis, "combined sweep");
  o2.threshold = 4.1e-4;  // above every maximum (4.087550e-04)
  EXPECT_FALSE(kp_ks_map(case_a(), o2).d4.diluted);
}

TEST(KpKsMap, CombinedMaximumIsHonestOnEveryCdm) {
  // Issue 11, "impossible maximum": on CASI leo000001, meo000002, heo000001 and CARA's TERRA
  // CDM the combined sweep reported Pc max = 1 at K* = 1e-3, the bound of its search, with the
  // miss 107 m to 1.5 km outside HBRs of a few metres (the log-scaled quadrature's scale missed
  // the edge peak, as foster's did). For every bundled event (data/events/**/*.cdm) and every
  // shared CDM that reads (HBR 10 m where the file gives none), on a map whose axes span the
  // sweep's range [1e-3, 1e3] (25 nodes, a quarter decade apart):
  // - with the miss outside the disk, the disk lies in a half plane away from the mean: Pc < 1/2
  //   at every scale, so the maximum is < 1/2;
  // - the maximum exceeds the diagonal nodes (same K on both axes) by no more than the
  //   refinement can explain: it lies within one node of some node v0, where ln Pc, of
  //   curvature kappa, rises at most kappa du^2 / 2 = (2 v0 - v- - v+) / 2 above it (the second
  //   difference of the neighbours v-, v+), plus 1e-9 relative rounding;
  // - a maximum at a bound says so (at_bound) and is the node there;
  // - its value is foster's at K* (an independent integrator).
  std::vector<std::filesystem::path> files;
  for (const auto& e :
       std::filesystem::recursive_directory_iterator(test::source_dir() / "data/events")) {
    if (e.path().extension() == ".cdm") files.push_back(e.path());
  }
  const size_t bundled = files.size();
  ASSERT_GE(bundled, 30u);
  if (test::have_shared()) {
    for (const auto& e :
         std::filesystem::recursive_directory_iterator(test::shared_dir() / "cdm-samples")) {
      if (e.is_regular_file() && e.path().extension() != ".md") files.push_back(e.path());
    }
  } else {
    std::printf("shared reference material not found at %s: only the %zu bundled events\n",
                test::shared_dir().c_str(), bundled);
  }
  KpKsMapOptions o;
  o.kp = o.ks = {1e-3, 1e3, 25, AxisSpacing::log};
  o.ridges = false;
  int checked = 0, unreadable = 0, outside = 0, at_bound = 0;
  for (const auto& f : files) {
    ScaledEncounter enc;
    try {
      CdmReadOptions ro;
      ro.lenient_units = true;
      const Cdm cdm = read_cdm_file(f.string(), ro);
      ConjunctionOptions co;
      if (!cdm.hbr_comment_m) co.hbr_m = 10.0;
      enc = make_scaled_encounter(conjunction_from_cdm(cdm, co));
    } catch (const std::exception& e) {
      std::printf("skipped %s: %s\n", f.filename().c_str(), e.what());
      ++unreadable;
      continue;
    }
    const KpKsMap m = kp_ks_map(enc, o);
    const ScaleMaximum& c = m.combined;
    const std::string name = f.filename().string();
    ++checked;
    ASSERT_FALSE(std::isnan(c.log10_pc_max)) << name;
    EXPECT_LE(c.pc_max, 1.0) << name;
    const bool miss_outside = enc.miss.norm() > enc.hbr;
    if (miss_outside) {
      ++outside;
      EXPECT_LT(c.pc_max, 0.5) << name << " K* " << c.k_star;
    }
    const size_t n = m.kp.size();
    auto diag = [&](size_t i) { return m.log10_pc[m.index(i, i)] * kLn10Test; };  // ln Pc
    double largest = -INFINITY, allowed = -INFINITY;
    for (const double v : m.log10_pc) largest = std::max(largest, v);
    for (size_t i = 0; i < n; ++i) {
      const double gain =
          i > 0 && i + 1 < n ? std::max(0.0, 2 * diag(i) - diag(i - 1) - diag(i + 1)) / 2 : 0.0;
      allowed = std::max(allowed, diag(i) + gain + 1e-9 * (1 + std::fabs(diag(i))));
    }
    EXPECT_LE(c.log10_pc_max * kLn10Test, allowed) << name << " K* " << c.k_star;
    if (c.at_bound) {
      ++at_bound;
      // K* = exp(ln K): the bound to rounding.
      const bool lo = std::fabs(c.k_star / o.kp.lo - 1) < 1e-12;
      const bool hi = std::fabs(c.k_star / o.kp.hi - 1) < 1e-12;
      EXPECT_TRUE(lo || hi) << name << " K* " << c.k_star;
      const size_t i = lo ? 0 : n - 1;
      EXPECT_NEAR(c.log10_pc_max, m.log10_pc[m.index(i, i)], 1e-9 * (1 + std::fabs(c.log10_pc_max)))
          << name;
    } else if (std::isfinite(c.log10_pc_max)) {
      // Not above the map's largest node but for the refinement between nodes.
      EXPECT_LE(c.log10_pc_max, std::max(largest, allowed / kLn10Test)) << name;
    }
    if (std::isfinite(c.k_star)) {
      const PcResult f = scaled_pc(enc, c.k_star, c.k_star);
      EXPECT_NEAR(f.log10_pc, c.log10_pc_max, 1e-8 * (1 + std::fabs(f.log10_pc))) << name;
    }
  }
  std::printf(
      "combined maximum: %d CDMs checked (%d with the miss outside the HBR, %d at a "
      "bound), %d unreadable skipped\n",
      checked, outside, at_bound, unreadable);
  EXPECT_GE(checked, static_cast<int>(bundled));
}

TEST(KpKsMap, JsonContract) {
  KpKsMapOptions o;
  o.kp.n = o.ks.n = 9;
  o.box = RealisticBox{0.5, 2, 0.5, 2};
  const nlohmann::json j = to_json(kp_ks_map(case_a(), o));
  for (const char* k : {"pc_nominal", "kp",    "ks",       "pc",      "log10_pc",  "g_p",   "g_s",
                        "g_sum",      "flags", "combined", "primary", "secondary", "d3",    "box",
                        "d4",         "d1p",   "d1s",      "d2",      "threshold", "ridges"}) {
    EXPECT_TRUE(j.contains(k)) << k;
  }
  EXPECT_EQ(j["d3"]["code"], 11);
  EXPECT_TRUE(j["d3"].contains("pc_max"));
  EXPECT_TRUE(j["d3"].contains("sf_max"));
  EXPECT_TRUE(j["combined"].contains("k_star"));
  EXPECT_TRUE(j["combined"].contains("pc_max"));
  EXPECT_EQ(j["box"]["at"].size(), 2u);
  EXPECT_EQ(j["box"]["at_min"].size(), 2u);
  EXPECT_TRUE(j["box"].contains("fraction_d2"));
  EXPECT_EQ(j["ridges"]["ks_of_kp"].size(), 9u);
  EXPECT_TRUE(j["d1p"].get<bool>());
  EXPECT_EQ(j["flags"][8][8].get<int>(), 7);  // kp = ks = 10: D1p, D1s and D2 (bits 1 + 2 + 4)
  EXPECT_DOUBLE_EQ(j["threshold"].get<double>(), 1e-4);
}

TEST(KpKsMap, BadOptionsAreInputErrors) {
  const ScaledEncounter e = case_a();
  KpKsMapOptions o;
  o.kp.n = 1;
  EXPECT_THROW(kp_ks_map(e, o), InputError);
  o.kp.n = 513;
  EXPECT_THROW(kp_ks_map(e, o), InputError);
  o = {};
  o.ks.lo = 0;  // log axis through 0
  EXPECT_THROW(kp_ks_map(e, o), InputError);
  o = {};
  o.box = RealisticBox{2, 1, 0.5, 2};
  EXPECT_THROW(kp_ks_map(e, o), InputError);
  o = {};
  o.threshold = 0;
  EXPECT_THROW(kp_ks_map(e, o), InputError);
  o = {};
  o.d3_mode = "sideways";
  EXPECT_THROW(kp_ks_map(e, o), InputError);
  // 512 x 512 is allowed (the grid alone).
  KpKsMap m;
  m.kp = scale_axis_values({0.1, 10, 512, AxisSpacing::log});
  m.ks = scale_axis_values({0.1, 10, 512, AxisSpacing::linear});
  fill_kp_ks_grid(e, m);
  EXPECT_EQ(m.pc.size(), 512u * 512u);
}

}  // namespace
}  // namespace apsis::compute

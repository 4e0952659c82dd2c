// Tests of every 2-D Pc method at the disk's edge and far outside it (issue 11: "Pc = 1 at ten
// thousand sigma"): sigma from 1 mm to 100 km, aspect ratios to 1e5, misses inside, on and
// outside the edge and off both principal axes, against the 40-digit oracle of
// tests/fixtures/make_pc_oracle.py ("edge_cases"), the exact limits, and the default event's CDM
// with its covariances shrunk to 1e-4 m^2 and to 4.9e-324 (clipped to (1e-4 HBR)^2).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include "compute/assessment/assessment.h"
#include "compute/ccsds/cdm_reader.h"
#include "compute/conjunction/conjunction.h"
#include "compute/conjunction/encounter.h"
#include "compute/pc/elrod.h"
#include "compute/pc/foster.h"
#include "compute/pc/pc_method.h"
#include "compute/scaling/pc_gradient.h"
#include "compute/stats/normal.h"
#include "tests/support/cases.h"
#include "tests/support/shared.h"

namespace apsis::compute {
namespace {

constexpr double kLn10 = 2.30258509299404568402;

struct EdgeCase {
  double xm, ym, sx, sy, r;  // principal-axis miss [m], sigmas [m], HBR [m]
  double log10_pc;           // the oracle's log10 Pc [-]
  std::string text;
};

std::vector<EdgeCase> edge_cases() {
  const auto j = test::load_json(test::source_dir() / "tests/fixtures/pc_oracle.json");
  std::vector<EdgeCase> out;
  for (const auto& c : j.at("edge_cases")) {
    out.push_back({c["xm"], c["ym"], c["sx"], c["sy"], c["r"],
                   std::stod(c["log10_pc"].get<std::string>()), c.dump()});
  }
  return out;
}

// Error of a log10 Pc against the oracle, as a relative error of Pc [-].
double rel_error(double log10_got, double log10_expected) {
  return std::fabs(std::expm1((log10_got - log10_expected) * kLn10));
}

// The accuracy foster states: 1e-10 relative, and in log form ~1e-13 |ln Pc| far in the tails
// (every value of the integrand carries eps |ln Pc| of rounding) [-].
double foster_tolerance(double log10_pc) {
  return std::max(1e-10, 1e-13 * std::fabs(log10_pc * kLn10));
}

TEST(PcEdges, OracleFamilyCoversTheEdge) {
  // The family itself: without these the tests below could pass vacuously.
  const auto cases = edge_cases();
  ASSERT_GE(cases.size(), 50u);
  int inside = 0, near_edge = 0, far = 0, off_axis = 0;
  double s_lo = 1e300, s_hi = 0, aspect = 0;
  for (const auto& c : cases) {
    const double b = std::hypot(c.xm, c.ym);
    inside += b < 0.9 * c.r;
    near_edge += std::fabs(b - c.r) <= 0.1 * c.r;
    far += c.log10_pc < -300;
    off_axis += std::fabs(c.xm) > 0.1 * b && std::fabs(c.ym) > 0.1 * b;
    s_lo = std::min(s_lo, c.sx);
    s_hi = std::max(s_hi, c.sy);
    aspect = std::max(aspect, c.sy / c.sx);
  }
  EXPECT_GE(inside, 10);
  EXPECT_GE(near_edge, 15);
  EXPECT_GE(far, 10);  // below the double range: log10 Pc down to -2e10
  EXPECT_EQ(off_axis, static_cast<int>(cases.size()));
  EXPECT_LE(s_lo, 1e-3);
  EXPECT_GE(s_hi, 1e5);
  EXPECT_GE(aspect, 1e5);
}

TEST(PcEdges, FosterAndGradientMatchTheOracle) {
  // foster (and pc_gradient, the maps' integrator) at their stated accuracy on every case: the
  // defect gave Pc = 1 (a scale 1,519 nats low at sigma 0.1 m, 153 m miss, R 20 m).
  double worst_f = 0, worst_g = 0;
  for (const auto& c : edge_cases()) {
    const PcResult f = pc_foster_principal(c.xm, c.ym, c.sx, c.sy, c.r);
    const double tol = foster_tolerance(c.log10_pc);
    const double ef = rel_error(f.log10_pc, c.log10_pc);
    EXPECT_LT(ef, tol) << c.text << " foster log10 " << f.log10_pc;
    EXPECT_TRUE(f.pc <= 1 && f.pc >= 0) << c.text;
    if (c.log10_pc > -300) {
      EXPECT_LT(test::rel(f.pc, std::pow(10.0, c.log10_pc)), tol) << c.text << " pc " << f.pc;
    }
    worst_f = std::max(worst_f, ef / tol);
    Matrix2d cov;
    cov << c.sx * c.sx, 0, 0, c.sy * c.sy;
    const PcGradient g = pc_gradient(Vector2d(c.xm, c.ym), cov, c.r);
    const double eg = rel_error(g.log_pc / kLn10, c.log10_pc);
    EXPECT_LT(eg, tol) << c.text << " pc_gradient log10 " << g.log_pc / kLn10;
    EXPECT_TRUE(std::isfinite(g.dlnpc_dcov.sum())) << c.text;
    worst_g = std::max(worst_g, eg / tol);
  }
  std::printf("edge family: worst error / tolerance %.3g (foster), %.3g (pc_gradient)\n", worst_f,
              worst_g);
}

TEST(PcEdges, ExactLimits) {
  // Closed forms that need no oracle. Far outside: log Pc -> -(|b| - R)^2 / (2 sigma^2) for an
  // isotropic sigma, to O(log) terms; deep inside: Pc = 1; on the edge with sigma << R:
  // Phi((R - |b|) / sigma) to O(sigma / R).
  for (const double s : {1e-3, 1e-2, 0.1, 1.0}) {
    const double r = 20, b = 153;
    const double x = b * std::cos(0.6), y = b * std::sin(0.6);
    const PcResult f = pc_foster_principal(x, y, s, s, r);
    const double lead = -0.5 * (b - r) * (b - r) / (s * s);
    EXPECT_LT(std::fabs(f.log10_pc * kLn10 / lead - 1), 1e-3) << s;
    EXPECT_LE(f.pc, 1e-300) << s;
    // Half the radius from the centre, the edge is 10 m / (3 s) >= 40 major sigmas away.
    if (s <= 0.05) {
      const PcResult in = pc_foster_principal(0.5 * x / b * r, 0.5 * y / b * r, s, 3 * s, r);
      EXPECT_NEAR(in.pc, 1.0, foster_tolerance(0)) << s;  // 1 - e^-800 is 1 to foster's 1e-10
    }
    for (const double k : {-3.0, -1.0, 0.0, 1.0, 3.0}) {
      const double d = r + k * s;
      const PcResult e = pc_foster_principal(d * std::cos(0.6), d * std::sin(0.6), s, s, r);
      const double limit = normal_cdf(-k);
      EXPECT_NEAR(e.pc, limit, 3 * s / r) << s << " " << k;
    }
  }
}

// A warning that says the value is not to be trusted (not the clipping or underflow notes).
bool warns_untrusted(const PcResult& p) {
  for (const auto& w : p.warnings) {
    if (w.find("below the double range") != std::string::npos) continue;
    if (w.find("clipped") != std::string::npos) continue;
    return true;
  }
  return false;
}

bool has_warning(const PcResult& p, const std::string& text) {
  for (const auto& w : p.warnings) {
    if (w.find(text) != std::string::npos) return true;
  }
  return false;
}

// |ln(got / truth)| from log10 values [-].
double ln_ratio(double log10_got, double log10_truth) {
  return std::fabs(log10_got - log10_truth) * kLn10;
}

TEST(PcEdges, EveryMethodAgainstTheOracle) {
  // Every 2-D method on every case. Whatever its range, a method that is off the truth by more
  // than a factor 2 says so in a warning (not the clipping or underflow notes); a series method
  // never reports a Pc above the truth by orders of magnitude (a factor 100), nor 1.0 for a Pc
  // below 1/2, nor NaN, unless it says its value carries no accuracy. Where a method gives no
  // warning, its own accuracy:
  // - elrod: CARA's 64-point Gauss-Chebyshev rule where it is within 1e-3 of the accurate
  //   integral (its worst on CARA's own cases is 2.8e-4, pc-cara-notes 5.4), with that
  //   difference in abs_error; otherwise, with a warning, the adaptive integral (foster's).
  // - laas2015: Serra's guaranteed bounds bracket the truth, always (1e-12 slack for rounding).
  // - square: the circumscribing square bounds the disk's Pc from above, always.
  // - chan1997, isotropic: the series is exact but for its truncation, which it bounds.
  // - patera2005: Orekit's 1e-6 relative; alfano2005: the 1e-2 its half-strip check allows.
  // The small-disk approximations (the equal-area square, alfriend1999's constant density,
  // chan1997's equal-area circle for an anisotropic covariance) state no accuracy and give no
  // warning when the density changes across the disk (the default event's briefing shows them
  // unmarked): they are held to the factor-100 rule only (the square not even to that: its
  // corners reach 1.25 R).
  int warned = 0, checked = 0;
  for (const auto& c : edge_cases()) {
    const PcInput in = pc_input_principal(c.xm, c.ym, c.sx, c.sy, c.r);
    const double truth = c.log10_pc > -300 ? std::pow(10.0, c.log10_pc) : 0.0;
    for (const PcMethod* m : pc_methods()) {
      if (m->needs_states() || m->name() == "plausibility" || m->name() == "alfriend1999max") {
        continue;  // 3-D and Monte Carlo methods; a plausibility and a maximum are no Pc
      }
      const PcResult p = m->compute(in);
      const std::string name = m->name();
      const std::string what = name + " " + c.text + " gave log10 " + std::to_string(p.log10_pc);
      ++checked;
      const bool untrusted = warns_untrusted(p);
      warned += untrusted;
      ASSERT_FALSE(std::isnan(p.log10_pc)) << what;
      const double off = ln_ratio(p.log10_pc, c.log10_pc);
      // The small-disk approximations state no accuracy and do not warn (yet): see below.
      const bool approximation =
          name == "square" || name == "alfriend1999" || (name == "chan1997" && c.sx != c.sy);
      if (off > std::log(2.0) && !approximation) {
        EXPECT_TRUE(untrusted) << what << ": off by a factor e^" << off << " without a warning";
      }
      if (name == "foster") continue;  // above, at 1e-10
      // patera2005's trapezoid rule, when its nodes are more than twice the narrowest feature's
      // width apart within Orekit's 50000-evaluation budget, says its value carries no accuracy
      // and sets abs_error to the largest possible error (as Orekit, which gives ~1 there).
      const bool no_accuracy = has_warning(p, "carries no accuracy");
      if (no_accuracy) {
        EXPECT_GE(p.abs_error, std::max(p.pc, 1 - p.pc)) << what;
      } else if (name != "square" && name != "elrod") {
        if (c.log10_pc < std::log10(0.5)) {
          EXPECT_LT(p.pc, 1.0) << what;
        }
        EXPECT_LE(p.log10_pc, c.log10_pc + 2.0) << what;  // orders of magnitude: a factor 100
      }
      if (name == "laas2015") {
        ASSERT_TRUE(p.lower_bound && p.upper_bound) << what;
        EXPECT_LE(*p.lower_bound, truth * (1 + 1e-12) + 1e-300) << what;
        EXPECT_GE(*p.upper_bound, truth * (1 - 1e-12)) << what;
        EXPECT_LE(p.pc, *p.upper_bound) << what;
        EXPECT_GE(p.pc, *p.lower_bound) << what;
        if (!untrusted) {
          EXPECT_LE(std::fabs(p.pc - truth), std::max(p.abs_error, 1e-30) * 1.01 + 1e-12 * truth)
              << what;
        }
      } else if (name == "square") {
        ASSERT_TRUE(p.upper_bound) << what;
        EXPECT_GE(*p.upper_bound, truth * (1 - 1e-12)) << what;
      } else if (name == "elrod") {
        if (p.terms == 0) {  // the adaptive integral, as foster
          EXPECT_LT(rel_error(p.log10_pc, c.log10_pc), foster_tolerance(c.log10_pc)) << what;
        } else {  // the rule's value, kept only within 1e-3 of the accurate integral
          EXPECT_LT(rel_error(p.log10_pc, c.log10_pc), 1e-3 + foster_tolerance(c.log10_pc)) << what;
          EXPECT_LE(std::fabs(p.pc - truth), p.abs_error * 1.01 + 1e-12 * truth) << what;
        }
      } else if (untrusted) {
        continue;
      } else if (name == "patera2005") {
        EXPECT_LT(rel_error(p.log10_pc, c.log10_pc), 1e-6) << what;
      } else if (name == "alfano2005") {
        EXPECT_LT(rel_error(p.log10_pc, c.log10_pc), 1e-2) << what;
      } else if (name == "chan1997" && c.sx == c.sy) {
        EXPECT_LE(std::fabs(p.pc - truth), p.abs_error + 1e-9 * truth) << what;
      }
    }
  }
  EXPECT_GT(checked, 300);
  EXPECT_GT(warned, 0);
}

// The default event's CDM text with every position covariance term set to `pos` (cross terms
// `pos_cross`) and every rate term to `rate` (cross terms `rate_cross`) [m^2, m^2/s, m^2/s^2].
std::string default_cdm_with(const std::string& pos, const std::string& pos_cross,
                             const std::string& rate, const std::string& rate_cross) {
  std::ifstream f(test::source_dir() / "data/events/default.cdm");
  std::stringstream ss;
  ss << f.rdbuf();
  std::string text = ss.str();
  const std::regex term(R"(^(C(R|T|N|RDOT|TDOT|NDOT)_(R|T|N|RDOT|TDOT|NDOT))(\s*=\s*)\S+)");
  std::string out;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    std::smatch m;
    if (std::regex_search(line, m, term)) {
      const std::string row = m[2], col = m[3];
      const bool diagonal = row == col;
      const bool rate_row = row.find("DOT") != std::string::npos;
      const bool rate_col = col.find("DOT") != std::string::npos;
      std::string value;
      if (!rate_row && !rate_col) {
        value = diagonal ? pos : pos_cross;
      } else {
        value = diagonal ? rate : rate_cross;
      }
      line = m[1].str() + m[4].str() + value + line.substr(m[0].length());
    }
    out += line + "\n";
  }
  return out;
}

TEST(PcEdges, DefaultEventWithTinyCovariancesEndToEnd) {
  // data/events/default.cdm (miss 153 m, HBR 20 m) with 1e-4 m^2 position variances (sigma 1 cm
  // per object, Mahalanobis distance ~10,800), and with every term 4.9e-324 (clipped as CARA
  // does to (1e-4 HBR)^2 = 4e-6 m^2): Pc is e^-(~4e7) and below, so every 2-D method must give 0
  // or a value below the double range, and the verdict is green. The defect gave foster and
  // elrod Pc = 1 and a red verdict.
  struct Variant {
    const char* what;
    std::string text;
    double sigma;  // combined per-axis sigma on the plane [m]
  };
  const Variant variants[] = {
      {"1e-4 m^2", default_cdm_with("1e-4", "0.0", "1e-6", "0.0"), std::sqrt(2e-4)},
      {"4.9e-324", default_cdm_with("4.9e-324", "4.9e-324", "4.9e-324", "4.9e-324"), 2e-3},
  };
  for (const Variant& v : variants) {
    const Conjunction c = conjunction_from_cdm(parse_cdm(v.text, v.what));
    ASSERT_DOUBLE_EQ(c.hbr_m, 20.0);
    AssessOptions opt;
    opt.methods = {"foster",     "elrod",      "square",   "chan1997",
                   "alfano2005", "patera2005", "laas2015", "alfriend1999"};
    opt.escalate = false;
    const Assessment a = assess(c, {}, opt);
    const double b = a.encounter.plane.miss.norm();
    ASSERT_GT(b, 100.0);
    // Leading term of log Pc for a nearly isotropic sigma: -(|b| - R)^2 / (2 sigma^2).
    const double lead = -0.5 * (b - 20) * (b - 20) / (v.sigma * v.sigma);
    for (const auto& [name, p] : a.pc) {
      EXPECT_FALSE(std::isnan(p.log10_pc)) << v.what << " " << name;
      EXPECT_LT(p.pc, 1e-300) << v.what << " " << name;
      EXPECT_LT(p.log10_pc, -1e6) << v.what << " " << name;
    }
    const PcResult& f = a.pc.at("foster");
    EXPECT_LT(std::fabs(f.log10_pc * kLn10 / lead - 1), 1e-2) << v.what << " " << f.log10_pc;
    EXPECT_EQ(a.pc.at("elrod").log10_pc, f.log10_pc) << v.what;
    EXPECT_EQ(a.verdict, Verdict::green) << v.what;
  }
}

}  // namespace
}  // namespace apsis::compute

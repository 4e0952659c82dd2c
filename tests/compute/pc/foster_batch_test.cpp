// Tests of the batch forms of Foster's 2-D Pc (pc_foster_batch, the foster method's
// compute_batch, pc_foster_many_misses) against the one-at-a-time pc_foster and against the
// 40-digit mpmath oracles of tests/fixtures/pc_oracle.json ("cases": 197 curated and random
// encounters; "edge_cases": sigma 1 mm to 100 km, misses inside, on and outside the disk's edge,
// aspect ratios to 1e5, Pc to 1e-(2e10)), each case also rotated off the principal axes.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "compute/pc/foster.h"
#include "compute/pc/pc_method.h"
#include "tests/support/cases.h"
#include "tests/support/shared.h"

namespace apsis::compute {
namespace {

constexpr double kLn10 = 2.30258509299404568402;

struct OracleCase {
  double xm, ym, sx, sy, r;
  double log10_pc;  // the oracle's [-]
  std::string text;
};

// log10 of the oracle's "m.mmme-EEE" text, exact beyond the double range.
double log10_of(const std::string& text) {
  const size_t e = text.find('e');
  const double mantissa = std::stod(text.substr(0, e));
  const int exponent = e == std::string::npos ? 0 : std::stoi(text.substr(e + 1));
  return std::log10(mantissa) + exponent;
}

std::vector<OracleCase> oracle_cases() {
  const auto j = test::load_json(test::source_dir() / "tests/fixtures/pc_oracle.json");
  std::vector<OracleCase> out;
  for (const auto& c : j.at("cases")) {
    out.push_back({c["xm"], c["ym"], c["sx"], c["sy"], c["r"], log10_of(c["pc"]), c.dump()});
  }
  for (const auto& c : j.at("edge_cases")) {
    out.push_back({c["xm"], c["ym"], c["sx"], c["sy"], c["r"],
                   std::stod(c["log10_pc"].get<std::string>()), c.dump()});
  }
  return out;
}

// The case's encounter plane with its principal axes turned by `angle` [rad].
EncounterPlane plane_of(const OracleCase& c, double angle) {
  const Eigen::Rotation2Dd rot(angle);
  const Matrix2d u = rot.toRotationMatrix();
  EncounterPlane p;
  p.miss = u * Vector2d(c.xm, c.ym);
  p.cov = u * Vector2d(c.sx * c.sx, c.sy * c.sy).asDiagonal() * u.transpose();
  return p;
}

// Relative error of Pc from log10 values [-].
double rel_error(double log10_got, double log10_expected) {
  return std::fabs(std::expm1((log10_got - log10_expected) * kLn10));
}

// foster's stated accuracy: 1e-10 relative, ~1e-13 |ln Pc| far in the tails [-].
double foster_tolerance(double log10_pc) {
  return std::max(1e-10, 1e-13 * std::fabs(log10_pc * kLn10));
}

// Batch against one at a time: the same rules on the same nodes, the transcendental functions
// of libmvec (a few ulps) in both, so the values agree far below foster's tolerance: 1e-12
// relative, or 1e-15 |ln Pc| in the log far below the double range.
double batch_tolerance(double log10_pc) {
  return std::max(1e-12, 1e-15 * std::fabs(log10_pc * kLn10));
}

TEST(FosterBatch, MatchesOneAtATimeAndTheOraclesOnEveryCase) {
  const auto cases = oracle_cases();
  ASSERT_GE(cases.size(), 240u);  // 197 + the edge family
  for (const double angle : {0.0, 0.7, -2.2}) {
    std::vector<EncounterPlane> planes;
    std::vector<double> hbr;
    for (const auto& c : cases) {
      planes.push_back(plane_of(c, angle));
      hbr.push_back(c.r);
    }
    std::vector<PcResult> batch(cases.size());
    pc_foster_batch(planes, hbr, batch);
    double worst_one = 0, worst_oracle = 0;
    int common = 0, hard = 0;  // cases each fixed rule accepted (the rest: the adaptive path)
    for (size_t i = 0; i < cases.size(); ++i) {
      const auto& c = cases[i];
      const PcResult one = pc_foster(planes[i], hbr[i]);
      common += batch[i].terms == 15 || batch[i].terms == 31;
      hard += batch[i].terms >= 62 && batch[i].terms % 31 == 0;
      const std::string what = c.text + " angle " + std::to_string(angle);
      ASSERT_TRUE(std::isfinite(batch[i].log10_pc) || batch[i].pc == 0) << what;
      EXPECT_EQ(batch[i].method, "foster");
      const double e1 = rel_error(batch[i].log10_pc, one.log10_pc);
      EXPECT_LT(e1, batch_tolerance(c.log10_pc))
          << what << " batch " << batch[i].log10_pc << " one " << one.log10_pc;
      if (one.pc > 1e-300) {
        EXPECT_LT(test::rel(batch[i].pc, one.pc), batch_tolerance(c.log10_pc)) << what;
      }
      EXPECT_TRUE(batch[i].pc >= 0 && batch[i].pc <= 1) << what;
      worst_one = std::max(worst_one, e1 / batch_tolerance(c.log10_pc));
      // The oracle on the principal axes only: turned, the inputs change in their last bits,
      // which at an aspect ratio of 1e5 moves the minor variance by ~1e-16 * 1e10 of itself.
      if (angle != 0) continue;
      const double eo = rel_error(batch[i].log10_pc, c.log10_pc);
      EXPECT_LT(eo, foster_tolerance(c.log10_pc)) << what << " batch " << batch[i].log10_pc;
      worst_oracle = std::max(worst_oracle, eo / foster_tolerance(c.log10_pc));
    }
    // Both rules and the adaptive path are exercised (the oracles' cases span all three).
    EXPECT_GT(common, 50);
    EXPECT_GT(hard, 30);
    EXPECT_GT(static_cast<int>(cases.size()) - common - hard, 5);
    std::printf(
        "batch, axes turned %.1f rad: %d common rule, %d hard rule, %zu adaptive; worst / "
        "tolerance %.3g vs one at a time",
        angle, common, hard, cases.size() - common - hard, worst_one);
    if (angle == 0) std::printf(", %.3g vs the oracle", worst_oracle);
    std::printf("\n");
  }
}

TEST(FosterBatch, MethodComputeBatchIsTheBatchForm) {
  const PcMethod* m = find_pc_method("foster");
  ASSERT_NE(m, nullptr);
  std::vector<PcInput> in;
  std::vector<EncounterPlane> planes;
  std::vector<double> hbr;
  for (const auto& c : oracle_cases()) {
    in.push_back(pc_input_principal(c.xm, c.ym, c.sx, c.sy, c.r));
    planes.push_back(in.back().plane);
    hbr.push_back(c.r);
  }
  const std::vector<PcResult> got = m->compute_batch(in);
  std::vector<PcResult> want(in.size());
  pc_foster_batch(planes, hbr, want);
  ASSERT_EQ(got.size(), in.size());
  for (size_t i = 0; i < in.size(); ++i) {
    EXPECT_EQ(got[i].log10_pc, want[i].log10_pc) << i;
    EXPECT_EQ(got[i].pc, want[i].pc) << i;
  }
}

TEST(FosterBatch, DegenerateInputsAsOneAtATime) {
  // HBR 0 and infinite, a covariance with no positive eigenvalue, one to be clipped, a NaN miss:
  // the batch gives what pc_foster gives, warnings included.
  std::vector<EncounterPlane> planes(5);
  for (auto& p : planes) {
    p.miss = Vector2d(10, 20);
    p.cov << 25, 0, 0, 2500;
  }
  std::vector<double> hbr = {0, INFINITY, 5, 5, 5};
  planes[2].cov << -1, 0, 0, -2;
  planes[3].cov << 1e-12, 0, 0, 2500;
  planes[4].miss = Vector2d(NAN, 1);
  std::vector<PcResult> batch(planes.size());
  pc_foster_batch(planes, hbr, batch);
  for (size_t i = 0; i < planes.size(); ++i) {
    const PcResult one = pc_foster(planes[i], hbr[i]);
    EXPECT_TRUE(batch[i].pc == one.pc || (std::isnan(batch[i].pc) && std::isnan(one.pc))) << i;
    EXPECT_EQ(batch[i].warnings, one.warnings) << i;
    EXPECT_EQ(batch[i].covariance_repaired, one.covariance_repaired) << i;
  }
  EXPECT_EQ(batch[0].pc, 0.0);
  EXPECT_EQ(batch[1].pc, 1.0);
  EXPECT_TRUE(std::isnan(batch[2].pc));
  EXPECT_TRUE(batch[3].covariance_repaired);
}

TEST(FosterBatch, ManyMissesAgainstOneAtATimeAndTheOracles) {
  // Each oracle case's covariance (on its principal axes, and turned 0.4 rad) and HBR with many
  // misses: the case's own (held to the oracle on the principal axes) and 0, 1/4, 1/2, 2, 4 times
  // it and turned by 1 and 2.5 rad (held to pc_foster on the same input).
  int n = 0;
  for (const auto& c : oracle_cases()) {
    for (const double angle : {0.0, 0.4}) {
      const EncounterPlane p = plane_of(c, angle);
      std::vector<Vector2d> misses = {p.miss};
      for (const double k : {0.0, 0.25, 0.5, 2.0, 4.0}) misses.push_back(k * p.miss);
      for (const double a : {1.0, 2.5}) misses.push_back(Eigen::Rotation2Dd(a) * p.miss);
      std::vector<double> pc(misses.size()), log10_pc(misses.size());
      pc_foster_many_misses(p.cov, c.r, misses, pc, log10_pc);
      if (angle == 0) {
        EXPECT_LT(rel_error(log10_pc[0], c.log10_pc), foster_tolerance(c.log10_pc)) << c.text;
      }
      for (size_t i = 0; i < misses.size(); ++i) {
        EncounterPlane q = p;
        q.miss = misses[i];
        const PcResult one = pc_foster(q, c.r);
        EXPECT_LT(rel_error(log10_pc[i], one.log10_pc), batch_tolerance(one.log10_pc))
            << c.text << " miss " << i << ": " << log10_pc[i] << " vs " << one.log10_pc;
        EXPECT_TRUE(pc[i] == one.pc || test::rel(pc[i], one.pc) < batch_tolerance(one.log10_pc))
            << c.text << " miss " << i;
        ++n;
      }
    }
  }
  EXPECT_GT(n, 3000);
  // Without log10_pc_out, and a covariance with no positive eigenvalue: NaN.
  std::vector<Vector2d> misses = {Vector2d(1, 2)};
  std::vector<double> pc(1);
  pc_foster_many_misses(-Matrix2d::Identity(), 5, misses, pc);
  EXPECT_TRUE(std::isnan(pc[0]));
}

}  // namespace
}  // namespace apsis::compute

// Tests of the 2-D methods elrod, square and plausibility (compute/pc/{elrod,square,
// plausibility}.h) against CARA's numbers, closed forms, foster and a Monte Carlo validity check.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>
#include <span>
#include <string>
#include <vector>

#include "compute/ccsds/cdm_reader.h"
#include "compute/conjunction/encounter.h"
#include "compute/pc/elrod.h"
#include "compute/pc/foster.h"
#include "compute/pc/pc_method.h"
#include "compute/pc/plausibility.h"
#include "compute/pc/square.h"
#include "tests/support/cases.h"
#include "tests/support/shared.h"

namespace apsis::compute {
namespace {

using test::cara_as_given;
using test::encounter_of;
using test::rel;

TEST(Elrod, ConvergesToFosterWithOrder) {
  // A chord much wider than the minor sigma: the rule needs its nodes.
  const EncounterPlane plane = pc_input_principal(3, 80, 4, 150, 15).plane;
  const double exact = pc_foster(plane, 15).pc;
  EXPECT_LT(rel(pc_elrod(plane, 15, 64).pc, exact), 1e-8);
  EXPECT_LT(rel(pc_elrod(plane, 15, 512).pc, exact), 1e-12);
  EXPECT_GT(rel(pc_elrod(plane, 15, 4).pc, exact), 1e-6);  // few points: visibly off
  EXPECT_EQ(pc_elrod(plane, 15, 64).terms, 64);
  EXPECT_EQ(pc_elrod(plane, 0, 64).pc, 0.0);
}

TEST(Elrod, CaraPcCircleGc64Values) {
  APSIS_REQUIRE_SHARED();
  // CARA PcCircle (default EstimationMode 64), ../shared/reference/pc_cara.json: the unit tests'
  // Pc2D_PcCircle values are GC-64 numbers, including its 1e-4 error at HBR >= 1 km
  // (pc-cara-notes.md 5.4), which the same rule reproduces; 1e-8 allows for the km inputs'
  // last bits (5.9). The 53 real CDMs' Pc2D_PcCircle (as given) within 1e-6.
  const auto cases = test::load_json(test::shared_dir() / "reference/pc_cara.json");
  int n = 0;
  double worst = 0;
  for (const auto& c : cases) {
    const std::string group = c["group"];
    if (!c["expected"].contains("Pc2D_PcCircle") || c["expected"]["Pc2D_PcCircle"].is_null())
      continue;
    if (group != "cara_unit_test" && group != "cara_pcmethod_53") continue;
    const double expected = c["expected"]["Pc2D_PcCircle"];
    const Encounter e = encounter_of(c);
    const PcResult r = pc_elrod(cara_as_given(e), c["hbr"], 64);
    if (expected == 0) {
      EXPECT_LT(r.pc, 1e-12) << c["name"];
      continue;
    }
    double tol = group == "cara_pcmethod_53" ? 1e-6 : 1e-8;
    if (expected < 1e-12) tol = 1e-7;
    EXPECT_LT(rel(r.pc, expected), tol) << c["name"] << " " << r.pc << " vs " << expected;
    worst = std::max(worst, rel(r.pc, expected));
    ++n;
  }
  EXPECT_GE(n, 60);
  std::printf("elrod GC-64 vs CARA PcCircle: worst relative error %.2e over %d cases\n", worst, n);
  // The GC-64 artefact itself: at HBR = 1 km the rule is 1.1e-4 off the exact integral.
  for (const auto& c : cases) {
    if (c["name"] != "cara_ut_hbr_sweep_1000") continue;
    const Encounter e = encounter_of(c);
    const double gc = pc_elrod(cara_as_given(e), 1000, 64).pc,
                 exact = pc_foster(cara_as_given(e), 1000).pc;
    EXPECT_GT(rel(gc, exact), 1e-4);
  }
}

TEST(Square, BoundsAndCaraValues) {
  // The circumscribing square contains the disk: its Pc bounds the disk's from above, over
  // Orekit's and our oracle's principal-axis cases.
  const auto oracle = test::load_json(test::source_dir() / "tests/fixtures/pc_oracle.json");
  for (const auto& c : oracle["cases"]) {
    const EncounterPlane p = pc_input_principal(c["xm"], c["ym"], c["sx"], c["sy"], c["r"]).plane;
    const PcResult s = pc_square(p, c["r"]);
    const PcResult f = pc_foster(p, c["r"]);
    ASSERT_TRUE(s.upper_bound);
    if (f.pc > 1e-300) {
      EXPECT_GE(*s.upper_bound, f.pc * (1 - 1e-12)) << c.dump();
    }
  }
  // Concentric isotropic: equal-area square = erf(sqrt(pi)/2 R / (sqrt2 s))^2 in closed form.
  const double s = 10, r = 7;
  const double e = std::erf(0.5 * std::sqrt(M_PI) * r / (std::sqrt(2.0) * s));
  EXPECT_LT(rel(pc_square(pc_input_principal(0, 0, s, s, r).plane, r).pc, e * e), 1e-14);
  APSIS_REQUIRE_SHARED();
  // CARA Pc2D_Foster square / equal-area square, Omitron case 1 (pc_cara.json,
  // cara_ut_omitron01), CARA's tolerance 1e-3.
  for (const auto& c : test::load_json(test::shared_dir() / "reference/pc_cara.json")) {
    if (c["name"] != "cara_ut_omitron01") continue;
    const Encounter enc = encounter_of(c);
    const PcResult q = pc_square(cara_as_given(enc), c["hbr"]);
    EXPECT_LT(rel(q.pc, c["expected"]["Pc2D_Foster_squareEquArea"]), 1e-6);
    EXPECT_LT(rel(*q.upper_bound, c["expected"]["Pc2D_Foster_square"]), 1e-6);
  }
}

TEST(Plausibility, ClosedFormsAndValidity) {
  // Isotropic sigma, mean miss d > R: m_min = (d - R) / sigma exactly.
  const EncounterPlane p = pc_input_principal(300, 400, 50, 50, 20).plane;
  EXPECT_NEAR(min_mahalanobis_to_disk(p, 20), (500.0 - 20.0) / 50.0, 1e-9);
  EXPECT_NEAR(plausibility_of_collision(p, 20).pc, std::exp(-0.5 * 9.6 * 9.6), 1e-15);
  // Inside the disk: plausibility 1.
  EXPECT_EQ(plausibility_of_collision(pc_input_principal(3, 4, 1, 2, 10).plane, 10).pc, 1.0);
  // Elongated: along the major axis the distance is (d - R) / sigma_y.
  EXPECT_NEAR(min_mahalanobis_to_disk(pc_input_principal(0, 1000, 10, 100, 50).plane, 50), 9.5,
              1e-9);
  // Validity (spec 4.3): with a true edge hit, P(pl <= 0.05) <= 0.05; the spec's Monte Carlo
  // gives 0.0147, 0.0401 and 0.0487 for sigma/R = 1, 10, 100. 20000 seeded draws each.
  std::mt19937_64 rng(4243);
  std::normal_distribution<double> z;
  for (const double ratio : {1.0, 10.0, 100.0}) {
    const double R = 1.0, sigma = ratio * R;
    int low = 0;
    const int n = 20000;
    for (int i = 0; i < n; ++i) {
      const EncounterPlane est =
          pc_input_principal(R + sigma * z(rng), sigma * z(rng), sigma, sigma, R).plane;
      if (plausibility_of_collision(est, R).pc <= 0.05) ++low;
    }
    const double frac = static_cast<double>(low) / n;
    EXPECT_LE(frac, 0.05 + 3 * std::sqrt(0.05 * 0.95 / n)) << "sigma/R " << ratio;
  }
}

TEST(Methods2d, RegisteredAndConsistent) {
  for (const char* name : {"foster", "elrod", "square", "plausibility"}) {
    ASSERT_NE(find_pc_method(name), nullptr) << name;
  }
  const auto c = conjunction_from_cdm(
      read_cdm_file((test::source_dir() / "data/events/default.cdm").string()));
  const PcInput in = pc_input(c, make_encounter(c));
  const double f = find_pc_method("foster")->compute(in).pc;
  EXPECT_LT(rel(find_pc_method("elrod")->compute(in).pc, f), 1e-9);
  EXPECT_GE(*find_pc_method("square")->compute(in).upper_bound, f);
  EXPECT_GE(find_pc_method("plausibility")->compute(in).pc, f);
  // Batch = one at a time.
  const std::vector<PcInput> many(5, in);
  for (const PcResult& r : find_pc_method("elrod")->compute_batch(many)) {
    EXPECT_EQ(r.pc, find_pc_method("elrod")->compute(in).pc);
  }
}

// The one adapter of every method (FunctionPcMethod): a 2-D method sees the plane and the HBR
// of its input and no states; an event method its whole input and options; and a method with a
// batch path of its own can still override compute_batch.
TEST(FunctionPcMethod, ForwardsAndAllowsABatchOverride) {
  const PcInput in = pc_input_principal(30, 40, 100, 50, 12);
  const FunctionPcMethod plane("p", "a plane method", [](const EncounterPlane& pl, double hbr) {
    PcResult r;
    r.pc = pl.miss.norm() + hbr;  // 50 m + 12 m
    return r;
  });
  EXPECT_EQ(plane.name(), "p");
  EXPECT_EQ(plane.description(), "a plane method");
  EXPECT_FALSE(plane.needs_states());
  EXPECT_EQ(plane.compute(in).pc, 62);
  const FunctionPcMethod event(
      "e", "an event method",
      [](const PcInput& i, const PcOptions& o) {
        PcResult r;
        r.pc = static_cast<double>(o.samples) + (i.has_states ? 1 : 0);
        return r;
      },
      true);
  EXPECT_TRUE(event.needs_states());
  PcOptions opt;
  opt.samples = 7;
  EXPECT_EQ(event.compute(in, opt).pc, 7);
  struct Batched : FunctionPcMethod {
    using FunctionPcMethod::FunctionPcMethod;
    std::vector<PcResult> compute_batch(std::span<const PcInput> many,
                                        const PcOptions&) const override {
      return std::vector<PcResult>(many.size() + 1);
    }
  };
  const Batched batched("b", "batched", pc_foster);
  const PcMethod& base = batched;
  const std::vector<PcInput> two(2, in);
  EXPECT_EQ(base.compute_batch(two).size(), 3u);
  EXPECT_EQ(base.compute(in).pc, pc_foster(in.plane, in.hbr).pc);
  // Every registered method has a name, a description and a unique name.
  std::set<std::string> names;
  for (const PcMethod* m : pc_methods()) {
    EXPECT_FALSE(m->description().empty()) << m->name();
    EXPECT_TRUE(names.insert(m->name()).second) << m->name();
  }
  EXPECT_EQ(names.size(), 14u);
}

}  // namespace
}  // namespace apsis::compute

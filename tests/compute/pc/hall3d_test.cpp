// Tests of compute/pc/hall3d.h (3-D Nc), compute/pc/hall3d_elements.h and compute/pc/lebedev.h
// against NASA CARA's Pc3D_Hall values in ../shared/reference/pc_cara.json, exact spherical
// moments, two-body propagation and finite differences.
#include "compute/pc/hall3d.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "compute/casi/casi.h"
#include "compute/conjunction/conjunction.h"
#include "compute/conjunction/encounter.h"
#include "compute/pc/hall3d_elements.h"
#include "compute/pc/lebedev.h"
#include "compute/pc/pc_methods.h"
#include "compute/propagate/kepler_elements.h"
#include "compute/propagate/two_body.h"
#include "tests/support/cases.h"
#include "tests/support/shared.h"

namespace apsis::compute {
namespace {

using test::mat6;
using test::rel;
using test::vec3;

TEST(Hall3dLebedev, ExactToDegree131) {
  // The rule's defining property: every polynomial of degree <= 131 is integrated exactly.
  // (u.w)^n for a direction w has harmonics of every degree n, n-2, ..., so testing it for
  // several generic directions and every n exercises all the generators; its integral is
  // 4 pi / (n + 1) for even n and 0 for odd n. A mistyped generator shows up well above the
  // threshold.
  const SphereQuadrature& q = lebedev_5810();
  ASSERT_EQ(q.nodes.size(), 5810u);
  double wsum = 0;
  for (size_t k = 0; k < q.nodes.size(); ++k) {
    EXPECT_NEAR(q.nodes[k].norm(), 1.0, 1e-15);
    wsum += q.weights[k];
  }
  EXPECT_NEAR(wsum, 4 * M_PI, 1e-12);
  double worst = 0;
  for (const Vector3d& w : {Vector3d(0.3, -0.5, 0.81), Vector3d(-0.9, 0.2, 0.1),
                            Vector3d(0.11, 0.23, -0.97), Vector3d(1, 2, 3), Vector3d(0, 0, 1)}) {
    const Vector3d d = w.normalized();
    std::vector<double> sums(132, 0.0);
    for (size_t k = 0; k < q.nodes.size(); ++k) {
      const double x = q.nodes[k].dot(d);
      double p = q.weights[k];
      for (int n = 0; n <= 131; ++n, p *= x) sums[n] += p;
    }
    for (int n = 0; n <= 131; ++n) {
      const double exact = n % 2 ? 0.0 : 4 * M_PI / (n + 1);
      worst = std::max(worst, std::fabs(sums[n] - exact) / (4 * M_PI / (n + 1)));
    }
  }
  // The table gives 2e-14; one generator off in its 11th digit already gives 7e-13.
  std::printf("Lebedev 5810: worst relative error of (u.w)^n, n <= 131: %.2e\n", worst);
  EXPECT_LT(worst, 2e-13);
}

TEST(Hall3dElements, RoundTripPropagationAndJacobian) {
  // A LEO and an eccentric, inclined orbit: elements back to the same state, the state after dt
  // equal to universal-variable two-body propagation, and the Jacobian equal to central
  // differences.
  for (const KeplerElements& k : {KeplerElements{6.9e6, 0.001, 1.2, 0.3, 0.5, 2.0},
                                  KeplerElements{2.4e7, 0.7, 0.5, 4.0, 1.0, 3.0}}) {
    const CartesianState s = cartesian_from_elements(k);
    Vector6d x;
    x << s.r, s.v;
    const auto e = equinoctial_from_cartesian(x);
    ASSERT_TRUE(e.has_value());
    const PropagatedState p0 = propagate_equinoctial(*e, 0);
    EXPECT_LT((p0.x.head<3>() - s.r).norm(), 1e-6);
    EXPECT_LT((p0.x.tail<3>() - s.v).norm(), 1e-9);
    for (const double dt : {-3000.0, 1234.5}) {
      const PropagatedState p = propagate_equinoctial(*e, dt);
      const CartesianState ref = propagate_two_body(s, dt);
      EXPECT_LT((p.x.head<3>() - ref.r).norm(), 1e-4) << dt;
      EXPECT_LT((p.x.tail<3>() - ref.v).norm(), 1e-7) << dt;
      for (int j = 0; j < 6; ++j) {
        const double h = j == 0 ? 1e-7 * (*e)(0) : 1e-7;
        Vector6d ep = *e, em = *e;
        ep(j) += h;
        em(j) -= h;
        const Vector6d fd =
            (propagate_equinoctial(ep, dt).x - propagate_equinoctial(em, dt).x) / (2 * h);
        EXPECT_LT((fd - p.jac.col(j)).norm(), 1e-6 * (1 + p.jac.col(j).norm())) << j;
      }
    }
  }
  // No elements for an unbound orbit.
  Vector6d hyper;
  hyper << 7e6, 0, 0, 0, 12000, 0;
  EXPECT_FALSE(equinoctial_from_cartesian(hyper).has_value());
}

Hall3dOptions options_of(const nlohmann::json& c) {
  Hall3dOptions o;
  if (c.contains("params") && c["params"].contains("Nc3D_Hall")) {
    const auto& p = c["params"]["Nc3D_Hall"];
    if (p.contains("Tmin_limit")) o.tmin_limit = p["Tmin_limit"].get<double>();
    if (p.contains("Tmax_limit")) o.tmax_limit = p["Tmax_limit"].get<double>();
    if (p.contains("Tmin_initial")) o.tmin_initial = p["Tmin_initial"].get<double>();
    if (p.contains("Tmax_initial")) o.tmax_initial = p["Tmax_initial"].get<double>();
    if (p.contains("Neph")) o.neph = p["Neph"].get<int>();
  }
  return o;
}

Hall3dResult run_case(const nlohmann::json& c, const Hall3dOptions& o) {
  return nc_hall3d(vec3(c["r1"]), vec3(c["v1"]), mat6(c["C1"]), vec3(c["r2"]), vec3(c["v2"]),
                   mat6(c["C2"]), c["hbr"], o);
}

// Every case of one group with an expected Nc3D_Hall, within the tolerance CARA's own test or
// spreadsheet check uses for it (tol_rel, or tol_abs for a zero); prints each case, the worst
// relative error and the time per event.
void run_group(const std::string& group) {
  const auto cases = test::load_json(test::shared_dir() / "reference/pc_cara.json");
  double worst = 0, total_s = 0, slowest = 0, worst_octave = 0;
  std::string worst_name;
  int n = 0;
  for (const auto& c : cases) {
    if (c["group"] != group || !c["expected"].contains("Nc3D_Hall")) continue;
    const std::string name = c["name"];
    const double expected = c["expected"]["Nc3D_Hall"];
    const auto t0 = std::chrono::steady_clock::now();
    const Hall3dResult r = run_case(c, options_of(c));
    const double secs =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    total_s += secs;
    slowest = std::max(slowest, secs);
    ++n;
    const double e = rel(r.nc, expected);
    std::printf("  %-56s CARA %.10e apsis %.10e rel %.1e [%.0f, %.0f] s, %d Ncdot, %.2f s%s\n",
                name.c_str(), expected, r.nc, e, r.tmin, r.tmax, r.pc.terms, secs,
                r.whole_segment ? " (whole segment)" : "");
    if (c.contains("tol_abs") && c["tol_abs"].contains("Nc3D_Hall")) {
      EXPECT_NEAR(r.nc, expected, c["tol_abs"]["Nc3D_Hall"].get<double>()) << name;
      continue;
    }
    EXPECT_LT(e, c["tol_rel"]["Nc3D_Hall"].get<double>()) << name;
    // GNU Octave running CARA's code on the same inputs (crosscheck.octave_cara; its 0 for
    // 20211220_012535 is the missed peak described above, so zeros are left out).
    if (c.contains("crosscheck") && c["crosscheck"].contains("octave_cara") &&
        c["crosscheck"]["octave_cara"].contains("Nc3D_Hall")) {
      const double octave = c["crosscheck"]["octave_cara"]["Nc3D_Hall"];
      if (octave > 0) worst_octave = std::max(worst_octave, rel(r.nc, octave));
    }
    if (e > worst) {
      worst = e;
      worst_name = name;
    }
  }
  EXPECT_GT(n, 0);
  std::printf(
      "hall3d vs CARA Nc3D_Hall, %s: %d cases, worst relative error %.2e (%s), %.2e against "
      "Octave's run of CARA; %.2f s, %.3f s per event, slowest %.2f s\n",
      group.c_str(), n, worst, worst_name.c_str(), worst_octave, total_s, total_s / std::max(n, 1),
      slowest);
  EXPECT_LT(worst_octave, 1e-3);
}

// CARA's PcMethod test set: the Nc3D column of CARA_PcMethod_Test_Conjunctions.xlsx
// (../shared/reference/pc_cara.json, group cara_pcmethod_53), default Pc3D_Hall parameters,
// states and EME2000 covariances from the 53 CDMs, tol_rel 1e-3.
//
// Three 48901/48903 events (0.3-11 m/s relative speed) are the hard ones. CARA's own numbers
// depend on the refinement path there: GNU Octave running the same CARA code (pc_cara.json
// crosscheck.octave_cara) agrees with MATLAB to 2.7e-4 and 1.6e-4 on 20211219_182317 and
// _235030, where apsis follows Octave's path (2.7e-4, 1.4e-4 from MATLAB), and returns 0 on
// 20211220_012535, whose collision-rate peak is 1500 s before TCA, far outside the Coppola
// window. apsis finds that peak by its segment scan and integrates the whole segment, as CARA's
// PcMultiStep (3-D Nc "Full") does; Octave's PcMultiStep gives 1.01073459e-5 there, MATLAB's
// default Pc3D_Hall 1.01073460e-5.
TEST(Hall3d, CaraPcMethod53) {
  APSIS_REQUIRE_SHARED();
  run_group("cara_pcmethod_53");
  const auto cases = test::load_json(test::shared_dir() / "reference/pc_cara.json");
  for (const auto& c : cases) {
    if (c["name"] != "cara_pcmethod_000048901_conj_000048903_20211220_012535") continue;
    const Hall3dResult r = run_case(c, {});
    EXPECT_TRUE(r.whole_segment);
    EXPECT_FALSE(r.pc.warnings.empty());
    EXPECT_LT(rel(r.nc, c["crosscheck"]["octave_cara"]["PcMultiStep"].get<double>()), 1e-3);
  }
}

// Alfano (2009) cases 1-12: Pc3D_Hall_UnitTest.m testAlfano values with its +-T limits
// (initial window = encounter segment) and Neph = 1000 (pc_cara.json group alfano2009,
// "params"), tol_rel 1e-3. Cases 1-4 are GEO retrograde-equatorial (axes permuted), 11-12 near
// zero relative velocity; case 6's covariances are asymmetric at 2e-4 (only their symmetric
// part is used, as CARA does).
TEST(Hall3d, Alfano2009) {
  APSIS_REQUIRE_SHARED();
  run_group("alfano2009");
}

// Pc3D_Hall_UnitTest.m: testSimilarTo2D (cara_example1), test2D3DDisagreementCase (Omitron
// test 08), testNonPositiveDefinite (Omitron test 07: 0 within 1e-10 absolute), testOutputStruct
// (Alfano test case 07 from its CDM: CARA checks 5e-3 against Alfano's Monte Carlo); and
// Pc3D_Hall_Example2.m (cara_example2). Groups cara_unit_test and cara_example.
TEST(Hall3d, CaraUnitTestsAndExample) {
  APSIS_REQUIRE_SHARED();
  run_group("cara_unit_test");
  run_group("cara_example");
}

TEST(Hall3d, NonPositiveDefiniteFallsBackToClippedCovariance) {
  APSIS_REQUIRE_SHARED();
  // Omitron test 07: the secondary's position covariance has an eigenvalue of -5755 m^2; with it
  // the conditioned velocities run away at every time, so the equinoctial covariances are
  // clipped to positive semi-definite and CARA's expected 0 follows, with a warning.
  const auto cases = test::load_json(test::shared_dir() / "reference/pc_cara.json");
  for (const auto& c : cases) {
    if (c["name"] != "cara_cdm_omitron07_nonPD") continue;
    const Hall3dResult r = run_case(c, {});
    EXPECT_TRUE(r.converged);
    EXPECT_TRUE(r.pc.covariance_repaired);
    EXPECT_EQ(r.nc, 0.0);
    EXPECT_FALSE(r.pc.warnings.empty());
  }
}

TEST(Hall3d, SphereRuleAndTimeSumErrors) {
  APSIS_REQUIRE_SHARED();
  // What CARA's discretisation costs: the trapezoid sum over its non-uniform grid is ~8e-4
  // above the Simpson sum of the same points on a typical LEO event, while the Lebedev rule
  // itself is ~1e-5 from a product rule 3x denser. cara_example1 (Pc3D_Hall_Example1.m).
  const auto cases = test::load_json(test::shared_dir() / "reference/pc_cara.json");
  for (const auto& c : cases) {
    if (c["name"] != "cara_example1_2D_equals_3D") continue;
    const Hall3dResult leb = run_case(c, {});
    Hall3dOptions o;
    o.sphere = Hall3dSphere::kGaussProduct;
    const Hall3dResult gp = run_case(c, o);
    const double bias = leb.nc / leb.nc_simpson - 1;
    std::printf(
        "cara_example1: trapezoid/Simpson - 1 = %.2e, Lebedev/product - 1 = %.2e, "
        "2-D Pc %.8e, Simpson %.8e\n",
        bias, leb.nc_simpson / gp.nc_simpson - 1, c["expected"]["Pc2D_Elrod"].get<double>(),
        leb.nc_simpson);
    EXPECT_GT(bias, 3e-4);
    EXPECT_LT(bias, 1.5e-3);
    EXPECT_NEAR(leb.pc.abs_error, std::fabs(leb.nc - leb.nc_simpson), 1e-18);
    EXPECT_LT(rel(leb.nc_simpson, gp.nc_simpson), 1e-4);
    // Nearly linear and fast: the accurate 3-D value equals the 2-D Pc to ~1e-5.
    EXPECT_LT(rel(gp.nc_simpson, c["expected"]["Pc2D_Elrod"].get<double>()), 1e-4);
  }
}

// A CASI event as apsis pc reads it (compute/casi): the spec drawn from (seed, index), its CDM,
// the conjunction and its encounter.
PcInput casi_input(Regime regime, uint64_t seed, uint64_t index) {
  const Conjunction c = conjunction_from_cdm(make_casi_cdm(draw_event_spec(regime, seed, index)));
  return pc_input(c, make_encounter(c));
}

// Issue 11, defect 6: Nc over a window is at least Nc over any window inside it (the rate is
// never negative), to the trapezoid sum's accuracy on different grids (~1e-3). The default
// (Coppola) window, a window 20 Coppola durations either side of TCA, the whole encounter
// segment, and the method's reported value, on HEO and GEO CASI events. HEO seed 2027 events
// 22 and 62 returned exactly 0 over the whole segment (and from the method, which reported it)
// against 1.8e-3 and 2.2e-4 in the Coppola window: a 101-point grid over the +-6000 s segment
// never saw the 0.2 s peak, and its closest point's neighbours towards TCA had no peak-overlap
// point (conditioned velocities beyond escape at perigee), so the search settled 30 s out.
TEST(Hall3d, WiderWindowNeverLowersNc) {
  const PcMethod* method = find_pc_method("hall3d");
  ASSERT_NE(method, nullptr);
  constexpr double kTol = 2e-3;
  struct Pick {
    Regime regime;
    uint64_t index;
  };
  std::vector<Pick> picks;
  for (uint64_t i = 0; i < 6; ++i) picks.push_back({Regime::heo, i});
  picks.push_back({Regime::heo, 22});
  picks.push_back({Regime::heo, 62});
  for (uint64_t i = 0; i < 6; ++i) picks.push_back({Regime::geo, i});
  int checked = 0;
  for (const Pick& p : picks) {
    PcInput in;
    try {
      in = casi_input(p.regime, 2027, p.index);
    } catch (const std::exception&) {
      continue;  // a spec CASI cannot build
    }
    const std::string name = std::string(regime_name(p.regime)) + " " + std::to_string(p.index);
    const Hall3dResult narrow = nc_hall3d(in);
    ASSERT_TRUE(std::isfinite(narrow.nc)) << name;
    Hall3dOptions mid;
    mid.tmin_initial = -20 * narrow.coppola.duration;
    mid.tmax_initial = 20 * narrow.coppola.duration;
    const Hall3dResult middle = nc_hall3d(in, mid);
    Hall3dOptions all;
    all.tmin_initial = -INFINITY;
    all.tmax_initial = INFINITY;
    const Hall3dResult whole = nc_hall3d(in, all);
    const PcResult reported = method->compute(in);
    std::printf("  %-8s Coppola %.6e  +-20 durations %.6e  segment %.6e  method %.6e\n",
                name.c_str(), narrow.nc, middle.nc, whole.nc, reported.pc);
    EXPECT_GE(middle.nc, narrow.nc * (1 - kTol)) << name;
    EXPECT_GE(whole.nc, middle.nc * (1 - kTol)) << name;
    EXPECT_GE(whole.nc, narrow.nc * (1 - kTol)) << name;
    EXPECT_GE(reported.pc, std::min(1.0, narrow.nc) * (1 - kTol)) << name;
    ++checked;
  }
  EXPECT_GE(checked, 10);
}

// The event of defect 6 itself: HEO seed 2027 event 22 (2-D Pc 1.80e-3). The method reported 0
// after summing the whole segment; now the segment, grown from the window's grid, agrees with
// the window and the 2-D Pc.
TEST(Hall3d, HeoWholeSegmentKeepsThePeak) {
  const PcInput in = casi_input(Regime::heo, 2027, 22);
  const Hall3dResult narrow = nc_hall3d(in);
  EXPECT_LT(rel(narrow.nc, 1.7962e-3), 1e-3);
  Hall3dOptions all;
  all.tmin_initial = -INFINITY;
  all.tmax_initial = INFINITY;
  const Hall3dResult whole = nc_hall3d(in, all);
  EXPECT_LT(whole.tmin, -5000.0);  // the whole segment was summed
  EXPECT_LT(rel(whole.nc, narrow.nc), 1e-3);
  const PcResult reported = find_pc_method("hall3d")->compute(in);
  EXPECT_LT(rel(reported.pc, narrow.nc), 1e-3);
}

TEST(Hall3d, EdgeValuesAndMethodInterface) {
  const Vector3d r1(7e6, 0, 0), v1(0, 7546, 0), r2(7e6 + 100, 0, 0), v2(0, 0, 7546);
  const Matrix6d c = Vector6d(1e4, 1e4, 1e4, 1, 1, 1).asDiagonal();
  EXPECT_EQ(nc_hall3d(r1, v1, c, r2, v2, c, 0).pc.pc, 0.0);
  EXPECT_EQ(nc_hall3d(r1, v1, c, r2, v2, c, INFINITY).pc.pc, 1.0);
  const Hall3dResult neg = nc_hall3d(r1, v1, c, r2, v2, c, -5);
  EXPECT_EQ(neg.pc.pc, 0.0);
  EXPECT_FALSE(neg.pc.warnings.empty());

  const PcMethod* m = find_pc_method("hall3d");
  ASSERT_NE(m, nullptr);
  EXPECT_TRUE(m->needs_states());
  EXPECT_TRUE(std::isnan(m->compute(pc_input_principal(10, 0, 5, 50, 5)).pc));
  PcInput in;
  in.has_states = true;
  in.r1 = r1;
  in.v1 = v1;
  in.r2 = r2;
  in.v2 = v2;
  in.c1 = in.c2 = c;
  in.hbr = 10;
  const PcResult p = m->compute(in);
  EXPECT_EQ(p.method, "hall3d");
  EXPECT_GT(p.pc, 0.0);
  EXPECT_LT(p.pc, 1.0);
  EXPECT_NEAR(p.log10_pc, std::log10(p.pc), 1e-12);
}

}  // namespace
}  // namespace apsis::compute

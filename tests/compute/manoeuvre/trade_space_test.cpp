// The manoeuvre trade space against independent references: the spec 5.2 displacement table
// and the cos(phi/2) geometry of 5.3, a brute-force maximum over the box, a Monte Carlo of the
// execution error with burns propagated by the closed-form Kepler solution, the refined TCA
// against a fine scan of the range, the combined risk, and the selection rule.
#include "compute/manoeuvre/trade_space.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "compute/ccsds/cdm_reader.h"
#include "compute/conjunction/conjunction.h"
#include "compute/core/input_error.h"
#include "compute/frames/rtn.h"
#include "compute/propagate/two_body.h"
#include "compute/scaling/scaled_encounter.h"
#include "tests/support/shared.h"

namespace apsis::compute {
namespace {

constexpr double kDeg = M_PI / 180;

// A circular equatorial primary at altitude alt [m] (RTN = inertial x, y, z at TCA), a
// secondary on a circle of the same speed crossing at angle phi, offset by miss (primary RTN)
// [m]; diagonal position covariances sigma [m] for each object, small velocity variances.
Conjunction synthetic(double alt_m, double phi_deg, const Vector3d& miss, const Vector3d& sigma_p,
                      const Vector3d& sigma_s, double hbr) {
  Conjunction c;
  c.source = "synthetic";
  c.tca = epoch_from_unix(1800000000);
  c.creation_date = c.tca.plus(-3 * 86400.0);
  const double a = kEarthRadius + alt_m, v = std::sqrt(kMuEarth / a);
  c.primary.name = "PRIMARY";
  c.primary.designator = "10001";
  c.secondary.name = "SECONDARY";
  c.secondary.designator = "20002";
  c.primary.r_eci = Vector3d(a, 0, 0);
  c.primary.v_eci = Vector3d(0, v, 0);
  c.secondary.r_eci = c.primary.r_eci + miss;
  c.secondary.v_eci = v * Vector3d(0, std::cos(phi_deg * kDeg), std::sin(phi_deg * kDeg));
  auto cov = [](const Vector3d& s) {
    Matrix6d m = Matrix6d::Zero();
    for (int i = 0; i < 3; ++i) m(i, i) = s(i) * s(i), m(i + 3, i + 3) = 1e-6;
    return m;
  };
  c.primary.cov_eci = c.primary.cov_rtn = cov(sigma_p);
  c.secondary.cov_eci = c.secondary.cov_rtn = cov(sigma_s);
  c.hbr_m = hbr;
  return c;
}

double period_of(const Conjunction& c) {
  return orbital_period({c.primary.r_eci, c.primary.v_eci});
}

TradeSpaceOptions one_node(double lead_s, double dv, DynamicsModel model) {
  TradeSpaceOptions o;
  o.lead_s = {lead_s};
  o.dv_mps = {dv};
  o.propagation.model = model;
  o.rescreen = false;
  return o;
}

// Spec 5.2 (700 km, per 1 cm/s along T) and 5.3: the along-track displacement enters the
// encounter plane times cos(phi/2), the radial one fully. With the mean miss at the origin the
// post-burn miss is the plane displacement itself.
TEST(TradeSpace, PlaneDisplacementFollowsTheSpecTableAndTheCrossingAngle) {
  struct Row {
    double orbits, radial, along;  // spec 5.2 table, 1 cm/s along T [m]
  };
  const Row rows[] = {
      {0.25, 18.864, -6.719}, {0.5, 37.729, -88.896}, {1, 0, -177.791}, {2, 0, -355.583}};
  for (const double phi : {90.0, 150.0, 180.0}) {
    for (const DynamicsModel model : {DynamicsModel::cw, DynamicsModel::two_body}) {
      const Conjunction c = synthetic(700e3, phi, Vector3d(1e-6, 0, 0), Vector3d(50, 200, 50),
                                      Vector3d(50, 200, 50), 10);
      for (const Row& r : rows) {
        const TradeSpace t =
            manoeuvre_trade_space(c, one_node(r.orbits * period_of(c), 0.01, model));
        const double along = r.along * std::cos(phi / 2 * kDeg);
        const double expected = std::hypot(r.radial, along);
        // The table's 3 decimals, and the linear CW / two-body STM difference (below 1e-4).
        EXPECT_NEAR(t.miss_m[0], expected, 2e-3 + 2e-4 * expected)
            << "phi " << phi << " tau " << r.orbits << " model " << t.model;
      }
    }
  }
}

// A head-on event is not cleared by a whole-orbit along-track burn (its displacement is along
// the relative velocity), only by the half-orbit radial response.
TEST(TradeSpace, HeadOnIsClearedOnlyByTheRadialResponse) {
  const Conjunction c =
      synthetic(700e3, 180, Vector3d(5, 0, 0), Vector3d(20, 100, 20), Vector3d(20, 100, 20), 10);
  const double p = period_of(c);
  const TradeSpace whole =
      manoeuvre_trade_space(c, one_node(1.0 * p, 0.05, DynamicsModel::two_body));
  const TradeSpace half =
      manoeuvre_trade_space(c, one_node(0.5 * p, 0.05, DynamicsModel::two_body));
  EXPECT_NEAR(whole.miss_m[0], 5.0, 0.05);
  // The primary rises by 5 x 37.729 m towards the secondary 5 m above it.
  EXPECT_NEAR(half.miss_m[0], 5 * 37.729 - 5, 0.5);
  EXPECT_LT(half.pc[0], 1e-3 * whole.pc[0]);
}

// Pc'_box is the exact maximum over the sampled box: the pruning by the density bound never
// drops the best node. Brute force over the same nodes, from millimetre to kilometre sigmas and
// HBRs from far below to far above them.
TEST(TradeSpace, BoxMaximumEqualsBruteForceOverTheBoxNodes) {
  for (const double sigma : {0.01, 1.0, 30.0, 2000.0}) {
    for (const double hbr : {0.5, 20.0, 500.0}) {
      const Conjunction c =
          synthetic(700e3, 150, Vector3d(3 * sigma, 0, sigma), Vector3d(sigma, 4 * sigma, sigma),
                    Vector3d(2 * sigma, 3 * sigma, 0.5 * sigma), hbr);
      TradeSpaceOptions o = one_node(0.5 * period_of(c), 1e-4, DynamicsModel::two_body);
      o.lead_s = {0.3 * period_of(c), 0.5 * period_of(c)};
      o.dv_mps = {-1e-3, 1e-4, 1e-2};
      o.box = RealisticBox{0.6, 1.8, 0.4, 2.5};
      o.box_nodes_kp = 5;
      o.box_nodes_ks = 7;
      const TradeSpace t = manoeuvre_trade_space(c, o);
      // Brute force: the same grid with the box shrunk to each of its nodes in turn (a one-point
      // box is that node's Pc'(Kp, Ks), exact foster), and the largest of them.
      std::vector<double> brute(t.pc_box.size(), 0.0);
      double best = 0;
      const ScaledEncounter enc = make_scaled_encounter(c);
      for (int ia = 0; ia < 5; ++ia) {
        for (int ib = 0; ib < 7; ++ib) {
          const double kp = 0.6 * std::pow(1.8 / 0.6, ia / 4.0);
          const double ks = 0.4 * std::pow(2.5 / 0.4, ib / 6.0);
          TradeSpaceOptions one = o;
          one.box = RealisticBox{kp, kp, ks, ks};
          const TradeSpace u = manoeuvre_trade_space(c, one);
          for (size_t i = 0; i < brute.size(); ++i) brute[i] = std::max(brute[i], u.pc_box[i]);
          best = std::max(best, scaled_pc(enc, kp, ks).pc);
        }
      }
      for (size_t i = 0; i < brute.size(); ++i) {
        EXPECT_NEAR(t.pc_box[i], brute[i], 1e-300 + 1e-12 * brute[i]) << sigma << " " << hbr;
      }
      EXPECT_NEAR(t.nominal_pc_box, best, 1e-12 + 1e-9 * best) << sigma << " " << hbr;
    }
  }
}

// Execution error (Gates): the post-burn Pc with the mapped execution covariance against a
// Monte Carlo that samples the delivered burn, propagates it with the closed-form Kepler solution
// and samples the objects' position errors in the plane.
TEST(TradeSpace, ExecutionErrorMatchesMonteCarloOfPropagatedBurns) {
  const double dv = 0.1;  // [m/s] along T, half an orbit ahead: about 377 m radial at TCA
  const Conjunction c =
      synthetic(700e3, 180, Vector3d(377.29, 0, 0), Vector3d(3, 30, 3), Vector3d(3, 30, 3), 50);
  const double lead = 0.5 * period_of(c);
  TradeSpaceOptions o = one_node(lead, dv, DynamicsModel::two_body);
  o.execution_error = ExecutionError{0.3, 10 * kDeg};
  const TradeSpace t = manoeuvre_trade_space(c, o);

  const CartesianState p0{c.primary.r_eci, c.primary.v_eci};
  const CartesianState burn = propagate_two_body(p0, -lead);
  const Matrix3d m = rtn_to_inertial(burn.r, burn.v);
  const Vector3d dv_rtn(0, dv, 0);
  const Matrix3d q = execution_covariance(dv_rtn, *o.execution_error);
  const Eigen::LLT<Matrix3d> lq(q);
  const ScaledEncounter enc = make_scaled_encounter(c);
  const Matrix2d a = enc.cov_primary + enc.cov_secondary;
  const Eigen::LLT<Matrix2d> la(a);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> z;
  const int n = 200000;
  int hits = 0;
  const Vector3d r_s = c.secondary.r_eci;
  for (int k = 0; k < n; ++k) {
    const Vector3d dv_s = dv_rtn + lq.matrixL() * Vector3d(z(rng), z(rng), z(rng));
    CartesianState s = burn;
    s.v += m * dv_s;
    const CartesianState at = propagate_two_body(s, lead);
    const Vector2d b = enc.axes * (r_s - at.r) + la.matrixL() * Vector2d(z(rng), z(rng));
    if (b.norm() < c.hbr_m) ++hits;
  }
  const double p_mc = double(hits) / n, sd = std::sqrt(p_mc * (1 - p_mc) / n);
  ASSERT_GT(p_mc, 0.05);
  EXPECT_NEAR(t.pc[0], p_mc, 4 * sd + 0.01 * p_mc) << "MC " << p_mc << " +- " << sd;
  // Without the execution error the Pc differs by far more than the Monte Carlo's resolution.
  o.execution_error.reset();
  const TradeSpace exact = manoeuvre_trade_space(c, o);
  EXPECT_GT(std::abs(exact.pc[0] - p_mc), 20 * sd);
}

// A slow encounter (GEO, 0.5 m/s): the TCA moves by far more than the linear relative motion
// allows; the refined miss is the range minimum found by a fine scan of propagated states.
TEST(TradeSpace, RefinedTcaOnSlowEncounterMatchesRangeMinimum) {
  Conjunction c = synthetic(35786e3, 0, Vector3d(200, 0, 0), Vector3d(100, 300, 100),
                            Vector3d(100, 300, 100), 10);
  c.secondary.v_eci = c.primary.v_eci + Vector3d(0, 0.01, 0.05);
  const double lead = 0.3 * period_of(c);
  TradeSpaceOptions o = one_node(lead, -0.02, DynamicsModel::two_body);
  const TradeSpace t = manoeuvre_trade_space(c, o);
  ASSERT_TRUE(t.geometry_changed[0]) << "the shift is " << t.tca_shift_s[0] << " s";
  const CartesianState p0{c.primary.r_eci, c.primary.v_eci};
  CartesianState burn = propagate_two_body(p0, -lead);
  burn.v += rtn_to_inertial(burn.r, burn.v) * Vector3d(0, -0.02, 0);
  const CartesianState s0{c.secondary.r_eci, c.secondary.v_eci};
  // Every local minimum of the range over +-30,000 s on a 1 s scan; the refined TCA must be
  // one of them (the nearest to it), with its miss.
  auto range = [&](double dt) {
    return (propagate_two_body(s0, dt).r - propagate_two_body(burn, lead + dt).r).norm();
  };
  double best = 1e300, best_t = 0, prev2 = range(-30001), prev = range(-30000);
  for (double dt = -29999; dt <= 30000; dt += 1.0) {
    const double d = range(dt);
    if (prev < prev2 && prev <= d &&
        std::abs(dt - 1 - t.tca_shift_s[0]) < std::abs(best_t - t.tca_shift_s[0])) {
      best = prev, best_t = dt - 1;
    }
    prev2 = prev;
    prev = d;
  }
  EXPECT_NEAR(t.tca_shift_s[0], best_t, 2.0);
  EXPECT_NEAR(t.miss_m[0], best, 0.01 * best + 0.5);
  // The linear model alone would be far off here: refining is what makes it agree.
  EXPECT_GT(std::abs(t.tca_shift_s[0]), 1000.0);
}

// --also with the event itself: the combined risk is 1 - (1 - Pc'_box)^2 at every node.
TEST(TradeSpace, CombinedRiskOfTwoEventsIsTheProductRule) {
  const Conjunction c =
      synthetic(700e3, 150, Vector3d(30, 0, 10), Vector3d(20, 100, 20), Vector3d(20, 100, 20), 15);
  TradeSpaceOptions o;
  o.lead_s = {0.5 * period_of(c), 1.2 * period_of(c)};
  o.dv_mps = {-0.01, 0.001, 0.02};
  o.also = {c};
  o.rescreen = false;
  const TradeSpace t = manoeuvre_trade_space(c, o);
  ASSERT_EQ(t.pc_combined.size(), t.pc_box.size());
  for (size_t i = 0; i < t.pc_box.size(); ++i) {
    const double p = t.pc_box[i];
    EXPECT_NEAR(t.pc_combined[i], 1 - (1 - p) * (1 - p), 1e-12 + 1e-9 * p);
  }
  Conjunction other = c;
  other.primary.designator = "99999";
  o.also = {other};
  EXPECT_THROW(manoeuvre_trade_space(c, o), InputError);
}

// The selection rule over a grid: the smallest |dv| reaching T_post, ties to the shortest lead;
// the deadline is the shortest lead with any feasible node; both re-screened nodes exist.
TEST(TradeSpace, SelectionRuleAndDeadline) {
  const Conjunction c =
      synthetic(700e3, 170, Vector3d(10, 0, 5), Vector3d(20, 150, 20), Vector3d(20, 150, 20), 15);
  TradeSpaceOptions o;
  const double p = period_of(c);
  for (int i = 1; i <= 12; ++i) o.lead_s.push_back(0.25 * i * p);
  o.dv_mps = default_dv_grid(1.0, 16);
  o.rescreen = false;
  const TradeSpace t = manoeuvre_trade_space(c, o);
  ASSERT_GT(t.nominal_pc_box, o.t_post);
  ASSERT_TRUE(t.recommended.has_value());
  const size_t nd = t.dv_mps.size();
  double best_mag = 1e9, best_lead = 1e18, dead_lead = 1e18;
  for (size_t i = 0; i < t.pc_box.size(); ++i) {
    if (t.pc_box[i] > o.t_post || std::abs(t.dv_mps[i % nd]) > o.max_dv_mps) continue;
    const double mag = std::abs(t.dv_mps[i % nd]), lead = t.lead_s[i / nd];
    if (mag < best_mag || (mag == best_mag && lead < best_lead)) best_mag = mag, best_lead = lead;
    dead_lead = std::min(dead_lead, lead);
  }
  EXPECT_DOUBLE_EQ(t.recommended->dv_rtn.norm(), best_mag);
  EXPECT_DOUBLE_EQ(t.recommended->lead_s, best_lead);
  EXPECT_LE(t.recommended->pc_box, o.t_post);
  ASSERT_TRUE(t.deadline.has_value());
  EXPECT_DOUBLE_EQ(t.deadline->lead_s, dead_lead);
  // Nothing feasible under a tiny |dv| cap: said plainly.
  o.max_dv_mps = 1e-5;
  const TradeSpace none = manoeuvre_trade_space(c, o);
  EXPECT_FALSE(none.recommended.has_value());
  EXPECT_NE(none.summary.find("No feasible burn"), std::string::npos) << none.summary;
  // Already at or below T_post without a burn: no burn is recommended and no deadline given
  // (the smallest grid burn was listed as "recommended" under "No burn needed").
  o.max_dv_mps = 1.0;
  o.t_post = 2 * t.nominal_pc_box;
  const TradeSpace clear = manoeuvre_trade_space(c, o);
  EXPECT_FALSE(clear.recommended.has_value());
  EXPECT_FALSE(clear.deadline.has_value());
  EXPECT_NE(clear.summary.find("No burn needed"), std::string::npos) << clear.summary;
}

// The best direction's Mahalanobis miss is at least that of T, R, N and of 2,000 random
// directions of the same |dv|.
TEST(TradeSpace, BestDirectionBeatsEveryOtherDirection) {
  const Conjunction c =
      synthetic(700e3, 120, Vector3d(40, 0, -20), Vector3d(20, 150, 30), Vector3d(25, 120, 20), 10);
  TradeSpaceOptions o = one_node(0.7 * period_of(c), 0.004, DynamicsModel::two_body);
  o.direction = parse_burn_direction("best");
  const TradeSpace best = manoeuvre_trade_space(c, o);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> z;
  std::vector<std::string> dirs = {"T", "R", "N", "0,-1,0", "-1,0,0", "0,0,-1"};
  for (int k = 0; k < 2000; ++k) {
    const Vector3d u(z(rng), z(rng), z(rng));
    dirs.push_back(std::to_string(u(0)) + "," + std::to_string(u(1)) + "," + std::to_string(u(2)));
  }
  for (const std::string& d : dirs) {
    o.direction = parse_burn_direction(d);
    const TradeSpace t = manoeuvre_trade_space(c, o);
    EXPECT_GE(best.mahalanobis[0], t.mahalanobis[0] * (1 - 1e-9)) << d;
  }
}

// The default grid ends inside the CDM's validity even when it is cut there (a GEO CDM created
// two days before TCA: five orbits would be five days); CASI meo000002 failed on the rounding.
TEST(TradeSpace, DefaultGridNeverStartsBeforeTheCdm) {
  for (const double days : {2.0, 1.3, 0.9}) {
    Conjunction c = synthetic(35786e3, 30, Vector3d(100, 0, 50), Vector3d(100, 300, 100),
                              Vector3d(100, 300, 100), 10);
    c.creation_date = c.tca.plus(-days * 86400);
    TradeSpaceOptions o;
    o.lead_s = default_lead_grid(c, 20);
    o.dv_mps = default_dv_grid(1.0, 4);
    o.rescreen = false;
    EXPECT_NO_THROW(manoeuvre_trade_space(c, o)) << days;
    EXPECT_LE(o.lead_s.back(), days * 86400);
  }
}

TEST(TradeSpace, RefusesWhatCannotBeComputed) {
  Conjunction c =
      synthetic(700e3, 150, Vector3d(30, 0, 10), Vector3d(20, 100, 20), Vector3d(20, 100, 20), 15);
  // A burn before the CDM was created.
  EXPECT_THROW(manoeuvre_trade_space(c, one_node(4 * 86400.0, 0.01, DynamicsModel::j2)),
               InputError);
  EXPECT_THROW(manoeuvre_trade_space(c, one_node(-1, 0.01, DynamicsModel::j2)), InputError);
  EXPECT_THROW(manoeuvre_trade_space(c, one_node(3000, 0, DynamicsModel::j2)), InputError);
  // Clohessy-Wiltshire on an eccentric primary.
  c.primary.v_eci *= 1.05;
  EXPECT_THROW(manoeuvre_trade_space(c, one_node(3000, 0.01, DynamicsModel::cw)), InputError);
  EXPECT_THROW(parse_burn_direction("sideways"), InputError);
  EXPECT_THROW(parse_burn_direction("0,0,0"), InputError);
}

// The bundled red default event: a recommended burn below T_post, re-screened, whose own
// approach in the re-screen (propagated, not linear) agrees with the linear post-burn miss.
TEST(TradeSpace, DefaultEventGetsARescreenedBurn) {
  const Conjunction c = conjunction_from_cdm(
      read_cdm_file((test::source_dir() / "data/events/default.cdm").string()));
  TradeSpaceOptions o;
  o.lead_s = default_lead_grid(c, 40);
  o.dv_mps = default_dv_grid(1.0, 24);
  const TradeSpace t = manoeuvre_trade_space(c, o);
  ASSERT_TRUE(t.recommended.has_value()) << t.summary;
  EXPECT_LE(t.recommended->pc_box, o.t_post);
  ASSERT_TRUE(t.recommended->rescreened);
  bool found = false;
  for (const CloseApproach& a : t.recommended->rescreen) {
    if (!a.is_event) continue;
    found = true;
    EXPECT_NEAR(a.miss_m, t.recommended->miss_m, 0.02 * t.recommended->miss_m + 1);
  }
  EXPECT_TRUE(found) << "the event's own approach is under 5 km and must be listed";
}

}  // namespace
}  // namespace apsis::compute

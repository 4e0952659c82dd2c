// CASI: exact TCA, positive-definite covariances, the CDM writer's round trip (KVN and XML),
// the written layout against the standard's example, Monte Carlo hit rates against the 2-D Pc
// in every regime, and CDM series (count, dates, shrinking covariance, k_true).
#include "compute/casi/casi.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <boost/math/special_functions/beta.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "compute/casi/series.h"
#include "compute/casi/study.h"
#include "compute/ccsds/cdm_reader.h"
#include "compute/ccsds/cdm_writer.h"
#include "compute/conjunction/conjunction.h"
#include "compute/conjunction/encounter.h"
#include "compute/core/input_error.h"
#include "compute/frames/rtn.h"
#include "compute/pc/foster.h"
#include "compute/stats/random.h"
#include "tests/support/shared.h"

namespace apsis::compute {
namespace {

const Regime kRegimes[] = {Regime::leo, Regime::meo, Regime::geo, Regime::heo};

double rel(double a, double b) { return std::fabs(a - b) / std::max(std::fabs(b), 1e-300); }

TEST(Casi, TcaIsExactAndCovariancesPositiveDefinite) {
  for (Regime g : kRegimes) {
    for (uint64_t i = 0; i < 200; ++i) {
      const CasiEventSpec s = draw_event_spec(g, 11, i);
      const Cdm c = make_casi_cdm(s);
      const Vector3d dr = c.objects[1].r - c.objects[0].r, dv = c.objects[1].v - c.objects[0].v;
      // Relative position normal to the relative velocity: the linear TCA correction
      // -(dr . dv) / |dv|^2 is at round-off (dr carries the cancellation of r2 - r1, ~1e-9 m).
      ASSERT_LT(std::fabs(dr.dot(dv)) / dv.squaredNorm(), 1e-9) << regime_name(g) << i;
      ASSERT_LT(std::fabs(dr.norm() - s.miss_m), 1e-8);  // [m], r2 - r1 at ~4e7 m
      for (int k = 0; k < 2; ++k) {
        ASSERT_EQ(Eigen::LLT<Matrix6d>(c.objects[k].cov_rtn6()).info(), Eigen::Success);
      }
      if (s.relative_speed_mps) {
        // acos near 1 for slow GEO encounters (5 m/s of 3 km/s) costs digits: 1e-10 seen.
        ASSERT_LT(rel(dv.norm(), *s.relative_speed_mps), 1e-8);
      }
      // The regime's altitude band (the primary at TCA).
      const double h = (c.objects[0].r.norm() - kEarthRadius) / 1e3;
      if (g == Regime::leo) {
        ASSERT_TRUE(h > 290 && h < 2100) << h;
      }
      if (g == Regime::meo) {
        ASSERT_TRUE(h > 19000 && h < 21500) << h;
      }
      if (g == Regime::geo) {
        ASSERT_TRUE(h > 35700 && h < 35900) << h;
      }
      if (g == Regime::heo) {
        ASSERT_TRUE(h > 150 && h < 30000) << h;
      }
    }
  }
}

TEST(Casi, MissDirectionIsTheAngleInTheEncounterPlane) {
  CasiEventSpec s = draw_event_spec(Regime::leo, 3, 0);
  for (double deg : {0.0, 90.0, 180.0, 270.0, 33.0}) {
    s.miss_angle_rad = deg * kPi / 180;
    const Encounter e = make_encounter(conjunction_from_cdm(make_casi_cdm(s)));
    // make_encounter's plane: x horizontal, y the projected radial direction.
    const double angle = std::atan2(e.plane.miss.y(), e.plane.miss.x()) * 180 / kPi;
    EXPECT_NEAR(std::remainder(angle - deg, 360.0), 0, 1e-6) << deg;
    EXPECT_NEAR(e.plane.miss.norm(), s.miss_m, 1e-6);
  }
}

TEST(Casi, RejectsWhatCannotBeBuilt) {
  CasiEventSpec s = draw_event_spec(Regime::leo, 3, 0);
  CasiEventSpec bad = s;
  bad.primary_uncertainty.correlation(0, 1) = bad.primary_uncertainty.correlation(1, 0) = 1.5;
  EXPECT_THROW(make_casi_cdm(bad), InputError);
  bad = s;
  bad.relative_speed_mps = 30000;  // more than two LEO orbits can close at
  EXPECT_THROW(make_casi_cdm(bad), InputError);
  bad = s;
  bad.primary.e = 1.2;
  EXPECT_THROW(make_casi_cdm(bad), InputError);
}

// The values a reader gets back agree with the written ones to the printed precision: 16
// significant digits for states and covariances, 8 for the relative state and miss.
void expect_same_to_printed_precision(const Cdm& a, const Cdm& b) {
  EXPECT_EQ(a.tca.iso(3), b.tca.iso(3));
  EXPECT_EQ(a.creation_date.iso(3), b.creation_date.iso(3));
  EXPECT_EQ(a.message_id, b.message_id);
  EXPECT_EQ(a.originator, b.originator);
  EXPECT_LT(rel(b.miss_distance, a.miss_distance), 6e-8);
  EXPECT_LT(rel(*b.relative_speed, *a.relative_speed), 6e-8);
  for (int i = 0; i < 3; ++i) {
    EXPECT_LE(std::fabs((*b.relative_position_rtn)(i) - (*a.relative_position_rtn)(i)),
              6e-8 * std::fabs((*a.relative_position_rtn)(i)) + 1e-12);
  }
  EXPECT_LT(rel(*b.collision_probability, *a.collision_probability), 6e-6);
  EXPECT_EQ(b.collision_probability_method, a.collision_probability_method);
  ASSERT_TRUE(b.hbr_comment_m.has_value());
  EXPECT_LT(rel(*b.hbr_comment_m, *a.hbr_comment_m), 6e-6);  // written with 6 digits
  for (int k = 0; k < 2; ++k) {
    const CdmObject &o = a.objects[k], &p = b.objects[k];
    EXPECT_EQ(o.object_designator, p.object_designator);
    EXPECT_EQ(o.object_name, p.object_name);
    EXPECT_EQ(o.ref_frame, p.ref_frame);
    EXPECT_EQ(o.maneuverable, p.maneuverable);
    for (int i = 0; i < 3; ++i) {
      EXPECT_LT(rel(p.r(i), o.r(i)), 1e-15);
      EXPECT_LT(rel(p.v(i), o.v(i)), 1e-15);
    }
    for (int i = 0; i < 6; ++i) {
      for (int j = 0; j <= i; ++j) {
        EXPECT_LE(std::fabs(p.cov_rtn(i, j) - o.cov_rtn(i, j)), 1e-15 * std::fabs(o.cov_rtn(i, j)))
            << k << " " << i << " " << j;
      }
    }
  }
}

TEST(CdmWriter, RoundTripKvnAndXmlEveryRegime) {
  for (Regime g : kRegimes) {
    for (uint64_t i = 0; i < 5; ++i) {
      const Cdm c = make_casi_cdm(draw_event_spec(g, 5, i));
      const Cdm k = parse_cdm(cdm_to_kvn(c), "kvn");
      EXPECT_EQ(k.format, Cdm::Format::kvn);
      expect_same_to_printed_precision(c, k);
      EXPECT_TRUE(k.warnings.empty()) << k.warnings.front();
      const Cdm x = parse_cdm(cdm_to_xml(c), "xml");
      EXPECT_EQ(x.format, Cdm::Format::xml);
      expect_same_to_printed_precision(c, x);
      EXPECT_TRUE(x.warnings.empty()) << x.warnings.front();
      // Written twice, the same bytes. (Read back and written again need not be: 16 digits
      // and the km -> m -> km conversion can move the last digit.)
      EXPECT_EQ(cdm_to_kvn(c), cdm_to_kvn(make_casi_cdm(draw_event_spec(g, 5, i))));
    }
  }
}

std::vector<std::string> kvn_keywords(const std::string& text) {
  std::vector<std::string> keys;
  std::istringstream in(text);
  std::string line;
  const std::regex re(R"(^\s*([A-Z_0-9]+)\s*=)");
  std::smatch m;
  while (std::getline(in, line)) {
    if (std::regex_search(line, m, re)) keys.push_back(m[1]);
  }
  return keys;
}

TEST(CdmWriter, KvnFollowsTheStandardsExampleOrderAndLayout) {
  APSIS_REQUIRE_SHARED();
  std::ifstream in(test::shared_dir() / "cdm-samples/orekit/CDMExample1.txt");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::vector<std::string> ref = kvn_keywords(ss.str());
  ASSERT_GT(ref.size(), 60u);
  const std::string ours_text = cdm_to_kvn(make_casi_cdm(draw_event_spec(Regime::leo, 5, 0)));
  const std::vector<std::string> ours = kvn_keywords(ours_text);
  // Every keyword both files have comes in the same order (each object's block in turn).
  std::vector<std::string> a, b;
  for (const auto& k : ref)
    if (std::find(ours.begin(), ours.end(), k) != ours.end()) a.push_back(k);
  for (const auto& k : ours)
    if (std::find(ref.begin(), ref.end(), k) != ref.end()) b.push_back(k);
  EXPECT_EQ(a, b);
  EXPECT_GT(a.size(), 60u);
  // Mandatory keywords of CCSDS 508.0-B-1 (header, relative data, per object metadata, state,
  // 6x6 covariance) all present.
  for (const char* k :
       {"CCSDS_CDM_VERS", "CREATION_DATE", "ORIGINATOR", "MESSAGE_ID", "TCA", "MISS_DISTANCE"}) {
    EXPECT_EQ(std::count(ours.begin(), ours.end(), k), 1) << k;
  }
  for (const char* k : {"OBJECT",
                        "OBJECT_DESIGNATOR",
                        "CATALOG_NAME",
                        "OBJECT_NAME",
                        "INTERNATIONAL_DESIGNATOR",
                        "EPHEMERIS_NAME",
                        "COVARIANCE_METHOD",
                        "MANEUVERABLE",
                        "REF_FRAME",
                        "X",
                        "Y",
                        "Z",
                        "X_DOT",
                        "Y_DOT",
                        "Z_DOT",
                        "CR_R",
                        "CT_R",
                        "CT_T",
                        "CN_R",
                        "CN_T",
                        "CN_N",
                        "CRDOT_R",
                        "CRDOT_T",
                        "CRDOT_N",
                        "CRDOT_RDOT",
                        "CTDOT_R",
                        "CTDOT_T",
                        "CTDOT_N",
                        "CTDOT_RDOT",
                        "CTDOT_TDOT",
                        "CNDOT_R",
                        "CNDOT_T",
                        "CNDOT_N",
                        "CNDOT_RDOT",
                        "CNDOT_TDOT",
                        "CNDOT_NDOT"}) {
    EXPECT_EQ(std::count(ours.begin(), ours.end(), k), 2) << k;
  }
  // Values aligned in one column, units in brackets in another, as the example does.
  std::istringstream lines(ours_text);
  std::string line;
  while (std::getline(lines, line)) {
    if (line.rfind("COMMENT", 0) == 0) continue;
    ASSERT_EQ(line.find('='), 33u) << line;
    const size_t u = line.find('[');
    if (u != std::string::npos) {
      EXPECT_EQ(u, 60u) << line;
      EXPECT_EQ(line.back(), ']');
    }
  }
  EXPECT_NE(ours_text.find("COMMENT HBR = "), std::string::npos);
}

// Monte Carlo by projection (spec section 7.4), independent of the CDM path: draw both
// positions from the spec's own RTN covariances rotated with each object's frame, project the
// relative position on the plane normal to the relative velocity, count hits inside the HBR.
// The 2-D Pc of the CDM as written and read back must lie in the 99.9 % Clopper-Pearson
// interval of the hit rate.
TEST(Casi, MonteCarloHitRatesAgreeWithThe2dPcInEveryRegime) {
  const ZigguratTables& zt = ziggurat_tables();
  int checked = 0;
  for (Regime g : kRegimes) {
    int found = 0;
    for (uint64_t i = 0; i < 5000 && found < 3; ++i) {
      CasiEventSpec s = draw_event_spec(g, 21, i);
      const Cdm cdm = parse_cdm(cdm_to_kvn(make_casi_cdm(s)), "mc");
      const double pc = pc_foster(make_encounter(conjunction_from_cdm(cdm)).plane, s.hbr_m).pc;
      if (!(pc > 3e-3 && pc < 0.5)) continue;
      ++found;
      const Cdm truth = make_casi_cdm(s);
      Matrix3d chol[2], rot[2];
      for (int k = 0; k < 2; ++k) {
        const RtnUncertainty& u = k == 0 ? s.primary_uncertainty : s.secondary_uncertainty;
        chol[k] = Eigen::LLT<Matrix3d>(u.covariance().topLeftCorner<3, 3>()).matrixL();
        rot[k] = rtn_to_inertial(truth.objects[k].r, truth.objects[k].v);
      }
      const Vector3d z = (truth.objects[1].v - truth.objects[0].v).normalized();
      const Vector3d dr = truth.objects[1].r - truth.objects[0].r;
      Xoshiro256pp rng(77, i);
      const int64_t n = 400000;
      int64_t hits = 0;
      for (int64_t t = 0; t < n; ++t) {
        Vector3d e[2];
        for (int k = 0; k < 2; ++k) {
          Vector3d w;
          for (int j = 0; j < 3; ++j) w(j) = standard_normal(rng, zt);
          e[k] = rot[k] * (chol[k] * w);
        }
        Vector3d rr = dr + e[1] - e[0];
        rr -= rr.dot(z) * z;
        if (rr.squaredNorm() < s.hbr_m * s.hbr_m) ++hits;
      }
      const double a = 0.0005;  // 99.9 % two-sided
      const double lo = boost::math::ibeta_inv(double(hits), double(n - hits + 1), a);
      const double hi = boost::math::ibeta_inv(double(hits + 1), double(n - hits), 1 - a);
      EXPECT_TRUE(pc >= lo && pc <= hi)
          << regime_name(g) << " event " << i << ": Pc " << pc << " outside [" << lo << ", " << hi
          << "] (" << hits << " hits of " << n << ")";
      ++checked;
    }
    EXPECT_EQ(found, 3) << regime_name(g);
  }
  EXPECT_EQ(checked, 12);
}

TEST(CasiSeries, DatesCountAndShrinkingCovariance) {
  const CasiEventSpec e = draw_event_spec(Regime::leo, 9, 4);
  SeriesSpec ss;
  const std::vector<Cdm> s = make_cdm_series(e, ss);
  ASSERT_EQ(s.size(), 19u);  // 7 d to 1 d every 8 h
  for (size_t i = 0; i < s.size(); ++i) {
    EXPECT_NEAR(s[i].tca.seconds_since(s[i].creation_date), (7.0 - i / 3.0) * 86400, 1e-3);
    EXPECT_EQ(s[i].tca.iso(3), s[0].tca.iso(3));
    if (i > 0) {
      for (int k = 0; k < 2; ++k) {
        for (int j = 0; j < 6; ++j) {
          EXPECT_LT(s[i].objects[k].cov_rtn(j, j), s[i - 1].objects[k].cov_rtn(j, j));
        }
      }
    }
    // Every CDM reads back, and its Pc is the one of its own (estimated) states.
    const Cdm r = parse_cdm(cdm_to_kvn(s[i]), "series");
    EXPECT_LT(rel(*r.collision_probability,
                  pc_foster(make_encounter(conjunction_from_cdm(r)).plane, e.hbr_m).pc),
              1e-5);
  }
  // The last CDM states the event's own covariance (the model is anchored there).
  EXPECT_LT((s.back().objects[1].cov_rtn6() - e.secondary_uncertainty.covariance()).norm() /
                e.secondary_uncertainty.covariance().norm(),
            1e-14);
  // The prediction-age model as stated in series.h.
  const Vector6d f = series_sigma_factor(ss, 7.0);
  EXPECT_NEAR(f(1), (1 + 12.25) / (1 + 0.25), 1e-14);
  EXPECT_NEAR(f(0), 1.7 / 1.1, 1e-14);
  // Reproducible from the seed, different with another.
  EXPECT_EQ(cdm_to_kvn(make_cdm_series(e, ss)[5]), cdm_to_kvn(s[5]));
  SeriesSpec other = ss;
  other.seed = 1;
  EXPECT_NE(cdm_to_kvn(make_cdm_series(e, other)[5]), cdm_to_kvn(s[5]));
  // More than 10,000 CDMs is an InputError, also when the count is infinite (a step of 1e-300 h,
  // whose count converted to int was undefined behaviour) or exactly at the bound.
  SeriesSpec tiny = ss;
  for (const double step_h : {1e-300, 0.01}) {
    tiny.step_hours = step_h;
    EXPECT_THROW(make_cdm_series(e, tiny), InputError) << step_h;
    EXPECT_THROW(series_cdm_count(tiny), InputError) << step_h;
  }
  tiny.first_lead_days = tiny.last_lead_days + 9999 / 24.0;  // 10,000 CDMs an hour apart
  tiny.step_hours = 1;
  EXPECT_EQ(make_cdm_series(e, tiny).size(), 10000u);
  EXPECT_EQ(series_cdm_count(tiny), 10000);
  EXPECT_EQ(series_cdm_count(ss), static_cast<int>(s.size()));  // 7 d to 1 d every 8 h: 19
}

// The estimates' errors follow k_true^2 C: over many CDMs the squared Mahalanobis distance of
// the position error (estimate - truth, with the covariance the CDM states) has mean 3 k^2 and
// variance 6 k^4 (chi-square, 3 degrees of freedom, scaled by k^2).
TEST(CasiSeries, EstimateErrorsFollowKTrue) {
  for (double k_true : {1.0, 1.6}) {
    double sum = 0, sum2 = 0;
    int n = 0;
    for (uint64_t ev = 0; ev < 60; ++ev) {
      const CasiEventSpec e = draw_event_spec(kRegimes[ev % 4], 31, ev);
      const Cdm truth = make_casi_cdm(e, 86400.0);
      SeriesSpec ss;
      ss.k_true_secondary = k_true;
      ss.seed = 1000 + ev;
      for (const Cdm& c : make_cdm_series(e, ss)) {
        const Conjunction cj = conjunction_from_cdm(c);
        const Vector3d err = cj.secondary.r_eci - truth.objects[1].r;
        const Matrix3d cov = cj.secondary.cov_eci.topLeftCorner<3, 3>();
        const double m2 = err.dot(cov.llt().solve(err));
        sum += m2;
        sum2 += m2 * m2;
        ++n;
      }
    }
    const double mean = sum / n, var = sum2 / n - mean * mean, k2 = k_true * k_true;
    EXPECT_NEAR(mean, 3 * k2, 4 * std::sqrt(6 * k2 * k2 / n)) << k_true;
    EXPECT_NEAR(var, 6 * k2 * k2, 0.25 * 6 * k2 * k2) << k_true;  // 4th moment: loose
  }
}

TEST(CasiStudy, DistributionsAndErrors) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "apsis_casi_study";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "s.toml").string();
  {
    std::ofstream f(path);
    f << "regime = \"geo\"\ncount = 400\nseed = 5\n[parameters]\n"
         "miss_m = { distribution = \"log-uniform\", min = 10, max = 1000 }\n"
         "hbr_m = 12.5\n"
         "miss_angle_deg = { distribution = \"uniform\", min = 0, max = 90 }\n"
         "relative_speed_mps = { distribution = \"normal\", mean = 200, sd = 30, min = 150, max = "
         "400 }\n"
         "secondary_sigma_t_m = 2000\n"
         "[series]\nk_true_secondary = 1.5\n";
  }
  const CasiStudy s = read_casi_study(path);
  EXPECT_EQ(s.regime, Regime::geo);
  EXPECT_EQ(s.count, 400);
  ASSERT_TRUE(s.series.has_value());
  EXPECT_EQ(s.series->k_true_secondary, 1.5);
  double log_sum = 0, speed_sum = 0;
  for (int64_t i = 0; i < s.count; ++i) {
    const CasiEventSpec e = draw_study_event(s, i);
    ASSERT_GE(e.miss_m, 10);
    ASSERT_LE(e.miss_m, 1000);
    ASSERT_EQ(e.hbr_m, 12.5);
    ASSERT_GE(e.miss_angle_rad, 0);
    ASSERT_LE(e.miss_angle_rad, kPi / 2);
    ASSERT_EQ(e.secondary_uncertainty.sigma(1), 2000);
    ASSERT_TRUE(e.relative_speed_mps && *e.relative_speed_mps >= 150 &&
                *e.relative_speed_mps <= 400);
    log_sum += std::log(e.miss_m);
    speed_sum += *e.relative_speed_mps;
    if (i < 20) {
      const Cdm c = make_casi_cdm(e);
      EXPECT_LT(rel(*c.relative_speed, *e.relative_speed_mps), 1e-10);
    }
  }
  // log-uniform: mean of log = (ln 10 + ln 1000) / 2, sd of the mean (ln 100)/sqrt(12 n).
  EXPECT_NEAR(log_sum / s.count, 0.5 * (std::log(10.0) + std::log(1000.0)),
              4 * std::log(100.0) / std::sqrt(12.0 * s.count));
  // Normal truncated to [150, 400] with mean 200, sd 30: mean 203.134, sd 27.083
  // (scipy.stats.truncnorm(-5/3, 20/3, loc=200, scale=30)). 20,000 draws (4 SE = 0.77) tell the
  // truncation's +3.1 shift from an untruncated normal.
  EXPECT_NEAR(speed_sum / s.count, 203.134, 4 * 27.083 / std::sqrt(double(s.count)));
  {
    double sum = 0;
    const int n = 20000;
    for (int i = 0; i < n; ++i) sum += *draw_study_event(s, 1000 + i).relative_speed_mps;
    EXPECT_NEAR(sum / n, 203.134, 4 * 27.083 / std::sqrt(double(n)));
  }

  auto error_of = [&](const std::string& text) {
    std::ofstream(path) << text;
    try {
      read_casi_study(path);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error_of("regime = \"leo\"\n[parameters]\nmiss = 5\n")
                .rfind(path + ":3: miss: unknown parameter", 0),
            0u);
  // A float where an integer belongs is an error, not a conversion: toml++'s value<int64_t>()
  // cast 2e76 to int64 (undefined behaviour; fuzz_casi_study in CI, 17 Dec 2026).
  EXPECT_EQ(error_of("regime = \"leo\"\nseed = 2.0e76\n").rfind(path + ":2: seed:", 0), 0u);
  EXPECT_EQ(error_of("regime = \"leo\"\ncount = 1e300\n").rfind(path + ":2: count:", 0), 0u);
  EXPECT_EQ(error_of("regime = \"leo\"\ncount = 5.0\n").rfind(path + ":2: count:", 0), 0u);
  EXPECT_NE(
      error_of("regime = \"leo\"\n[parameters]\nmiss_m = { distribution = \"gamma\", min = 1 }\n")
          .find(path + ":3: miss_m.distribution"),
      std::string::npos);
  EXPECT_NE(
      error_of(
          "regime = \"leo\"\n\n[parameters]\nhbr_m = { distribution = \"uniform\", min = 5 }\n")
          .find(path + ":4: hbr_m: distribution \"uniform\" needs max"),
      std::string::npos);
  EXPECT_NE(
      error_of("regime = \"leo\"\n[parameters]\nprimary_sigma_r_m = { distribution = \"normal\", "
               "mean = 5, sd = 2 }\n")
          .find(":3: primary_sigma_r_m: a normal distribution of this parameter needs min and max"),
      std::string::npos);
  EXPECT_NE(error_of("regime = \"lunar\"\n").find(path + ":1: regime"), std::string::npos);
  EXPECT_NE(error_of("count = 3\nregime = = \"leo\"\n").find(path + ":2:"), std::string::npos);
  EXPECT_NE(error_of("[parameters]\neccentricity = 1.0\n").find(":2: eccentricity: value"),
            std::string::npos);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace apsis::compute

// Tests of compute/realism/mahalanobis_samples.h: hand-built events with known M^2, the
// coverage of the realism interval over simulated CASI CDM series (compute/casi/series.h), and
// the mode-B CSV.
#include "compute/realism/mahalanobis_samples.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "compute/casi/casi.h"
#include "compute/casi/series.h"
#include "compute/core/input_error.h"
#include "compute/propagate/two_body.h"
#include "compute/realism/scale_interval.h"
#include "tests/support/shared.h"

namespace apsis::compute {
namespace {

Conjunction make_event(const std::string& file, double created_before_tca_s, const Vector3d& r2,
                       const Vector3d& sigma2, double tca_shift_s = 0) {
  Conjunction c;
  c.source = file;
  c.inertial_frame = "EME2000";
  c.tca = Epoch{86400 * 9000, 0.0}.plus(tca_shift_s);
  c.creation_date = Epoch{86400 * 9000, 0.0}.plus(-created_before_tca_s);
  c.primary.designator = "11111";
  c.secondary.designator = "22222";
  c.primary.r_eci = Vector3d(7.0e6, 0, 0);
  c.primary.v_eci = Vector3d(0, 7.5e3, 0);
  c.primary.cov_eci = Matrix6d::Identity() * 100.0;
  c.secondary.r_eci = r2;
  c.secondary.v_eci = Vector3d(0, 0, 7.5e3);
  c.secondary.cov_eci = Matrix6d::Identity();
  for (int k = 0; k < 3; ++k) c.secondary.cov_eci(k, k) = sigma2(k) * sigma2(k);
  return c;
}

TEST(MahalanobisSamples, ExactCase) {
  // Reference (created last) at r0; earlier CDMs displaced by known dr with diagonal sigmas:
  // M^2 = sum (dr_j / sigma_j)^2, and with C_ref added sum dr_j^2 / (sigma_j^2 + sigma_ref^2).
  const Vector3d r0(7.0e6, 100, 0);
  const Vector3d sr(2, 3, 4);
  std::vector<Conjunction> s = {
      make_event("c.cdm", 3 * 86400.0, r0 + Vector3d(30, -40, 12), Vector3d(10, 20, 6)),
      make_event("ref.cdm", 86400.0, r0, sr),
      make_event("b.cdm", 5 * 86400.0, r0 + Vector3d(-5, 0, 0), Vector3d(1, 1, 1))};
  SeriesSamplesOptions o;
  o.add_reference_covariance = false;
  const MahalanobisSeries a = mahalanobis_samples_from_series(s, o);
  ASSERT_EQ(a.samples.size(), 2u);
  EXPECT_EQ(a.samples[0].source, "b.cdm");  // oldest first
  EXPECT_NEAR(a.samples[0].m2, 25.0, 1e-12);
  EXPECT_NEAR(a.samples[1].m2, 9.0 + 4.0 + 4.0, 1e-12);
  EXPECT_DOUBLE_EQ(a.samples[0].lead_time_s, 5 * 86400.0);
  EXPECT_EQ(a.reference_source, "ref.cdm");
  EXPECT_EQ(a.designator, "22222");
  o.add_reference_covariance = true;
  o.decorrelate = false;
  const MahalanobisSeries b = mahalanobis_samples_from_series(s, o);
  EXPECT_NEAR(b.samples[0].m2, 25.0 / 5.0, 1e-12);
  EXPECT_NEAR(b.samples[1].m2, 900.0 / 104 + 1600.0 / 409 + 144.0 / 52, 1e-12);
  EXPECT_EQ(to_json(b)["samples"][1]["source"], "c.cdm");
  EXPECT_EQ(b.covariance_used, "C_i + C_ref");
  // Decorrelated: the first sample is unchanged; the second is its innovation given the first,
  // axis by axis here (diagonal covariances): e = d2 - r / (s1 + r) d1 with variance
  // (s2 + r) - r^2 / (s1 + r), for variances s1, s2 of the two CDMs and r of the reference.
  o.decorrelate = true;
  const MahalanobisSeries c = mahalanobis_samples_from_series(s, o);
  EXPECT_EQ(c.covariance_used, "C_i + C_ref, decorrelated");
  EXPECT_NEAR(c.samples[0].m2, 25.0 / 5.0, 1e-12);
  const double d1[3] = {-5, 0, 0}, d2[3] = {30, -40, 12}, s1[3] = {1, 1, 1}, s2[3] = {100, 400, 36},
               r[3] = {4, 9, 16};
  double m2 = 0;
  for (int k = 0; k < 3; ++k) {
    const double e = d2[k] - r[k] / (s1[k] + r[k]) * d1[k];
    m2 += e * e / ((s2[k] + r[k]) - r[k] * r[k] / (s1[k] + r[k]));
  }
  EXPECT_NEAR(c.samples[1].m2, m2, 1e-10);
}

TEST(MahalanobisSamples, TcaShiftIsPropagated) {
  // An earlier CDM whose TCA is 20 s before the reference's: its state is the displaced state
  // propagated back 20 s; moving it to the reference TCA must give the displacement back
  // (two-body round trip, 1e-6 m), and its covariance, pushed back by the STM, must give the
  // original diagonal M^2 (finite-difference STM: 1e-6 relative).
  const Vector3d r0(7.0e6, 100, 0), dr(30, -40, 12);
  const Vector3d v2(0, 0, 7.5e3);
  const Vector3d sig(10, 20, 6);
  Conjunction shifted = make_event("early.cdm", 3 * 86400.0, r0 + dr, sig);
  const CartesianState back = propagate_two_body({r0 + dr, v2}, -20.0);
  // The covariance at the earlier TCA: Phi(-20) C Phi(-20)' by finite differences.
  Matrix6d c6 = shifted.secondary.cov_eci;
  Matrix6d phi;
  for (int j = 0; j < 6; ++j) {
    CartesianState p{r0 + dr, v2}, m{r0 + dr, v2};
    const double h = j < 3 ? 1.0 : 1e-3;
    (j < 3 ? p.r(j) : p.v(j - 3)) += h;
    (j < 3 ? m.r(j) : m.v(j - 3)) -= h;
    const CartesianState pp = propagate_two_body(p, -20.0), mm = propagate_two_body(m, -20.0);
    phi.block<3, 1>(0, j) = (pp.r - mm.r) / (2 * h);
    phi.block<3, 1>(3, j) = (pp.v - mm.v) / (2 * h);
  }
  shifted.secondary.cov_eci = phi * c6 * phi.transpose();
  shifted.secondary.r_eci = back.r;
  shifted.secondary.v_eci = back.v;
  shifted.tca = shifted.tca.plus(-20.0);
  std::vector<Conjunction> s = {shifted, make_event("ref.cdm", 86400.0, r0, Vector3d(1, 1, 1))};
  SeriesSamplesOptions o;
  o.add_reference_covariance = false;
  const MahalanobisSeries a = mahalanobis_samples_from_series(s, o);
  ASSERT_EQ(a.samples.size(), 1u);
  EXPECT_NEAR(a.samples[0].tca_shift_s, 20.0, 1e-9);
  EXPECT_LT((a.samples[0].dr - dr).norm(), 1e-6);
  EXPECT_NEAR(a.samples[0].m2, 9.0 + 4.0 + 4.0, 1e-5);
}

TEST(MahalanobisSamples, MixedEventsAreAnInputError) {
  const Vector3d r0(7.0e6, 100, 0);
  std::vector<Conjunction> s = {make_event("a.cdm", 3 * 86400.0, r0, Vector3d(1, 1, 1)),
                                make_event("ref.cdm", 86400.0, r0, Vector3d(1, 1, 1))};
  s[0].secondary.designator = "33333";
  try {
    mahalanobis_samples_from_series(s);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "a.cdm");
    EXPECT_EQ(e.keyword(), "OBJECT_DESIGNATOR");
    EXPECT_NE(std::string(e.what()).find("33333"), std::string::npos) << e.what();
  }
  EXPECT_THROW(mahalanobis_samples_from_series({s[1]}), InputError);
}

// The coverage study: over many simulated series, how often the (1 - alpha) interval holds
// k_true, for four references: the latest CDM with C_i, with C_i + C_ref, with C_i + C_ref and
// the shared reference error decorrelated (the default), and (a control only a simulation has)
// the true state, against which the samples are i.i.d.
struct Coverage {
  int covered[4][2] = {};  // [C_i, C_i + C_ref, decorrelated, truth][alpha 5 %, 10 %]
};

Coverage coverage_study(double k_true, int n_series, uint64_t seed0, double first_lead_days) {
  Coverage cov;
  const double alphas[2] = {0.05, 0.10};
  for (int j = 0; j < n_series; ++j) {
    const CasiEventSpec ev = draw_event_spec(Regime::leo, seed0, static_cast<uint64_t>(j));
    SeriesSpec ss;
    ss.k_true_secondary = k_true;
    ss.first_lead_days = first_lead_days;
    ss.seed = seed0 * 7919 + static_cast<uint64_t>(j);
    std::vector<Cdm> cdms = make_cdm_series(ev, ss);
    for (int mode = 0; mode < 4; ++mode) {
      SeriesSamplesOptions o;
      o.add_reference_covariance = mode == 1 || mode == 2;
      o.decorrelate = mode == 2;
      std::vector<Cdm> input = cdms;
      if (mode == 3) input.push_back(make_casi_cdm(ev, 0.5 * 86400.0));  // the truth, created last
      const std::vector<double> m2 = mahalanobis_samples_from_cdms(input, o).m2();
      for (int a = 0; a < 2; ++a) {
        ScaleIntervalOptions so;
        so.alpha = alphas[a];
        const ScaleInterval r = scale_interval(m2, so);
        cov.covered[mode][a] += r.k_min <= k_true && k_true <= r.k_max;
      }
    }
  }
  return cov;
}

TEST(MahalanobisSamples, CoverageStudyOverCasiSeries) {
  // 500 LEO CASI series for each k_true of the secondary (1.0 and 1.5), CDMs every 8 h to 1 d
  // before TCA, first at 7 d (the series default: 19 CDMs) and at 3 d (7 CDMs). Expected
  // coverage 1 - alpha; binomial standard error sqrt(alpha (1 - alpha) / 500) (0.0097 at 5 %,
  // 0.0134 at 10 %). Four references:
  //  - the truth (a control only a simulation has): samples i.i.d. k^2 chi2(3); the whole chain
  //    (CDM states, RTN-to-inertial covariances, Cholesky M^2, exact D_crit, inversion) must
  //    cover within 3 standard errors.
  //  - the latest CDM, decorrelated (the default): the differences' joint covariance (blocks
  //    delta_ij C_i + C_ref) whitened, so the M^2 are i.i.d. again: within 3 standard errors.
  //  - the latest CDM with C_i + C_ref: each M^2 / k^2 is chi2(3), but all share e_ref (the
  //    reference's radial and normal sigmas are 65-90 % of the samples'), the EDF strays further
  //    than an i.i.d. sample's and the i.i.d. critical value is too small: coverage falls short.
  //  - the latest CDM with C_i: ignores the reference's own error; shorter still.
  // The last two are printed and asserted only in order.
  const auto t0 = std::chrono::steady_clock::now();
  const int n = 500;
  const double se05 = std::sqrt(0.05 * 0.95 / n), se10 = std::sqrt(0.10 * 0.90 / n);
  for (const double first : {7.0, 3.0}) {
    for (const double k : {1.0, 1.5}) {
      const Coverage c = coverage_study(k, n, k == 1.0 ? 101 : 202, first);
      double f[4][2];
      for (int m = 0; m < 4; ++m)
        for (int a = 0; a < 2; ++a) f[m][a] = c.covered[m][a] / double(n);
      std::printf(
          "[coverage] first CDM %.0f d, k_true %.1f, %d series, alpha 5 %% / 10 %%: "
          "C_i %.3f / %.3f; C_i + C_ref %.3f / %.3f; decorrelated %.3f / %.3f; truth %.3f / %.3f\n",
          first, k, n, f[0][0], f[0][1], f[1][0], f[1][1], f[2][0], f[2][1], f[3][0], f[3][1]);
      for (int m : {2, 3}) {
        EXPECT_NEAR(f[m][0], 0.95, 3 * se05) << "k_true " << k << " mode " << m;
        EXPECT_NEAR(f[m][1], 0.90, 3 * se10) << "k_true " << k << " mode " << m;
      }
      for (int a = 0; a < 2; ++a) EXPECT_LT(f[0][a], f[1][a]) << "k_true " << k;
    }
  }
  std::printf("[coverage] study time %.2f s\n",
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
}

std::vector<ResidualRow> sample_rows() {
  std::vector<ResidualRow> rows;
  for (int i = 0; i < 4; ++i) {
    ResidualRow r;
    r.epoch = Epoch{86400 * 9000 + 3600 * i, 0.125};
    r.age_s = 3600.0 * (i + 1) + 0.1;
    r.predicted = Vector3d(7.0e6 + i, -1234.5678901234567, 1e-3 * i);
    r.definitive = r.predicted + Vector3d(3.0 * i, -2.0, 1.0 / 3.0);
    r.cov << 100, 5, -3, 5, 400, 7, -3, 7, 25.0 / 3.0;
    rows.push_back(r);
  }
  return rows;
}

TEST(ResidualCsv, RoundTripAndSamples) {
  const std::vector<ResidualRow> rows = sample_rows();
  const std::string text = format_residual_csv(rows);
  const std::vector<ResidualRow> back = parse_residual_csv(text, "res.csv");
  ASSERT_EQ(back.size(), rows.size());
  for (size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(back[i].epoch, rows[i].epoch);
    EXPECT_EQ(back[i].age_s, rows[i].age_s);
    EXPECT_EQ(back[i].predicted, rows[i].predicted);
    EXPECT_EQ(back[i].definitive, rows[i].definitive);
    EXPECT_EQ(back[i].cov, rows[i].cov);
    EXPECT_EQ(back[i].line, static_cast<int>(i) + 2);
  }
  const MahalanobisSeries s = mahalanobis_samples_from_residuals(back, "res.csv");
  ASSERT_EQ(s.samples.size(), 4u);
  const Vector3d dr = rows[2].predicted - rows[2].definitive;
  EXPECT_NEAR(s.samples[2].m2, dr.dot(rows[2].cov.inverse() * dr), 1e-12 * s.samples[2].m2);
  EXPECT_EQ(s.samples[2].line, 4);
  const std::vector<AgeBin> bins = bin_by_age(s, {0, 7300, 20000});
  ASSERT_EQ(bins.size(), 2u);
  EXPECT_EQ(bins[0].series.samples.size(), 2u);
  EXPECT_EQ(bins[1].series.samples.size(), 2u);
  // Columns in another order, comments and blank lines.
  const std::string reordered =
      "# residuals\n\nage_s,epoch,def_x,def_y,def_z,pred_x,pred_y,pred_z,cov_zz,cov_yz,cov_yy,"
      "cov_xz,cov_xy,cov_xx\n60,2027-01-01T00:00:00,1,2,3,2,2,3,1,0,1,0,0,4\n";
  const auto r2 = parse_residual_csv(reordered, "x.csv");
  ASSERT_EQ(r2.size(), 1u);
  EXPECT_NEAR(mahalanobis_samples_from_residuals(r2, "x.csv").samples[0].m2, 0.25, 1e-15);
  // From a file.
  const auto path = test::build_dir() / "realism_residuals_test.csv";
  { std::ofstream(path) << text; }
  EXPECT_EQ(read_residual_csv(path.string()).size(), 4u);
}

void expect_error(const std::string& text, int line, const std::string& column,
                  const std::string& fragment) {
  try {
    parse_residual_csv(text, "bad.csv");
    ADD_FAILURE() << "no error for " << fragment;
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "bad.csv");
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(e.keyword(), column) << e.what();
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).rfind("bad.csv:" + std::to_string(line) + ": " + column, 0), 0u)
        << e.what();
  }
}

TEST(ResidualCsv, BadInputNamesFileLineColumn) {
  const std::string h =
      "epoch,age_s,pred_x,pred_y,pred_z,def_x,def_y,def_z,cov_xx,cov_xy,cov_xz,cov_yy,cov_yz,cov_"
      "zz\n";
  const std::string ok = "2027-01-01T00:00:00,60,1,2,3,1,2,3,1,0,0,1,0,1\n";
  expect_error(h + ok + "2027-01-01T00:00:00,60,1,abc,3,1,2,3,1,0,0,1,0,1\n", 3, "pred_y",
               "not a number");
  expect_error(h + "2027-02-30T00:00:00,60,1,2,3,1,2,3,1,0,0,1,0,1\n", 2, "epoch", "not a UTC");
  expect_error(h + "2027-01-01T00:00:00,-5,1,2,3,1,2,3,1,0,0,1,0,1\n", 2, "age_s", ">= 0");
  expect_error(h + "2027-01-01T00:00:00,60,1,2,3,1,2,3,1,2,0,1,0,1\n", 2, "cov_xy",
               "not positive definite");
  expect_error(h + "2027-01-01T00:00:00,60,1,2,3,1,2,3,0,0,0,1,0,1\n", 2, "cov_xx", "> 0");
  expect_error(h + "2027-01-01T00:00:00,60,1,2,3,1,2,3,1,0,0,1,0,inf\n", 2, "cov_zz", "finite");
  expect_error(h + "2027-01-01T00:00:00,60,1,2,3\n", 2, "", "5 values");
  expect_error(h + "2027-01-01T00:00:00,60,,2,3,1,2,3,1,0,0,1,0,1\n", 2, "pred_x", "empty");
  expect_error("epoch,age_s,pred_x\n", 1, "pred_y", "missing column");
  expect_error("# only a comment\nepoch,age,pred_x\n", 2, "age", "unknown column");
  expect_error("epoch,epoch\n", 1, "epoch", "twice");
  expect_error("", 1, "header", "no header");
}

}  // namespace
}  // namespace apsis::compute

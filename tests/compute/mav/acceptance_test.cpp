// The acceptance criteria of uq-mav.md 4.11 on the study's own design: a 10,000-run Latin
// hypercube (UQ, filtering, PCE) and a pick-freeze design with N = 315 (9,450 runs), as the
// JPL study sized it. This is the integration test of the model and the whole UQ pipeline;
// it takes about half a minute on two cores (speed itself is measured in bench/, not here).
#include "compute/mav/acceptance.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "compute/mav/inputs.h"
#include "compute/mav/mav_uq.h"
#include "compute/mav/study.h"
#include "compute/uq/analysis.h"

namespace apsis {
namespace {

TEST(MavAcceptance, PaperDesignMeetsCriteria1To5) {
  const compute::MavStudy s = compute::default_mav_study();
  ASSERT_EQ(s.samples, 10000);
  ASSERT_EQ(s.sobol_n, 315);
  const compute::UqModel model = compute::mav_uq_model(s.model);
  const compute::SampleTable lhs = compute::run_lhs_sample(model, s.inputs, 10000, s.seed, false);
  const compute::UqAnalysis a = compute::analyse_sample(model, s.inputs, lhs, s.analysis);
  const compute::SobolSample sobol = compute::run_sobol_sample(model, s.inputs, 315, s.seed);
  ASSERT_EQ(sobol.table.x.rows(), 315 * 30);
  const std::vector<compute::SobolIndices> idx =
      compute::sobol_study_indices(sobol, s.analysis.bootstrap, s.seed);
  const auto checks = compute::mav_acceptance(s, lhs, a, idx);
  ASSERT_EQ(checks.size(), 6u);
  for (const auto& c : checks) {
    std::printf("criterion %d: %s | %s | %s\n", c.id, c.text.c_str(), c.measured.c_str(),
                compute::acceptance_result_name(c.result));
    if (c.id <= 4) {
      EXPECT_EQ(c.result, compute::AcceptanceCheck::Result::pass) << c.id << ": " << c.measured;
    } else if (c.id == 5) {
      // At N = 315 the pick-freeze S_T(att_roll) has a 95 % interval of about +-0.1 (measured
      // [0.8, 1.0]), wider than the 0.05 the criterion allows: agreement can be refuted but not
      // shown, so the honest outcome is inconclusive (N ~ 2000 would resolve it). Not a fail,
      // and the estimates themselves agree within 0.05 (below).
      EXPECT_NE(c.result, compute::AcceptanceCheck::Result::fail) << c.measured;
    }
  }
  {
    const int inc = compute::mav_output_index("inclination");
    int col = -1;
    for (size_t i = 0; i < s.analysis.outputs.size(); ++i) {
      if (s.analysis.outputs[i] == inc) col = static_cast<int>(i);
    }
    ASSERT_GE(col, 0);
    ASSERT_TRUE(a.pce.has_value());
    for (Eigen::Index j = 0; j < idx[inc].ST.size(); ++j) {
      EXPECT_LE(std::abs(a.pce->ST(j, col) - idx[inc].ST[j]), 0.05) << "input " << j;
    }
  }
  // Failed runs are reported, never dropped: every row has a status and finite outputs.
  EXPECT_EQ(static_cast<int>(lhs.status.size()), 10000);
  EXPECT_TRUE(lhs.y.allFinite());
  EXPECT_TRUE(sobol.table.y.allFinite());
  // The study's failure rate is small (the prototype saw 0.1 %); more means a model problem.
  EXPECT_LT(a.failures, 100) << a.failures << " failed runs";
  // Criterion 5's second half: a LOO error for every reported output.
  ASSERT_TRUE(a.pce.has_value());
  EXPECT_EQ(a.pce->loo_error.size(), static_cast<Eigen::Index>(s.analysis.outputs.size()));
  for (Eigen::Index c = 0; c < a.pce->loo_error.size(); ++c) {
    std::printf("PCE LOO %s: %.4f\n", model.outputs[s.analysis.outputs[c]].name.c_str(),
                a.pce->loo_error[c]);
    EXPECT_TRUE(std::isfinite(a.pce->loo_error[c]));
  }
}

}  // namespace
}  // namespace apsis

// --- The three-valued outcome on synthetic indices (fast; no model runs) -----------------------

namespace apsis {
namespace {

using compute::AcceptanceCheck;
using Result = compute::AcceptanceCheck::Result;

// A sample of n MAV runs: inclination 93 + 0.17 sin(0.37 r) deg (a range of 0.34 deg), the
// other outputs 0; no analysis beyond the run count.
struct Synthetic {
  compute::MavStudy study = compute::default_mav_study();
  compute::SampleTable sample;
  compute::UqAnalysis analysis;
  std::vector<compute::SobolIndices> sobol;
  explicit Synthetic(int n = 2000) {
    const int k = static_cast<int>(compute::mav_input_variables().size());
    const int outs = static_cast<int>(compute::mav_output_variables().size());
    sample.x = Eigen::MatrixXd::Zero(n, k);
    sample.y = Eigen::MatrixXd::Zero(n, outs);
    sample.status.assign(n, 0);
    const int inc = compute::mav_output_index("inclination");
    for (int r = 0; r < n; ++r) sample.y(r, inc) = 93.0 + 0.1 * std::sin(0.37 * r) * 1.7;
    analysis.runs = n;
    study.analysis.pce = false;
    // Indices with a narrow interval by default: ST = 0.001 +- 0.0005 everywhere, S = 0.
    for (int o = 0; o < outs; ++o)
      sobol.push_back(indices(Eigen::VectorXd::Constant(k, 0.001), 0.0005));
  }
  // Indices ST with R = 400 replicates ST_b = ST + h (2 (b + 0.5) / R - 1): uniform over
  // [ST - h, ST + h], so the 95 % interval is about ST +- 0.95 h.
  static compute::SobolIndices indices(const Eigen::VectorXd& st, double h) {
    const int R = 400, k = static_cast<int>(st.size());
    compute::SobolIndices s;
    s.n = 64;
    s.S = Eigen::VectorXd::Zero(k);
    s.ST = st;
    s.S_boot = Eigen::MatrixXd::Zero(R, k);
    s.ST_boot.resize(R, k);
    for (int b = 0; b < R; ++b)
      s.ST_boot.row(b) = (st.array() + h * (2.0 * (b + 0.5) / R - 1.0)).matrix().transpose();
    s.S_lo = s.S_hi = Eigen::VectorXd::Zero(k);
    s.ST_lo = (st.array() - 0.95 * h).matrix();
    s.ST_hi = (st.array() + 0.95 * h).matrix();
    s.S_sd = s.ST_sd = s.S_conf = s.ST_conf = Eigen::VectorXd::Zero(k);
    s.check.assign(static_cast<size_t>(k), compute::SobolCheck::ok);
    s.sum_S = 0;
    s.sum_ST = st.sum();
    return s;
  }
  void set_roll_on_inclination(double st, double h) {
    const int inc = compute::mav_output_index("inclination"),
              roll = compute::mav_input_index("att_roll");
    Eigen::VectorXd v = sobol[inc].ST;
    v[roll] = st;
    sobol[inc] = indices(v, h);
  }
};

const AcceptanceCheck& criterion(const std::vector<AcceptanceCheck>& c, int id) {
  return c.at(static_cast<size_t>(id - 1));
}

// Criterion 1's S_T(att_roll) >= 0.75 on 10,000 runs (13.5 beyond each tail: resolved):
// 0.80 +- 0.02 passes, 0.70 +- 0.02 fails, 0.78 with an interval of [0.69, 0.87] holds 0.75
// inside it: inconclusive, not pass.
TEST(MavAcceptanceOutcome, ThresholdInsideTheIntervalIsInconclusive) {
  Synthetic s(10000);
  s.set_roll_on_inclination(0.80, 0.02);
  EXPECT_EQ(criterion(compute::mav_acceptance(s.study, s.sample, s.analysis, s.sobol), 1).result,
            Result::pass);
  s.set_roll_on_inclination(0.70, 0.02);
  EXPECT_EQ(criterion(compute::mav_acceptance(s.study, s.sample, s.analysis, s.sobol), 1).result,
            Result::fail);
  s.set_roll_on_inclination(0.78, 0.095);
  const AcceptanceCheck c =
      criterion(compute::mav_acceptance(s.study, s.sample, s.analysis, s.sobol), 1);
  EXPECT_EQ(c.result, Result::inconclusive) << c.measured;
  EXPECT_STREQ(compute::acceptance_result_name(c.result), "inconclusive");
}

// The 3-sigma range of 2,000 runs has 2.7 runs beyond each tail: not resolved, so criterion 1
// cannot pass on it even with a clear S_T, and the measured text says how many runs lie beyond.
TEST(MavAcceptanceOutcome, UnresolvedTailCannotPass) {
  Synthetic s;
  s.set_roll_on_inclination(0.95, 0.02);
  const AcceptanceCheck c =
      criterion(compute::mav_acceptance(s.study, s.sample, s.analysis, s.sobol), 1);
  EXPECT_EQ(c.result, Result::inconclusive) << c.measured;
  EXPECT_NE(c.measured.find("2.7 runs expected beyond each tail: not resolved"), std::string::npos)
      << c.measured;
}

// Criterion 4 (S_T < 0.02 for the non-influential inputs): 0.001 +- 0.0005 passes; an
// interval [0.011, 0.029] around 0.02 is inconclusive; [0.031, 0.049] fails.
TEST(MavAcceptanceOutcome, NonInfluentialThreeWays) {
  Synthetic s;
  EXPECT_EQ(criterion(compute::mav_acceptance(s.study, s.sample, s.analysis, s.sobol), 4).result,
            Result::pass);
  const int hp = compute::mav_output_index("periapsis_alt"), bgx = compute::mav_input_index("b_gx");
  Eigen::VectorXd v = s.sobol[hp].ST;
  v[bgx] = 0.02;
  s.sobol[hp] = Synthetic::indices(v, 0.0095);
  EXPECT_EQ(criterion(compute::mav_acceptance(s.study, s.sample, s.analysis, s.sobol), 4).result,
            Result::inconclusive);
  v[bgx] = 0.04;
  s.sobol[hp] = Synthetic::indices(v, 0.0095);
  EXPECT_EQ(criterion(compute::mav_acceptance(s.study, s.sample, s.analysis, s.sobol), 4).result,
            Result::fail);
}

// Criterion 2's ranking "att_pitch top driver of ha": pitch 0.50 +- 0.2 against yaw 0.45 +- 0.2
// swaps between resamples (inconclusive); 0.50 +- 0.02 against 0.10 holds (the sums then decide).
TEST(MavAcceptanceOutcome, RankingThatChangesBetweenResamplesIsInconclusive) {
  Synthetic s;
  const int hp = compute::mav_output_index("periapsis_alt"),
            ha = compute::mav_output_index("apoapsis_alt");
  const int pitch = compute::mav_input_index("att_pitch"),
            yaw = compute::mav_input_index("att_yaw");
  Eigen::VectorXd v = s.sobol[ha].ST;
  v[pitch] = 0.50;
  v[yaw] = 0.45;
  // Replicates of pitch rise with b and those of yaw fall: their order swaps half-way.
  compute::SobolIndices ix = Synthetic::indices(v, 0.2);
  for (int b = 0; b < ix.ST_boot.rows(); ++b)
    ix.ST_boot(b, yaw) = 0.45 + 0.2 * (1.0 - 2.0 * (b + 0.5) / ix.ST_boot.rows());
  s.sobol[ha] = ix;
  s.sobol[hp] = Synthetic::indices(v, 0.02);
  AcceptanceCheck c = criterion(compute::mav_acceptance(s.study, s.sample, s.analysis, s.sobol), 2);
  EXPECT_EQ(c.result, Result::inconclusive) << c.measured;
  EXPECT_NE(c.measured.find("changes between resamples"), std::string::npos) << c.measured;
  v[yaw] = 0.10;
  s.sobol[ha] = Synthetic::indices(v, 0.02);
  c = criterion(compute::mav_acceptance(s.study, s.sample, s.analysis, s.sobol), 2);
  // Sums 0.50 + 0.10 + 0.001 = 0.601 against 0.6 with intervals of +-0.06: inconclusive too,
  // but no longer for the ranking.
  EXPECT_EQ(c.measured.find("changes between resamples"), std::string::npos) << c.measured;
}

// Criterion 5 without a PCE is "not evaluated" and says why; with a PCE whose indices are NaN
// it is never "pass" (a NaN difference used to slip past |d| > worst and pass as 0).
TEST(MavAcceptanceOutcome, NoOrBrokenPceIsNotPass) {
  Synthetic s;
  AcceptanceCheck c = criterion(compute::mav_acceptance(s.study, s.sample, s.analysis, s.sobol), 5);
  EXPECT_EQ(c.result, Result::not_evaluated);
  EXPECT_NE(c.measured.find("no PCE: disabled in the study"), std::string::npos) << c.measured;
  s.study.analysis.pce = true;
  c = criterion(compute::mav_acceptance(s.study, s.sample, s.analysis, s.sobol), 5);
  EXPECT_EQ(c.result, Result::not_evaluated);
  EXPECT_NE(c.measured.find("too few nominal runs"), std::string::npos) << c.measured;
  const int k = static_cast<int>(compute::mav_input_variables().size());
  const int outputs = static_cast<int>(s.study.analysis.outputs.size());
  compute::PceFit p;
  p.S = Eigen::MatrixXd::Constant(k, outputs, std::nan(""));
  p.ST = Eigen::MatrixXd::Constant(k, outputs, std::nan(""));
  p.loo_error = Eigen::VectorXd::Constant(outputs, std::nan(""));
  s.analysis.pce = p;
  c = criterion(compute::mav_acceptance(s.study, s.sample, s.analysis, s.sobol), 5);
  EXPECT_EQ(c.result, Result::fail) << c.measured;
}

}  // namespace
}  // namespace apsis

namespace apsis {
namespace {

// Without a Sobol design (what `apsis mav run` writes into summary.json) criteria 1-5 are
// "not evaluated": the result of a criterion never judged was value-initialised to the enum's
// 0, then `pass`, and read "pass" in the JSON and on the page.
TEST(MavAcceptanceOutcome, NothingJudgedWithoutSobolIsNotEvaluated) {
  Synthetic s;
  for (const AcceptanceCheck& c : compute::mav_acceptance(s.study, s.sample, s.analysis, {})) {
    EXPECT_EQ(c.result, Result::not_evaluated) << c.id << ": " << c.measured;
    // ...and each says why in its Measured cell (criteria 2-4 left it empty on the page).
    EXPECT_FALSE(c.measured.empty()) << c.id;
    if (c.id <= 4) {
      EXPECT_NE(c.measured.find("no pick-freeze Sobol design"), std::string::npos)
          << c.id << ": " << c.measured;
    }
  }
}

}  // namespace
}  // namespace apsis

// The acceptance criteria of uq-mav.md 4.11 on the study's own design: a 10,000-run Latin
// hypercube (UQ, filtering, PCE) and a pick-freeze design with N = 315 (9,450 runs), as the
// JPL study sized it. This is the integration test of the model and the whole UQ pipeline;
// it takes about half a minute on two cores (speed itself is measured in bench/, not here).
#include <gtest/gtest.h>

#include <cstdio>

#include "compute/mav/acceptance.h"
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
  const std::vector<compute::SobolIndices> idx = compute::sobol_study_indices(sobol, s.analysis.bootstrap, s.seed);
  const auto checks = compute::mav_acceptance(s, lhs, a, idx);
  ASSERT_EQ(checks.size(), 6u);
  for (const auto& c : checks) {
    std::printf("criterion %d: %s | %s | %s\n", c.id, c.text.c_str(), c.measured.c_str(),
                compute::acceptance_result_name(c.result));
    if (c.id <= 5) {
      EXPECT_EQ(c.result, compute::AcceptanceCheck::Result::pass) << c.id << ": " << c.measured;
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
    std::printf("PCE LOO %s: %.4f\n", model.outputs[s.analysis.outputs[c]].name.c_str(), a.pce->loo_error[c]);
    EXPECT_TRUE(std::isfinite(a.pce->loo_error[c]));
  }
}

}  // namespace
}  // namespace apsis

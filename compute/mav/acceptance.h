// compute/mav/acceptance.h: the acceptance criteria of uq-mav.md 4.11, evaluated on a study's
// LHS analysis and (when given) its pick-freeze Sobol indices, so that the report and the tests
// state the same figures.
#pragma once
#include <string>
#include <vector>

#include "compute/mav/study.h"
#include "compute/uq/analysis.h"

namespace apsis::compute {

struct AcceptanceCheck {
  int id = 0;            // 1..6 as in the spec
  std::string text;      // the criterion
  std::string measured;  // the figures it was judged on
  // inconclusive: a threshold lies inside the 95 % bootstrap interval of what it is compared
  // with (or a ranking changes between resamples), so neither pass nor fail is shown.
  // not_evaluated comes first: `AcceptanceCheck{id, text, measured, {}}` value-initialises the
  // result to the enum's 0, which was `pass`, so a criterion never judged (criterion 5 without
  // a PCE) read "pass".
  enum class Result { not_evaluated, pass, fail, inconclusive } result = Result::not_evaluated;
};

// "pass", "fail", "inconclusive", "not evaluated"
const char* acceptance_result_name(AcceptanceCheck::Result r);

// Criteria 1-5 (6, reproducibility across compilers, is a build-level test and is reported as
// such). `sobol` may be empty: the Sobol-based parts are then not evaluated.
std::vector<AcceptanceCheck> mav_acceptance(const MavStudy& study, const SampleTable& sample,
                                            const UqAnalysis& analysis,
                                            const std::vector<SobolIndices>& sobol);

}  // namespace apsis::compute

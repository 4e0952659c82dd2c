// compute/uq/analysis.h: the study's analysis of one Monte Carlo sample of any model, in the
// order the JPL MAV study reports it: percentiles with bootstrap 3-sigma bounds, CDFs and
// histograms; Monte Carlo filtering (two-sample KS, Holm) for each behavioural predicate; a
// CART entropy tree explaining the split; percentile trend lines over equiprobable input bins
// with the requirement solve; and a polynomial chaos metamodel with its Sobol indices.
#pragma once
#include <Eigen/Dense>
#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "compute/uq/cart.h"
#include "compute/uq/distribution.h"
#include "compute/uq/empirical.h"
#include "compute/uq/filtering.h"
#include "compute/uq/model.h"
#include "compute/uq/pce.h"
#include "compute/uq/runner.h"
#include "compute/uq/sample_csv.h"
#include "compute/uq/sobol.h"
#include "compute/uq/trend.h"

namespace apsis::compute {

// A behavioural predicate: every condition holds (min <= output <= max) and, when
// require_nominal is set, the run's status is 0.
struct UqPredicate {
  struct Condition {
    int output = 0;  // index into the model's outputs
    double min = -std::numeric_limits<double>::infinity();
    double max = std::numeric_limits<double>::infinity();
  };
  std::string name, description;
  std::vector<Condition> conditions;
  bool require_nominal = true;
  bool holds(const double* y, int status) const {
    if (require_nominal && status != 0) return false;
    for (const Condition& c : conditions) {
      if (!(y[c.output] >= c.min && y[c.output] <= c.max)) return false;
    }
    return true;
  }
};

// An output requirement to meet by limiting one input (the study's "attitude error under
// 0.25 deg for +/-25 km"): the tails of `output` (percentiles p_lo and p_hi) must stay in
// [min, max].
struct UqRequirement {
  std::string name;
  int input = 0, output = 0;
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  double p_lo = 0.00135, p_hi = 0.99865;
};

struct UqAnalysisSettings {
  std::vector<int> outputs;             // the outputs to report (indices)
  std::vector<UqPredicate> predicates;  // filtering; the first also drives the tree
  std::vector<UqRequirement> requirements;
  int bootstrap = 1000;  // resamples for CDF and percentile bands
  uint64_t seed = 2027;  // of every bootstrap (own sub-streams)
  double alpha = 0.05;   // KS significance (after Holm)
  int trend_bins = 10;   // equiprobable bins a trend fit
  int tree_depth = 3;
  double tree_min_leaf_fraction = 0.01;  // of the sample
  bool pce = true;
  int pce_degree = 3, pce_interaction = 2;
};

// --- Designs run ------------------------------------------------------------------------

// A Latin hypercube of `n` runs of `model` over `inputs` (seed's stream 1), run in parallel.
SampleTable run_lhs_sample(const UqModel& model, const std::vector<Distribution>& inputs, int n,
                           uint64_t seed, bool centred, const RunOptions& run = {});

// The pick-freeze design of N (k + 2) runs: A and B two independent Latin hypercubes (seed's
// streams 2 and 3, DAKOTA's choice), rows [A; B; AB_1..AB_k], run in parallel.
struct SobolSample {
  int n = 0;          // N, the base size
  SampleTable table;  // N (k + 2) rows in block order
};
SobolSample run_sobol_sample(const UqModel& model, const std::vector<Distribution>& inputs, int n,
                             uint64_t seed, const RunOptions& run = {});

// The base rows j (0..N-1) of which any of the k + 2 runs failed (status != 0).
std::vector<int> sobol_failed_base_rows(const SobolSample& s);

// Sobol indices of every output of a pick-freeze sample (bootstrap on `seed`'s stream 4), over
// the base rows whose k + 2 runs all flew nominally: a failed run's outputs (an orbit hundreds
// of km low) are real but belong to another population, and one of them in an AB block would
// give its input an index of 0.5 at N = 512. The rows left out are listed by
// sobol_failed_base_rows and reported, never silently dropped.
std::vector<SobolIndices> sobol_study_indices(const SobolSample& s, int bootstrap, uint64_t seed);

// A percentile level as its percentage, shortest form: 0.00135 -> "0.135", 0.5 -> "50" (the
// JSON's keys; the report adds " %").
std::string percent_level(double p);

// The input ranked first by the filtering's KS statistic; -1 when not computable.
int top_ks_input(const FilteringResult& f);

// --- The analysis of one sample --------------------------------------------------------

struct OutputAnalysis {
  int output = 0;             // index into the model's outputs
  EmpiricalSummary summary;   // the paper's percentiles, mean, sd, min, max
  BootstrapResult bootstrap;  // 3-sigma bands on the CDF (200-point grid) and percentiles
};

struct PredicateAnalysis {
  UqPredicate predicate;
  FilteringResult filtering;  // two-sample KS per input, Holm
};

struct RequirementAnalysis {
  UqRequirement requirement;
  InputTrend trend;  // the input's percentile lines over equiprobable bins (bootstrap CI)
  std::vector<InputTrend>
      ranking;                 // every input's trend on the same output (no bootstrap), by rank
  RequirementSolve solve;      // the input range that keeps the tails inside the band
  BinnedPercentiles abs_bins;  // the output's tails over bins of |x - centre| (what the solve fits)
};

struct UqAnalysis {
  int runs = 0, failures = 0;
  std::vector<std::pair<int, int>> status_counts;  // (status, runs) for every status seen
  std::vector<OutputAnalysis> outputs;
  std::vector<PredicateAnalysis> predicates;
  std::optional<CartTree> tree;  // on the first predicate (when both classes)
  std::vector<RequirementAnalysis> requirements;
  std::optional<PceFit> pce;  // every reported output, on the nominal runs
  int pce_runs = 0;           // the runs it was fitted on (status 0)
};

// Everything above, deterministic for the same sample and settings.
UqAnalysis analyse_sample(const UqModel& model, const std::vector<Distribution>& inputs,
                          const SampleTable& sample, const UqAnalysisSettings& settings);

// The JSON of the analysis (the summary `apsis mav run` writes); names from the model.
nlohmann::json analysis_json(const UqModel& model, const std::vector<Distribution>& inputs,
                             const UqAnalysis& a, const UqAnalysisSettings& settings);

// The JSON of Sobol indices: {output: {input: {S, S_lo, S_hi, S_sd, ST, ST_lo, ST_hi, ST_sd}}}
// plus each output's variance, mean and sums.
nlohmann::json sobol_json(const UqModel& model, const SobolSample& s,
                          const std::vector<SobolIndices>& indices);

}  // namespace apsis::compute

// compute/uq/filtering.h: Monte Carlo filtering, or regional sensitivity analysis (Hornberger
// and Spear 1981; Saltelli et al. 2008, Global Sensitivity Analysis: The Primer, ch. 5): split
// the sample into behavioural (B, e.g. "orbit requirement met") and non-behavioural (B-bar)
// runs and rank the inputs by how different their marginal distributions are in the two
// classes, by the two-sample KS statistic (../shared/specs/uq-mav.md 2.5).
#pragma once
#include <Eigen/Dense>
#include <functional>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "compute/uq/ks2.h"

namespace apsis::compute {

struct FilteringInput {
  std::string name;
  double d = 0;              // sup |F_B - F_Bbar| of the input [-]
  double p = 1;              // P(D >= d) under "same distribution" [-]
  double p_holm = 1;         // Holm-adjusted over the k inputs [-]
  bool significant = false;  // p_holm <= alpha
  int rank = 0;              // 1 = largest D (ties: input order)
};

struct FilteringResult {
  bool computable =
      false;  // false when a class is empty: then `reason` says which, inputs is empty
  std::string reason;
  int n_behavioural = 0;  // n
  int n_other = 0;        // m
  double alpha = 0.05;
  Ks2Method method = Ks2Method::Exact;  // as resolved from Auto for these n, m
  double d_critical = 0;  // c(alpha) sqrt((n + m)/(n m)), the unadjusted asymptotic threshold
  std::vector<FilteringInput> inputs;  // in the input order of x
};

// Filtering of the N x k sample x (inputs' units) with names[k] by the mask behavioural[N].
// Throws std::invalid_argument on mismatched sizes or alpha outside (0, 1); an empty class is
// not an error: it gives computable = false.
FilteringResult mc_filtering(const Eigen::MatrixXd& x, const std::vector<std::string>& names,
                             const std::vector<bool>& behavioural, double alpha = 0.05,
                             Ks2Method method = Ks2Method::Auto);

// The mask of the rows of y (N x outputs) for which `predicate` holds.
std::vector<bool> behavioural_mask(const Eigen::MatrixXd& y,
                                   const std::function<bool(const Eigen::RowVectorXd&)>& predicate);

// The struct's fields by name; "inputs" as an array of objects in the input order.
nlohmann::json to_json(const FilteringResult& r);

}  // namespace apsis::compute

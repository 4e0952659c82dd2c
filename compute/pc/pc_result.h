// compute/pc/pc_result.h: what every Pc method returns.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace apsis::compute {

// A statistical confidence interval of a Monte Carlo estimate [-].
struct PcInterval {
  double lo = 0, hi = 0;
  std::string kind;  // e.g. "95 % Clopper-Pearson"
};

struct PcResult {
  std::string method;    // "foster", ...
  double pc = 0;         // probability (or expected number) of collision [-]
  double log10_pc = 0;   // log10(pc), finite even where pc underflows [-]
  double abs_error = 0;  // bound or estimate of |pc - exact| of the method [-]
  // Guaranteed bounds of methods that give them (laas2015 both, square an upper bound) [-].
  std::optional<double> lower_bound, upper_bound;
  std::optional<PcInterval> interval;  // Monte Carlo confidence interval
  int64_t samples = 0, hits = 0;       // Monte Carlo trials and hits (0 for analytic methods)
  int terms = 0;                       // series terms or quadrature nodes used (0: n/a)
  bool covariance_repaired = false;    // eigenvalue clipping was applied
  std::vector<std::string> warnings;   // e.g. covariance repaired
};

}  // namespace apsis::compute

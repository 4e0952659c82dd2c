// compute/pc/pc_result.h: what every Pc method returns.
#pragma once
#include <string>
#include <vector>

namespace apsis::compute {

struct PcResult {
  std::string method;                 // "foster", ...
  double pc = 0;                      // probability of collision [-]
  double log10_pc = 0;                // log10(pc), finite even where pc underflows [-]
  double abs_error = 0;               // bound on |pc - exact| [-]
  bool covariance_repaired = false;   // eigenvalue clipping was applied
  std::vector<std::string> warnings;  // e.g. covariance repaired
};

}  // namespace apsis::compute

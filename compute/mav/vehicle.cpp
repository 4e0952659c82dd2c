#include "compute/mav/vehicle.h"

#include <cmath>

#include "compute/mav/constants.h"

namespace apsis::compute {

double litvc_flow(const LitvcMoments& m, double arm, double k_amplification, double isp) {
  return std::sqrt(m.pitch * m.pitch + m.yaw * m.yaw) / (arm * kG0 * k_amplification * isp);
}

}  // namespace apsis::compute

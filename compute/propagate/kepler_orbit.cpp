#include "compute/propagate/kepler_orbit.h"

namespace apsis::compute {

void KeplerOrbit::at_universal(double t, Vector3d& r, Vector3d& v, double& rn) const {
  const CartesianState st = propagate_two_body({r0, v0}, t);
  r = st.r;
  v = st.v;
  rn = r.norm();
}

}  // namespace apsis::compute

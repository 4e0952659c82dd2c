// compute/frames/sun.h: where the Sun is, for lighting pictures (not for dynamics).
#pragma once
#include "compute/core/types.h"
#include "compute/time/epoch.h"

namespace apsis::compute {

// Unit vector from the Earth to the Sun in the mean equator and equinox of date (close to
// EME2000), by the Astronomical Almanac's low-precision formula (about 0.01 deg, 1950-2050).
Vector3d sun_direction_eci(const Epoch& utc);

}  // namespace apsis::compute

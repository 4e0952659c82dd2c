// compute/pc/square.h: 2-D Pc over squares instead of the disk (CARA's PcCircle estimation modes
// 0 and -1): the square of equal area (an approximation) and the circumscribing square (an upper
// bound), both aligned with the principal axes, in closed form.
#pragma once
#include "compute/pc/pc_method.h"

namespace apsis::compute {

// pc = the equal-area square (half-width sqrt(pi)/2 R); upper_bound = the circumscribing square
// (half-width R), which contains the disk so bounds the disk's Pc from above. hbr [m].
PcResult pc_square(const EncounterPlane& plane, double hbr);

}  // namespace apsis::compute

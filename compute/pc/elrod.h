// compute/pc/elrod.h: 2-D Pc by Gauss-Chebyshev quadrature (Elrod 2019; CARA's PcCircle default
// EstimationMode 64, and any order).
#pragma once
#include "compute/pc/pc_method.h"

namespace apsis::compute {

// CARA's quadrature: along the major axis of the (clipped) plane covariance, x = xm + R t with
// Gauss-Chebyshev nodes t_i = cos(i pi / (n + 1)) of the second kind (the sqrt(1 - t^2) of the
// chord is in the weights), the chord across the minor axis by an erf difference. As CARA does,
// when the disk is not well inside +/- 4 sigma of the major axis (large HBR or small
// covariance), the rule is not trusted and the adaptive integral (foster) is used instead; the
// result then says so in `terms` = 0. order >= 2 (CARA's default 64). hbr [m].
PcResult pc_elrod(const EncounterPlane& plane, double hbr, int order = 64);

}  // namespace apsis::compute

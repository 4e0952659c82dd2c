// report/plot/colormap.h: the colour map of every heat map: viridis, perceptually uniform,
// readable by colour-blind readers and monotone in lightness, so it prints well in grey.
#pragma once
#include "report/plot/figure.h"

namespace apsis::report {

// The colour at t in [0, 1] (clamped; NaN gives the low end), interpolated linearly.
Color viridis(double t);

}  // namespace apsis::report

// compute/pc/lebedev.h: the 5810-point Lebedev-Laikov rule on the unit sphere (algebraic degree
// 131), the rule CARA's Pc3D_Hall integrates the collision rate with.
#pragma once
#include <vector>

#include "compute/core/types.h"

namespace apsis::compute {

struct SphereQuadrature {
  std::vector<Vector3d> nodes;  // unit vectors [-]
  std::vector<double> weights;  // sum to 4 pi [sr]
};

// Built once from the rule's published generators (Lebedev & Laikov 1999, Doklady Mathematics
// 59(3) 477-481): 3 fixed orbits and 141 parametrised ones of the octahedral group with
// inversion, each expanded here into its distinct signed permutations. Exact for every
// polynomial of degree <= 131 in (x, y, z) to about 1e-14.
const SphereQuadrature& lebedev_5810();

}  // namespace apsis::compute

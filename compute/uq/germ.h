// compute/uq/germ.h: the germ of an input in a polynomial chaos expansion. An input
// distribution maps its value x to a germ variable xi (an isoprobabilistic transform), and the
// expansion uses the germ's orthonormal polynomials.
#pragma once

namespace apsis::compute {

enum class Germ {
  Hermite,   // xi ~ N(0, 1), probabilists' Hermite He_n / sqrt(n!)
  Legendre,  // xi ~ U(-1, 1), sqrt(2n + 1) P_n
};

}  // namespace apsis::compute

// compute/numerics/vector_math.h: exp, erfc, sin and cos of whole arrays, eight or four doubles a
// call through glibc's libmvec (its AVX-512 or AVX2 variants, chosen at run time; a plain loop
// of the scalar functions on a CPU with neither). For the batch forms of the 2-D Pc, whose cost is
// these functions over every node of every encounter.
#pragma once
#include <cstddef>

namespace apsis::compute {

// out[i] = f(in[i]) for i < n; out may alias in. libmvec's vector variants are accurate to a few
// ulps (glibc's stated bound is 4 ulps), against 1 for the scalar functions.
void exp_array(const double* in, double* out, std::size_t n);
void erfc_array(const double* in, double* out, std::size_t n);
void sincos_array(const double* in, double* sin_out, double* cos_out, std::size_t n);

}  // namespace apsis::compute

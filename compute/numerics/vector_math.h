// compute/numerics/vector_math.h: exp, erfc, sin and cos of whole arrays, eight or four doubles a
// call through glibc's libmvec (its AVX-512 or AVX2 variants, chosen at run time; a plain loop
// of the scalar functions on a CPU with neither). For the batch forms of the 2-D Pc, whose cost is
// these functions over every node of every encounter.
#pragma once
#include <cstddef>

// A function compiled three times, for AVX-512, AVX2 and the baseline x86-64, the best the CPU
// has chosen when the program loads (gcc's and clang's target_clones): for plain loops that the
// compiler vectorises, which then run on the wide registers without -march flags. None of the
// three enables FMA, so they round alike and give the same bits.
#if defined(__x86_64__) && defined(__has_attribute)
#if __has_attribute(target_clones)
#define APSIS_VECTOR_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#endif
#endif
#ifndef APSIS_VECTOR_CLONES
#define APSIS_VECTOR_CLONES
#endif

namespace apsis::compute {

// out[i] = f(in[i]) for i < n; out may alias in. libmvec's vector variants are accurate to a few
// ulps (glibc's stated bound is 4 ulps), against 1 for the scalar functions.
void exp_array(const double* in, double* out, std::size_t n);
void erfc_array(const double* in, double* out, std::size_t n);
void sincos_array(const double* in, double* sin_out, double* cos_out, std::size_t n);

}  // namespace apsis::compute

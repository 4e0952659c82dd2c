#include "compute/numerics/vector_math.h"

#include <cmath>

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define APSIS_HAVE_LIBMVEC 1
// glibc's libmvec (2.35 and later), linked through libm's linker script. math-vector.h declares
// these only under -ffast-math, which the project does not use (it would change every other
// floating-point result), so they are named here and called explicitly.
#if defined(__clang__)
// clang checks a callee's vector ABI at each call, so the declarations carry the instruction
// set their arguments need (gcc takes it from the calling function's target attribute).
#define APSIS_ISA_AVX2 __attribute__((target("avx2,fma")))
#define APSIS_ISA_AVX512 __attribute__((target("avx512f")))
#else
#define APSIS_ISA_AVX2
#define APSIS_ISA_AVX512
#endif
extern "C" {
APSIS_ISA_AVX2 __m256d _ZGVdN4v_exp(__m256d);
APSIS_ISA_AVX2 __m256d _ZGVdN4v_erfc(__m256d);
APSIS_ISA_AVX2 __m256d _ZGVdN4v_sin(__m256d);
APSIS_ISA_AVX2 __m256d _ZGVdN4v_cos(__m256d);
APSIS_ISA_AVX512 __m512d _ZGVeN8v_exp(__m512d);
APSIS_ISA_AVX512 __m512d _ZGVeN8v_erfc(__m512d);
APSIS_ISA_AVX512 __m512d _ZGVeN8v_sin(__m512d);
APSIS_ISA_AVX512 __m512d _ZGVeN8v_cos(__m512d);
}
#endif

namespace apsis::compute {
namespace {

#ifdef APSIS_HAVE_LIBMVEC
bool have_avx2() {
  static const bool yes = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  return yes;
}

bool have_avx512() {
  static const bool yes = __builtin_cpu_supports("avx512f");
  return yes;
}

template <__m512d (*F)(__m512d), double (*S)(double)>
__attribute__((target("avx512f"))) void map_avx512(const double* in, double* out, std::size_t n) {
  std::size_t i = 0;
  for (; i + 8 <= n; i += 8) _mm512_storeu_pd(out + i, F(_mm512_loadu_pd(in + i)));
  for (; i < n; ++i) out[i] = S(in[i]);
}

__attribute__((target("avx512f"))) void sincos_avx512(const double* in, double* s, double* c,
                                                      std::size_t n) {
  std::size_t i = 0;
  for (; i + 8 <= n; i += 8) {
    const __m512d x = _mm512_loadu_pd(in + i);
    _mm512_storeu_pd(s + i, _ZGVeN8v_sin(x));
    _mm512_storeu_pd(c + i, _ZGVeN8v_cos(x));
  }
  for (; i < n; ++i) {
    s[i] = std::sin(in[i]);
    c[i] = std::cos(in[i]);
  }
}

template <__m256d (*F)(__m256d), double (*S)(double)>
__attribute__((target("avx2,fma"))) void map_avx2(const double* in, double* out, std::size_t n) {
  std::size_t i = 0;
  for (; i + 4 <= n; i += 4) _mm256_storeu_pd(out + i, F(_mm256_loadu_pd(in + i)));
  for (; i < n; ++i) out[i] = S(in[i]);
}

__attribute__((target("avx2,fma"))) void sincos_avx2(const double* in, double* s, double* c,
                                                     std::size_t n) {
  std::size_t i = 0;
  for (; i + 4 <= n; i += 4) {
    const __m256d x = _mm256_loadu_pd(in + i);
    const __m256d sv = _ZGVdN4v_sin(x), cv = _ZGVdN4v_cos(x);
    _mm256_storeu_pd(s + i, sv);
    _mm256_storeu_pd(c + i, cv);
  }
  for (; i < n; ++i) {
    const double x = in[i];
    s[i] = std::sin(x);
    c[i] = std::cos(x);
  }
}
#endif

double scalar_exp(double x) { return std::exp(x); }
double scalar_erfc(double x) { return std::erfc(x); }

}  // namespace

void exp_array(const double* in, double* out, std::size_t n) {
#ifdef APSIS_HAVE_LIBMVEC
  if (n >= 8 && have_avx512()) return map_avx512<_ZGVeN8v_exp, scalar_exp>(in, out, n);
  if (have_avx2()) return map_avx2<_ZGVdN4v_exp, scalar_exp>(in, out, n);
#endif
  for (std::size_t i = 0; i < n; ++i) out[i] = std::exp(in[i]);
}

void erfc_array(const double* in, double* out, std::size_t n) {
#ifdef APSIS_HAVE_LIBMVEC
  if (n >= 8 && have_avx512()) return map_avx512<_ZGVeN8v_erfc, scalar_erfc>(in, out, n);
  if (have_avx2()) return map_avx2<_ZGVdN4v_erfc, scalar_erfc>(in, out, n);
#endif
  for (std::size_t i = 0; i < n; ++i) out[i] = std::erfc(in[i]);
}

void sincos_array(const double* in, double* sin_out, double* cos_out, std::size_t n) {
#ifdef APSIS_HAVE_LIBMVEC
  if (n >= 8 && have_avx512()) return sincos_avx512(in, sin_out, cos_out, n);
  if (have_avx2()) return sincos_avx2(in, sin_out, cos_out, n);
#endif
  for (std::size_t i = 0; i < n; ++i) {
    sin_out[i] = std::sin(in[i]);
    cos_out[i] = std::cos(in[i]);
  }
}

}  // namespace apsis::compute

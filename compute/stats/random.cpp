#include "compute/stats/random.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "compute/numerics/vector_math.h"

#if defined(__x86_64__) && defined(__GNUC__)
// gcc 12 warns of _mm512_undefined_epi32's deliberately uninitialised value inside the AVX-512
// intrinsics (GCC PR 105593, fixed in gcc 13); the warning is about the header, not this file.
#if !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <immintrin.h>
#if !defined(__clang__)
#pragma GCC diagnostic pop
#endif
#endif

namespace apsis::compute {

ZigguratTables::ZigguratTables() {
  // Doornik (2005), "An improved ziggurat method to generate normal random samples": layer
  // edges of equal area V under f(x) = exp(-x^2/2) (unnormalised), the base layer holding the
  // tail beyond R.
  const auto f = [](double u) { return std::exp(-0.5 * u * u); };
  v = kR * f(kR) + std::sqrt(0.5 * 3.14159265358979323846) * std::erfc(kR * 0.70710678118654752440);
  x[0] = v / f(kR);
  x[1] = kR;
  for (int i = 2; i < kLayers; ++i) x[i] = std::sqrt(-2.0 * std::log(v / x[i - 1] + f(x[i - 1])));
  x[kLayers] = 0.0;
  for (int i = 0; i < kLayers; ++i) {
    ratio[i] = x[i + 1] / x[i];
    scale53[i] = x[i] * 0x1.0p-52;
    scale24[i] = x[i] * 0x1.0p-23;
    limit53[i] = static_cast<int64_t>(ratio[i] * 0x1.0p52);
    limit24[i] = static_cast<int32_t>(ratio[i] * 0x1.0p23);
  }
}

const ZigguratTables& ziggurat_tables() {
  static const ZigguratTables tables;
  return tables;
}

double ziggurat_slow(Xoshiro256pp& g, const ZigguratTables& t, int layer, double u) {
  for (;;) {
    if (layer == 0) {
      // The tail beyond R (Marsaglia 1964): x = -log(U1)/R, accepted when -2 log(U2) > x^2.
      double xt, yt;
      do {
        xt = -std::log(g.uniform_open()) / ZigguratTables::kR;
        yt = -std::log(g.uniform_open());
      } while (yt + yt < xt * xt);
      return u < 0 ? -(ZigguratTables::kR + xt) : ZigguratTables::kR + xt;
    }
    const double xv = u * t.x[layer];
    // The wedge between the rectangle of this layer and the curve: accept under f.
    const double f0 = std::exp(-0.5 * (t.x[layer] * t.x[layer] - xv * xv));
    const double f1 = std::exp(-0.5 * (t.x[layer + 1] * t.x[layer + 1] - xv * xv));
    if (f1 + g.uniform_open() * (f0 - f1) < 1.0) return xv;
    // Rejected: a fresh draw with full precision.
    const uint64_t bits = g();
    layer = static_cast<int>(bits & 0xFF);
    const int64_t ui = static_cast<int64_t>(bits) >> 11;
    u = static_cast<double>(ui) * 0x1.0p-52;
    if ((ui < 0 ? -ui : ui) < t.limit53[layer]) return static_cast<double>(ui) * t.scale53[layer];
  }
}

}  // namespace apsis::compute

// ---- batches -------------------------------------------------------------------------------

namespace apsis::compute {

void Xoshiro256pp::jump() {
  // Blackman and Vigna's JUMP constants for xoshiro256: the polynomial of x^(2^128).
  static constexpr uint64_t kJump[] = {0x180ec6d33cfd0abaull, 0xd5a61266f0c9392cull,
                                       0xa9582618e03fc9aaull, 0x39abdc4529b1661cull};
  uint64_t s[4] = {0, 0, 0, 0};
  for (const uint64_t word : kJump) {
    for (int b = 0; b < 64; ++b) {
      if (word & (uint64_t{1} << b)) {
        for (int k = 0; k < 4; ++k) s[k] ^= s_[k];
      }
      (*this)();
    }
  }
  for (int k = 0; k < 4; ++k) s_[k] = s[k];
}

namespace {

// Eight xoshiro256++ lanes as one vector of eight 64-bit words (gcc's vector extension: one
// AVX-512 register, two AVX2 or four SSE2 ones): n words into out, lane k's draws at k, k + 8...
using U64x8 = uint64_t __attribute__((vector_size(64)));
APSIS_VECTOR_CLONES void draw_lanes(uint64_t (&lanes)[4][NormalBatches::kLanes], uint64_t* out,
                                    size_t n) {
  U64x8 s0, s1, s2, s3;
  std::memcpy(&s0, lanes[0], 64);
  std::memcpy(&s1, lanes[1], 64);
  std::memcpy(&s2, lanes[2], 64);
  std::memcpy(&s3, lanes[3], 64);
  for (size_t j = 0; j < n; j += NormalBatches::kLanes) {
    const U64x8 sum = s0 + s3;
    const U64x8 result = ((sum << 23) | (sum >> 41)) + s0;
    std::memcpy(out + j, &result, 64);
    const U64x8 t = s1 << 17;
    s2 ^= s0;
    s3 ^= s1;
    s1 ^= s2;
    s0 ^= s3;
    s2 ^= t;
    s3 = (s3 << 45) | (s3 >> 19);
  }
  std::memcpy(lanes[0], &s0, 64);
  std::memcpy(lanes[1], &s1, 64);
  std::memcpy(lanes[2], &s2, 64);
  std::memcpy(lanes[3], &s3, 64);
}

// The ziggurat's fast path on n words (2n halves): z[h] = u x[layer] 2^-23 for half h (h = 2i
// the low half of word i, 2i + 1 the high one), and the index of every half that fails the fast
// test (|u| >= ratio 2^23) appended to rej; returns their count. Three forms, identical results.
size_t fast_path_baseline(const uint64_t* w, size_t n, const ZigguratTables& t, double* z,
                          uint32_t* rej) {
  size_t n_rej = 0;
  for (size_t i = 0; i < 2 * n; ++i) {
    const uint32_t half = static_cast<uint32_t>(w[i >> 1] >> (32 * (i & 1)));
    const int layer = static_cast<int>(half & 0xFF);
    const int32_t u = static_cast<int32_t>(half) >> 8;
    z[i] = static_cast<double>(u) * t.scale24[layer];
    rej[n_rej] = static_cast<uint32_t>(i);
    n_rej += !((u < 0 ? -u : u) < t.limit24[layer]);
  }
  return n_rej;
}

#if defined(__x86_64__) && defined(__GNUC__)
#define APSIS_HAVE_GATHERS 1
__attribute__((target("avx2"))) size_t fast_path_avx2(const uint64_t* w, size_t n,
                                                      const ZigguratTables& t, double* z,
                                                      uint32_t* rej) {
  size_t n_rej = 0;
  const __m256i low8 = _mm256_set1_epi32(0xFF);
  for (size_t i = 0; i < n; i += 4) {  // 4 words, 8 halves
    const __m256i bits = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(w + i));
    const __m256i layer = _mm256_and_si256(bits, low8);
    const __m256i u = _mm256_srai_epi32(bits, 8);
    const __m256i limit = _mm256_i32gather_epi32(t.limit24, layer, 4);
    const __m256i fast = _mm256_cmpgt_epi32(limit, _mm256_abs_epi32(u));
    unsigned bad = ~static_cast<unsigned>(_mm256_movemask_ps(_mm256_castsi256_ps(fast))) & 0xFFu;
    while (bad) {
      rej[n_rej++] = static_cast<uint32_t>(2 * i + __builtin_ctz(bad));
      bad &= bad - 1;
    }
    const __m128i l0 = _mm256_castsi256_si128(layer), l1 = _mm256_extracti128_si256(layer, 1);
    const __m128i u0 = _mm256_castsi256_si128(u), u1 = _mm256_extracti128_si256(u, 1);
    _mm256_storeu_pd(z + 2 * i,
                     _mm256_mul_pd(_mm256_cvtepi32_pd(u0), _mm256_i32gather_pd(t.scale24, l0, 8)));
    _mm256_storeu_pd(z + 2 * i + 4,
                     _mm256_mul_pd(_mm256_cvtepi32_pd(u1), _mm256_i32gather_pd(t.scale24, l1, 8)));
  }
  return n_rej;
}

// AVX-512 without the limit's gather (on AMD Zen 4 a 16-lane gather costs about 10 cycles, and
// the limit and scale gathers were most of the batch's time): each lane's layer byte indexes
// the top 8 bits of the limit (limit24 >> 15) in four registers by two byte permutes (VBMI),
// and |u| >> 15 < that byte accepts at once, exactly as the full test would. The rest (the
// rejects and the 1 in 256 whose top bits tie) go to the list and are settled by the exact
// integer test when they are finished.
__attribute__((target("avx512f,avx512bw,avx512vbmi"))) size_t fast_path_avx512(
    const uint64_t* w, size_t n, const ZigguratTables& t, double* z, uint32_t* rej) {
  alignas(64) uint8_t top_bits[256];
  for (int i = 0; i < 256; ++i) top_bits[i] = static_cast<uint8_t>(t.limit24[i] >> 15);
  const __m512i tab0 = _mm512_load_si512(top_bits), tab1 = _mm512_load_si512(top_bits + 64);
  const __m512i tab2 = _mm512_load_si512(top_bits + 128), tab3 = _mm512_load_si512(top_bits + 192);
  size_t n_rej = 0;
  const __m512i low8 = _mm512_set1_epi32(0xFF);
  const __m512i iota = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
  for (size_t i = 0; i < n; i += 8) {  // 8 words, 16 halves
    const __m512i bits = _mm512_loadu_si512(w + i);
    const __m512i layer = _mm512_and_si512(bits, low8);
    const __m512i u = _mm512_srai_epi32(bits, 8);
    // Byte j of a lane looks up entry (byte j & 127) of the low or high half of the table as
    // its bit 7 says; only byte 0, the layer, is kept.
    const __m512i lo = _mm512_permutex2var_epi8(tab0, bits, tab1);
    const __m512i hi = _mm512_permutex2var_epi8(tab2, bits, tab3);
    const __m512i limit_top =
        _mm512_and_si512(_mm512_mask_blend_epi8(_mm512_movepi8_mask(bits), lo, hi), low8);
    const __mmask16 bad =
        _mm512_cmpge_epi32_mask(_mm512_srli_epi32(_mm512_abs_epi32(u), 15), limit_top);
    _mm512_mask_compressstoreu_epi32(rej + n_rej, bad,
                                     _mm512_add_epi32(iota, _mm512_set1_epi32(2 * i)));
    n_rej += static_cast<size_t>(__builtin_popcount(bad));
    const __m256i l0 = _mm512_castsi512_si256(layer), l1 = _mm512_extracti64x4_epi64(layer, 1);
    const __m256i u0 = _mm512_castsi512_si256(u), u1 = _mm512_extracti64x4_epi64(u, 1);
    _mm512_storeu_pd(z + 2 * i,
                     _mm512_mul_pd(_mm512_cvtepi32_pd(u0), _mm512_i32gather_pd(l0, t.scale24, 8)));
    _mm512_storeu_pd(z + 2 * i + 8,
                     _mm512_mul_pd(_mm512_cvtepi32_pd(u1), _mm512_i32gather_pd(l1, t.scale24, 8)));
  }
  return n_rej;
}
#endif

NormalBatches::Isa best_isa() {
  static const NormalBatches::Isa isa =
      NormalBatches::supported(NormalBatches::Isa::kAvx512) ? NormalBatches::Isa::kAvx512
      : NormalBatches::supported(NormalBatches::Isa::kAvx2) ? NormalBatches::Isa::kAvx2
                                                            : NormalBatches::Isa::kBaseline;
  return isa;
}

}  // namespace

bool NormalBatches::supported(Isa isa) {
#ifdef APSIS_HAVE_GATHERS
  if (isa == Isa::kAvx512) {
    return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
           __builtin_cpu_supports("avx512vbmi");
  }
  if (isa == Isa::kAvx2) return __builtin_cpu_supports("avx2");
  return true;
#else
  return isa == Isa::kBaseline;
#endif
}

NormalBatches::NormalBatches(uint64_t seed, uint64_t stream) : finish_(seed, stream) {
  for (int k = 0; k < kLanes; ++k) {
    for (int j = 0; j < 4; ++j) lanes_[j][k] = finish_.state()[j];
    finish_.jump();
  }
}

void NormalBatches::fill(double* z, size_t n) { fill_with(best_isa(), z, n); }

void NormalBatches::fill_with(Isa isa, double* z, size_t n) {
  const ZigguratTables& t = ziggurat_tables();
  constexpr size_t kWords = 512;  // a piece: 1024 normals, 4 KB of words on the stack
  alignas(64) uint64_t words[kWords];
  uint32_t rej[2 * kWords];
  for (size_t done = 0; done < n; done += 2 * kWords) {
    const size_t m = std::min(kWords, (n - done) / 2);  // words in this piece, a multiple of 8
    draw_lanes(lanes_, words, m);
    double* zp = z + done;
    size_t n_rej = 0;
#ifdef APSIS_HAVE_GATHERS
    if (isa == Isa::kAvx512) {
      n_rej = fast_path_avx512(words, m, t, zp, rej);
    } else if (isa == Isa::kAvx2) {
      n_rej = fast_path_avx2(words, m, t, zp, rej);
    } else {
      n_rej = fast_path_baseline(words, m, t, zp, rej);
    }
#else
    n_rej = fast_path_baseline(words, m, t, zp, rej);
#endif
    for (size_t r = 0; r < n_rej; ++r) {
      const uint32_t h = rej[r];
      const uint32_t half = static_cast<uint32_t>(words[h >> 1] >> (32 * (h & 1)));
      const int layer = static_cast<int>(half & 0xFF);
      const int32_t u = static_cast<int32_t>(half) >> 8;
      if ((u < 0 ? -u : u) < t.limit24[layer]) continue;  // a tie of the AVX-512 pre-test
      zp[h] = ziggurat_slow(finish_, t, layer, static_cast<double>(u) * 0x1.0p-23);
    }
  }
}

}  // namespace apsis::compute

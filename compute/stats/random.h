// compute/stats/random.h: the seeded random numbers of the Monte Carlo methods: SplitMix64 to
// seed, xoshiro256++ to draw, a 256-layer ziggurat for standard normals.
#pragma once
#include <cmath>
#include <cstddef>
#include <cstdint>

namespace apsis::compute {

// SplitMix64 (Steele, Lea and Flood 2014): a bijective 64-bit mixer, used only to turn a user
// seed (and a stream number) into well-spread generator states, as Vigna recommends for xoshiro.
inline uint64_t splitmix64_next(uint64_t& state) {
  uint64_t z = (state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// xoshiro256++ (Blackman and Vigna 2019), written here because Debian 12 ships no library with
// it (Boost.Random 1.74 and libstdc++ offer mt19937 and the like, 3-5 times slower and with a
// 2.5 KB state that makes a generator per block costly to seed). Why "++" and not "+": "+" is
// meant for doubles built from the high 53 bits and its low bits are weak (linear); the normal
// transform below spends every bit of each draw (index, sign and magnitude), which "++" passes
// in BigCrush and PractRand, at one extra rotate-and-add.
class Xoshiro256pp {
 public:
  // The state of stream `stream` of seed `seed`: SplitMix64 over both, so neighbouring seeds
  // and streams give unrelated states (the chance that two of 2^40 blocks overlap over 2^40
  // draws each is about 2^-176).
  Xoshiro256pp(uint64_t seed, uint64_t stream = 0) {
    uint64_t sm = seed;
    const uint64_t mixed_seed = splitmix64_next(sm);
    uint64_t s = mixed_seed ^ (stream * 0xD1B54A32D192ED03ull + 0x8CB92BA72F3D8DD7ull);
    splitmix64_next(s);  // one round more: the stream number spreads to every bit
    for (uint64_t& w : s_) w = splitmix64_next(s);
  }

  uint64_t operator()() {
    const uint64_t result = rotl(s_[0] + s_[3], 23) + s_[0];
    const uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }

  // Uniform on (0, 1) with 53 random bits, never 0 (safe under log) [-].
  double uniform_open() { return (static_cast<double>((*this)() >> 11) + 0.5) * 0x1.0p-53; }

  // Advances the state by 2^128 draws (Blackman and Vigna's jump polynomial): the generator
  // before and after a jump give non-overlapping sequences of 2^128 draws, so one stream splits
  // into independent lanes.
  void jump();

  const uint64_t* state() const { return s_; }

 private:
  static uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  uint64_t s_[4];
};

// The 256-layer ziggurat of Marsaglia and Tsang (2000) in Doornik's (2005) "ZIGNOR" form: a
// uniform u in (-1, 1) and a layer i, accepted at once when |u| < x[i+1]/x[i] (99.3 % of draws:
// one multiply and one compare), else the wedge or the tail (Marsaglia's exponential method)
// decide. Chosen over Box-Muller or the inverse CDF because the fast path has no log, sqrt or
// trig: about 2 ns a normal here against 10-20 ns.
struct ZigguratTables {
  static constexpr int kLayers = 256;
  static constexpr double kR = 3.6541528853610088;  // start of the tail [-]
  // Area of each layer [-]: R f(R) + the tail's area, computed from R (4.928673233975e-3)
  // rather than taken as Marsaglia and Tsang's 12 digits, so that the layers close at x = 0
  // to 1e-15 instead of 5e-12.
  double v = 0;
  double x[kLayers + 1];     // layer edges, x[0] = V / f(R) > R, x[1] = R, x[256] = 0
  double ratio[kLayers];     // x[i+1] / x[i]
  double scale53[kLayers];   // x[i] * 2^-52: a signed 53-bit integer to a value in (-x[i], x[i])
  double scale24[kLayers];   // x[i] * 2^-23: a signed 24-bit integer to the same
  int64_t limit53[kLayers];  // ratio[i] * 2^52: the fast test done on the integer
  int32_t limit24[kLayers];  // ratio[i] * 2^23
  ZigguratTables();
};

// The tables, built once (thread-safe static initialisation).
const ZigguratTables& ziggurat_tables();

// The slow path of the ziggurat (wedges and tail), out of line to keep the fast path small.
double ziggurat_slow(Xoshiro256pp& g, const ZigguratTables& t, int layer, double u);

// A standard normal from one 64-bit draw on the fast path: 8 bits choose the layer and the top
// 53 bits give u (52 bits of magnitude and a sign) [-].
inline double standard_normal(Xoshiro256pp& g, const ZigguratTables& t) {
  const uint64_t bits = g();
  const int layer = static_cast<int>(bits & 0xFF);
  const int64_t u = static_cast<int64_t>(bits) >> 11;  // signed, |u| < 2^52
  if ((u < 0 ? -u : u) < t.limit53[layer]) return static_cast<double>(u) * t.scale53[layer];
  return ziggurat_slow(g, t, layer, static_cast<double>(u) * 0x1.0p-52);
}

// Two standard normals from one 64-bit draw on the fast path: each 32-bit half gives a layer (8
// bits) and u with 23 bits of magnitude. The values then sit on a grid of x[i] 2^-23 (at most
// 4.4e-7 of a standard deviation): far below anything a Pc estimate of up to 1e9 trials can
// resolve (a hit test moves only for draws within 4e-7 sigma of the hard-body boundary), and it
// halves the generator's share of the cost. Wedge and tail draws use full 53-bit uniforms.
inline void standard_normal_pair(Xoshiro256pp& g, const ZigguratTables& t, double& a, double& b) {
  const uint64_t bits = g();
  const uint32_t lo = static_cast<uint32_t>(bits), hi = static_cast<uint32_t>(bits >> 32);
  const int la = static_cast<int>(lo & 0xFF), lb = static_cast<int>(hi & 0xFF);
  const int32_t ua = static_cast<int32_t>(lo) >> 8, ub = static_cast<int32_t>(hi) >> 8;
  if ((ua < 0 ? -ua : ua) < t.limit24[la]) {
    a = static_cast<double>(ua) * t.scale24[la];
  } else {
    a = ziggurat_slow(g, t, la, static_cast<double>(ua) * 0x1.0p-23);
  }
  if ((ub < 0 ? -ub : ub) < t.limit24[lb]) {
    b = static_cast<double>(ub) * t.scale24[lb];
  } else {
    b = ziggurat_slow(g, t, lb, static_cast<double>(ub) * 0x1.0p-23);
  }
}

}  // namespace apsis::compute

namespace apsis::compute {

// ---- standard normals in batches -----------------------------------------------------------
//
// The same ziggurat as standard_normal_pair (two normals from each 64-bit draw, 8 bits of layer
// and 23 bits of magnitude and a sign a half, the wedges and the tail at full precision), drawn
// a batch at a time so that the work vectorises: eight xoshiro256++ lanes side by side (lane k
// is the seed stream jumped k times by 2^128), the fast path on whole vectors of halves (its
// table look-ups as AVX-512 or AVX2 gathers where the CPU has them, chosen at run time, a plain
// loop elsewhere), and the rare draws outside the fast path (1.5 %) finished afterwards, in
// index order, from a ninth lane. Every path does the same integer tests and the same one
// multiplication a value, so the same seed gives the same bits on any x86-64 CPU. Why not one
// generator a trial as before: its fast path, a table look-up and a branch a normal after a
// serial generator step, was 85 % of the linear Monte Carlo's time and cannot vectorise.
class NormalBatches {
 public:
  static constexpr int kLanes = 8;
  // The lanes of stream `stream` of seed `seed` (Xoshiro256pp(seed, stream) and its jumps).
  NormalBatches(uint64_t seed, uint64_t stream);
  // Standard normals into z[0, n), n a multiple of 16 [-].
  void fill(double* z, size_t n);

  // The instruction sets of the fast path; fill uses the best the CPU has. For the tests.
  enum class Isa { kBaseline, kAvx2, kAvx512 };
  static bool supported(Isa isa);
  void fill_with(Isa isa, double* z, size_t n);

 private:
  alignas(64) uint64_t lanes_[4][kLanes];  // lanes_[j][k]: word j of lane k's state
  Xoshiro256pp finish_;                    // the wedge and tail draws
};

}  // namespace apsis::compute

#pragma once
// Deterministic random numbers that do not depend on the standard library's
// distributions (whose output is implementation-defined).
#include <cmath>
#include <cstdint>

namespace rgbd::synth {

inline uint64_t splitmix64(uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

inline uint64_t mixSeed(uint64_t a, uint64_t b) { return splitmix64(a ^ splitmix64(b + 0x632be59bd9b4e019ULL)); }

/// xoshiro-style fast generator (xorshift64*), seeded through splitmix64.
class Rng {
 public:
  explicit Rng(uint64_t seed) : s_(splitmix64(seed) | 1) {}
  uint64_t next() {
    s_ ^= s_ >> 12;
    s_ ^= s_ << 25;
    s_ ^= s_ >> 27;
    return s_ * 0x2545F4914F6CDD1DULL;
  }
  /// Uniform in [0, 1).
  double uniform() { return static_cast<double>(next() >> 11) * (1.0 / 9007199254740992.0); }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  int uniformInt(int lo, int hi) {  // inclusive
    return lo + static_cast<int>(uniform() * (hi - lo + 1));
  }
  bool chance(double p) { return uniform() < p; }
  double gaussian() {  // Box-Muller; used at scene-build time, not per pixel
    const double u1 = 1.0 - uniform(), u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }

 private:
  uint64_t s_;
};

/// A standard normal sample looked up from a fixed table by the low 16 bits of `bits`
/// (per-pixel noise must be cheap: 300k samples per frame).
const float* gaussianTableData();
inline float gaussianTable(uint32_t bits) {
  static const float* table = gaussianTableData();
  return table[bits & 0xffff];
}

}  // namespace rgbd::synth

#pragma once
// A small seeded random stream whose draws are the same on every build (the standard
// library's distributions are implementation-defined), so composites are byte-identical.
#include <cmath>
#include <cstdint>
#include <string>

namespace rgbd::composite {

/// splitmix64: one 64-bit draw per step.
class Rng {
 public:
  explicit Rng(uint64_t seed) : state_(seed) {}
  uint64_t next() {
    uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  /// Uniform in [0, 1).
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Uniform integer in [0, n); n > 0.
  int index(int n) { return static_cast<int>(uniform() * n); }
  bool chance(double p) { return uniform() < p; }
  /// Standard normal (Box-Muller).
  double normal() {
    const double u1 = 1.0 - uniform(), u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }

 private:
  uint64_t state_;
};

/// The seed of one (background, frame) pair from the global seed: FNV-1a of the name mixed
/// with the seed and the index, so adding a background does not change the others' frames.
inline uint64_t seedFor(uint64_t seed, const std::string& name, uint64_t index) {
  uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : name) h = (h ^ c) * 1099511628211ULL;
  Rng mix(h ^ (seed * 0x9e3779b97f4a7c15ULL) ^ (index * 0xd1b54a32d192ed03ULL));
  return mix.next();
}

}  // namespace rgbd::composite

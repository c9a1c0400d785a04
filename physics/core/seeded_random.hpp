// Seeded, portable pseudo-random numbers (sample layouts, scan and sensor
// noise): the same seed gives the same sequence on every platform and
// standard library (unlike std::normal_distribution). xoshiro256** seeded
// through splitmix64, Gaussian deviates by the Box–Muller transform.
// No allocation, so the real-time loop can use it.
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>

namespace telenano::core {

class SeededRandom {
 public:
  explicit SeededRandom(std::uint64_t seed = 1) { reseed(seed); }

  void reseed(std::uint64_t seed) {
    for (auto& word : s_) {  // splitmix64
      seed += 0x9e3779b97f4a7c15ULL;
      std::uint64_t z = seed;
      z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
      z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
      word = z ^ (z >> 31);
    }
    has_spare_ = false;
  }

  std::uint64_t next_u64() {  // xoshiro256**
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }

  // Uniform in (0, 1): never exactly 0, so log() below is safe.
  double uniform() { return (static_cast<double>(next_u64() >> 11) + 0.5) * 0x1.0p-53; }
  // Uniform in (lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }

  // Approximately standard normal (Irwin–Hall: 4 uniforms, unit variance,
  // bounded at ±2√3): a tenth of the cost of gaussian(), for per-tick noise
  // that is clipped anyway.
  double fast_gaussian() {
    constexpr double k = 0x1.0p-53 * 1.7320508075688772;  // √3 / 2^53
    double sum = 0.0;
    for (int i = 0; i < 4; ++i) sum += static_cast<double>(next_u64() >> 11);
    return sum * k - 2.0 * 1.7320508075688772;
  }

  // Standard normal deviate.
  double gaussian() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double r = std::sqrt(-2.0 * std::log(uniform()));
    const double phi = 2.0 * std::numbers::pi * uniform();
    spare_ = r * std::sin(phi);
    has_spare_ = true;
    return r * std::cos(phi);
  }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::uint64_t s_[4] = {};
  double spare_ = 0.0;
  bool has_spare_ = false;
};

// Independent streams from one user seed (sample layout, scan noise, ...), so
// that changing the noise never moves the particles.
inline std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ull * (stream + 1);  // SplitMix64 finalizer
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

}  // namespace telenano::core

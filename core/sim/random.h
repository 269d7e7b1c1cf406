#pragma once
// Rng: the simulator's seeded noise source (xoshiro256**, seeded through splitmix64).
// Our own generator and Gaussian rather than <random>'s distributions, whose output
// differs between standard libraries: the same seed must give the same run everywhere.
#include <cmath>
#include <cstdint>

namespace cairn::sim {

class Rng {
 public:
  explicit Rng(uint64_t seed = 1) { reseed(seed); }
  void reseed(uint64_t seed) {
    for (auto &word : s_) word = splitmix(seed);
    hasSpare_ = false;
  }
  uint64_t next() {
    const uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }
  double uniform() { return double(next() >> 11) * 0x1.0p-53; }  ///< [0, 1)
  /// N(0, sigma²); sigma ≤ 0 gives 0 without drawing, so a noiseless sensor costs nothing.
  double gaussian(double sigma) {
    if (sigma <= 0.0) return 0.0;
    if (hasSpare_) {
      hasSpare_ = false;
      return sigma * spare_;
    }
    double u1 = uniform();
    const double u2 = uniform();
    if (u1 < 1e-300) u1 = 1e-300;
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(2.0 * M_PI * u2);
    hasSpare_ = true;
    return sigma * r * std::cos(2.0 * M_PI * u2);
  }
  /// A stream for one part (robot, sensor) derived from a run seed.
  static uint64_t derive(uint64_t seed, uint64_t part) {
    uint64_t x = seed ^ (part * 0xD1B54A32D192ED03ull);
    return splitmix(x);
  }

 private:
  static uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  static uint64_t splitmix(uint64_t &x) {
    uint64_t z = (x += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  uint64_t s_[4] = {};
  double spare_ = 0.0;
  bool hasSpare_ = false;
};

}  // namespace cairn::sim

#pragma once
// Seeded random numbers for the simulator, the same on every standard library: std::mt19937_64's
// output sequence is fixed by the C++ standard, but the std:: distributions are not, so the
// uniform and normal variates are computed here (53-bit uniform; Marsaglia's polar method).
// The normal uses only sqrt (exact in IEEE 754) and log, so results agree to the last bit across
// libstdc++ versions and to within libm's log rounding across C libraries.
#include <cmath>
#include <cstdint>
#include <random>

namespace usv_fusion::sim {

/// SplitMix64 finaliser: decorrelates a (seed, stream) pair into an engine seed.
constexpr std::uint64_t mix_seed(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ULL * (stream + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

/// Independent streams per sensor, so that changing one sensor (or a fault) does not change the
/// noise another sensor sees for the same seed.
enum class RngStream : std::uint64_t {
  gps = 1, compass = 2, imu = 3, imu_bias = 4, gps_markov = 5,
  // The at-sea effects (sim/at_sea.hpp): each its own stream, so that switching one effect on or
  // off changes nothing else that a seed produces.
  compass_markov = 6, imu_bias_walk = 7, imu_attitude = 8, at_sea_params = 9
};

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : eng_(seed) {}
  Rng(std::uint64_t seed, RngStream stream) : eng_(mix_seed(seed, static_cast<std::uint64_t>(stream))) {}

  /// Uniform in [0, 1) with 53 random bits.
  double uniform01() { return static_cast<double>(eng_() >> 11) * 0x1.0p-53; }

  /// Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform01(); }

  /// Standard normal N(0, 1), Marsaglia's polar method (pairs; the spare is cached).
  double normal() {
    if (has_spare_) { has_spare_ = false; return spare_; }
    double u, v, s;
    do {
      u = 2.0 * uniform01() - 1.0;
      v = 2.0 * uniform01() - 1.0;
      s = u * u + v * v;
    } while (s >= 1.0 || s == 0.0);
    const double f = std::sqrt(-2.0 * std::log(s) / s);
    spare_ = v * f;
    has_spare_ = true;
    return u * f;
  }

  /// N(0, sigma^2); sigma == 0 still consumes a variate, so streams stay aligned.
  double normal(double sigma) { return sigma * normal(); }

 private:
  std::mt19937_64 eng_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace usv_fusion::sim

#pragma once
// Property tests with a seeded generator: for_all() runs a property on many random
// cases, each with its own seed, and on the first failing case names the seed that reproduces it:
//     USV_PROPERTY_SEED=<seed> USV_PROPERTY_CASES=1 build/test/test_property_xxx --gtest_filter=...
// USV_PROPERTY_CASES=N runs N cases instead of the test's default (a long run: 100000).
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <random>
#include <string>

namespace usv_fusion::testing {

inline std::uint64_t property_env(const char* name, std::uint64_t fallback) {
  const char* v = std::getenv(name);
  return (v && *v) ? std::strtoull(v, nullptr, 0) : fallback;
}

/// Calls property(rng) for `cases` cases (USV_PROPERTY_CASES overrides); stops at the first
/// case that fails and reports its seed.
template <class F> void for_all(int cases, F&& property) {
  const std::uint64_t base = property_env("USV_PROPERTY_SEED", 20261214);
  const std::uint64_t n = property_env("USV_PROPERTY_CASES", static_cast<std::uint64_t>(cases));
  for (std::uint64_t i = 0; i < n; ++i) {
    const std::uint64_t seed = base + i * 0x9E3779B97F4A7C15ull;
    std::mt19937_64 rng(seed);
    property(rng);
    if (::testing::Test::HasFailure()) {
      ADD_FAILURE() << "property failed on case " << i << "; reproduce with USV_PROPERTY_SEED=" << seed
                    << " USV_PROPERTY_CASES=1";
      return;
    }
  }
}

inline double uniform(std::mt19937_64& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}
inline int uniform_int(std::mt19937_64& rng, int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); }
inline bool chance(std::mt19937_64& rng, double p) { return std::bernoulli_distribution(p)(rng); }

}  // namespace usv_fusion::testing

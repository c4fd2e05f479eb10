// Property tests of the configuration, each from a fuzz finding of fuzz_config:
//  - test/fuzz/regressions/config/ukf_alpha_underflow.yaml: every ukf.alpha/beta/kappa that
//    validate() accepts gives Merwe weights (eqs. 12-14) that are finite and still describe the
//    sigma points -- the mean weights sum to 1 and the spread gamma^2 * 2 Wi is 1, for the
//    engine's 10 states and the 8 of the marginalised predict -- and constructs a FusionEngine.
//    Below the range, N + lambda is lost to rounding (alpha 1e-10: infinite weights, no exception)
//    or alpha^2 underflows (1e-200: the engine threw from its constructor after the loader had
//    accepted it).
//  - test/fuzz/regressions/config/comma_*.yaml: any short text is a configuration or a
//    ConfigError, in bounded memory (a file holding "," made yaml-cpp's LoadAll fill the memory
//    with empty documents until the kernel killed the program).
#include <gtest/gtest.h>

#include <sys/resource.h>

#include <cmath>
#include <random>
#include <string>

#include "support/property.hpp"
#include "usv_fusion/engine.hpp"
#include "usv_fusion/engine/config/validation.hpp"
#include "usv_fusion/engine/config/yaml.hpp"
#include "usv_fusion/filter/sigma_points.hpp"

using namespace usv_fusion;
using usv_fusion::testing::for_all;
using usv_fusion::testing::uniform;

namespace {

template <int N> void expect_weights_describe_the_points(const UkfConfig& u) {
  const auto w = MerweWeights<double, N>::make(UkfParams<double>{u.alpha, u.beta, u.kappa});
  ASSERT_TRUE(w.wm.allFinite() && w.wc.allFinite() && std::isfinite(w.gamma)) << "N " << N << " alpha " << u.alpha;
  ASSERT_GT(w.gamma, 0.0);
  EXPECT_NEAR(w.wm.sum(), 1.0, 1e-6) << "N " << N << " alpha " << u.alpha << " kappa " << u.kappa;
  EXPECT_NEAR(w.gamma * w.gamma * 2.0 * w.wm[1], 1.0, 1e-6) << "N " << N << " alpha " << u.alpha;
}

EngineConfig with_ukf(double alpha, double beta, double kappa) {
  EngineConfig c;
  c.ukf.alpha = alpha;
  c.ukf.beta = beta;
  c.ukf.kappa = kappa;
  return c;
}

}  // namespace

TEST(PropertyConfig, EveryAcceptedUkfParameterSetGivesUsableWeights) {
  for_all(2000, [](std::mt19937_64& rng) {
    // alpha log-uniform over its range, the edges often.
    const double r = uniform(rng, 0.0, 1.0);
    const double alpha = r < 0.1 ? 1e-4 : r < 0.2 ? 10.0 : std::pow(10.0, uniform(rng, -4.0, 1.0));
    const double kappa = uniform(rng, 0.0, 1.0) < 0.1 ? -4.0 : uniform(rng, -4.0, 100.0);
    const EngineConfig c = with_ukf(alpha, uniform(rng, 0.0, 10.0), kappa);
    ASSERT_EQ(validate(c), "");
    expect_weights_describe_the_points<10>(c.ukf);
    expect_weights_describe_the_points<8>(c.ukf);
  });
}

TEST(PropertyConfig, AcceptedUkfEdgesConstructTheEngine) {
  for (const double alpha : {1e-4, 1e-3, 1.0, 10.0})
    for (const double kappa : {-4.0, 0.0, 100.0}) {
      const EngineConfig c = with_ukf(alpha, 2.0, kappa);
      ASSERT_EQ(validate(c), "");
      EXPECT_NO_THROW(FusionEngine{c}) << "alpha " << alpha << " kappa " << kappa;
    }
}

TEST(PropertyConfig, AlphaBelowTheRangeIsRefusedWithItsRange) {
  EXPECT_EQ(validate(with_ukf(1e-200, 2.0, 0.0)), "ukf.alpha = 1e-200 is outside [0.0001, 10]");
  EXPECT_EQ(validate(with_ukf(1e-10, 2.0, 0.0)), "ukf.alpha = 1e-10 is outside [0.0001, 10]");
  EXPECT_EQ(validate(with_ukf(9.9e-5, 2.0, 0.0)), "ukf.alpha = 9.9e-05 is outside [0.0001, 10]");
  EXPECT_EQ(validate(with_ukf(0.0, 2.0, 0.0)), "ukf.alpha = 0 is outside [0.0001, 10]");
  // What the bound prevents: at alpha 1e-10 the weights are not finite, and nothing throws.
  const auto w = MerweWeights<double, 10>::make(UkfParams<double>{1e-10, 2.0, 0.0});
  EXPECT_FALSE(w.wm.allFinite());
}

namespace {
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kAsan = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kAsan = true;
#else
constexpr bool kAsan = false;
#endif
#else
constexpr bool kAsan = false;
#endif

/// A regression must fail this test, not take the machine's memory: 2 GiB of address space
/// (not under ASan, which reserves far more; its allocator reports instead).
void limit_memory() {
  if (kAsan) return;
  rlimit r{};
  ASSERT_EQ(getrlimit(RLIMIT_AS, &r), 0);
  const rlim_t cap = rlim_t(2) << 30;
  if (r.rlim_cur == RLIM_INFINITY || r.rlim_cur > cap) {
    r.rlim_cur = cap;
    ASSERT_EQ(setrlimit(RLIMIT_AS, &r), 0);
  }
}

/// "" when `text` gives a configuration, else the ConfigError's message; any other exception
/// (std::bad_alloc included) fails the test.
std::string load(const std::string& text) {
  try {
    (void)config_from_yaml_text(text, "t.yaml");
    return "";
  } catch (const ConfigError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not a ConfigError: " << e.what() << " for\n" << text;
    return "?";
  }
}
}  // namespace

TEST(PropertyConfig, AStrayCommaIsAnErrorNotEndlessDocuments) {
  limit_memory();
  EXPECT_EQ(load(","), "config: 't.yaml' is not valid YAML: ',' at line 1, column 1 starts no document");
  EXPECT_EQ(load("[a],"), "config: 't.yaml' is not valid YAML: ',' at line 1, column 4 starts no document");
  EXPECT_EQ(load("ukf:\n  alpha: 1.0\n---\n,"),
            "config: 't.yaml' is not valid YAML: ',' at line 4, column 1 starts no document");
  // What still holds: one document (or none) loads, two are named as two.
  EXPECT_EQ(load(""), "");
  EXPECT_EQ(load("ukf:\n  alpha: 0.5\n"), "");
  EXPECT_EQ(config_from_yaml_text("ukf:\n  alpha: 0.5\n", "t.yaml").ukf.alpha, 0.5);
  EXPECT_EQ(load("ukf:\n  alpha: 0.5\n---\n"), "config: 't.yaml' holds 2 YAML documents; a configuration is one");
  EXPECT_EQ(load("---\n---\n---\n"), "config: 't.yaml' holds 3 YAML documents; a configuration is one");
}

TEST(PropertyConfig, AnyShortTextIsAConfigurationOrAConfigError) {
  limit_memory();
  static const std::string pieces[] = {",", "[", "]", "{", "}", "-", "- ", ":", ": ", "\n", " ", "?", "#", "&a",
                                       "*a", "!!int", "'", "\"", "---\n", "...\n", "ukf", "alpha", "gps", "1e-3",
                                       "0", "ukf:\n  alpha: ", "  ", "\t", "|", ">"};
  for_all(3000, [](std::mt19937_64& rng) {
    std::string text;
    const int n = usv_fusion::testing::uniform_int(rng, 1, 12);
    for (int i = 0; i < n; ++i)
      text += pieces[static_cast<std::size_t>(usv_fusion::testing::uniform_int(rng, 0, std::size(pieces) - 1))];
    (void)load(text);
  });
}

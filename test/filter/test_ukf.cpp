// Ukf<UsvModel<double>>: the sigma-point weights and parameters, and the typed suite
// (filter/ukf_typed_suite.hpp) in double; test_ukf_float.cpp runs the suite in float.
#include "filter/ukf_typed_suite.hpp"

namespace {

TEST(UkfParams, DefaultWeightsAreNonNegativeAndSumToOne) {
  const auto w = MerweWeights<double, 5>::make(UkfParams<double>{});
  EXPECT_DOUBLE_EQ(w.lambda, 0.0);
  EXPECT_DOUBLE_EQ(w.gamma, std::sqrt(5.0));
  EXPECT_NEAR(w.wm.sum(), 1.0, 1e-15);
  EXPECT_GE(w.wm.minCoeff(), 0.0);
  EXPECT_GE(w.wc.minCoeff(), 0.0);
  EXPECT_DOUBLE_EQ(w.wc[0], 2.0);  // eq. 13 with alpha = 1, beta = 2
  // FilterPy's classic alpha = 1e-3: W0m = lambda / (n + lambda) ~ -1e6 (why it is not the default)
  const auto s = MerweWeights<double, 5>::make(UkfParams<double>{1e-3, 2, 0});
  EXPECT_NEAR(s.wm[0], -999999.0, 1e-3);
}

TEST(UkfParams, InvalidParametersThrow) {
  using F = Ukf<UsvModel<double>>;
  EXPECT_THROW(F(UkfParams<double>{0.0, 2, 0}), std::invalid_argument);
  EXPECT_THROW(F(UkfParams<double>{1.0, 2, -5}), std::invalid_argument);
  EXPECT_THROW(F(UkfParams<double>{std::nan(""), 2, 0}), std::invalid_argument);
}

INSTANTIATE_TYPED_TEST_SUITE_P(Double, UkfTyped, double);

}  // namespace

// UsvBiasModel: reduces to the paper's model with zero biases, its Jacobian matches finite
// differences, and a 10-minute predict-only run (GPS outage) keeps P symmetric positive definite
// in double and float without NaN.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>

#include "usv_fusion/filter/ekf.hpp"
#include "usv_fusion/filter/ukf.hpp"
#include "usv_fusion/models/measurements.hpp"
#include "usv_fusion/models/usv_bias_model.hpp"

using namespace usv_fusion;

TEST(BiasModel, ZeroBiasesIsThePapersModel) {
  using M = UsvBiasModel<double>;
  M::State x;
  x << 10, -5, 2.0, 1.0, 3.0, 0, 0, 0;
  const M::Input u{0.3, -0.2, 0.4};
  const M::State y = M::f(x, u, 0.02);
  const UsvModel<double>::State y5 = UsvModel<double>::f(x.head<5>(), u, 0.02);
  EXPECT_TRUE(y.head<5>().isApprox(y5, 1e-15));
  EXPECT_TRUE(y.tail<3>().isZero());
}

TEST(BiasModel, BiasIsSubtractedFromTheInput) {
  using M = UsvBiasModel<double>;
  M::State x;
  x << 0, 0, 1.0, 0.0, 0.0, 0.05, -0.02, 0.01;
  const M::Input u{0.05, -0.02, 0.01};  // the IMU reads exactly its bias: no motion change
  const M::State y = M::f(x, u, 0.5);
  EXPECT_NEAR(y[M::VX], 1.0, 1e-12);
  EXPECT_NEAR(y[M::VY], 0.0, 1e-12);
  EXPECT_NEAR(y[M::THETA], 0.0, 1e-12);
  EXPECT_NEAR(y[M::PX], 0.5, 1e-12);
}

TEST(BiasModel, JacobianMatchesFiniteDifferences) {
  using M = UsvBiasModel<double>;
  M::State x;
  x << 3, 4, 1.5, -0.5, 2.0, 0.03, -0.04, 0.002;
  const M::Input u{0.4, 0.3, 0.2};
  const double dt = 0.1, h = 1e-6;
  const M::StateCov F = M::jacobian(x, u, dt);
  for (int j = 0; j < M::kStateDim; ++j) {
    M::State a = x, b = x;
    a[j] += h;
    b[j] -= h;
    const M::State col = M::residual(M::f(a, u, dt), M::f(b, u, dt)) / (2 * h);
    for (int i = 0; i < M::kStateDim; ++i) EXPECT_NEAR(F(i, j), col[i], 1e-7) << "F(" << i << "," << j << ")";
  }
}

template <typename S> void ten_minute_outage() {
  using M = UsvBiasModel<S>;
  Ukf<M> f;
  typename M::State x;
  x << S(0), S(0), S(3), S(1), S(0.5), S(0.01), S(-0.01), S(0.001);
  typename M::StateCov P = M::StateCov::Zero();
  P.diagonal() << S(4), S(4), S(0.02), S(0.02), S(0.001), S(1e-4), S(1e-4), S(1e-6);
  ASSERT_EQ(f.reset(x, P), FilterStatus::ok);
  const auto Q = M::process_noise(S(0.02), S(2e-4), S(2e-6), S(1e-7), S(1e-10));
  const typename M::Input u{S(0.02), S(0.3), S(0.1)};  // circling
  for (int k = 0; k < 600 * 50; ++k) {
    ASSERT_EQ(f.predict(S(0.02), u, Q), FilterStatus::ok) << "step " << k;
    if (k % 500 == 0) {
      const auto& C = f.covariance();
      ASSERT_TRUE(C.allFinite());
      ASSERT_LE((C - C.transpose()).cwiseAbs().maxCoeff(), S(0)) << "P symmetric";
      Eigen::LLT<typename M::StateCov> llt(C);
      ASSERT_EQ(llt.info(), Eigen::Success) << "P positive definite at step " << k;
    }
  }
  EXPECT_TRUE(f.state().allFinite());
  // One GPS fix after the outage is accepted and shrinks the position uncertainty.
  const typename GpsPosition<S, M>::Vector z = f.state().template head<2>();
  const auto r = f.template update<GpsPosition<S, M>>(z, GpsPosition<S, M>::Cov::Identity() * S(6.25));
  EXPECT_EQ(r.status, FilterStatus::ok);
  EXPECT_LT(f.covariance()(0, 0), S(6.25));
}

TEST(BiasModel, TenMinutePredictOnlyKeepsPSpdDouble) { ten_minute_outage<double>(); }
TEST(BiasModel, TenMinutePredictOnlyKeepsPSpdFloat) { ten_minute_outage<float>(); }

// The UKF's marginalised predict for models with a linear tail (filter/ukf.hpp): the head is the
// (n - k)-state UKF exactly, the tail is exact, and the head-tail covariance agrees with the joint
// n-state UKF to second order; P stays symmetric positive definite.
#include <gtest/gtest.h>

#include <cmath>

#include "support/spd.hpp"
#include "usv_fusion/filter/ukf.hpp"
#include "usv_fusion/models/measurements.hpp"
#include "usv_fusion/models/usv_bias_model.hpp"
#include "usv_fusion/models/usv_gps_error_model.hpp"

using namespace usv_fusion;

namespace {
using Gm = UsvGpsErrorModel<double>;
using Bias = UsvBiasModel<double>;
/// The same model, predicted with the joint sigma points of all ten states.
struct JointGm : Gm {
  static constexpr int kLinearTail = 0;
};

NoiseDensities<double> noise() { return NoiseDensities<double>{2e-4, 2e-6, 1e-5, 1e-10, 1.25, 90.0}; }

Gm::State start_state() {
  Gm::State x = Gm::State::Zero();
  x.head<8>() << 120, -45, 1.5, -0.7, 2.9, 0.01, -0.02, 1e-4;
  x.tail<2>() << 0.7, -0.4;
  return x;
}
Gm::StateCov start_cov() {
  Gm::StateCov P = Gm::StateCov::Identity() * 1e-4;
  P.diagonal().head<5>() << 2, 3, 0.04, 0.05, 0.004;
  P(Gm::GE, Gm::GE) = P(Gm::GN, Gm::GN) = 1.5;
  P(Gm::PX, Gm::GE) = P(Gm::GE, Gm::PX) = -0.9;  // a fix couples position and its error
  P(Gm::PY, Gm::GN) = P(Gm::GN, Gm::PY) = -1.1;
  P(Gm::THETA, Gm::GE) = P(Gm::GE, Gm::THETA) = 0.01;
  return P;
}
Gm::Input input(double dt) {
  Gm::Input u{0.3, 0.2, 0.05};
  u.gps_error_decay = std::exp(-dt / noise().gps_error_tau_s);
  return u;
}
}  // namespace

TEST(UkfMarginal, UncorrelatedTailLeavesTheHeadTheEightStateUkf) {
  Ukf<Gm> gm;
  Ukf<Bias> bias;
  Gm::StateCov P = start_cov();
  P.block<8, 2>(0, 8).setZero();
  P.block<2, 8>(8, 0).setZero();
  ASSERT_EQ(gm.reset(start_state(), P), FilterStatus::ok);
  ASSERT_EQ(bias.reset(start_state().head<8>(), P.topLeftCorner<8, 8>()), FilterStatus::ok);
  const double dt = 0.02;
  for (int k = 0; k < 200; ++k) {
    ASSERT_EQ(gm.predict(dt, input(dt), Gm::process_noise(dt, noise())), FilterStatus::ok);
    ASSERT_EQ(bias.predict(dt, input(dt), Bias::process_noise(dt, noise())), FilterStatus::ok);
  }
  EXPECT_LT((gm.state().head<8>() - bias.state()).cwiseAbs().maxCoeff(), 1e-10);
  const double head_diff = (gm.covariance().topLeftCorner<8, 8>() - bias.covariance()).cwiseAbs().maxCoeff();
  EXPECT_LT(head_diff, 1e-12);
  // the tail alone: exact Gauss-Markov propagation, no coupling appears
  const double phi = std::pow(input(dt).gps_error_decay, 200), s2 = 1.25 * 1.25;
  EXPECT_NEAR(gm.state()[Gm::GE], 0.7 * phi, 1e-12);
  EXPECT_NEAR(gm.covariance()(Gm::GE, Gm::GE), phi * phi * 1.5 + s2 * (1 - phi * phi), 1e-12);
  const double cross = gm.covariance().block<8, 2>(0, 8).cwiseAbs().maxCoeff();
  EXPECT_LT(cross, 1e-15);
}

TEST(UkfMarginal, AgreesWithTheJointUkfWhenCorrelated) {
  Ukf<Gm> marginal;
  Ukf<JointGm> joint;
  ASSERT_EQ(marginal.reset(start_state(), start_cov()), FilterStatus::ok);
  ASSERT_EQ(joint.reset(start_state(), start_cov()), FilterStatus::ok);
  const double dt = 0.02;
  for (int k = 0; k < 250; ++k) {  // 5 s of a turning, accelerating boat
    ASSERT_EQ(marginal.predict(dt, input(dt), Gm::process_noise(dt, noise())), FilterStatus::ok);
    ASSERT_EQ(joint.predict(dt, input(dt), Gm::process_noise(dt, noise())), FilterStatus::ok);
  }
  const Gm::StateCov& Pm = marginal.covariance();
  const Gm::StateCov& Pj = joint.covariance();
  EXPECT_LT((marginal.state() - joint.state()).cwiseAbs().maxCoeff(), 2e-3);
  // the head-tail covariance (what the marginalisation approximates): within 1 % of its size
  const double cross_diff = (Pm.block<8, 2>(0, 8) - Pj.block<8, 2>(0, 8)).cwiseAbs().maxCoeff();
  const double cross_size = Pj.block<8, 2>(0, 8).cwiseAbs().maxCoeff();
  EXPECT_LT(cross_diff, 0.01 * cross_size);
  const double tail_diff = (Pm.bottomRightCorner<2, 2>() - Pj.bottomRightCorner<2, 2>()).cwiseAbs().maxCoeff();
  EXPECT_LT(tail_diff, 1e-12);
  EXPECT_LT((Pm - Pj).cwiseAbs().maxCoeff(), 0.01 * Pj.cwiseAbs().maxCoeff());
}

TEST(UkfMarginal, GpsUpdateThenTenMinutesOfPredictionKeepPPositiveDefinite) {
  Ukf<Gm> f;
  ASSERT_EQ(f.reset(start_state(), start_cov()), FilterStatus::ok);
  using Meas = GpsPositionWithError<double, Gm>;
  const auto r = f.update<Meas>(Meas::h(f.state()) + Eigen::Vector2d(0.5, -0.3), Eigen::Matrix2d::Identity());
  ASSERT_EQ(r.status, FilterStatus::ok);
  const double dt = 0.02;
  for (int k = 0; k < 30000; ++k) ASSERT_EQ(f.predict(dt, input(dt), Gm::process_noise(dt, noise())), FilterStatus::ok) << k;
  const Gm::StateCov& P = f.covariance();
  EXPECT_TRUE(P.isApprox(P.transpose(), 0.0));
  EXPECT_GT(test::min_eigenvalue_of(P), 0.0);
  EXPECT_NEAR(P(Gm::GE, Gm::GE), 1.25 * 1.25, 1e-3);  // the error state forgets: back to its prior
}

#pragma once
// The typed suite of Ekf<UsvModel<Scalar>>, instantiated for double in test_ekf.cpp and for float in
// test_ekf_float.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "filter/test_ukf_util.hpp"
#include "usv_fusion/filter/ekf.hpp"
#include "usv_fusion/filter/ukf.hpp"
#include "usv_fusion/models/measurements.hpp"
#include "usv_fusion/models/usv_model.hpp"

namespace {
using namespace usv_fusion;
using usv_fusion::test::is_spd;
using usv_fusion::test::sample_cov;
using usv_fusion::test::sample_state;

template <typename T> class EkfTyped : public ::testing::Test {};
TYPED_TEST_SUITE_P(EkfTyped);
template <typename S> S tol() { return std::is_same<S, float>::value ? S(2e-4) : S(1e-11); }

template <class Meas, typename S>
void expect_same_update(const typename Meas::Vector& z, const typename Meas::Cov& R) {
  Ekf<UsvModel<S>> e;
  Ukf<UsvModel<S>> u;
  ASSERT_EQ(e.reset(sample_state<S>(), sample_cov<S>()), FilterStatus::ok);
  ASSERT_EQ(u.reset(sample_state<S>(), sample_cov<S>()), FilterStatus::ok);
  const auto re = e.template update<Meas>(z, R);
  const auto ru = u.template update_sigma<Meas>(z, R);
  ASSERT_EQ(re.status, FilterStatus::ok);
  ASSERT_EQ(ru.status, FilterStatus::ok);
  EXPECT_LT(UsvModel<S>::residual(e.state(), u.state()).cwiseAbs().maxCoeff(), tol<S>() * 200);
  EXPECT_LT((e.covariance() - u.covariance()).cwiseAbs().maxCoeff(), tol<S>() * 10);
  EXPECT_NEAR(double(re.nis), double(ru.nis), 1e3 * double(tol<S>()) * (1 + double(ru.nis)));
}

TYPED_TEST_P(EkfTyped, LinearUpdatesEqualTheUkf) {
  using S = TypeParam;
  const auto x = sample_state<S>();
  expect_same_update<GpsPosition<S>, S>(typename GpsPosition<S>::Vector(x[0] + 2, x[1] - 1),
                                        GpsPosition<S>::Cov::Identity() * S(4));
  expect_same_update<CompassYaw<S>, S>(CompassYaw<S>::Vector::Constant(S(-3.12)),  // across the wrap
                                       CompassYaw<S>::Cov::Constant(S(0.001)));
  expect_same_update<GpsPositionYaw<S>, S>(typename GpsPositionYaw<S>::Vector(x[0] + 2, x[1] - 1, S(-3.12)),
                                           GpsPositionYaw<S>::Cov::Identity() * S(0.5));
  expect_same_update<GpsVelocityEnu<S>, S>(typename GpsVelocityEnu<S>::Vector(x[2] + S(0.2), x[3]),
                                           GpsVelocityEnu<S>::Cov::Identity() * S(0.04));
}

TYPED_TEST_P(EkfTyped, PredictEqualsUkfForLinearMotionAndIsCloseInATurn) {
  using S = TypeParam;
  using Model = UsvModel<S>;
  const S dt = S(0.02);
  const auto Q = Model::process_noise(dt, S(0.05), S(1e-4));
  Ekf<Model> e;
  Ukf<Model> u;
  ASSERT_EQ(e.reset(sample_state<S>(), sample_cov<S>()), FilterStatus::ok);
  ASSERT_EQ(u.reset(sample_state<S>(), sample_cov<S>()), FilterStatus::ok);
  ASSERT_EQ(e.predict(dt, typename Model::Input{}, Q), FilterStatus::ok);
  ASSERT_EQ(u.predict(dt, typename Model::Input{}, Q), FilterStatus::ok);
  EXPECT_LT((e.covariance() - u.covariance()).cwiseAbs().maxCoeff(), tol<S>() * 10);
  EXPECT_LT(Model::residual(e.state(), u.state()).cwiseAbs().maxCoeff(), tol<S>() * 200);
  // one second of turning and accelerating: the two differ only by second-order terms
  for (int k = 0; k < 50; ++k) {
    const typename Model::Input in{S(0.5), S(0.3), S(0.3)};
    ASSERT_EQ(e.predict(dt, in, Q), FilterStatus::ok);
    ASSERT_EQ(u.predict(dt, in, Q), FilterStatus::ok);
  }
  EXPECT_LT(Model::residual(e.state(), u.state()).cwiseAbs().maxCoeff(), S(1e-3));
  EXPECT_LT((e.covariance() - u.covariance()).cwiseAbs().maxCoeff(), S(1e-3) * e.covariance().cwiseAbs().maxCoeff());
}

TYPED_TEST_P(EkfTyped, CovarianceStaysSpdThroughTenMinuteOutage) {
  using S = TypeParam;
  Ekf<UsvModel<S>> f;
  ASSERT_EQ(f.reset(sample_state<S>(), sample_cov<S>()), FilterStatus::ok);
  int bad_P = 0;
  EXPECT_EQ(usv_fusion::test::outage_run(f, 600.0, 0.05, 1e-4, &bad_P), 0);
  EXPECT_EQ(bad_P, 0);
  EXPECT_TRUE(is_spd(f.covariance()));
}

TYPED_TEST_P(EkfTyped, GateAndFaultsLeaveStateUnchanged) {
  using S = TypeParam;
  using Model = UsvModel<S>;
  const auto x = sample_state<S>();
  const auto P = sample_cov<S>();
  Ekf<Model> f;
  ASSERT_EQ(f.reset(x, P), FilterStatus::ok);
  const auto R = GpsPosition<S>::Cov::Identity() * S(6.25);
  const auto r = f.template update<GpsPosition<S>>(typename GpsPosition<S>::Vector(x[0] + 60, x[1]), R, S(13.8));
  EXPECT_EQ(r.status, FilterStatus::rejected);
  EXPECT_GT(r.nis, S(13.8));
  const S nan = std::numeric_limits<S>::quiet_NaN();
  EXPECT_EQ(f.template update<GpsPosition<S>>(typename GpsPosition<S>::Vector(nan, 0), R).status,
            FilterStatus::fault_non_finite);
  EXPECT_EQ(f.template update<GpsPosition<S>>(typename GpsPosition<S>::Vector(x[0], x[1]), R * S(-10)).status,
            FilterStatus::fault_not_pd);
  EXPECT_EQ(f.predict(S(-1), typename Model::Input{}, Model::process_noise(S(0.02), S(1), S(1))), FilterStatus::bad_input);
  EXPECT_EQ(f.predict(nan, typename Model::Input{}, Model::process_noise(S(0.02), S(1), S(1))),
            FilterStatus::fault_non_finite);
  EXPECT_TRUE((f.state().array() == x.array()).all());
  EXPECT_TRUE((f.covariance().array() == P.array()).all());
  auto Pbad = P;
  Pbad(2, 2) = S(-1);
  EXPECT_EQ(f.reset(x, Pbad), FilterStatus::fault_not_pd);
  EXPECT_EQ(f.predict(S(0.02), typename Model::Input{}, Model::process_noise(S(0.02), S(1), S(1))),
            FilterStatus::fault_not_pd);
}

REGISTER_TYPED_TEST_SUITE_P(EkfTyped, LinearUpdatesEqualTheUkf, PredictEqualsUkfForLinearMotionAndIsCloseInATurn, CovarianceStaysSpdThroughTenMinuteOutage, GateAndFaultsLeaveStateUnchanged);

}  // namespace

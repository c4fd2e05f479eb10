#pragma once
// The typed suite of Ukf<UsvModel<Scalar>>, instantiated for double in test_ukf.cpp and for float
// in test_ukf_float.cpp (one program per scalar: each compiles in half the time): SPD through a
// 10-minute outage, the linear fast path equals the sigma-point path, angle-aware means, gating and
// faults (state unchanged).
#include <gtest/gtest.h>

#include <Eigen/LU>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "filter/test_ukf_util.hpp"
#include "usv_fusion/filter/ukf.hpp"
#include "usv_fusion/models/measurements.hpp"
#include "usv_fusion/models/usv_model.hpp"

namespace {
using namespace usv_fusion;
using usv_fusion::test::is_spd;
using usv_fusion::test::sample_cov;
using usv_fusion::test::sample_state;

template <typename T> class UkfTyped : public ::testing::Test {};
TYPED_TEST_SUITE_P(UkfTyped);

template <typename S> S tol() { return std::is_same<S, float>::value ? S(2e-4) : S(1e-11); }

// Must show: P stays SPD through a 10-minute predict-only run (a GPS outage), no NaN.
TYPED_TEST_P(UkfTyped, CovarianceStaysSpdThroughTenMinuteOutage) {
  using S = TypeParam;
  using Model = UsvModel<S>;
  struct Tuning { double q, qg; };
  // the last tuning drives sigma_theta to 140 deg: past the ~80 deg the wrapped mean handles
  // with alpha = 1 (sigma_points.hpp), so only SPD and finiteness are required there
  for (const Tuning tu : {Tuning{0.05, 1e-4}, Tuning{1.0, 1e-3}, Tuning{1e-4, 1e-7}, Tuning{1.0, 1e-2}}) {
    Ukf<Model> f;
    ASSERT_EQ(f.reset(sample_state<S>(), sample_cov<S>()), FilterStatus::ok);
    int bad_P = 0;
    const int not_ok = usv_fusion::test::outage_run(f, 600.0, tu.q, tu.qg, &bad_P);
    EXPECT_EQ(not_ok, 0) << "q=" << tu.q;
    EXPECT_EQ(bad_P, 0) << "q=" << tu.q;
    EXPECT_TRUE(is_spd(f.covariance()));
    // The heading is a random walk independent of the rest: its variance is exactly
    // P0 + qg T (checks that the accumulation over 30000 steps stays accurate).
    const double expect_thth = double(sample_cov<S>()(4, 4)) + tu.qg * 600.0;
    if (std::sqrt(expect_thth) < deg2rad(80.0)) {
      EXPECT_NEAR(double(f.covariance()(4, 4)), expect_thth, (std::is_same<S, float>::value ? 2e-3 : 1e-9) * expect_thth);
    }
    // the position uncertainty grew at least by the white-acceleration term q T^3 / 3
    EXPECT_GT(double(f.covariance()(0, 0)), tu.q * 600.0 * 600.0 * 600.0 / 3.0 * 0.99);
  }
}

// With zero input the model is linear: the UKF predict must give exactly F P F' + Q.
TYPED_TEST_P(UkfTyped, PredictIsExactForLinearMotion) {
  using S = TypeParam;
  using Model = UsvModel<S>;
  Ukf<Model> f;
  const auto x0 = sample_state<S>(S(0.3));
  const auto P0 = sample_cov<S>();
  ASSERT_EQ(f.reset(x0, P0), FilterStatus::ok);
  const S dt = S(0.1);
  const auto Q = Model::process_noise(dt, S(0.1), S(1e-3));
  ASSERT_EQ(f.predict(dt, typename Model::Input{}, Q), FilterStatus::ok);
  const auto F = Model::jacobian(x0, typename Model::Input{}, dt);
  const typename Model::StateCov P = F * P0 * F.transpose() + Q;
  EXPECT_LT((f.covariance() - P).cwiseAbs().maxCoeff(), tol<S>() * 10);
  EXPECT_LT((f.state() - Model::f(x0, typename Model::Input{}, dt)).cwiseAbs().maxCoeff(), tol<S>() * 200);
}

// A linear measurement takes an exact fast path (docs/design.md, The filter's numerics): prove it equal.
template <class Meas, typename S>
void expect_fast_path_equals_sigma_path(const typename Meas::Vector& z, const typename Meas::Cov& R,
                                        const typename UsvModel<S>::State& x, const typename UsvModel<S>::StateCov& P) {
  Ukf<UsvModel<S>> a, b;
  ASSERT_EQ(a.reset(x, P), FilterStatus::ok);
  ASSERT_EQ(b.reset(x, P), FilterStatus::ok);
  const auto ra = a.template update_linear<Meas>(z, R);
  const auto rb = b.template update_sigma<Meas>(z, R);
  ASSERT_EQ(ra.status, FilterStatus::ok);
  ASSERT_EQ(rb.status, FilterStatus::ok);
  const S t = tol<S>();
  const S scale = S(1) + x.cwiseAbs().maxCoeff();
  EXPECT_LT(UsvModel<S>::residual(a.state(), b.state()).cwiseAbs().maxCoeff(), t * scale);
  EXPECT_LT((a.covariance() - b.covariance()).cwiseAbs().maxCoeff(), t);
  EXPECT_LT((ra.S - rb.S).cwiseAbs().maxCoeff(), t * (S(1) + rb.S.cwiseAbs().maxCoeff()));
  EXPECT_LT((ra.innovation - rb.innovation).cwiseAbs().maxCoeff(), t * scale);
  EXPECT_NEAR(double(ra.nis), double(rb.nis), double(t) * (1.0 + double(rb.nis)) * 10);
  // and update<> dispatches to the fast path
  Ukf<UsvModel<S>> c;
  ASSERT_EQ(c.reset(x, P), FilterStatus::ok);
  const auto rc = c.template update<Meas>(z, R);
  EXPECT_EQ(rc.nis, ra.nis);
  EXPECT_TRUE((c.state().array() == a.state().array()).all());
}

TYPED_TEST_P(UkfTyped, LinearFastPathEqualsSigmaPointPath) {
  using S = TypeParam;
  std::mt19937 rng(7);
  std::normal_distribution<double> n01;
  for (int trial = 0; trial < 50; ++trial) {
    // random heading (including right at the wrap) and random SPD covariance
    const S th = trial % 5 == 0 ? kPi<S> - S(1e-3) : S(wrap_pi(3.3 * n01(rng)));
    auto x = sample_state<S>(th);
    x[0] += S(10 * n01(rng));
    typename UsvModel<S>::StateCov A;
    for (int i = 0; i < 25; ++i) A.data()[i] = S(0.3 * n01(rng));
    typename UsvModel<S>::StateCov P = A * A.transpose() / S(5) + sample_cov<S>();
    P(4, 4) += S(0.002);
    P(4, 0) = P(0, 4) = S(0.01);
    const typename GpsPosition<S>::Vector zp(x[0] + S(2 * n01(rng)), x[1] + S(2 * n01(rng)));
    typename GpsPosition<S>::Cov Rp;
    Rp << S(4), S(0.5), S(0.5), S(6);
    expect_fast_path_equals_sigma_path<GpsPosition<S>, S>(zp, Rp, x, P);
    // a compass reading on the other side of +-180 deg
    const typename CompassYaw<S>::Vector zc = CompassYaw<S>::Vector::Constant(wrap_pi(th + S(0.05 * n01(rng))));
    expect_fast_path_equals_sigma_path<CompassYaw<S>, S>(zc, CompassYaw<S>::Cov::Constant(S(0.001)), x, P);
    const typename GpsPositionYaw<S>::Vector z3(zp[0], zp[1], zc[0]);
    typename GpsPositionYaw<S>::Cov R3 = GpsPositionYaw<S>::Cov::Zero();
    R3.template topLeftCorner<2, 2>() = Rp;
    R3(2, 2) = S(0.001);
    expect_fast_path_equals_sigma_path<GpsPositionYaw<S>, S>(z3, R3, x, P);
    const typename GpsVelocityEnu<S>::Vector zv(x[2] + S(0.2 * n01(rng)), x[3] + S(0.2 * n01(rng)));
    expect_fast_path_equals_sigma_path<GpsVelocityEnu<S>, S>(zv, GpsVelocityEnu<S>::Cov::Identity() * S(0.04), x, P);
  }
}

// docs/design.md, The filter's numerics: sigma points straddling +-180 deg must average to ~180 deg, not 0.
TYPED_TEST_P(UkfTyped, HeadingMeanAcrossTheWrap) {
  using S = TypeParam;
  using Model = UsvModel<S>;
  for (const S alpha : {S(1), S(0.1), S(1e-3)}) {
    Ukf<Model> f(UkfParams<S>{alpha, S(2), S(0)});
    auto P = sample_cov<S>();
    P(4, 4) = deg2rad(S(20)) * deg2rad(S(20));  // sigma points clearly on both sides
    ASSERT_EQ(f.reset(sample_state<S>(kPi<S>), P), FilterStatus::ok);
    // turn left at 0.5 rad/s for 0.1 s: heading pi + 0.05 -> wraps to -pi + 0.05
    ASSERT_EQ(f.predict(S(0.1), typename Model::Input{S(0), S(0), S(0.5)}, Model::process_noise(S(0.1), S(0.01), S(1e-4))),
              FilterStatus::ok);
    EXPECT_NEAR(double(f.state()[4]), -double(kPi<S>) + 0.05, 1e-4);
    EXPECT_NEAR(double(f.covariance()(4, 4)), double(P(4, 4)) + 1e-5, 1e-3 * double(P(4, 4)));
    // a compass reading of 179 deg (yaw) pulls the heading back across the wrap, not through 0
    const auto r = f.template update<CompassYaw<S>>(CompassYaw<S>::Vector::Constant(deg2rad(S(179))),
                                                    CompassYaw<S>::Cov::Constant(deg2rad(S(1)) * deg2rad(S(1))));
    ASSERT_EQ(r.status, FilterStatus::ok);
    EXPECT_NEAR(double(r.innovation[0]), wrap_pi(deg2rad(179.0) - (-M_PI + 0.05)), 1e-4);  // about -3.9 deg
    EXPECT_GT(std::abs(double(f.state()[4])), deg2rad(178.0));
  }
}

TYPED_TEST_P(UkfTyped, GateRejectsAndLeavesStateUnchanged) {
  using S = TypeParam;
  using Model = UsvModel<S>;
  Ukf<Model> f;
  const auto x = sample_state<S>();
  const auto P = sample_cov<S>();
  ASSERT_EQ(f.reset(x, P), FilterStatus::ok);
  const typename GpsPosition<S>::Vector z(x[0] + S(60), x[1]);  // a 60 m jump
  const typename GpsPosition<S>::Cov R = GpsPosition<S>::Cov::Identity() * S(6.25);
  const S gate = S(13.8155);  // chi-square 2 dof, p = 0.999
  const auto r = f.template update<GpsPosition<S>>(z, R, gate);
  EXPECT_EQ(r.status, FilterStatus::rejected);
  EXPECT_TRUE((f.state().array() == x.array()).all());
  EXPECT_TRUE((f.covariance().array() == P.array()).all());
  // nis is y' S^-1 y with S = H P H' + R
  const typename GpsPosition<S>::Cov S_ = P.template topLeftCorner<2, 2>() + R;
  const S nis = (z - x.template head<2>()).dot(S_.inverse() * (z - x.template head<2>()));
  EXPECT_NEAR(double(r.nis), double(nis), 1e-4 * double(nis));
  EXPECT_GT(r.nis, gate);
  // the same measurement with no gate is accepted and moves the state
  const auto r2 = f.template update<GpsPosition<S>>(z, R);
  EXPECT_EQ(r2.status, FilterStatus::ok);
  EXPECT_GT(double(f.state()[0]), double(x[0]) + 1.0);
}

TYPED_TEST_P(UkfTyped, FaultsReturnStatusAndLeaveStateUnchanged) {
  using S = TypeParam;
  using Model = UsvModel<S>;
  const S nan = std::numeric_limits<S>::quiet_NaN();
  const S inf = std::numeric_limits<S>::infinity();
  const auto x = sample_state<S>();
  const auto P = sample_cov<S>();
  const auto Q = Model::process_noise(S(0.02), S(0.05), S(1e-4));
  Ukf<Model> f;
  ASSERT_EQ(f.reset(x, P), FilterStatus::ok);
  auto unchanged = [&] {
    return (f.state().array() == x.array()).all() && (f.covariance().array() == P.array()).all();
  };
  EXPECT_EQ(f.predict(nan, typename Model::Input{}, Q), FilterStatus::fault_non_finite);
  EXPECT_EQ(f.predict(S(0.02), typename Model::Input{inf, 0, 0}, Q), FilterStatus::fault_non_finite);
  auto Qbad = Q;
  Qbad(1, 1) = nan;
  EXPECT_EQ(f.predict(S(0.02), typename Model::Input{}, Qbad), FilterStatus::fault_non_finite);
  EXPECT_EQ(f.predict(S(-0.02), typename Model::Input{}, Q), FilterStatus::bad_input);
  // a Q that makes P- indefinite
  auto Qneg = Q;
  Qneg(0, 0) = S(-1000);
  EXPECT_EQ(f.predict(S(0.02), typename Model::Input{}, Qneg), FilterStatus::fault_not_pd);
  EXPECT_TRUE(unchanged());

  const typename GpsPosition<S>::Cov R = GpsPosition<S>::Cov::Identity();
  auto r = f.template update<GpsPosition<S>>(typename GpsPosition<S>::Vector(nan, S(0)), R);
  EXPECT_EQ(r.status, FilterStatus::fault_non_finite);
  r = f.template update_sigma<GpsPosition<S>>(typename GpsPosition<S>::Vector(S(1), S(0)), R * inf);
  EXPECT_EQ(r.status, FilterStatus::fault_non_finite);
  // an R that makes S indefinite, on both paths
  r = f.template update<GpsPosition<S>>(typename GpsPosition<S>::Vector(S(1), S(0)), R * S(-100));
  EXPECT_EQ(r.status, FilterStatus::fault_not_pd);
  r = f.template update_sigma<GpsPosition<S>>(typename GpsPosition<S>::Vector(S(1), S(0)), R * S(-100));
  EXPECT_EQ(r.status, FilterStatus::fault_not_pd);
  // an R that leaves S PD but makes the new P indefinite (negative measurement variance)
  const auto rc = f.template update<CompassYaw<S>>(CompassYaw<S>::Vector::Constant(x[4]),
                                                   CompassYaw<S>::Cov::Constant(-P(4, 4) * S(0.5)));
  EXPECT_EQ(rc.status, FilterStatus::fault_not_pd);
  EXPECT_TRUE(unchanged());

  // an indefinite P at reset: reported, and every later step faults until a good reset
  auto Pbad = P;
  Pbad(0, 0) = S(-1);
  EXPECT_EQ(f.reset(x, Pbad), FilterStatus::fault_not_pd);
  EXPECT_EQ(f.predict(S(0.02), typename Model::Input{}, Q), FilterStatus::fault_not_pd);
  EXPECT_EQ(f.template update<GpsPosition<S>>(typename GpsPosition<S>::Vector(S(1), S(0)), R).status,
            FilterStatus::fault_not_pd);
  EXPECT_TRUE(f.state().allFinite());
  Pbad(0, 0) = nan;
  EXPECT_EQ(f.reset(x, Pbad), FilterStatus::fault_non_finite);
  EXPECT_EQ(f.reset(x, P), FilterStatus::ok);
  EXPECT_EQ(f.predict(S(0.02), typename Model::Input{}, Q), FilterStatus::ok);
}

TYPED_TEST_P(UkfTyped, ResetSymmetrises) {
  using S = TypeParam;
  Ukf<UsvModel<S>> f;
  auto P = sample_cov<S>();
  P(0, 1) += S(0.01);  // slightly asymmetric input
  ASSERT_EQ(f.reset(sample_state<S>(), P), FilterStatus::ok);
  EXPECT_TRUE(is_spd(f.covariance()));
  EXPECT_NEAR(double(f.covariance()(0, 1)), double(sample_cov<S>()(0, 1)) + 0.005, 1e-6);
}

// A filtered run with every sensor: converges, stays consistent in size, no NaN.
TYPED_TEST_P(UkfTyped, FilteredRunTracksTruth) {
  using S = TypeParam;
  using Model = UsvModel<S>;
  std::mt19937 rng(11);
  std::normal_distribution<double> n01;
  typename Model::State truth;
  truth << 0, 0, 2, 0, S(3.0);
  Ukf<Model> f;
  typename Model::StateCov P0 = Model::StateCov::Zero();
  P0.diagonal() << 25, 25, 4, 4, S(0.1);
  typename Model::State x0 = truth;
  x0[0] += 4;
  x0[4] = wrap_pi(x0[4] + S(0.2));
  ASSERT_EQ(f.reset(x0, P0), FilterStatus::ok);
  const S dt = S(0.02);
  const auto Q = Model::process_noise(dt, S(0.05), S(1e-4));
  double worst_tail = 0;
  for (int k = 0; k < 50 * 120; ++k) {
    const S w = S(0.3 * std::sin(k * 0.001));
    const typename Model::Input u{S(0.05), w * S(2), w};
    truth = Model::f(truth, u, dt);
    ASSERT_EQ(f.predict(dt, typename Model::Input{u.ax + S(0.02 * n01(rng)), u.ay + S(0.02 * n01(rng)), w}, Q),
              FilterStatus::ok);
    if (k % 5 == 0) {
      ASSERT_EQ(f.template update<CompassYaw<S>>(
                     CompassYaw<S>::Vector::Constant(wrap_pi(truth[4] + S(0.03 * n01(rng)))),
                     CompassYaw<S>::Cov::Constant(S(0.0009)), S(15)).status, FilterStatus::ok);
    }
    if (k % 50 == 0) {
      ASSERT_EQ(f.template update<GpsPosition<S>>(
                     typename GpsPosition<S>::Vector(truth[0] + S(2.5 * n01(rng)), truth[1] + S(2.5 * n01(rng))),
                     GpsPosition<S>::Cov::Identity() * S(6.25), S(20)).status, FilterStatus::ok);
    }
    ASSERT_TRUE(f.state().allFinite());
    if (k > 50 * 60) worst_tail = std::max(worst_tail, double((f.state() - truth).template head<2>().norm()));
  }
  EXPECT_LT(worst_tail, 5.0);
  EXPECT_LT(std::abs(double(wrap_pi(f.state()[4] - truth[4]))), 0.05);
  EXPECT_TRUE(is_spd(f.covariance()));
}

REGISTER_TYPED_TEST_SUITE_P(UkfTyped, CovarianceStaysSpdThroughTenMinuteOutage, PredictIsExactForLinearMotion, LinearFastPathEqualsSigmaPointPath, HeadingMeanAcrossTheWrap, GateRejectsAndLeavesStateUnchanged, FaultsReturnStatusAndLeaveStateUnchanged, ResetSymmetrises, FilteredRunTracksTruth);

}  // namespace

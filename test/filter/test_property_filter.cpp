// Property test of the UKF: under any sequence of valid inputs -- random initial state
// and SPD covariance, random time steps, IMU inputs and process noise, GPS position, compass and
// GPS velocity updates with random R, through the linear fast path and the sigma-point path --
// every step succeeds and P stays symmetric positive definite, with a finite state. For the
// product's 8-state model and the paper's 5-state model in double, and the 5-state model in float.
// Three filters' worth of fixed-size Eigen at -O3 takes long to compile and gains nothing here.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC optimize("O1")
#endif
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "support/property.hpp"
#include "support/spd.hpp"
#include "usv_fusion/filter/ukf.hpp"
#include "usv_fusion/models/measurements.hpp"
#include "usv_fusion/models/usv_bias_model.hpp"
#include "usv_fusion/models/usv_model.hpp"

using namespace usv_fusion;
using usv_fusion::testing::chance;
using usv_fusion::testing::for_all;
using usv_fusion::testing::uniform;
using usv_fusion::testing::uniform_int;

namespace {


template <class Model> void check_spd(const Ukf<Model>& f, int step) {
  using S = typename Model::Scalar;
  const auto& P = f.covariance();
  ASSERT_TRUE(f.state().allFinite()) << "step " << step;
  ASSERT_TRUE(P.allFinite()) << "step " << step;
  ASSERT_EQ((P - P.transpose()).cwiseAbs().maxCoeff(), S(0)) << "step " << step;  // symmetrised exactly
  ASSERT_GT(test::min_eigenvalue_of(P), 0.0) << "step " << step << "\nP =\n" << P;
  Eigen::LLT<typename Model::StateCov> llt(P);
  ASSERT_EQ(llt.info(), Eigen::Success) << "step " << step;
}

template <class Model> void run_property(int cases, int steps) {
  using S = typename Model::Scalar;
  using State = typename Model::State;
  constexpr int N = Model::kStateDim;
  for_all(cases, [steps](std::mt19937_64& rng) {
    Ukf<Model> f;
    State x;
    for (int i = 0; i < N; ++i) x[i] = S(uniform(rng, -1.0, 1.0));
    x[Model::PX] = S(uniform(rng, -5000.0, 5000.0));
    x[Model::PY] = S(uniform(rng, -5000.0, 5000.0));
    x[Model::VX] = S(uniform(rng, -10.0, 10.0));
    x[Model::VY] = S(uniform(rng, -10.0, 10.0));
    x[Model::THETA] = S(uniform(rng, -M_PI, M_PI));
    // A random SPD covariance: diagonal spread over decades, random correlations.
    Eigen::Matrix<double, N, N> B = Eigen::Matrix<double, N, N>::Zero();
    for (int r = 0; r < N; ++r)
      for (int c = 0; c <= r; ++c) B(r, c) = uniform(rng, -0.5, 0.5);
    for (int r = 0; r < N; ++r) B(r, r) = uniform(rng, 0.6, 1.0);
    // Standard deviations a navigation filter can meet: position 1 cm..30 m, velocity
    // 1 mm/s..5 m/s, heading 0.001..1 rad (an angle's spread beyond that is no longer Gaussian),
    // accelerometer bias 1e-4..0.5 m/s^2, yaw-rate bias 1e-5..0.05 rad/s.
    Eigen::Matrix<double, N, 1> sd;
    for (int i = 0; i < N; ++i) {
      static constexpr double kLo[] = {-2, -2, -3, -3, -3, -4, -4, -5}, kHi[] = {1.5, 1.5, 0.7, 0.7, 0, -0.3, -0.3, -1.3};
      sd[i] = std::pow(10.0, uniform(rng, kLo[i], kHi[i]));
    }
    const Eigen::Matrix<double, N, N> P0 = sd.asDiagonal() * (B * B.transpose()) * sd.asDiagonal();
    ASSERT_EQ(f.reset(x, P0.template cast<S>()), FilterStatus::ok);
    NoiseDensities<S> q;
    q.accel_psd = S(std::pow(10.0, uniform(rng, -4.0, 0.0)));
    q.yaw_rate_psd = S(std::pow(10.0, uniform(rng, -6.0, -2.0)));
    q.accel_bias_psd = S(std::pow(10.0, uniform(rng, -8.0, -4.0)));
    q.yaw_rate_bias_psd = S(std::pow(10.0, uniform(rng, -10.0, -6.0)));
    for (int k = 0; k < steps; ++k) {
      FilterStatus st = FilterStatus::ok;
      const int what = uniform_int(rng, 0, 9);
      if (what < 5) {  // predict, at IMU rate mostly, sometimes across a gap
        const S dt = S(chance(rng, 0.05) ? uniform(rng, 0.1, 2.0) : uniform(rng, 0.001, 0.05));
        ImuInput<S> u{S(uniform(rng, -3.0, 3.0)), S(uniform(rng, -3.0, 3.0)), S(uniform(rng, -1.0, 1.0)),
                      chance(rng, 0.95)};
        st = f.predict(dt, u, Model::process_noise(dt, q));
      } else if (what < 7) {  // GPS position
        const double s = std::pow(10.0, uniform(rng, -1.3, 1.0));
        typename GpsPosition<S, Model>::Vector z =
            f.state().template head<2>() + Eigen::Matrix<S, 2, 1>(S(uniform(rng, -3, 3) * s), S(uniform(rng, -3, 3) * s));
        const typename GpsPosition<S, Model>::Cov R = (Eigen::Matrix<S, 2, 1>(S(s * s), S(s * s * uniform(rng, 0.5, 2.0)))).asDiagonal();
        st = chance(rng, 0.5) ? f.template update<GpsPosition<S, Model>>(z, R).status
                              : f.template update_sigma<GpsPosition<S, Model>>(z, R).status;
      } else if (what < 9) {  // compass, anywhere on the circle (wrapped residual)
        const double s = std::pow(10.0, uniform(rng, -3.0, -0.8));
        typename CompassYaw<S, Model>::Vector z(S(chance(rng, 0.1) ? uniform(rng, -M_PI, M_PI)
                                                                   : wrap_pi(double(f.state()[Model::THETA]) + uniform(rng, -3, 3) * s)));
        const typename CompassYaw<S, Model>::Cov R(S(s * s));
        st = chance(rng, 0.5) ? f.template update<CompassYaw<S, Model>>(z, R).status
                              : f.template update_sigma<CompassYaw<S, Model>>(z, R).status;
      } else {  // GPS velocity
        const double s = std::pow(10.0, uniform(rng, -2.0, 0.0));
        typename GpsVelocityEnu<S, Model>::Vector z(S(uniform(rng, -10, 10)), S(uniform(rng, -10, 10)));
        const typename GpsVelocityEnu<S, Model>::Cov R = Eigen::Matrix<S, 2, 2>::Identity() * S(s * s);
        st = f.template update<GpsVelocityEnu<S, Model>>(z, R).status;
      }
      ASSERT_EQ(st, FilterStatus::ok) << "step " << k << " (kind " << what << ", status " << to_string(st)
                                      << ")\nx = " << f.state().transpose() << "\nP =\n" << f.covariance();
      check_spd(f, k);
    }
  });
}

}  // namespace

TEST(PropertyUkf, BiasModelKeepsPSymmetricPositiveDefinite) { run_property<UsvBiasModel<double>>(200, 400); }
TEST(PropertyUkf, PaperModelKeepsPSymmetricPositiveDefinite) { run_property<UsvModel<double>>(200, 400); }
TEST(PropertyUkf, PaperModelInFloatKeepsPSymmetricPositiveDefinite) { run_property<UsvModel<float>>(100, 400); }

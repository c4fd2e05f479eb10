// Sensor models: the noise statistics match their parameters; the RNG is portable.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "usv_fusion/sim/random.hpp"
#include "usv_fusion/sim/sensors.hpp"

#include "support/moments.hpp"

using namespace usv_fusion;
using namespace usv_fusion::sim;

namespace {

using usv_fusion::testing::Moments;

TruthState moving(double t, double heading_deg) {
  TruthState s;
  s.t = t;
  s.yaw_rad = heading_deg_to_yaw(heading_deg);
  s.speed_mps = 5.0;
  s.vel_en = 5.0 * Eigen::Vector2d(std::cos(s.yaw_rad), std::sin(s.yaw_rad));
  s.pos_en = Eigen::Vector2d(100.0, -200.0);
  s.yaw_rate_rps = 0.05;
  s.accel_left_mps2 = 0.25;
  s.accel_forward_mps2 = 0.1;
  return s;
}

}  // namespace

TEST(SimRandom, EngineIsTheStandardMt19937_64) {
  // The C++ standard fixes the 10000th output of a default-seeded mt19937_64.
  std::mt19937_64 e;
  e.discard(9999);
  EXPECT_EQ(e(), 9981545732273789042ULL);
}

TEST(SimRandom, NormalHasUnitMomentsAndIsDeterministic) {
  Rng a(42, RngStream::gps), b(42, RngStream::gps), c(42, RngStream::compass);
  Moments m;
  int same_as_other_stream = 0;
  for (int i = 0; i < 200000; ++i) {
    const double x = a.normal();
    ASSERT_EQ(x, b.normal());
    same_as_other_stream += (x == c.normal());
    m.add(x);
  }
  EXPECT_NEAR(m.mean(), 0.0, 0.01);   // 4.5 sigma of the mean
  EXPECT_NEAR(m.std(), 1.0, 0.006);   // 3.8 sigma of the sample std
  EXPECT_LT(same_as_other_stream, 5);
  Rng u(1);
  for (int i = 0; i < 10000; ++i) {
    const double x = u.uniform01();
    ASSERT_GE(x, 0.0);
    ASSERT_LT(x, 1.0);
  }
}

TEST(SimSensors, GpsWhiteNoiseMatchesSigmaTimesHdop) {
  GpsParams p;
  p.hdop = 1.4;
  GpsModel gps(p, 11);
  Moments e, n, ve, vn;
  for (int i = 0; i < 40000; ++i) {
    const GpsMeasurement m = gps.measure(moving(i, 30.0), 1.0);
    e.add(m.error_en.x());
    n.add(m.error_en.y());
    ve.add(m.vel_en.x() - moving(i, 30.0).vel_en.x());
    vn.add(m.vel_en.y() - moving(i, 30.0).vel_en.y());
  }
  const double s = p.sigma_per_axis_m * p.hdop;
  EXPECT_NEAR(e.std(), s, 0.02 * s);  // sample std of 40000: 0.35 % sd
  EXPECT_NEAR(n.std(), s, 0.02 * s);
  EXPECT_NEAR(e.mean(), 0.0, 4 * s / 200.0);
  EXPECT_NEAR(n.mean(), 0.0, 4 * s / 200.0);
  EXPECT_NEAR(ve.std(), p.sigma_velocity_mps, 0.02 * p.sigma_velocity_mps);
  EXPECT_NEAR(vn.std(), p.sigma_velocity_mps, 0.02 * p.sigma_velocity_mps);
}

TEST(SimSensors, GpsGaussMarkovComponentHasItsStdAndCorrelationTime) {
  GpsParams p;
  p.sigma_per_axis_m = 0.0;
  p.markov_sigma_m = 1.5;
  p.markov_tau_s = 30.0;
  GpsModel gps(p, 5);
  std::vector<double> x;
  x.reserve(200000);
  for (int i = 0; i < 200000; ++i) x.push_back(gps.measure(moving(i, 0.0), 1.0).error_en.x());
  Moments m;
  for (double v : x) m.add(v);
  // Effective sample size ~ N / (2 tau) = 3300: sample std within ~1.2 %; allow 6 %.
  EXPECT_NEAR(m.std(), 1.5, 0.09);
  double num = 0, den = 0;
  for (std::size_t i = 1; i < x.size(); ++i) { num += x[i] * x[i - 1]; den += x[i - 1] * x[i - 1]; }
  EXPECT_NEAR(num / den, std::exp(-1.0 / 30.0), 0.005);
}

TEST(SimSensors, CompassNoiseDeviationAndVariation) {
  CompassParams p;
  CompassModel c(p, 3);
  Moments err;
  for (int i = 0; i < 40000; ++i) {
    const double hdg = std::fmod(0.009 * i, 360.0);
    const CompassMeasurement m = c.measure(moving(i * 0.1, hdg));
    EXPECT_DOUBLE_EQ(m.variation_deg, -1.0);
    EXPECT_NEAR(m.deviation_deg, 0.5 * std::sin(deg2rad(hdg)) - 0.3 * std::cos(deg2rad(hdg)), 1e-12);
    err.add(std::remainder(m.true_heading_deg() - hdg, 360.0));  // true = mag + dev + var
  }
  EXPECT_NEAR(err.std(), p.sigma_deg, 0.02 * p.sigma_deg);
  EXPECT_NEAR(err.mean(), 0.0, 0.03);
}

TEST(SimSensors, ImuFrdFrameNoiseAndPerSeedBias) {
  ImuParams p;
  ImuModel imu(p, -1.0, 9);
  const TruthState s = moving(0.0, 45.0);
  Moments a[3], g[3];
  for (int i = 0; i < 40000; ++i) {
    const nmea::VnymrData d = imu.measure(s);
    for (int k = 0; k < 3; ++k) { a[k].add(d.accel_mps2[k]); g[k].add(d.gyro_rps[k]); }
    if (i == 0) {
      EXPECT_NEAR(d.yaw_deg, 46.0, 5.0);  // magnetic = true - variation(-1)
      const double horiz = std::hypot(d.mag_gauss[0], d.mag_gauss[1]);
      EXPECT_NEAR(horiz, p.mag_horizontal_gauss, 0.01);
      EXPECT_NEAR(d.mag_gauss[2], p.mag_down_gauss, 0.01);
    }
  }
  // Means: the ideal FRD values plus this seed's bias (f_z = -g, a_right = -a_left, r_down = -r_up).
  const Eigen::Vector3d f(s.accel_forward_mps2, -s.accel_left_mps2, -p.gravity_mps2);
  const Eigen::Vector3d w(0.0, 0.0, -s.yaw_rate_rps);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(a[k].mean(), f[k] + imu.accel_bias_frd()[k], 4 * p.accel_sigma_mps2 / 200.0) << k;
    EXPECT_NEAR(g[k].mean(), w[k] + imu.gyro_bias_frd()[k], 4 * p.gyro_sigma_rps / 200.0) << k;
    EXPECT_NEAR(a[k].std(), p.accel_sigma_mps2, 0.02 * p.accel_sigma_mps2) << k;
    EXPECT_NEAR(g[k].std(), p.gyro_sigma_rps, 0.02 * p.gyro_sigma_rps) << k;
  }
}

TEST(SimSensors, ImuBiasSpreadOverSeedsMatchesItsSigma) {
  ImuParams p;
  Moments ab, gb;
  for (std::uint64_t seed = 0; seed < 1000; ++seed) {
    ImuModel imu(p, -1.0, seed);
    for (int k = 0; k < 3; ++k) { ab.add(imu.accel_bias_frd()[k]); gb.add(imu.gyro_bias_frd()[k]); }
    ImuModel again(p, -1.0, seed);
    ASSERT_EQ(again.accel_bias_frd(), imu.accel_bias_frd());
  }
  EXPECT_NEAR(ab.std(), p.accel_bias_sigma_mps2, 0.08 * p.accel_bias_sigma_mps2);  // 3000 draws: 1.3 % sd
  EXPECT_NEAR(gb.std(), p.gyro_bias_sigma_rps, 0.08 * p.gyro_bias_sigma_rps);
}

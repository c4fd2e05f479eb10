// Property tests of FusionEngine, on random cases from a seeded generator (property.hpp):
//   - NavState is finite for any sequence of accepted samples: random voyages written as NMEA
//     (sentence_writer.hpp) and decoded (SampleDecoder), so every sample is one the decoder
//     accepts, with outliers, no-fix and low-quality fixes, wild IMU readings, time going back,
//     jumps and gaps; state() and state_at() are checked after every push;
//   - EngineCounters::samples() equals the number of samples pushed, for any sequence: the same
//     voyages, and samples of arbitrary values (NaN, inf, huge, negative, any time);
// for the product's engine (8 states) and the paper's (5 states).
// Two engines' worth of fixed-size Eigen at -O3 takes long to compile and gains nothing here.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC optimize("O1")
#endif
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <string>

#include "support/property.hpp"
#include "usv_fusion/core/geodesy.hpp"
#include "usv_fusion/engine.hpp"
#include "usv_fusion/nmea/decoder.hpp"
#include "usv_fusion/nmea/sentence_writer.hpp"

using namespace usv_fusion;
using namespace usv_fusion::nmea;
using usv_fusion::testing::chance;
using usv_fusion::testing::for_all;
using usv_fusion::testing::uniform;
using usv_fusion::testing::uniform_int;

namespace {

double wrap_180(double deg) { return std::remainder(deg, 360.0); }

::testing::AssertionResult finite(const NavState& s) {
  const double v[] = {s.t, s.lat_deg, s.lon_deg, s.east_m, s.north_m, s.ve_mps, s.vn_mps, s.yaw_rad, s.heading_deg,
                      s.std_east_m, s.std_north_m, s.std_ve_mps, s.std_vn_mps, s.std_heading_deg, s.origin_lat_deg,
                      s.origin_lon_deg, s.yaw_rate_bias_rps};
  for (double x : v)
    if (!std::isfinite(x)) return ::testing::AssertionFailure() << "a non-finite field (t " << s.t << ", flags " << s.flags << ")";
  if (!s.covariance.allFinite() || !s.accel_bias_mps2.allFinite())
    return ::testing::AssertionFailure() << "a non-finite covariance or bias";
  if ((s.flags & kNavInitialised) && !(s.heading_deg >= 0.0 && s.heading_deg < 360.0))
    return ::testing::AssertionFailure() << "heading " << s.heading_deg << " outside [0, 360)";
  if ((s.flags & kNavInitialised) && !(s.covariance.diagonal().array() >= 0.0).all())
    return ::testing::AssertionFailure() << "a negative variance";
  return ::testing::AssertionSuccess();
}

/// A random voyage as the sentences a GPS, a compass and a VectorNav would send, each with its
/// receive time. Calls emit(t, sentence) in receive order (with the time disturbances drawn).
template <class Emit> void random_voyage(std::mt19937_64& rng, Emit&& emit) {
  std::normal_distribution<double> n01(0.0, 1.0);
  const double lat0 = uniform(rng, -80.0, 80.0), lon0 = uniform(rng, -180.0, 180.0);
  const LocalTangentPlane plane(lat0, lon0, 0.0);
  double t = uniform(rng, 0.0, 1e6);
  double e = 0, nn = 0, heading = uniform(rng, 0.0, 360.0), speed = uniform(rng, 0.0, 8.0), turn = 0.0;
  const double gps_std = std::pow(10.0, uniform(rng, -1.0, 1.0));
  const double outlier_p = chance(rng, 0.5) ? 0.0 : uniform(rng, 0.0, 0.2);
  const double wild_imu_p = chance(rng, 0.5) ? 0.0 : uniform(rng, 0.0, 0.05);
  const double time_p = chance(rng, 0.5) ? 0.0 : uniform(rng, 0.0, 0.01);
  const int steps = uniform_int(rng, 200, 2500);  // 50 Hz: 4 to 50 s
  const double utc0 = uniform(rng, 0.0, 86000.0);
  SentenceWriter w;
  for (int k = 0; k < steps; ++k) {
    double dt = 0.02;
    if (chance(rng, time_p)) {  // time disturbances: back a little or a lot, a jump, a gap
      switch (uniform_int(rng, 0, 3)) {
        case 0: dt = -uniform(rng, 0.0, 0.2); break;
        case 1: dt = -uniform(rng, 1.0, 100.0); break;
        case 2: dt = uniform(rng, 1.0, 30.0); break;
        default: dt = uniform(rng, 60.0, 1000.0); break;
      }
    }
    t += dt;
    if (chance(rng, 0.01)) turn = uniform(rng, -10.0, 10.0);  // deg/s
    heading = std::fmod(heading + turn * 0.02 + 360.0, 360.0);
    e += speed * 0.02 * std::sin(deg2rad(heading));
    nn += speed * 0.02 * std::cos(deg2rad(heading));
    const double utc = std::fmod(utc0 + k * 0.02, 86400.0);
    // IMU, 50 Hz
    VnymrData v;
    v.yaw_deg = wrap_180(heading);
    v.pitch_deg = 2.0 * n01(rng);
    v.roll_deg = 3.0 * n01(rng);
    v.accel_mps2[0] = 0.2 * n01(rng);
    v.accel_mps2[1] = deg2rad(turn) * speed + 0.2 * n01(rng);
    v.accel_mps2[2] = -9.81 + 0.2 * n01(rng);
    v.gyro_rps[2] = deg2rad(turn) + 0.01 * n01(rng);
    if (chance(rng, wild_imu_p))
      for (int i = 0; i < 3; ++i) {
        v.accel_mps2[i] = uniform(rng, -150.0, 150.0);
        v.gyro_rps[i] = uniform(rng, -30.0, 30.0);
      }
    emit(t, write_vnymr(w, v));
    // Compass, 10 Hz (true heading = magnetic + variation)
    if (k % 5 == 0) {
      HdgData h;
      h.variation_deg = 3.0;
      h.heading_mag_deg = std::fmod(heading - 3.0 + 1.5 * n01(rng) + 720.0, 360.0);
      if (chance(rng, outlier_p)) h.heading_mag_deg = uniform(rng, 0.0, 360.0);
      emit(t + 0.001, write_hdg(w, h));
    }
    // GPS, 1 Hz: GGA then RMC of the same epoch
    if (k % 50 == 0) {
      Eigen::Vector2d p(e + gps_std * n01(rng), nn + gps_std * n01(rng));
      if (chance(rng, outlier_p)) p += Eigen::Vector2d(uniform(rng, -5000, 5000), uniform(rng, -5000, 5000));
      const LatLon ll = plane.from_en(p);
      GgaData g;
      g.utc_s = utc;
      g.has_fix = !chance(rng, outlier_p);
      g.lat_deg = std::clamp(ll.lat_deg, -90.0, 90.0);
      g.lon_deg = wrap_180(ll.lon_deg);
      g.quality = chance(rng, outlier_p) ? uniform_int(rng, 0, 8) : 1;
      g.num_sats = chance(rng, outlier_p) ? uniform_int(rng, 0, 5) : 9;
      g.hdop = chance(rng, outlier_p) ? uniform(rng, 0.5, 99.0) : 0.9;
      emit(t + 0.002, write_gga(w, g));
      RmcData r;
      r.utc_s = utc;
      r.valid = g.has_fix;
      r.lat_deg = g.lat_deg;
      r.lon_deg = g.lon_deg;
      r.sog_mps = chance(rng, outlier_p) ? uniform(rng, 0.0, 1000.0) : std::max(0.0, speed + 0.05 * n01(rng));
      r.cog_true_deg = std::fmod(heading + 720.0, 360.0);
      r.mag_var_deg = 3.0;
      emit(t + 0.003, write_rmc(w, r));
    }
  }
}

template <class Engine> void accepted_samples_property(int cases) {
  int initialised_cases = 0, total = 0;
  for_all(cases, [&](std::mt19937_64& rng) {
    Engine engine;
    SampleDecoder dec;
    std::uint64_t pushed = 0;
    bool was_initialised = false;
    bool failed = false;
    random_voyage(rng, [&](double t, std::string_view sentence) {
      if (failed) return;
      ASSERT_FALSE(sentence.empty());
      const DecodeResult r = dec.decode(sentence, t);
      ASSERT_EQ(r.error, Error::none) << sentence;
      for (int i = 0; i < r.count; ++i) {
        engine.push(r.samples[static_cast<std::size_t>(i)]);
        ++pushed;
        ASSERT_EQ(engine.counters().samples(), pushed);
        const NavState s = engine.state();
        failed = !finite(s);
        ASSERT_TRUE(finite(s)) << "after " << pushed << " samples, the last: " << sentence;
        was_initialised = was_initialised || engine.initialised();
      }
      if (engine.initialised() && r.count > 0) {
        const NavState s = engine.state_at(engine.time() + uniform(rng, 0.0, 3.0));
        failed = !finite(s);
        ASSERT_TRUE(finite(s)) << "state_at after " << pushed << " samples";
      }
    });
    ++total;
    initialised_cases += was_initialised ? 1 : 0;
  });
  // The property is not vacuous: most voyages get the engine going.
  std::printf("%d of %d voyages initialised the engine\n", initialised_cases, total);
  EXPECT_GE(initialised_cases, total / 2) << initialised_cases << " of " << total << " voyages initialised";
}

double arbitrary(std::mt19937_64& rng) {
  switch (uniform_int(rng, 0, 9)) {
    case 0: return std::numeric_limits<double>::quiet_NaN();
    case 1: return chance(rng, 0.5) ? INFINITY : -INFINITY;
    case 2: return uniform(rng, -1e300, 1e300);
    case 3: return 0.0;
    case 4: return std::numeric_limits<double>::denorm_min();
    default: return uniform(rng, -200.0, 200.0);
  }
}

SensorSample arbitrary_sample(std::mt19937_64& rng, double& t) {
  t = chance(rng, 0.9) ? t + uniform(rng, -0.1, 0.5) : arbitrary(rng);
  switch (uniform_int(rng, 0, 4)) {
    case 0: {
      GpsFix f;
      f.t = t;
      f.position_valid = chance(rng, 0.8);
      f.lat_deg = chance(rng, 0.7) ? uniform(rng, 10.0, 10.001) : arbitrary(rng);
      f.lon_deg = chance(rng, 0.7) ? uniform(rng, 20.0, 20.001) : arbitrary(rng);
      f.origin = static_cast<Origin>(uniform_int(rng, 0, 10));
      if (chance(rng, 0.8)) f.quality = static_cast<FixQuality>(uniform_int(rng, 0, 8));
      if (chance(rng, 0.8)) f.num_sats = uniform_int(rng, -5, 99);
      if (chance(rng, 0.8)) f.hdop = chance(rng, 0.7) ? uniform(rng, 0.5, 3.0) : arbitrary(rng);
      if (chance(rng, 0.5)) f.utc_s = arbitrary(rng);
      if (chance(rng, 0.2)) f.std_en_m = Eigen::Vector2d(arbitrary(rng), arbitrary(rng));
      if (chance(rng, 0.2)) f.mag_variation_deg = arbitrary(rng);
      return f;
    }
    case 1: {
      GpsVelocity v;
      v.t = t;
      v.speed_mps = chance(rng, 0.7) ? uniform(rng, 0.0, 5.0) : arbitrary(rng);
      if (chance(rng, 0.8)) v.course_true_deg = chance(rng, 0.7) ? uniform(rng, 0.0, 360.0) : arbitrary(rng);
      if (chance(rng, 0.5)) v.quality = static_cast<FixQuality>(uniform_int(rng, 0, 8));
      if (chance(rng, 0.2)) v.vel_en_mps = Eigen::Vector2d(arbitrary(rng), arbitrary(rng));
      if (chance(rng, 0.5)) v.utc_s = arbitrary(rng);
      v.origin = static_cast<Origin>(uniform_int(rng, 0, 10));
      return v;
    }
    case 2: {
      GpsNoise g;
      g.t = t;
      g.std_lat_m = arbitrary(rng);
      g.std_lon_m = arbitrary(rng);
      return g;
    }
    case 3: {
      CompassHeading h;
      h.t = t;
      h.heading_deg = chance(rng, 0.7) ? uniform(rng, 0.0, 360.0) : arbitrary(rng);
      h.is_true = chance(rng, 0.5);
      h.origin = static_cast<Origin>(uniform_int(rng, 0, 10));
      if (chance(rng, 0.3)) h.variation_deg = arbitrary(rng);
      return h;
    }
    default: {
      ImuSample m;
      m.t = t;
      for (int i = 0; i < 3; ++i) {
        m.accel_mps2[i] = chance(rng, 0.9) ? uniform(rng, -1.0, 1.0) + (i == 2 ? 9.8 : 0.0) : arbitrary(rng);
        m.gyro_rps[i] = chance(rng, 0.9) ? uniform(rng, -0.1, 0.1) : arbitrary(rng);
      }
      if (chance(rng, 0.5)) {
        Eigen::Vector4d q(arbitrary(rng), arbitrary(rng), arbitrary(rng), arbitrary(rng));
        if (chance(rng, 0.7)) q = Eigen::Vector4d(1, 0, 0, 0) + 0.1 * Eigen::Vector4d::Random();
        m.orientation = Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
      }
      m.origin = static_cast<Origin>(uniform_int(rng, 0, 10));
      return m;
    }
  }
}

template <class Engine> void arbitrary_samples_property(int cases) {
  for_all(cases, [](std::mt19937_64& rng) {
    Engine engine;
    double t = uniform(rng, 0.0, 1000.0);
    const int n = uniform_int(rng, 1, 3000);
    for (int i = 1; i <= n; ++i) {
      const SensorSample s = arbitrary_sample(rng, t);
      ASSERT_NO_THROW(engine.push(s));
      ASSERT_EQ(engine.counters().samples(), static_cast<std::uint64_t>(i));
    }
  });
}

}  // namespace

TEST(PropertyEngine, NavStateIsFiniteForAnySequenceOfAcceptedSamples) { accepted_samples_property<FusionEngine>(60); }
TEST(PropertyEngine, PaperEngineNavStateIsFiniteForAnySequenceOfAcceptedSamples) {
  accepted_samples_property<PaperFusionEngine>(30);
}
TEST(PropertyEngine, CountersAccountForEverySampleOfAnySequence) { arbitrary_samples_property<FusionEngine>(100); }
TEST(PropertyEngine, PaperEngineCountersAccountForEverySampleOfAnySequence) {
  arbitrary_samples_property<PaperFusionEngine>(50);
}

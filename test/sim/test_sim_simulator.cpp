// The simulator end to end: every sentence valid and decodable by the project's SampleDecoder,
// receive-time order, determinism per seed, noise through the sentences, faults where configured.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <string>

#include "usv_fusion/nmea/decoder.hpp"
#include "usv_fusion/sim/simulator.hpp"

#include "support/moments.hpp"

using namespace usv_fusion;
using namespace usv_fusion::sim;

namespace {

using usv_fusion::testing::Moments;

std::uint64_t fnv1a(std::uint64_t h, std::string_view s) {
  for (char c : s) { h ^= static_cast<unsigned char>(c); h *= 1099511628211ULL; }
  return h;
}

std::uint64_t log_hash(const Scenario& sc, const SimConfig& cfg, std::uint64_t seed) {
  std::uint64_t h = 1469598103934665603ULL;
  Simulator sim(sc, cfg, seed);
  sim.run([](const TruthSample&) {},
          [&](double t, const char* src, std::string_view s) {
            h = fnv1a(h, src);
            h = fnv1a(h, std::string_view(reinterpret_cast<const char*>(&t), sizeof t));
            h = fnv1a(h, s);
          });
  return h;
}

}  // namespace

TEST(SimSimulator, EverySentenceDecodesInReceiveTimeOrder) {
  for (const auto& sc : paper_scenarios()) {
    Simulator sim(sc, SimConfig{}, 1);
    nmea::SampleDecoder dec;
    double last_t = -1.0;
    std::size_t n = 0, gps = 0, compass = 0, imu = 0, truth = 0;
    const SimStats st = sim.run(
        [&](const TruthSample&) { ++truth; },
        [&](double t, const char* src, std::string_view s) {
          ASSERT_GE(t, last_t);
          last_t = t;
          ++n;
          const auto r = dec.decode(s, t);
          ASSERT_TRUE(r.ok()) << s;
          ASSERT_GE(r.count, 1) << s;
          const SensorSample& x = r.samples[0];
          if (std::strcmp(src, kSourceGps) == 0) { ++gps; ASSERT_TRUE(std::holds_alternative<GpsFix>(x)); EXPECT_TRUE(std::get<GpsFix>(x).has_position()); }
          else if (std::strcmp(src, kSourceCompass) == 0) { ++compass; ASSERT_TRUE(std::holds_alternative<CompassHeading>(x)); EXPECT_TRUE(std::get<CompassHeading>(x).is_true); }
          else if (std::strcmp(src, kSourceImu) == 0) { ++imu; ASSERT_TRUE(std::holds_alternative<ImuSample>(x)); }
          else ADD_FAILURE() << "unknown source " << src;
        });
    EXPECT_EQ(st.write_errors, 0u);
    EXPECT_EQ(dec.counters().rejected_total(), 0u);
    EXPECT_EQ(gps, st.gga + st.rmc);
    EXPECT_EQ(compass, st.hdg);
    EXPECT_EQ(imu, st.vnymr);
    EXPECT_EQ(truth, st.vnymr);
    // Rates: 1 Hz GGA + RMC, 10 Hz HDG, 50 Hz VNYMR over the whole run.
    const double T = sim.duration();
    EXPECT_EQ(st.gga, static_cast<std::size_t>(std::floor(T)) + 1);
    EXPECT_EQ(st.rmc, st.gga);
    EXPECT_EQ(st.hdg, static_cast<std::size_t>(std::floor(T * 10 + 1e-9)) + 1);
    EXPECT_EQ(st.vnymr, static_cast<std::size_t>(std::floor(T * 50 + 1e-9)) + 1);
    EXPECT_LE(last_t, T + 1e-9);
  }
}

TEST(SimSimulator, DeterministicPerSeed) {
  const Scenario sc = scenario2();
  SimConfig cfg;
  cfg.faults = jumps_and_outage_faults(make_trajectory(sc).duration());
  const std::uint64_t a = log_hash(sc, cfg, 77);
  EXPECT_EQ(a, log_hash(sc, cfg, 77));
  EXPECT_NE(a, log_hash(sc, cfg, 78));
  // In-memory run gives the same records as the callback run.
  Simulator sim(sc, cfg, 77);
  const SimulationResult r = sim.run();
  std::uint64_t h = 1469598103934665603ULL;
  for (const auto& rec : r.log) {
    h = fnv1a(h, rec.source);
    h = fnv1a(h, std::string_view(reinterpret_cast<const char*>(&rec.t), sizeof rec.t));
    h = fnv1a(h, rec.sentence);
  }
  EXPECT_EQ(h, a);
  EXPECT_EQ(r.truth.size(), r.stats.vnymr);
}

TEST(SimSimulator, DecodedMeasurementsMatchTruthWithTheConfiguredNoise) {
  const Scenario sc = scenario2();
  SimConfig cfg;
  Simulator sim(sc, cfg, 2024);
  const LocalTangentPlane plane(sc.datum.lat_deg, sc.datum.lon_deg, sc.datum.h_m);
  const Trajectory& traj = sim.trajectory();
  nmea::SampleDecoder dec;
  Moments ge, gn, hdg, sog;
  Moments acc[3], gyr[3];
  std::size_t truth_checked = 0;
  SimStats st = sim.run(
      [&](const TruthSample& s) {
        // Truth lat/lon and east/north agree through the plane.
        const Eigen::Vector2d en = plane.to_en(s.lat_deg, s.lon_deg);
        EXPECT_LT(std::hypot(en.x() - s.east_m, en.y() - s.north_m), 1e-6);
        ++truth_checked;
      },
      [&](double t, const char*, std::string_view s) {
        const auto r = dec.decode(s, t);
        ASSERT_TRUE(r.ok());
        const TruthState tr = traj.at(t);
        for (int i = 0; i < r.count; ++i) {
          const SensorSample& x = r.samples[i];
          if (s.substr(3, 3) == "GGA") {
            const auto& f = std::get<GpsFix>(x);
            const Eigen::Vector2d en = plane.to_en(f.lat_deg, f.lon_deg);
            ge.add(en.x() - tr.pos_en.x());
            gn.add(en.y() - tr.pos_en.y());
            EXPECT_EQ(f.num_sats.value_or(-1), cfg.gps.num_sats);
            EXPECT_NEAR(f.hdop.value_or(-1.0), cfg.gps.hdop, 1e-9);
          } else if (std::holds_alternative<GpsVelocity>(x)) {
            sog.add(std::get<GpsVelocity>(x).speed_mps - tr.speed_mps);
          } else if (std::holds_alternative<CompassHeading>(x)) {
            hdg.add(std::remainder(std::get<CompassHeading>(x).heading_deg - tr.heading_deg(), 360.0));
          } else if (std::holds_alternative<ImuSample>(x)) {
            const auto& m = std::get<ImuSample>(x);  // FLU after the decoder
            const Eigen::Vector3d f(tr.accel_forward_mps2, tr.accel_left_mps2, cfg.imu.gravity_mps2);
            for (int k = 0; k < 3; ++k) acc[k].add(m.accel_mps2[k] - f[k]);
            gyr[0].add(m.gyro_rps.x());
            gyr[1].add(m.gyro_rps.y());
            gyr[2].add(m.gyro_rps.z() - tr.yaw_rate_rps);
          }
        }
      });
  EXPECT_EQ(truth_checked, st.truth);
  // ~2200 fixes: sample std within 10 % (sd ~1.5 %), mean within 4 sd.
  EXPECT_NEAR(ge.std(), cfg.gps.sigma_per_axis_m, 0.25);
  EXPECT_NEAR(gn.std(), cfg.gps.sigma_per_axis_m, 0.25);
  EXPECT_NEAR(ge.mean(), 0.0, 4 * 2.5 / std::sqrt(ge.n));
  EXPECT_NEAR(gn.mean(), 0.0, 4 * 2.5 / std::sqrt(gn.n));
  // SOG error: the speed of a noisy velocity, ~ the along-track velocity noise (0.1 m/s).
  EXPECT_NEAR(sog.std(), cfg.gps.sigma_velocity_mps, 0.015);
  // Compass through HDG (deviation and variation undone by the decoder): 1.5 deg, unbiased;
  // the 0.1 deg field resolution adds ~0.04 deg in quadrature.
  EXPECT_NEAR(hdg.std(), cfg.compass.sigma_deg, 0.05);
  EXPECT_NEAR(hdg.mean(), 0.0, 0.05);
  // IMU, FLU: the FRD biases come back with flipped y and z; noise at its sigma.
  const Eigen::Vector3d ab(st.accel_bias_frd.x(), -st.accel_bias_frd.y(), -st.accel_bias_frd.z());
  const Eigen::Vector3d gb(st.gyro_bias_frd.x(), -st.gyro_bias_frd.y(), -st.gyro_bias_frd.z());
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(acc[k].mean(), ab[k], 4 * cfg.imu.accel_sigma_mps2 / std::sqrt(acc[k].n) + 1e-3) << k;
    EXPECT_NEAR(gyr[k].mean(), gb[k], 4 * cfg.imu.gyro_sigma_rps / std::sqrt(gyr[k].n) + 1e-6) << k;
    EXPECT_NEAR(acc[k].std(), cfg.imu.accel_sigma_mps2, 0.03 * cfg.imu.accel_sigma_mps2) << k;
    EXPECT_NEAR(gyr[k].std(), cfg.imu.gyro_sigma_rps, 0.03 * cfg.imu.gyro_sigma_rps) << k;
  }
}

TEST(SimSimulator, FaultsAreInjectedWhereConfigured) {
  const Scenario sc = scenario1();
  SimConfig cfg;
  cfg.faults.gps_jumps = {{100.0, 60.0, 90.0}, {150.5, 60.0, 180.0}};   // the second lands on t = 151
  cfg.faults.compass_jumps = {{200.05, 45.0}, {250.0, -45.0}};          // first lands on t = 200.1
  cfg.faults.gps_outages = {{300.0, 330.0, false}, {400.0, 410.0, true}};
  Simulator sim(sc, cfg, 5);
  const LocalTangentPlane plane(sc.datum.lat_deg, sc.datum.lon_deg, sc.datum.h_m);
  nmea::SampleDecoder dec;
  std::size_t no_fix_gga = 0, void_rmc = 0, gps_in_silent_outage = 0;
  double max_other_gps_err = 0.0, max_other_compass_err = 0.0;
  const SimStats st = sim.run([](const TruthSample&) {}, [&](double t, const char* src, std::string_view s) {
    const auto r = dec.decode(s, t);
    ASSERT_TRUE(r.ok()) << s;
    const TruthState tr = sim.trajectory().at(t);
    if (std::strcmp(src, kSourceGps) == 0) {
      if (t >= 300.0 && t < 330.0) ++gps_in_silent_outage;
      const auto& f = std::get<GpsFix>(r.samples[0]);
      if (t >= 400.0 && t < 410.0) {
        EXPECT_FALSE(f.has_position()) << s;
        if (s.substr(3, 3) == "GGA") ++no_fix_gga; else ++void_rmc;
        return;
      }
      ASSERT_TRUE(f.has_position()) << s;
      const Eigen::Vector2d err = plane.to_en(f.lat_deg, f.lon_deg) - tr.pos_en;
      if (std::abs(t - 100.0) < 1e-9) {
        EXPECT_NEAR(err.x(), 60.0, 10.0);  // 60 m East, +- 4 sigma of the noise
        EXPECT_NEAR(err.y(), 0.0, 10.0);
      } else if (std::abs(t - 151.0) < 1e-9) {
        EXPECT_NEAR(err.y(), -60.0, 10.0);  // South
      } else {
        max_other_gps_err = std::max(max_other_gps_err, err.norm());
      }
    } else if (std::strcmp(src, kSourceCompass) == 0) {
      const double e = std::remainder(std::get<CompassHeading>(r.samples[0]).heading_deg - tr.heading_deg(), 360.0);
      if (std::abs(t - 200.1) < 1e-6) EXPECT_NEAR(e, 45.0, 7.0);
      else if (std::abs(t - 250.0) < 1e-6) EXPECT_NEAR(e, -45.0, 7.0);
      else max_other_compass_err = std::max(max_other_compass_err, std::abs(e));
    }
  });
  EXPECT_EQ(gps_in_silent_outage, 0u);
  EXPECT_EQ(st.gps_epochs_suppressed, 30u);
  EXPECT_EQ(st.gps_epochs_no_fix, 10u);
  EXPECT_EQ(no_fix_gga, 10u);
  EXPECT_EQ(void_rmc, 10u);
  EXPECT_LT(max_other_gps_err, 20.0);      // 8 sigma of a 2-D error with 2.5 m per axis
  EXPECT_LT(max_other_compass_err, 10.0);  // 6.7 sigma
  ASSERT_EQ(st.faults.size(), 6u);
  EXPECT_EQ(st.faults[0].kind, InjectedFault::Kind::gps_jump);
  EXPECT_DOUBLE_EQ(st.faults[1].t_s, 151.0);
  EXPECT_EQ(st.faults[2].kind, InjectedFault::Kind::compass_jump);
  EXPECT_NEAR(st.faults[2].t_s, 200.1, 1e-9);
  EXPECT_EQ(st.faults[4].kind, InjectedFault::Kind::gps_outage);
}

TEST(SimSimulator, Issue3FaultSetIsFiveJumpsEachAndOneOutage) {
  for (const auto& sc : paper_scenarios()) {
    SimConfig cfg;
    cfg.faults = jumps_and_outage_faults(make_trajectory(sc).duration());
    Simulator sim(sc, cfg, 3);
    const SimStats st = sim.run([](const TruthSample&) {}, [](double, const char*, std::string_view) {});
    int gj = 0, cj = 0, out = 0;
    for (const auto& f : st.faults) {
      gj += f.kind == InjectedFault::Kind::gps_jump && f.magnitude == 60.0;
      cj += f.kind == InjectedFault::Kind::compass_jump && std::abs(f.magnitude) == 45.0;
      out += f.kind == InjectedFault::Kind::gps_outage && f.magnitude == 30.0;
    }
    EXPECT_EQ(gj, 5) << sc.name;
    EXPECT_EQ(cj, 5) << sc.name;
    EXPECT_EQ(out, 1) << sc.name;
    EXPECT_EQ(st.gps_epochs_suppressed, 30u) << sc.name;
  }
  EXPECT_THROW(jumps_and_outage_faults(100.0), std::invalid_argument);
}

TEST(SimSimulator, FaultsDoNotChangeTheOtherNoise) {
  // Separate RNG streams: the IMU log is byte-identical with and without GPS/compass faults.
  const Scenario sc = scenario1();
  SimConfig clean, faulty;
  faulty.faults = jumps_and_outage_faults(make_trajectory(sc).duration());
  std::uint64_t h1 = 1469598103934665603ULL, h2 = h1;
  Simulator(sc, clean, 9).run([](const TruthSample&) {}, [&](double, const char* src, std::string_view s) {
    if (std::strcmp(src, kSourceImu) == 0) h1 = fnv1a(h1, s);
  });
  Simulator(sc, faulty, 9).run([](const TruthSample&) {}, [&](double, const char* src, std::string_view s) {
    if (std::strcmp(src, kSourceImu) == 0) h2 = fnv1a(h2, s);
  });
  EXPECT_EQ(h1, h2);
}

TEST(SimSimulator, BadConfigIsAClearError) {
  SimConfig cfg;
  cfg.faults.gps_outages = {{50.0, 40.0, false}};
  EXPECT_THROW(Simulator(scenario1(), cfg, 1), std::invalid_argument);
  SimConfig cfg2;
  cfg2.imu.rate_hz = 0.0;
  EXPECT_THROW(Simulator(scenario1(), cfg2, 1), std::invalid_argument);
}

TEST(SimSimulator, UtcAndDateRollOver) {
  int d = 31, m = 12, y = 2023;
  add_days(d, m, y, 1);
  EXPECT_EQ(d, 1); EXPECT_EQ(m, 1); EXPECT_EQ(y, 2024);
  d = 28; m = 2; y = 2024;
  add_days(d, m, y, 1);
  EXPECT_EQ(d, 29);
  add_days(d, m, y, 1);
  EXPECT_EQ(d, 1); EXPECT_EQ(m, 3);
}

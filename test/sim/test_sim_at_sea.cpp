// The at-sea sensor effects and their configuration (sim/at_sea.hpp, sim/sensors.hpp): the
// paper's defaults still write the bytes they wrote before the effects existed; each effect's
// statistics match its parameters over long runs; latency, GST and HDOP through the sentences;
// VNYMR round-trips through the decoder; at-sea configs are deterministic, inside their ranges,
// span them, and switch one effect at a time; the survey scenario is what docs/scenarios.md says.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <iterator>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "usv_fusion/core/frames.hpp"
#include "usv_fusion/eval/scenario_run.hpp"
#include "usv_fusion/nmea/decoder.hpp"
#include "usv_fusion/sim/at_sea.hpp"
#include "usv_fusion/sim/simulator.hpp"

#include "support/moments.hpp"

using namespace usv_fusion;
using namespace usv_fusion::sim;
using usv_fusion::testing::Moments;

namespace {

std::uint64_t fnv(std::uint64_t h, const void* p, std::size_t n) {
  const auto* c = static_cast<const unsigned char*>(p);
  for (std::size_t i = 0; i < n; ++i) { h ^= c[i]; h *= 1099511628211ULL; }
  return h;
}
constexpr std::uint64_t kFnvBasis = 1469598103934665603ULL;

/// A short run with one turn (~400 s): two legs off Cowes.
Scenario short_scenario() {
  Scenario s = scenario2();
  s.name = "short";
  s.waypoints = {{50.7720, -1.2950}, {50.7700, -1.2750}, {50.7650, -1.2650}};
  s.waypoint_names = {"a", "b", "c"};
  s.datum = {s.waypoints.front().lat_deg, s.waypoints.front().lon_deg, 0.0};
  return s;
}

struct StreamHashes {
  std::uint64_t gps = kFnvBasis, compass = kFnvBasis, imu = kFnvBasis;
};

StreamHashes stream_hashes(const Scenario& sc, const SimConfig& cfg, std::uint64_t seed) {
  StreamHashes h;
  Simulator(sc, cfg, seed).run([](const TruthSample&) {}, [&](double t, const char* src, std::string_view s) {
    std::uint64_t& x = std::strcmp(src, kSourceGps) == 0 ? h.gps : std::strcmp(src, kSourceCompass) == 0 ? h.compass : h.imu;
    x = fnv(x, &t, sizeof t);
    x = fnv(x, s.data(), s.size());
  });
  return h;
}

/// Every number of a SimConfig that at_sea_config sets, by name.
std::map<std::string, double> flatten(const SimConfig& c) {
  std::map<std::string, double> m;
  auto waves = [&](const char* name, const std::vector<WaveComponent>& w) {
    double p = 0, ph = 0;
    for (const auto& x : w) { p += x.period_s; ph += x.phase_rad; }
    m[std::string(name) + ".count"] = static_cast<double>(w.size());
    m[std::string(name) + ".amplitude"] = equivalent_amplitude(w);
    m[std::string(name) + ".periods"] = p;
    m[std::string(name) + ".phases"] = ph;
  };
  waves("hull.roll_waves", c.hull.roll_waves);
  waves("hull.pitch_waves", c.hull.pitch_waves);
  waves("hull.heave_waves", c.hull.heave_waves);
  m["hull.trim_deg"] = c.hull.trim_deg;
  m["hull.heel_deg_per_mps2"] = c.hull.heel_deg_per_mps2;
  m["hull.heel_lag_s"] = c.hull.heel_lag_s;
  m["current.speed_start_mps"] = c.current.speed_start_mps;
  m["current.speed_end_mps"] = c.current.speed_end_mps;
  m["current.set_start_deg"] = c.current.set_start_deg;
  m["current.set_end_deg"] = c.current.set_end_deg;
  m["gps.sigma_per_axis_m"] = c.gps.sigma_per_axis_m;
  m["gps.markov_sigma_m"] = c.gps.markov_sigma_m;
  m["gps.markov_tau_s"] = c.gps.markov_tau_s;
  m["gps.hdop"] = c.gps.hdop;
  m["gps.hdop_amplitude"] = c.gps.hdop_amplitude;
  m["gps.hdop_period_s"] = c.gps.hdop_period_s;
  m["gps.hdop_phase_rad"] = c.gps.hdop_phase_rad;
  m["gps.latency_s"] = c.gps.latency_s;
  for (int i = 0; i < 3; ++i) m["gps.antenna_lever_arm_frd." + std::to_string(i)] = c.gps.antenna_lever_arm_frd[i];
  m["compass.sigma_deg"] = c.compass.sigma_deg;
  m["compass.markov_sigma_deg"] = c.compass.markov_sigma_deg;
  m["compass.markov_tau_s"] = c.compass.markov_tau_s;
  m["compass.heeling_residual"] = c.compass.heeling_residual;
  m["imu.accel_bias_walk"] = c.imu.accel_bias_walk;
  m["imu.gyro_bias_walk"] = c.imu.gyro_bias_walk;
  m["imu.pitch_roll_markov_sigma_deg"] = c.imu.pitch_roll_markov_sigma_deg;
  m["imu.yaw_markov_sigma_deg"] = c.imu.yaw_markov_sigma_deg;
  m["imu.attitude_markov_tau_s"] = c.imu.attitude_markov_tau_s;
  for (int i = 0; i < 3; ++i) m["imu.lever_arm_frd." + std::to_string(i)] = c.imu.lever_arm_frd[i];
  return m;
}

/// Autocorrelation of x at `lag` samples (mean removed).
double autocorrelation(const std::vector<double>& x, std::size_t lag) {
  double mean = 0.0;
  for (double v : x) mean += v;
  mean /= static_cast<double>(x.size());
  double num = 0.0, den = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    den += (x[i] - mean) * (x[i] - mean);
    if (i >= lag) num += (x[i] - mean) * (x[i - lag] - mean);
  }
  return num / den;
}

TruthState straight_truth(double t, double heading_deg, double speed) {
  TruthState s;
  s.t = t;
  s.yaw_rad = heading_deg_to_yaw(heading_deg);
  s.speed_mps = speed;
  s.vel_en = speed * Eigen::Vector2d(std::cos(s.yaw_rad), std::sin(s.yaw_rad));
  return s;
}

}  // namespace

TEST(SimAtSea, PaperDefaultsWriteTheSameBytesAsBeforeTheEffects) {
  // Hashes of the log (source, receive time, sentence) and of the truth, computed on main at
  // beb5f71 (before sim/hull.hpp and the at-sea effects existed), Debian bookworm x86-64 (glibc libm).
  // The at-sea parameters all default to off, and off they must change nothing.
  // The truth hashes were pinned again when LocalTangentPlane::from_en became Newton on (lat, lon):
  // the truth's lat/lon moved by under 1e-8 m (test_geodesy); the log hashes are still beb5f71's.
  struct Case { Scenario sc; std::uint64_t seed; bool faults; std::uint64_t log, truth; };
  const Case cases[] = {{scenario1(), 0, false, 0xa3c40cc76ba16432ULL, 0xebf9a068c6143affULL},
                        {scenario1(), 1, true, 0xdfadb1118280b38aULL, 0xebf9a068c6143affULL},
                        {scenario2(), 7, false, 0x563afd2e7ce91379ULL, 0x5ab78cd69b644f35ULL},
                        {scenario2(), 42, true, 0x398d62f23741294cULL, 0x5ab78cd69b644f35ULL}};
  for (const auto& c : cases) {
    SimConfig cfg;
    if (c.faults) cfg.faults = jumps_and_outage_faults(make_trajectory(c.sc).duration());
    std::uint64_t hl = kFnvBasis, ht = kFnvBasis;
    Simulator(c.sc, cfg, c.seed)
        .run(
            [&](const TruthSample& s) {
              for (double v : {s.t, s.east_m, s.north_m, s.ve_mps, s.vn_mps, s.yaw_rad, s.lat_deg, s.lon_deg})
                ht = fnv(ht, &v, sizeof v);
            },
            [&](double t, const char* src, std::string_view s) {
              hl = fnv(hl, src, std::strlen(src));
              hl = fnv(hl, &t, sizeof t);
              hl = fnv(hl, s.data(), s.size());
            });
    EXPECT_EQ(hl, c.log) << c.sc.name << " seed " << c.seed;
    EXPECT_EQ(ht, c.truth) << c.sc.name << " seed " << c.seed;
  }
}

TEST(SimAtSea, ConfigIsDeterministicInsideItsRangesAndSpansThem) {
  const AtSeaRanges rg;
  std::map<std::string, std::vector<double>> seen;
  for (std::uint64_t seed = 0; seed < 500; ++seed) {
    const SimConfig c = at_sea_config(seed, AtSeaEffects::every());
    ASSERT_EQ(flatten(c), flatten(at_sea_config(seed, AtSeaEffects::every()))) << seed;
    if (seed > 0) {
      ASSERT_NE(flatten(c), flatten(at_sea_config(seed - 1, AtSeaEffects::every())));
    }
    ASSERT_EQ(c.hull.roll_waves.size(), static_cast<std::size_t>(kWaveComponents));
    for (const auto* w : {&c.hull.roll_waves, &c.hull.pitch_waves, &c.hull.heave_waves})
      for (const auto& x : *w) {
        seen["period"].push_back(x.period_s);
        ASSERT_GE(x.phase_rad, 0.0);
        ASSERT_LT(x.phase_rad, 2.0 * kPi<double>);
        ASSERT_GT(x.amplitude, 0.0);
      }
    seen["roll"].push_back(equivalent_amplitude(c.hull.roll_waves));
    seen["pitch"].push_back(equivalent_amplitude(c.hull.pitch_waves));
    seen["heave"].push_back(equivalent_amplitude(c.hull.heave_waves));
    seen["trim"].push_back(c.hull.trim_deg);
    seen["heel"].push_back(c.hull.heel_deg_per_mps2);
    seen["heel_lag"].push_back(c.hull.heel_lag_s);
    seen["current"].push_back(c.current.speed_start_mps);
    seen["current"].push_back(c.current.speed_end_mps);
    seen["set"].push_back(c.current.set_start_deg);
    seen["set_change"].push_back(c.current.set_end_deg - c.current.set_start_deg);
    seen["gm_sigma"].push_back(c.gps.markov_sigma_m);
    seen["gm_tau"].push_back(c.gps.markov_tau_s);
    seen["hdop"].push_back(c.gps.hdop);
    seen["hdop_amp"].push_back(c.gps.hdop_amplitude);
    seen["hdop_period"].push_back(c.gps.hdop_period_s);
    seen["latency"].push_back(c.gps.latency_s);
    seen["mast"].push_back(-c.gps.antenna_lever_arm_frd.z());
    seen["cmp_white"].push_back(c.compass.sigma_deg);
    seen["cmp_gm"].push_back(c.compass.markov_sigma_deg);
    seen["cmp_tau"].push_back(c.compass.markov_tau_s);
    seen["cmp_heel"].push_back(c.compass.heeling_residual);
    seen["acc_walk"].push_back(c.imu.accel_bias_walk);
    seen["gyr_walk"].push_back(c.imu.gyro_bias_walk);
    seen["att_gm"].push_back(c.imu.pitch_roll_markov_sigma_deg);
    seen["yaw_gm"].push_back(c.imu.yaw_markov_sigma_deg);
    seen["att_tau"].push_back(c.imu.attitude_markov_tau_s);
    EXPECT_DOUBLE_EQ(c.gps.sigma_per_axis_m, rg.gps_white_sigma_m);  // "plus 1 m white"
  }
  const std::map<std::string, Range> ranges = {
      {"period", rg.wave_period_s}, {"roll", rg.roll_amplitude_deg}, {"pitch", rg.pitch_amplitude_deg},
      {"heave", rg.heave_amplitude_m}, {"trim", rg.trim_deg}, {"heel", rg.heel_deg_per_mps2},
      {"heel_lag", rg.heel_lag_s}, {"current", rg.current_speed_mps}, {"set", rg.current_set_deg},
      {"set_change", rg.current_set_change_deg}, {"gm_sigma", rg.gps_markov_sigma_m}, {"gm_tau", rg.gps_markov_tau_s},
      {"hdop", rg.hdop_mean}, {"hdop_amp", rg.hdop_amplitude}, {"hdop_period", rg.hdop_period_s},
      {"latency", rg.gps_latency_s}, {"mast", rg.mast_height_m}, {"cmp_white", rg.compass_white_sigma_deg},
      {"cmp_gm", rg.compass_markov_sigma_deg}, {"cmp_tau", rg.compass_markov_tau_s},
      {"cmp_heel", rg.compass_heeling_residual}, {"acc_walk", rg.accel_bias_walk}, {"gyr_walk", rg.gyro_bias_walk},
      {"att_gm", rg.attitude_markov_sigma_deg}, {"yaw_gm", rg.yaw_markov_sigma_deg},
      {"att_tau", rg.attitude_markov_tau_s}};
  ASSERT_EQ(ranges.size(), seen.size());
  for (const auto& [name, values] : seen) {
    const Range r = ranges.at(name);
    double lo = 1e300, hi = -1e300;
    for (double v : values) { lo = std::min(lo, v); hi = std::max(hi, v); }
    EXPECT_GE(lo, r.lo - 1e-12) << name;
    EXPECT_LE(hi, r.hi + 1e-12) << name;
    // 500 uniform draws (or more) miss the outer 5 % at either end with probability 0.95^500 = 7e-12.
    EXPECT_LT(lo, r.lo + 0.05 * (r.hi - r.lo)) << name;
    EXPECT_GT(hi, r.hi - 0.05 * (r.hi - r.lo)) << name;
  }
  // The ranges, named (so that a change to AtSeaRanges' defaults is a visible decision).
  EXPECT_EQ(rg.roll_amplitude_deg.lo, 3.0);  EXPECT_EQ(rg.roll_amplitude_deg.hi, 6.0);
  EXPECT_EQ(rg.pitch_amplitude_deg.lo, 1.0); EXPECT_EQ(rg.pitch_amplitude_deg.hi, 3.0);
  EXPECT_EQ(rg.wave_period_s.lo, 5.0);       EXPECT_EQ(rg.wave_period_s.hi, 8.0);
  EXPECT_EQ(rg.trim_deg.lo, 2.0);            EXPECT_EQ(rg.trim_deg.hi, 4.0);
  EXPECT_EQ(rg.current_speed_mps.lo, 0.3);   EXPECT_EQ(rg.current_speed_mps.hi, 0.6);
  EXPECT_EQ(rg.gps_markov_sigma_m.lo, 1.0);  EXPECT_EQ(rg.gps_markov_sigma_m.hi, 1.5);
  EXPECT_EQ(rg.gps_markov_tau_s.lo, 60.0);   EXPECT_EQ(rg.gps_markov_tau_s.hi, 180.0);
  EXPECT_EQ(rg.gps_latency_s.lo, 0.1);       EXPECT_EQ(rg.gps_latency_s.hi, 0.3);
  EXPECT_EQ(rg.compass_markov_tau_s.lo, 30.0); EXPECT_EQ(rg.compass_markov_tau_s.hi, 120.0);
  EXPECT_LE(rg.compass_markov_sigma_deg.hi, 1.0);
  EXPECT_EQ(rg.compass_white_sigma_deg.lo, 1.0); EXPECT_EQ(rg.compass_white_sigma_deg.hi, 1.5);
}

TEST(SimAtSea, EachEffectChangesOnlyItsOwnParametersAndSensors) {
  struct Expect {
    const char* effect;
    std::vector<std::string> keys;  // prefixes of the parameters it may change
    bool gps, compass, imu;         // the log streams it must change (the others stay byte-identical)
  };
  const std::vector<Expect> expect = {
      {"waves", {"hull.roll_waves", "hull.pitch_waves", "hull.heave_waves"}, false, false, true},
      {"trim", {"hull.trim_deg"}, false, false, true},
      {"heel", {"hull.heel_deg_per_mps2"}, false, false, true},
      {"current", {"current."}, false, true, true},  // the hull crabs; the ground track (GPS) is unchanged
      {"gps_correlated", {"gps.sigma_per_axis_m", "gps.markov_"}, true, false, false},
      {"gps_hdop", {"gps.hdop_"}, true, false, false},
      {"gps_latency", {"gps.latency_s"}, true, false, false},
      {"compass_disturbance", {"compass.markov_"}, false, true, false},
      {"compass_heeling", {"compass.heeling_residual"}, false, true, false},
      {"imu_bias_walk", {"imu.accel_bias_walk", "imu.gyro_bias_walk"}, false, false, true},
      {"imu_attitude_error", {"imu.pitch_roll_markov", "imu.yaw_markov", "imu.attitude_markov"}, false, false, true},
      {"lever_arms", {"imu.lever_arm_frd", "gps.antenna_lever_arm_frd"}, true, false, true},
  };
  ASSERT_EQ(expect.size(), std::size(AtSeaEffects::kNames));
  const Scenario sc = short_scenario();
  const std::uint64_t seed = 21;
  for (const auto& e : expect) {
    SCOPED_TRACE(e.effect);
    AtSeaEffects on = AtSeaEffects::standard();
    for (const auto& n : AtSeaEffects::kNames)
      if (e.effect == std::string(n.name)) on.*n.flag = true;
    AtSeaEffects off = on;
    for (const auto& n : AtSeaEffects::kNames)
      if (e.effect == std::string(n.name)) off.*n.flag = false;
    ASSERT_NE(on, off);
    EXPECT_EQ(AtSeaEffects::parse(on.to_string() + ",-" + e.effect), off);
    const auto a = flatten(at_sea_config(seed, on)), b = flatten(at_sea_config(seed, off));
    bool changed = false;
    for (const auto& [k, v] : a) {
      bool mine = false;
      for (const auto& p : e.keys) mine = mine || k.rfind(p, 0) == 0;
      if (mine) changed = changed || v != b.at(k);
      else EXPECT_EQ(v, b.at(k)) << k;
    }
    EXPECT_TRUE(changed);
    const StreamHashes h1 = stream_hashes(sc, at_sea_config(seed, on), seed);
    const StreamHashes h2 = stream_hashes(sc, at_sea_config(seed, off), seed);
    EXPECT_EQ(h1.gps != h2.gps, e.gps) << "gps stream";
    EXPECT_EQ(h1.compass != h2.compass, e.compass) << "compass stream";
    EXPECT_EQ(h1.imu != h2.imu, e.imu) << "imu stream";
  }
  EXPECT_THROW(AtSeaEffects::parse("all,-wave"), std::invalid_argument);
  EXPECT_EQ(AtSeaEffects::parse("none"), AtSeaEffects::none());
  EXPECT_EQ(AtSeaEffects::parse("all"), AtSeaEffects::standard());
  EXPECT_EQ(AtSeaEffects::parse(AtSeaEffects::every().to_string()), AtSeaEffects::every());
  // All effects off: a level hull, no current, white GPS error of the same variance, no latency.
  const SimConfig none = at_sea_config(seed, AtSeaEffects::none());
  EXPECT_TRUE(none.hull.level());
  EXPECT_FALSE(none.current.active());
  EXPECT_EQ(none.gps.markov_sigma_m, 0.0);
  EXPECT_EQ(none.gps.latency_s, 0.0);
  const SimConfig all = at_sea_config(seed, AtSeaEffects::standard());
  EXPECT_NEAR(none.gps.sigma_per_axis_m * none.gps.sigma_per_axis_m * all.gps.hdop * all.gps.hdop,
              all.gps.sigma_per_axis_m * all.gps.sigma_per_axis_m * all.gps.hdop * all.gps.hdop +
                  all.gps.markov_sigma_m * all.gps.markov_sigma_m,
              1e-12);
}

TEST(SimAtSea, GpsErrorIsGaussMarkovPlusWhiteScaledByTheVaryingHdop) {
  GpsParams p;
  p.sigma_per_axis_m = 1.0;
  p.markov_sigma_m = 1.25;
  p.markov_tau_s = 100.0;
  p.hdop = 1.1;
  p.hdop_amplitude = 0.3;
  p.hdop_period_s = 700.0;
  GpsModel gps(p, 8);
  std::vector<double> gm;
  Moments gm_e, gm_n, w_e, w_n;
  std::set<double> hdops;
  const int n = 400000;  // epochs at 1 Hz: 4000 correlation times
  gm.reserve(n);
  for (int i = 0; i < n; ++i) {
    const GpsMeasurement m = gps.measure(straight_truth(i, 30.0, 4.0), 1.0);
    ASSERT_LT((m.error_en - (m.markov_en + m.white_en)).norm(), 1e-12);
    gm.push_back(m.markov_en.x());
    gm_e.add(m.markov_en.x());
    gm_n.add(m.markov_en.y());
    w_e.add(m.white_en.x() / m.hdop);
    w_n.add(m.white_en.y() / m.hdop);
    hdops.insert(m.hdop);
    ASSERT_GE(m.hdop, 0.8 - 1e-9);
    ASSERT_LE(m.hdop, 1.4 + 1e-9);
    ASSERT_NEAR(m.std_per_axis_m, std::hypot(m.hdop, 1.25), 1e-12);
  }
  // Effective samples of the GM part ~ n / (2 tau) = 2000: its std within ~1.6 % (sd); allow 6 %.
  EXPECT_NEAR(gm_e.std(), 1.25, 0.06 * 1.25);
  EXPECT_NEAR(gm_n.std(), 1.25, 0.06 * 1.25);
  EXPECT_NEAR(autocorrelation(gm, 1), std::exp(-1.0 / 100.0), 0.003);
  EXPECT_NEAR(autocorrelation(gm, 100), std::exp(-1.0), 0.06);  // at one tau: 1/e
  EXPECT_NEAR(autocorrelation(gm, 300), std::exp(-3.0), 0.07);
  // The white part is white and scales with the HDOP the GGA reports: (white / hdop) has sigma 1.
  EXPECT_NEAR(w_e.std(), 1.0, 0.01);
  EXPECT_NEAR(w_n.std(), 1.0, 0.01);
  EXPECT_EQ(hdops.size(), 7u);  // 0.8, 0.9, ..., 1.4
}

TEST(SimAtSea, CompassDisturbanceHasItsVarianceAndCorrelationTime) {
  CompassParams p;
  p.sigma_deg = 1.2;
  p.markov_sigma_deg = 0.8;
  p.markov_tau_s = 60.0;
  CompassModel c(p, 4);
  const HullState h = level_hull(straight_truth(0.0, 75.0, 4.0));
  std::vector<double> d;
  Moments dist, total;
  const int n = 2000000;  // 10 Hz for 200000 s: 3300 correlation times
  d.reserve(n);
  for (int i = 0; i < n; ++i) {
    const CompassMeasurement m = c.measure(h, 0.1);
    d.push_back(m.disturbance_deg);
    dist.add(m.disturbance_deg);
    total.add(std::remainder(m.true_heading_deg() - 75.0, 360.0));
  }
  EXPECT_NEAR(dist.std(), 0.8, 0.06 * 0.8);  // effective samples ~1700: sd 1.7 %
  EXPECT_NEAR(dist.mean(), 0.0, 0.1);
  EXPECT_NEAR(total.std(), std::hypot(1.2, 0.8), 0.03 * std::hypot(1.2, 0.8));
  EXPECT_NEAR(autocorrelation(d, 1), std::exp(-0.1 / 60.0), 2e-4);
  EXPECT_NEAR(autocorrelation(d, 600), std::exp(-1.0), 0.06);  // one tau
}

TEST(SimAtSea, CompassHeelingErrorFollowsTheResidualTilt) {
  // A compass that levels its field measurement with (1 - k) of the true tilt is left with a tilt
  // k * roll about the hull's fore-aft axis: on a northerly heading that axis points along the
  // horizontal field, the tilted athwartships axis picks up the vertical field, and the heading
  // is off by atan(sin(k roll) tan(dip)); on an easterly heading roll leaves the heading alone.
  // Fully compensated (k = 0) or level, there is no error.
  const double dip = deg2rad(66.2);
  EXPECT_NEAR(compass_heeling_error_rad(0.7, deg2rad(5.0), deg2rad(2.0), dip, 0.0), 0.0, 1e-12);
  EXPECT_NEAR(compass_heeling_error_rad(0.7, 0.0, 0.0, dip, 0.2), 0.0, 1e-12);
  const double k = 0.1, roll = deg2rad(5.0);
  const double north = compass_heeling_error_rad(0.0, roll, 0.0, dip, k);
  EXPECT_NEAR(std::abs(north), std::atan(std::sin(k * roll) * std::tan(dip)), 1e-12);
  EXPECT_GT(std::abs(north), deg2rad(1.0));  // 1.1 deg from 0.5 deg of residual tilt
  EXPECT_NEAR(compass_heeling_error_rad(kPi<double> / 2, roll, 0.0, dip, k), 0.0, 1e-12);
  // Pitch does the same on an easterly heading.
  EXPECT_NEAR(std::abs(compass_heeling_error_rad(kPi<double> / 2, 0.0, roll, dip, k)), std::atan(std::sin(k * roll) * std::tan(dip)), 1e-12);
}

TEST(SimAtSea, ImuBiasesRandomWalkWithVarianceGrowingAsSigmaSquaredTimesT) {
  ImuParams p;
  p.accel_bias_walk = 1e-3;
  p.gyro_bias_walk = 2e-5;
  const HullState h = level_hull(straight_truth(0.0, 10.0, 3.0));
  Moments da, dg;
  const double T = 1000.0;
  for (std::uint64_t seed = 0; seed < 800; ++seed) {
    ImuModel imu(p, -1.0, seed);
    for (int i = 0; i < 1000; ++i) imu.measure(h, T / 1000.0);
    for (int k = 0; k < 3; ++k) {
      da.add(imu.accel_bias_frd()[k] - imu.initial_accel_bias_frd()[k]);
      dg.add(imu.gyro_bias_frd()[k] - imu.initial_gyro_bias_frd()[k]);
    }
  }
  // 2400 increments: sample std within ~1.4 % (sd); allow 7 %.
  EXPECT_NEAR(da.std(), 1e-3 * std::sqrt(T), 0.07 * 1e-3 * std::sqrt(T));
  EXPECT_NEAR(dg.std(), 2e-5 * std::sqrt(T), 0.07 * 2e-5 * std::sqrt(T));
  EXPECT_NEAR(da.mean(), 0.0, 4.5 * 1e-3 * std::sqrt(T) / std::sqrt(2400.0));
  // Off: the bias stays the seed's, exactly.
  ImuModel still(ImuParams{}, -1.0, 3);
  for (int i = 0; i < 100; ++i) still.measure(h, 0.02);
  EXPECT_EQ(still.accel_bias_frd(), still.initial_accel_bias_frd());
}

TEST(SimAtSea, Vn100AttitudeErrorIsSlowPlusWhite) {
  ImuParams p;
  p.pitch_roll_sigma_deg = 0.1;
  p.pitch_roll_markov_sigma_deg = 0.4;
  p.yaw_markov_sigma_deg = 1.0;
  p.attitude_markov_tau_s = 30.0;
  ImuModel imu(p, -1.0, 6);
  HullState h = level_hull(straight_truth(0.0, 120.0, 4.0));
  h.level = false;
  h.roll_rad = deg2rad(3.0);
  h.pitch_rad = deg2rad(2.0);
  std::vector<double> pe;
  Moments pitch, roll, yaw;
  const int n = 300000;  // 1 s steps: 10000 correlation times
  for (int i = 0; i < n; ++i) {
    const nmea::VnymrData d = imu.measure(h, 1.0);
    pe.push_back(d.pitch_deg - 2.0);
    pitch.add(d.pitch_deg - 2.0);
    roll.add(d.roll_deg - 3.0);
    yaw.add(std::remainder(d.yaw_deg - (120.0 + 1.0), 360.0));  // magnetic = true - (-1)
  }
  const double s = std::hypot(0.4, 0.1);  // ~0.41 deg: the VN-100's ~0.5 deg dynamic class
  EXPECT_NEAR(pitch.std(), s, 0.04 * s);
  EXPECT_NEAR(roll.std(), s, 0.04 * s);
  EXPECT_NEAR(yaw.std(), std::hypot(1.0, 1.0), 0.04 * std::sqrt(2.0));
  // Autocorrelation at one tau: the slow part's share times 1/e.
  EXPECT_NEAR(autocorrelation(pe, 30), 0.16 / 0.17 * std::exp(-1.0), 0.05);
}

TEST(SimAtSea, GpsLatencyIsReceiveTimeMinusTheUtcEpochAndTheErrorIsTheInjectedOne) {
  const Scenario sc = short_scenario();
  SimConfig c = at_sea_config(5, AtSeaEffects::standard());
  c.gps.latency_s = 0.23;
  const Simulator sim(sc, c, 5);
  const LocalTangentPlane plane(sc.datum.lat_deg, sc.datum.lon_deg, sc.datum.h_m);
  nmea::SampleDecoder dec;
  std::vector<std::pair<double, Eigen::Vector2d>> fixes;  // (epoch, decoded error at the epoch)
  const SimStats st = sim.run([](const TruthSample&) {}, [&](double t, const char*, std::string_view s) {
    const auto r = dec.decode(s, t);
    ASSERT_TRUE(r.ok()) << s;
    if (const auto* f = std::get_if<GpsFix>(&r.samples[0]); f && f->origin == Origin::gga) {
      ASSERT_TRUE(f->utc_s.has_value());
      const double epoch = eval::epoch_time(f->utc_s, c.utc_start_s, -1.0);
      EXPECT_NEAR(t - epoch, 0.23, 1e-9);
      fixes.emplace_back(epoch, plane.to_en(f->lat_deg, f->lon_deg) - sim.trajectory().at(epoch).pos_en);
    }
  });
  ASSERT_EQ(fixes.size(), st.gps_errors.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < fixes.size(); ++i) {
    const auto& g = st.gps_errors[i];
    EXPECT_NEAR(g.t_rx - g.t_fix, 0.23, 1e-12);
    EXPECT_DOUBLE_EQ(fixes[i].first, g.t_fix);
    worst = std::max(worst, (fixes[i].second - (g.markov_en + g.white_en)).norm());
  }
  EXPECT_LT(worst, 0.02);  // the sentence's 1e-5 minute resolution; at the receive time it would be ~1.4 m
}

TEST(SimAtSea, GstAndHdopThroughTheSentences) {
  const Scenario sc = short_scenario();
  SimConfig c = at_sea_config(9, AtSeaEffects::standard());
  c.gps.emit_gst = true;
  nmea::SampleDecoder dec;
  std::vector<double> gst_std, gga_hdop;
  const SimStats st = Simulator(sc, c, 9).run([](const TruthSample&) {}, [&](double t, const char*, std::string_view s) {
    const auto r = dec.decode(s, t);
    ASSERT_TRUE(r.ok()) << s;
    if (const auto* n = std::get_if<GpsNoise>(&r.samples[0])) {
      EXPECT_DOUBLE_EQ(n->std_lat_m, n->std_lon_m);
      gst_std.push_back(n->std_lat_m);
    } else if (const auto* f = std::get_if<GpsFix>(&r.samples[0]); f && f->origin == Origin::gga) {
      gga_hdop.push_back(*f->hdop);
    }
  });
  EXPECT_EQ(st.gst, st.gga);
  ASSERT_EQ(gst_std.size(), st.gps_errors.size());
  std::set<double> distinct;
  for (std::size_t i = 0; i < gst_std.size(); ++i) {
    const double h = st.gps_errors[i].hdop;
    EXPECT_NEAR(gga_hdop[i], h, 1e-9);
    EXPECT_NEAR(gst_std[i], std::hypot(c.gps.sigma_per_axis_m * h, c.gps.markov_sigma_m), 0.006);
    distinct.insert(h);
  }
  EXPECT_GE(distinct.size(), 2u);  // it varies over the run
}

TEST(SimAtSea, VnymrRoundTripsThroughTheDecoder) {
  // Noise-free VN-100 on a rolling, pitching, heaving, crabbing, heeling hull with lever arms:
  // the decoder's orientation is the truth's attitude (magnetic yaw, as VNYMR sends it), and the
  // decoded FLU specific force, rotated to ENU with the true attitude, plus gravity, is the IMU
  // point's true acceleration (the 3-D eq. 1 of docs/design.md, Attitude at sea). The writer is the decoder's exact inverse.
  const Scenario sc = scenario2();
  const SimConfig c = at_sea_config(13, AtSeaEffects::every());
  ImuParams p = c.imu;
  p.accel_sigma_mps2 = p.accel_bias_sigma_mps2 = p.accel_bias_walk = 0.0;
  p.gyro_sigma_rps = p.gyro_bias_sigma_rps = p.gyro_bias_walk = 0.0;
  p.mag_sigma_gauss = p.yaw_sigma_deg = p.pitch_roll_sigma_deg = 0.0;
  p.yaw_markov_sigma_deg = p.pitch_roll_markov_sigma_deg = 0.0;
  ASSERT_FALSE(p.lever_arm_frd.isZero());
  ImuModel imu(p, c.compass.variation_deg, 13);
  const HullMotion hull(make_trajectory(sc), c.hull, c.current, sc.motion.cruise_speed_mps);
  nmea::SentenceWriter w;
  nmea::SampleDecoder dec;
  Eigen::Matrix3d t_enu_ned;
  t_enu_ned << 0, 1, 0, 1, 0, 0, 0, 0, -1;
  const Eigen::Matrix3d t_frd_flu = Eigen::Vector3d(1, -1, -1).asDiagonal();
  const Eigen::Matrix3d var = Eigen::AngleAxisd(deg2rad(-c.compass.variation_deg), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  double worst_att = 0.0, worst_acc = 0.0, worst_gyro = 0.0, max_roll = 0.0;
  for (double t = 0.5; t < hull.duration(); t += 1.7) {
    const HullState h = hull.at(t);
    max_roll = std::max(max_roll, std::abs(h.roll_rad));
    const auto r = dec.decode(nmea::write_vnymr(w, imu.measure(h, 0.02)), t);
    ASSERT_TRUE(r.ok());
    const ImuSample& s = std::get<ImuSample>(r.samples[0]);
    ASSERT_TRUE(s.orientation.has_value());
    const Eigen::Matrix3d r_true = t_enu_ned * h.r_ned_frd() * t_frd_flu;  // FLU -> ENU, true yaw
    const Eigen::Quaterniond q_mag(t_enu_ned * var * h.r_ned_frd() * t_frd_flu);
    worst_att = std::max(worst_att, rad2deg(s.orientation->angularDistance(q_mag)));
    const Eigen::Vector3d a_enu = r_true * s.accel_mps2 - Eigen::Vector3d(0, 0, 9.81);
    const Eigen::Vector3d a_ned = h.point_accel_ned(p.lever_arm_frd);
    worst_acc = std::max(worst_acc, (a_enu - Eigen::Vector3d(a_ned.y(), a_ned.x(), -a_ned.z())).norm());
    worst_gyro = std::max(worst_gyro, (s.gyro_rps - frd_to_flu(h.body_rate_frd())).norm());
  }
  EXPECT_GT(max_roll, deg2rad(3.0));  // the hull really rolled
  EXPECT_LT(worst_att, 2e-3);    // deg: VNYMR's 3 decimals
  EXPECT_LT(worst_acc, 2e-3);    // m/s^2: 3 decimals plus the attitude's rounding times g
  EXPECT_LT(worst_gyro, 1.0e-6);  // rad/s: 6 decimals
}

TEST(SimAtSea, CurrentMakesCourseOverGroundDifferFromHeadingThroughTheSentences) {
  const Scenario sc = scenario1();  // 196.5 deg, 4 m/s
  SimConfig c;
  const double course = make_trajectory(sc).at(10.0).heading_deg();
  c.current = {0.5, 0.5, course + 90.0, course + 90.0};
  const double crab = rad2deg(std::atan2(0.5, 4.0));
  nmea::SampleDecoder dec;
  Moments cog, hdg;
  double diff_min = 1e9, diff_max = -1e9;  // truth: course over ground - heading
  Simulator(sc, c, 2).run(
      [&](const TruthSample& s) {
        const double d = std::remainder(s.course_deg - s.heading_deg, 360.0);
        diff_min = std::min(diff_min, d);
        diff_max = std::max(diff_max, d);
      },
      [&](double t, const char*, std::string_view s) {
        const auto r = dec.decode(s, t);
        for (int i = 0; i < r.count; ++i) {
          if (const auto* v = std::get_if<GpsVelocity>(&r.samples[i])) cog.add(std::remainder(*v->course_true_deg - course, 360.0));
          if (const auto* h = std::get_if<CompassHeading>(&r.samples[i])) hdg.add(std::remainder(h->heading_deg - course, 360.0));
        }
      });
  EXPECT_NEAR(diff_min, crab, 1e-9);
  EXPECT_NEAR(diff_max, crab, 1e-9);
  EXPECT_NEAR(cog.mean(), 0.0, 0.2);    // 1364 fixes of ~1.4 deg COG noise: sd 0.04 deg
  EXPECT_NEAR(hdg.mean(), -crab, 0.1);  // 13634 readings of 1.5 deg: sd 0.013 deg
}

TEST(SimAtSea, SurveyIsAThirtyMinuteLawnMowerOnOpenWaterOffTheIsleOfWight) {
  const Scenario sc = survey();
  const Trajectory traj = make_trajectory(sc);
  EXPECT_NEAR(traj.duration(), 1804.5, 1.0);
  ASSERT_EQ(sc.waypoints.size(), 12u);
  ASSERT_EQ(sc.waypoint_names.size(), 12u);
  int turns = 0;
  for (const auto& s : traj.segments())
    if (s.kind == Segment::Kind::turn) {
      ++turns;
      EXPECT_NEAR(std::abs(s.yaw_rate * s.duration), kPi<double> / 2, 1e-4);  // waypoints rounded to 1e-5 deg
    }
  EXPECT_EQ(turns, 10);
  const LocalTangentPlane plane(sc.datum.lat_deg, sc.datum.lon_deg, 0.0);
  for (std::size_t i = 0; i < sc.waypoints.size(); i += 2) {
    const Eigen::Vector2d a = plane.to_en(sc.waypoints[i]), b = plane.to_en(sc.waypoints[i + 1]);
    EXPECT_NEAR(std::abs(b.y() - a.y()), 850.0, 1.0);  // N-S lines of 850 m
    EXPECT_NEAR(b.x(), a.x(), 0.5);
    EXPECT_NEAR(a.x(), 99.7 * (static_cast<double>(i) / 2.0), 1.0);  // 100 m apart (i is even)
  }
  for (const auto& w : sc.waypoints) {  // Sandown Bay, the box of docs/scenarios.md
    EXPECT_GE(w.lat_deg, 50.640);
    EXPECT_LE(w.lat_deg, 50.648);
    EXPECT_GE(w.lon_deg, -1.135);
    EXPECT_LE(w.lon_deg, -1.127);
  }
}

// Issue 8's defects, each reproduced (these tests fail on the engine before the split into parts)
// and the tests that used to hide them, made strict.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "engine/engine_test_util.hpp"
#include "usv_fusion/engine.hpp"
#include "usv_fusion/engine/config/presets.hpp"
#include "usv_fusion/nmea/decoder.hpp"
#include "usv_fusion/nmea/sentence_writer.hpp"

using namespace usv_fusion;
using usv_fusion::testing::LineScenario;
using usv_fusion::testing::true_heading;

namespace {

template <class E> void feed(E& e, const std::vector<SensorSample>& s) {
  for (const auto& x : s) e.push(x);
}

// The line scenario's sensors are the paper's (white GPS noise, no latency).
EngineConfig datum_config(const LineScenario& sc) {
  EngineConfig c = paper_conditions();
  c.datum.use_configured = true;
  c.datum.lat_deg = sc.lat0;
  c.datum.lon_deg = sc.lon0;
  return c;
}

double pos_error(const NavState& s, const LineScenario& sc) {
  return (Eigen::Vector2d(s.east_m, s.north_m) - sc.truth_en(s.t)).norm();
}

/// Pushes every sample a sentence decodes to.
template <class E> void push_sentence(E& e, nmea::SampleDecoder& d, std::string_view sentence, double t) {
  const nmea::DecodeResult r = d.decode(sentence, t);
  ASSERT_EQ(r.error, nmea::Error::none) << sentence;
  for (int i = 0; i < r.count; ++i) e.push(r.samples[static_cast<std::size_t>(i)]);
}

/// "$" + body + "*hh" with the NMEA checksum.
std::string with_checksum(const std::string& body) {
  unsigned cs = 0;
  for (char c : body) cs ^= static_cast<unsigned char>(c);
  char tail[8];
  std::snprintf(tail, sizeof tail, "*%02X", cs);
  return "$" + body + tail;
}

/// A filter whose predict or reset fails on request (defects 6 and 7).
template <class M> class FaultyUkf : public Ukf<M> {
 public:
  using Ukf<M>::Ukf;
  static inline bool fail_predict = false, fail_reset = false;
  FilterStatus predict(double dt, const typename M::Input& u, const typename M::StateCov& Q) {
    if (fail_predict) return FilterStatus::fault_not_pd;
    return Ukf<M>::predict(dt, u, Q);
  }
  FilterStatus reset(const typename M::State& x, const typename M::StateCov& P) {
    if (fail_reset) return FilterStatus::fault_not_pd;
    return Ukf<M>::reset(x, P);
  }
};

}  // namespace

// Defect 1: the last IMU reading drove the filter across the whole span after the IMU went silent,
// with IMU-grade noise, and state_at had no horizon.
TEST(EngineDefects, HeldImuReadingEndsAtTheImuTimeout) {
  LineScenario sc;
  FusionEngine e(datum_config(sc));
  feed(e, sc.samples(0.0, 60.0));
  ImuSample last;  // one last reading of 0.3 m/s^2 forward, then the IMU is silent
  last.t = 60.01;
  last.accel_mps2 = Eigen::Vector3d(0.3, 0.0, 9.81);
  e.push(last);
  // 30 s ahead: refused (stale), or at worst a constant-velocity guess; never 0.3 m/s^2 for 30 s.
  const NavState far = e.state_at(last.t + 30.0);
  EXPECT_TRUE(!far.valid() || pos_error(far, sc) < 10.0) << "state_at(+30 s) off by " << pos_error(far, sc) << " m";
  // Everything silent for 10 s, then a fix at the truth: the prediction must not have run away.
  const auto gated = e.counters().gps_gated, used = e.counters().gps_used;
  e.push(sc.fix(70.0, 70.0));
  EXPECT_EQ(e.counters().gps_gated, gated);
  EXPECT_EQ(e.counters().gps_used, used + 1);
}

TEST(EngineDefects, StateAtRefusesHorizonsBeyondTheLimit) {
  LineScenario sc;
  FusionEngine e(datum_config(sc));
  feed(e, sc.samples(0.0, 30.0));
  const double h = e.config().timing.max_horizon_s;
  EXPECT_TRUE(e.state_at(e.time() + 0.5 * h).valid());
  const NavState s = e.state_at(e.time() + 2.0 * h);
  EXPECT_FALSE(s.valid());
  EXPECT_TRUE(s.flags & kNavStale);
  EXPECT_TRUE(std::isfinite(s.lat_deg) && std::isfinite(s.east_m));
}

// Defect 2: RMC/GLL/VTG mode E (dead reckoning) passed as a measurement, and a quality-6 GGA did
// not keep the estimated RMC out.
TEST(EngineDefects, DeadReckonedFixesAreNeverFused) {
  LineScenario sc;
  FusionEngine e(datum_config(sc));
  nmea::SampleDecoder d;
  nmea::SentenceWriter w;
  auto epoch = [&](double t, int quality, char mode, const Eigen::Vector2d& offset) {
    const LatLon ll = sc.plane().from_en(sc.truth_en(t) + offset);
    nmea::GgaData g;
    g.utc_s = 36000.0 + t;
    g.lat_deg = ll.lat_deg;
    g.lon_deg = ll.lon_deg;
    g.quality = quality;
    g.num_sats = 8;
    push_sentence(e, d, std::string(nmea::write_gga(w, g)), t + 0.05);
    nmea::RmcData r;
    r.utc_s = g.utc_s;
    r.lat_deg = ll.lat_deg;
    r.lon_deg = ll.lon_deg;
    r.sog_mps = sc.speed;
    r.cog_true_deg = sc.heading_deg;
    r.mode = mode;
    push_sentence(e, d, std::string(nmea::write_rmc(w, r)), t + 0.12);
  };
  for (int k = 0; k <= 20; ++k) {
    e.push(true_heading(k, sc.heading_deg));
    epoch(k, 1, 'A', Eigen::Vector2d::Zero());
  }
  ASSERT_TRUE(e.initialised());
  const auto used = e.counters().gps_used, vel_used = e.counters().velocity_used;
  for (int k = 21; k <= 30; ++k) {  // the receiver dead-reckons, drifting away
    e.push(true_heading(k, sc.heading_deg));
    epoch(k, 6, 'E', Eigen::Vector2d(0.3 * (k - 20), 0.0));
  }
  EXPECT_EQ(e.counters().gps_used, used) << "dead-reckoned fixes were fused";
  EXPECT_EQ(e.counters().velocity_used, vel_used) << "dead-reckoned velocities were fused";
}

// Defect 3: RTK noise was raised to the autonomous floor. Each class keeps its own noise.
TEST(EngineDefects, EachFixQualityClassHasItsOwnNoise) {
  auto converged_std = [](FixQuality q) {
    LineScenario sc;
    EngineConfig c = datum_config(sc);
    c.gps.use_velocity = false;
    FusionEngine e(c);
    for (int k = 0; k <= 60; ++k) {
      e.push(true_heading(k, sc.heading_deg));
      GpsFix f = sc.fix(k, k);
      f.quality = q;
      e.push(f);
    }
    EXPECT_TRUE(e.initialised());
    return e.state().std_east_m;
  };
  const double autonomous = converged_std(FixQuality::gps), dgps = converged_std(FixQuality::dgps);
  const double rtk_float = converged_std(FixQuality::rtk_float), rtk_fixed = converged_std(FixQuality::rtk_fixed);
  EXPECT_LT(dgps, 0.7 * autonomous);
  EXPECT_LT(rtk_float, 0.7 * dgps);
  EXPECT_LT(rtk_fixed, 0.1) << "RTK fixed (0.05 m) raised to a floor";
  EXPECT_LT(rtk_fixed, 0.3 * rtk_float);
}

// Defect 4: at 10 Hz the receive-time de-duplication dropped real fixes; the UTC is the epoch key.
TEST(EngineDefects, EveryEpochIsUsedAtHighRates) {
  for (const double rate : {1.0, 5.0, 10.0, 20.0}) {
    LineScenario sc;
    FusionEngine e(datum_config(sc));
    const int n = static_cast<int>(60.0 * rate);
    std::uint64_t pushed = 0;
    for (int k = 0; k <= n; ++k) {
      const double t = k / rate;
      if (k % static_cast<int>(std::max(1.0, rate / 10.0)) == 0) e.push(true_heading(t, sc.heading_deg));
      GpsFix f = sc.fix(t + 0.01, t);  // UTC 10:00:00 + t, received 10 ms later
      e.push(f);
      ++pushed;
      GpsVelocity v;
      v.t = t + 0.015;
      v.utc_s = f.utc_s;
      v.speed_mps = sc.speed;
      v.course_true_deg = sc.heading_deg;
      e.push(v);
    }
    const auto& c = e.counters();
    EXPECT_EQ(c.gps_redundant, 0u) << rate << " Hz";
    EXPECT_EQ(c.velocity_redundant, 0u) << rate << " Hz";
    EXPECT_GE(c.gps_used + c.gps_gated, pushed - 3) << rate << " Hz";  // all but the fixes before initialisation
  }
}

// Defect 5: HDT and HDG of one compass reading were fused as two independent measurements.
TEST(EngineDefects, OneHeadingSentenceTypePerCompass) {
  auto run = [](bool both) {
    LineScenario sc;
    FusionEngine e(datum_config(sc));
    nmea::SampleDecoder d;
    for (const auto& x : sc.samples(0.0, 60.0)) {
      if (const auto* h = std::get_if<CompassHeading>(&x)) {
        char hdt[48], hdg[64];
        std::snprintf(hdt, sizeof hdt, "HCHDT,%.1f,T", h->heading_deg);
        std::snprintf(hdg, sizeof hdg, "HCHDG,%.1f,,,0.0,E", h->heading_deg);
        push_sentence(e, d, with_checksum(hdt), h->t);
        if (both) push_sentence(e, d, with_checksum(hdg), h->t + 0.004);
      } else {
        e.push(x);
      }
    }
    return e.state().std_heading_deg;
  };
  const double single = run(false), both = run(true);
  EXPECT_NEAR(both, single, 0.02 * single) << "HDT + HDG of one reading fused twice";
}

// Defect 6: after a fault re-initialisation the sample was counted a second time.
TEST(EngineDefects, EverySampleCountedOnceThroughAPredictFault) {
  using Faulty = FaultyUkf<UsvBiasModel<double>>;
  LineScenario sc;
  BasicFusionEngine<Faulty> e(datum_config(sc));
  const auto samples = sc.samples(0.0, 40.0);
  std::uint64_t pushed = 0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    Faulty::fail_predict = (i == samples.size() / 2);
    e.push(samples[i]);
    ++pushed;
  }
  Faulty::fail_predict = false;
  EXPECT_GE(e.counters().fault_reinits, 1u);
  EXPECT_EQ(e.counters().samples(), pushed);
}

// Defect 7a: the result of filter reset was ignored: a failed reset still claimed "initialised".
TEST(EngineDefects, AFailedFilterResetIsNotAnInitialisation) {
  using Faulty = FaultyUkf<UsvBiasModel<double>>;
  LineScenario sc;
  Faulty::fail_reset = true;
  BasicFusionEngine<Faulty> e(datum_config(sc));
  feed(e, sc.samples(0.0, 10.0));
  Faulty::fail_reset = false;
  EXPECT_FALSE(e.initialised());
  EXPECT_FALSE(e.state().valid());
  feed(e, sc.samples(10.02, 20.0));  // the next good reset initialises
  EXPECT_TRUE(e.initialised());
}

// Defect 7b: RMC's magnetic variation was parsed but never used: HDM alone fell back to 0.
TEST(EngineDefects, MagneticHeadingUsesTheGpsVariation) {
  LineScenario sc;
  FusionEngine e(datum_config(sc));  // configured variation: 0
  nmea::SampleDecoder d;
  nmea::SentenceWriter w;
  for (int k = 0; k <= 5; ++k) {
    const LatLon ll = sc.plane().from_en(sc.truth_en(k));
    nmea::RmcData r;
    r.utc_s = 36000.0 + k;
    r.lat_deg = ll.lat_deg;
    r.lon_deg = ll.lon_deg;
    r.sog_mps = sc.speed;
    r.cog_true_deg = sc.heading_deg;
    r.mag_var_deg = -2.0;  // 2 deg W
    push_sentence(e, d, std::string(nmea::write_rmc(w, r)), k + 0.05);
    char hdm[32];
    std::snprintf(hdm, sizeof hdm, "HCHDM,%.1f,M", sc.heading_deg + 2.0);  // magnetic = true - variation
    push_sentence(e, d, with_checksum(hdm), k + 0.1);
  }
  ASSERT_TRUE(e.initialised());
  EXPECT_NEAR(e.state().heading_deg, sc.heading_deg, 0.3);
}

// The tests that hid these, made strict: duplicate stamps must not make the filter over-confident
// in any state, and a long gap must re-initialise every state, not only the position.
TEST(EngineDefects, DuplicateStampsChangeNothing) {
  LineScenario sc;
  FusionEngine once(datum_config(sc)), twice(datum_config(sc));
  for (const auto& x : sc.samples(0.0, 30.0)) {
    once.push(x);
    twice.push(x);
    twice.push(x);  // every sample twice, same stamp
  }
  const NavState a = once.state(), b = twice.state();
  ASSERT_TRUE(b.valid());
  EXPECT_NEAR(b.east_m, a.east_m, 0.05);
  EXPECT_NEAR(b.ve_mps, a.ve_mps, 0.01);
  EXPECT_NEAR(b.heading_deg, a.heading_deg, 0.05);
  EXPECT_NEAR(b.std_east_m, a.std_east_m, 0.02 * a.std_east_m);
  EXPECT_NEAR(b.std_ve_mps, a.std_ve_mps, 0.02 * a.std_ve_mps);
  EXPECT_NEAR(b.std_heading_deg, a.std_heading_deg, 0.02 * a.std_heading_deg);
  // 10 minutes of silence, then data again: re-initialised, not a 10-minute extrapolation.
  feed(twice, sc.samples(630.0, 660.0));
  EXPECT_EQ(twice.counters().gap_reinits, 1u);
  const NavState s = twice.state();
  ASSERT_TRUE(s.valid());
  EXPECT_LT(pos_error(s, sc), 4.0);
  EXPECT_NEAR(s.ve_mps, sc.truth_v().x(), 0.3);
  EXPECT_NEAR(s.vn_mps, sc.truth_v().y(), 0.3);
  EXPECT_LT(s.std_east_m, 3.0);
}

TEST(EngineDefects, StateAtPredictsWithTheHeldImuWithoutChangingTheEngine) {
  LineScenario sc;  // realistic IMU noise, not a zero input
  FusionEngine e(datum_config(sc));
  feed(e, sc.samples(0.0, 60.0));
  const NavState now = e.state();
  const double h = 0.5 * e.config().timing.max_horizon_s;
  const NavState later = e.state_at(now.t + h);
  EXPECT_DOUBLE_EQ(e.state().east_m, now.east_m);
  EXPECT_DOUBLE_EQ(e.time(), now.t);
  ASSERT_TRUE(later.valid());
  EXPECT_NEAR(later.east_m - now.east_m, h * now.ve_mps, 0.1);
  EXPECT_NEAR(later.north_m - now.north_m, h * now.vn_mps, 0.1);
  EXPECT_LT(pos_error(later, sc), 3.0);
  EXPECT_GT(later.std_east_m, now.std_east_m);
  EXPECT_FALSE(later.flags & kNavImuOk);  // past the IMU timeout: the no-IMU model
}

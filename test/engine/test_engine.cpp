// FusionEngine behaviour: initialisation, gating and resets, GPS quality, timeouts and dead
// reckoning, time going backwards, duplicate stamps, long gaps, bad input, every sample counted.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "engine/engine_test_util.hpp"
#include "usv_fusion/engine.hpp"
#include "usv_fusion/engine/config/presets.hpp"
#include "usv_fusion/filter/ekf.hpp"

using namespace usv_fusion;
using usv_fusion::testing::LineScenario;
using usv_fusion::testing::true_heading;

namespace {

template <class E> void feed(E& e, const std::vector<SensorSample>& s) {
  for (const auto& x : s) e.push(x);
}

double pos_error(const NavState& s, const LineScenario& sc) {
  return (Eigen::Vector2d(s.east_m, s.north_m) - sc.truth_en(s.t)).norm();
}

double heading_error_deg(const NavState& s, const LineScenario& sc) {
  return std::abs(rad2deg(wrap_pi(deg2rad(s.heading_deg - sc.heading_deg))));
}

// The line scenario's sensors are the paper's (white GPS noise, no latency).
EngineConfig datum_config(const LineScenario& sc) {
  EngineConfig c = paper_conditions();
  c.datum.use_configured = true;
  c.datum.lat_deg = sc.lat0;
  c.datum.lon_deg = sc.lon0;
  return c;
}

GpsFix fix_at(const LineScenario& sc, double t, const Eigen::Vector2d& offset = Eigen::Vector2d::Zero()) {
  return sc.fix(t, t, offset);
}

}  // namespace

TEST(Engine, NotInitialisedUntilConfirmedPositionAndHeading) {
  LineScenario sc;
  FusionEngine e(datum_config(sc));
  EXPECT_FALSE(e.state().valid());
  e.push(true_heading(0.0, 30.0));
  for (int k = 0; k < e.config().init.confirm_fixes; ++k) {
    EXPECT_FALSE(e.initialised());
    e.push(fix_at(sc, k));
  }
  ASSERT_TRUE(e.initialised());  // confirm_fixes consistent fixes and a heading
  e.push(true_heading(2.0, 30.0));
  const NavState s = e.state();
  EXPECT_TRUE(s.valid());
  EXPECT_NEAR(s.heading_deg, 30.0, 0.5);
  const Eigen::Vector2d last = sc.truth_en(e.config().init.confirm_fixes - 1);
  EXPECT_NEAR(s.east_m, last.x(), 1e-6);
  EXPECT_NEAR(s.north_m, last.y(), 1e-6);
  EXPECT_EQ(e.counters().waiting_for_init, 1u + e.config().init.confirm_fixes);
}

TEST(Engine, OriginIsTheFirstConfirmedFixWithoutDatum) {
  LineScenario sc;
  FusionEngine e(paper_conditions());  // no datum configured
  GpsFix bad = fix_at(sc, 0.0);
  bad.quality = FixQuality::invalid;
  e.push(bad);
  GpsFix wild = fix_at(sc, 1.0, {5000.0, 0.0});  // one wild fix is never the origin
  e.push(wild);
  for (int k = 2; k <= 4; ++k) e.push(fix_at(sc, k));
  e.push(true_heading(4.05, 30.0));
  ASSERT_TRUE(e.initialised());
  const LatLon ll = sc.plane().from_en(sc.truth_en(4.0));
  EXPECT_NEAR(e.state().origin_lat_deg, ll.lat_deg, 1e-12);
  EXPECT_NEAR(e.state().origin_lon_deg, ll.lon_deg, 1e-12);
  EXPECT_NEAR(e.state().east_m, 0.0, 1e-9);
  EXPECT_EQ(e.counters().gps_no_fix, 1u);
}

TEST(Engine, ConvergesOnAStraightLine) {
  LineScenario sc;
  FusionEngine e(datum_config(sc));
  feed(e, sc.samples(0.0, 300.0));
  const NavState s = e.state();
  ASSERT_TRUE(s.valid());
  EXPECT_LT(pos_error(s, sc), 2.5);
  EXPECT_LT(heading_error_deg(s, sc), 1.5);
  EXPECT_NEAR(s.ve_mps, sc.truth_v().x(), 0.3);
  EXPECT_NEAR(s.vn_mps, sc.truth_v().y(), 0.3);
  EXPECT_TRUE(s.flags & kNavGpsAided);
  EXPECT_TRUE(s.flags & kNavCompassAided);
  EXPECT_TRUE(s.flags & kNavImuOk);
  EXPECT_FALSE(s.dead_reckoning());
  EXPECT_EQ(e.counters().samples(), sc.samples(0.0, 300.0).size());
  EXPECT_GT(e.counters().gps_used, 290u);
  EXPECT_GT(e.counters().compass_used, 2900u);
}

TEST(Engine, EkfEngineRunsTheSameTemplates) {
  LineScenario sc;
  BasicFusionEngine<Ekf<UsvModel<double>>> e(datum_config(sc));
  feed(e, sc.samples(0.0, 200.0));
  ASSERT_TRUE(e.state().valid());
  EXPECT_LT(pos_error(e.state(), sc), 2.5);
}

TEST(Engine, SingleGpsJumpIsRejectedAndCounted) {
  LineScenario sc;
  FusionEngine e(datum_config(sc));
  feed(e, sc.samples(0.0, 100.0));
  NavState before = e.state();
  const auto gated = e.counters().gps_gated, implausible = e.counters().gps_implausible;
  // 60 m in 0.5 s after the last fix: a vessel cannot do that (plausibility.max_speed_mps).
  e.push(fix_at(sc, 100.5, Eigen::Vector2d(60.0, 0.0)));
  EXPECT_EQ(e.counters().gps_implausible, implausible + 1);
  EXPECT_EQ(e.counters().gps_gated, gated);
  // 15 m: possible, but not what the filter predicts: gated.
  before = e.state();
  e.push(fix_at(sc, 100.6, Eigen::Vector2d(15.0, 0.0)));
  EXPECT_EQ(e.counters().gps_gated, gated + 1);
  const NavState after = e.state();
  EXPECT_LT((Eigen::Vector2d(after.east_m, after.north_m) - Eigen::Vector2d(before.east_m, before.north_m)).norm(),
            3.0);
}

TEST(Engine, RunOfRejectionsResetsToTheMeasurement) {
  LineScenario sc;
  EngineConfig c = datum_config(sc);
  c.gps.use_velocity = false;
  FusionEngine e(c);
  feed(e, sc.samples(0.0, 60.0));
  const auto gated = e.counters().gps_gated;
  // The receiver's position jumps for good by 40 m (e.g. a datum switch): after a run of rejected
  // fixes that agree with each other, follow it.
  for (int k = 1; k <= c.gate.max_consecutive_rejections; ++k) e.push(fix_at(sc, 60.0 + k, {40.0, 0.0}));
  EXPECT_EQ(e.counters().gps_implausible, 0u);
  EXPECT_EQ(e.counters().gps_gated - gated, static_cast<std::uint64_t>(c.gate.max_consecutive_rejections));
  EXPECT_EQ(e.counters().gps_resets, 1u);
  const NavState s = e.state();
  EXPECT_NEAR(s.east_m, sc.truth_en(s.t).x() + 40.0, 1e-6);
  EXPECT_NEAR(s.std_east_m, 2.5, 1e-9);
}

TEST(Engine, CompassJumpIsGated) {
  LineScenario sc;
  FusionEngine e(datum_config(sc));
  feed(e, sc.samples(0.0, 60.0));
  const auto gated = e.counters().compass_gated;
  e.push(true_heading(60.05, sc.heading_deg + 45.0));
  EXPECT_EQ(e.counters().compass_gated, gated + 1);
  EXPECT_LT(heading_error_deg(e.state(), sc), 2.0);
}

TEST(Engine, MagneticHeadingUsesVariation) {
  LineScenario sc;
  EngineConfig c = datum_config(sc);
  c.init.confirm_fixes = 1;
  c.compass.magnetic_variation_deg = -2.0;  // 2 deg West
  FusionEngine e(c);
  e.push(fix_at(sc, 0.0));
  CompassHeading h;
  h.t = 0.0;
  h.heading_deg = 32.0;  // magnetic, no variation in the sentence: configured one applies
  h.is_true = false;
  e.push(h);
  ASSERT_TRUE(e.initialised());
  EXPECT_NEAR(e.state().heading_deg, 30.0, 1e-9);

  FusionEngine e2(c);
  e2.push(fix_at(sc, 0.0));
  h.deviation_deg = 1.0;   // already applied by the decoder: informative only
  h.variation_deg = 3.0;   // sent: wins over the configured one
  e2.push(h);
  EXPECT_NEAR(e2.state().heading_deg, 35.0, 1e-9);
}

TEST(Engine, GpsQualityDecidesUse) {
  LineScenario sc;
  FusionEngine e(datum_config(sc));
  feed(e, sc.samples(0.0, 20.0));
  GpsFix f = fix_at(sc, 20.5);
  f.num_sats = 3;
  e.push(f);
  f = fix_at(sc, 20.6);
  f.utc_s = 2000;
  f.hdop = 25.0;
  e.push(f);
  f = fix_at(sc, 20.7);
  f.utc_s = 2001;
  f.quality = FixQuality::estimated;
  e.push(f);
  EXPECT_EQ(e.counters().gps_low_quality, 2u);
  EXPECT_EQ(e.counters().gps_not_measured, 1u);
  GpsFix nofix;
  nofix.t = 20.8;
  e.push(nofix);
  EXPECT_EQ(e.counters().gps_no_fix, 1u);
}

TEST(Engine, GstReplacesHdopNoiseModel) {
  LineScenario sc;
  EngineConfig c = datum_config(sc);
  c.gps.use_velocity = false;
  c.gate.max_consecutive_rejections = 1000;
  c.init.confirm_fixes = 1;
  FusionEngine a(c), b(c);
  for (auto* e : {&a, &b}) {
    e->push(fix_at(sc, 0.0));
    e->push(true_heading(0.0, 30.0));
  }
  GpsNoise gst;
  gst.t = 0.9;
  gst.std_lat_m = 0.6;
  gst.std_lon_m = 0.6;
  b.push(gst);
  a.push(fix_at(sc, 1.0));
  b.push(fix_at(sc, 1.0));
  EXPECT_LT(b.state().std_east_m, a.state().std_east_m * 0.5);
  EXPECT_EQ(b.counters().gst_received, 1u);
}

TEST(Engine, RedundantFixesOfOneEpochAreCountedNotUsedTwice) {
  LineScenario sc;
  FusionEngine e(datum_config(sc));
  feed(e, sc.samples(0.0, 10.0));
  const auto used = e.counters().gps_used;
  GpsFix gga = fix_at(sc, 10.5);
  GpsFix rmc = gga;
  rmc.origin = Origin::rmc;
  rmc.quality.reset();
  rmc.num_sats.reset();
  rmc.hdop.reset();
  rmc.t = 10.52;
  e.push(gga);
  e.push(rmc);
  EXPECT_EQ(e.counters().gps_used, used + 1);
  EXPECT_GE(e.counters().gps_redundant, 1u);
}

TEST(Engine, DeadReckoningFlagDuringGpsOutageAndRecovery) {
  LineScenario sc;
  FusionEngine e(datum_config(sc));
  auto s = sc.samples(0.0, 150.0);
  for (const auto& x : s) {
    const double t = sample_time(x);
    const bool gps = std::holds_alternative<GpsFix>(x) || std::holds_alternative<GpsVelocity>(x);
    if (gps && t > 100.0 && t < 130.0) continue;  // 30 s outage
    e.push(x);
    if (std::abs(t - 120.0) < 1e-9) {
      EXPECT_TRUE(e.state().dead_reckoning());
      EXPECT_FALSE(e.state().flags & kNavGpsAided);
      EXPECT_LT(pos_error(e.state(), sc), 10.0);
    }
  }
  EXPECT_FALSE(e.state().dead_reckoning());
  EXPECT_LT(pos_error(e.state(), sc), 3.0);
}

TEST(Engine, MissingImuPredictsAtConstantVelocity) {
  LineScenario sc;
  FusionEngine e(datum_config(sc));
  for (const auto& x : sc.samples(0.0, 120.0))
    if (!std::holds_alternative<ImuSample>(x)) e.push(x);
  ASSERT_TRUE(e.state().valid());
  EXPECT_FALSE(e.state().flags & kNavImuOk);
  EXPECT_LT(pos_error(e.state(), sc), 3.0);
  EXPECT_LT(heading_error_deg(e.state(), sc), 2.0);
}

TEST(Engine, MissingCompassInitialisesFromCourseOverGround) {
  LineScenario sc;
  FusionEngine e(datum_config(sc));
  for (const auto& x : sc.samples(0.0, 120.0))
    if (!std::holds_alternative<CompassHeading>(x)) e.push(x);
  ASSERT_TRUE(e.initialised());
  EXPECT_FALSE(e.state().flags & kNavCompassAided);
  EXPECT_LT(pos_error(e.state(), sc), 3.0);
}

TEST(Engine, TimeGoingBackwards) {
  LineScenario sc;
  FusionEngine e(datum_config(sc));
  feed(e, sc.samples(0.0, 50.0));
  const double t = e.time();
  // Slightly older than the filter: applied at the filter's time.
  e.push(true_heading(t - 0.01, 30.0));
  EXPECT_EQ(e.counters().out_of_order, 0u);
  // Clearly older: dropped and counted.
  e.push(true_heading(t - 1.0, 30.0));
  EXPECT_EQ(e.counters().out_of_order, 1u);
  EXPECT_DOUBLE_EQ(e.time(), t);
  // Far older: a new time base; the engine re-initialises from the samples that follow.
  auto again = sc.samples(0.0, 20.0);
  feed(e, again);
  EXPECT_EQ(e.counters().time_resets, 1u);
  EXPECT_EQ(e.counters().initialisations, 2u);
  ASSERT_TRUE(e.state().valid());
  EXPECT_LT(pos_error(e.state(), sc), 5.0);
}

TEST(Engine, DuplicateStampsAndLongGaps) {
  LineScenario sc;
  FusionEngine e(datum_config(sc));
  auto s = sc.samples(0.0, 30.0);
  for (const auto& x : s) {
    e.push(x);
    e.push(x);  // every sample twice, same stamp
  }
  ASSERT_TRUE(e.state().valid());
  EXPECT_TRUE(e.state().covariance.allFinite());
  EXPECT_LT(pos_error(e.state(), sc), 3.0);
  // 10 minutes of silence, then data again: re-initialised, not a 10-minute extrapolation.
  feed(e, sc.samples(630.0, 660.0));
  EXPECT_EQ(e.counters().gap_reinits, 1u);
  ASSERT_TRUE(e.state().valid());
  EXPECT_LT(pos_error(e.state(), sc), 4.0);
}

TEST(Engine, BadInputIsCountedNeverNaN) {
  LineScenario sc;
  FusionEngine e(datum_config(sc));
  feed(e, sc.samples(0.0, 20.0));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  ImuSample imu;
  imu.t = 20.01;
  imu.accel_mps2 = Eigen::Vector3d(nan, 0, 9.8);
  e.push(imu);
  imu.accel_mps2 = Eigen::Vector3d(500.0, 0, 9.8);
  e.push(imu);
  GpsFix f = fix_at(sc, 20.02);
  f.lat_deg = nan;
  e.push(f);
  CompassHeading h;
  h.t = nan;
  e.push(h);
  GpsVelocity v;
  v.t = 20.03;
  v.speed_mps = -1.0;
  e.push(v);
  EXPECT_EQ(e.counters().non_finite, 4u);
  EXPECT_EQ(e.counters().imu_rejected, 1u);
  const NavState s = e.state();
  EXPECT_TRUE(s.valid());
  EXPECT_TRUE(std::isfinite(s.lat_deg) && std::isfinite(s.heading_deg) && s.covariance.allFinite());
}

TEST(Engine, StateAtPredictsWithoutChangingTheEngine) {
  LineScenario sc;
  sc.accel_std = 0.0;  // the held IMU input is then zero: a constant-velocity prediction
  FusionEngine e(datum_config(sc));
  feed(e, sc.samples(0.0, 60.0));
  const NavState now = e.state();
  const NavState later = e.state_at(now.t + 2.0);
  EXPECT_DOUBLE_EQ(e.state().east_m, now.east_m);
  EXPECT_NEAR(later.east_m - now.east_m, 2.0 * now.ve_mps, 0.05);
  EXPECT_GT(later.std_east_m, now.std_east_m);
}

TEST(Engine, RejectsAnInvalidConfiguration) {
  EXPECT_NO_THROW(FusionEngine{});
  EngineConfig c;
  c.gate.probability = 1.5;
  EXPECT_THROW(FusionEngine{c}, std::invalid_argument);
  c = EngineConfig{};
  c.compass.std_deg = 0.0;
  EXPECT_THROW(FusionEngine{c}, std::invalid_argument);
}

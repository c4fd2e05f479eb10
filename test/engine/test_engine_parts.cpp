// The engine's parts, each on its own (engine/*.hpp): TimeBase, Propagator, ImuLeveller,
// GpsPolicy, CompassPolicy, Initialiser, GatedChannel, NavStateBuilder, the counters.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "usv_fusion/core/frames.hpp"
#include "usv_fusion/core/time_grid.hpp"
#include "usv_fusion/engine/compass_policy.hpp"
#include "usv_fusion/engine/counters.hpp"
#include "usv_fusion/engine/gated_channel.hpp"
#include "usv_fusion/engine/gps_policy.hpp"
#include "usv_fusion/engine/imu_leveller.hpp"
#include "usv_fusion/engine/initialiser.hpp"
#include "usv_fusion/engine/measurement_time.hpp"
#include "usv_fusion/engine/nav_state_builder.hpp"
#include "usv_fusion/engine/propagator.hpp"
#include "usv_fusion/engine/time_base.hpp"
#include "usv_fusion/filter/ukf.hpp"
#include "usv_fusion/models/measurements.hpp"
#include "usv_fusion/models/usv_bias_model.hpp"
#include "usv_fusion/output/summary.hpp"

using namespace usv_fusion;

namespace {
using Model = UsvBiasModel<double>;
using Filter = Ukf<Model>;

Filter filter_at(const Model::State& x, double pos_std = 1.0) {
  Filter f;
  Model::StateCov P = Model::StateCov::Identity() * 1e-4;
  P(0, 0) = P(1, 1) = pos_std * pos_std;
  P(2, 2) = P(3, 3) = 0.01;
  P(4, 4) = 1e-4;
  EXPECT_EQ(f.reset(x, P), FilterStatus::ok);
  return f;
}
}  // namespace

// ---- TimeBase ----
TEST(TimeBase, AppliesTolerableTimesAndDropsOlderOnes) {
  TimingConfig c;
  TimeBase tb(c);
  EXPECT_EQ(tb.decide(10.0), TimeDecision::first);
  tb.commit(10.0);
  EXPECT_EQ(tb.decide(10.02), TimeDecision::apply);
  tb.commit(10.02);
  EXPECT_EQ(tb.decide(10.0), TimeDecision::apply_at_filter_time);  // 20 ms back, within 50 ms
  EXPECT_EQ(tb.decide(9.0), TimeDecision::out_of_order);
  EXPECT_DOUBLE_EQ(tb.time(), 10.02);
}

TEST(TimeBase, OneSampleNeverRedefinesTime) {
  TimingConfig c;
  TimeBase tb(c);
  tb.decide(100.0);
  tb.commit(100.0);
  EXPECT_EQ(tb.decide(104.9), TimeDecision::suspect);  // one line 4.9 s in the future
  EXPECT_EQ(tb.decide(100.02), TimeDecision::apply);   // the clock it jumped from goes on
  tb.commit(100.02);
  EXPECT_EQ(tb.decide(80.0), TimeDecision::suspect);  // one line 20 s back
  EXPECT_EQ(tb.decide(100.04), TimeDecision::apply);
  EXPECT_DOUBLE_EQ(tb.time(), 100.02);
}

TEST(TimeBase, AgreeingSamplesConfirmAJump) {
  TimingConfig c;
  TimeBase tb(c);
  tb.decide(0.0);
  tb.commit(0.0);
  EXPECT_EQ(tb.decide(700.0), TimeDecision::suspect);
  EXPECT_EQ(tb.decide(700.02), TimeDecision::suspect);
  EXPECT_EQ(tb.decide(700.04), TimeDecision::gap);  // the third agreeing sample: beyond max_gap_s
  tb.restart(700.04);
  tb.decide(705.0);  // 5 s forward: a jump within the gap limit, bridged once confirmed
  tb.decide(705.02);
  EXPECT_EQ(tb.decide(705.04), TimeDecision::jump);
  tb.commit(705.04);
  tb.decide(600.0);
  tb.decide(600.02);
  EXPECT_EQ(tb.decide(600.04), TimeDecision::new_base);  // 105 s back, confirmed
}

TEST(TimeBase, AFixsUtcConfirmsAJumpAtOnce) {
  TimingConfig c;
  TimeBase tb(c);
  tb.decide(10.0);
  tb.commit(10.0);
  tb.note_fix_utc(10.0, 86395.0);                            // 23:59:55
  EXPECT_EQ(tb.decide(20.0, 5.0), TimeDecision::jump);        // 00:00:05: 10 s later by both clocks
  EXPECT_EQ(tb.decide(20.0, 3600.0), TimeDecision::suspect);  // the receiver's clock disagrees
}

TEST(TimeBase, UtcNeverConfirmsAGapOnItsOwn) {
  TimingConfig c;
  TimeBase tb(c);
  tb.decide(10.0);
  tb.commit(10.0);
  tb.note_fix_utc(10.0, 1000.0);
  // 1000 s later by both clocks: beyond max_gap_s the engine re-initialises, so one fix (whose
  // receive time may be the corrupt one) is not enough; agreeing samples must confirm it.
  EXPECT_EQ(tb.decide(1010.0, 2000.0), TimeDecision::suspect);
  EXPECT_EQ(tb.decide(1010.02), TimeDecision::suspect);
  EXPECT_EQ(tb.decide(1010.04), TimeDecision::gap);
}

// ---- MeasurementTime ----
TEST(MeasurementTime, OneEpochOneTimeAndAnyFiniteReceiveTime) {
  GpsConfig c;
  c.align_utc = true;
  c.latency_s = 0.2;
  MeasurementTime mt(c);
  // GGA then RMC of one epoch, the second 0.15 s later on the line: the same measurement time.
  const double a = mt.of(1000.30, 3600.0), b = mt.of(1000.45, 3600.0);
  EXPECT_NEAR(a, 1000.10, 1e-9);
  EXPECT_NEAR(b, a, 1e-9);
  // Receive times far outside any voyage (UBSan found the bucket arithmetic overflowing at
  // -1e300): defined, finite results.
  MeasurementTime far(c);
  for (double t : {-1e300, 1e300, -9.3e18, 9.3e18}) EXPECT_TRUE(std::isfinite(far.of(t, 10.0))) << t;
}

// ---- Propagator ----
TEST(Propagator, HeldReadingDrivesOnlyUntilTheImuTimeout) {
  EngineConfig c;
  c.imu.timeout_s = 0.5;
  Propagator<Model> p(c);
  Model::State x = Model::State::Zero();
  x[Model::VX] = 2.0;  // 2 m/s east, heading east
  Filter f = filter_at(x);
  p.hold(0.0, Model::Input{0.3, 0.0, 0.0});
  ASSERT_TRUE(p.predict(f, 0.0, 30.0));
  // 0.3 m/s^2 for 0.5 s, then constant velocity: 2*30 + 0.3*(0.5^2/2 + 0.5*29.5). (Not to the
  // last digit: the heading's 0.01 rad spread shortens the mean acceleration by ~(1 - cos).)
  EXPECT_NEAR(f.state()[Model::PX], 60.0 + 0.3 * (0.125 + 0.5 * 29.5), 1e-3);
  EXPECT_NEAR(f.state()[Model::VX], 2.15, 1e-4);
  EXPECT_FALSE(p.fresh(30.0));
  // the no-IMU part grows the covariance by the no-IMU noise, not the IMU's
  EXPECT_GT(f.covariance()(0, 0), 0.5 * c.imu.accel_psd_without_imu * std::pow(29.5, 3) / 3.0);
}

TEST(Propagator, BoundedPathTakesAtMostTwoStepsAndAgrees) {
  EngineConfig c;
  Propagator<Model> p(c);
  Model::State x = Model::State::Zero();
  x[Model::VX] = 1.0;
  Filter a = filter_at(x), b = filter_at(x);
  p.hold(0.0, Model::Input{0.1, 0.0, 0.0});
  ASSERT_TRUE(p.predict(a, 0.0, 1.5));
  ASSERT_TRUE(p.predict_bounded(b, 0.0, 1.5));
  EXPECT_NEAR(a.state()[Model::PX], b.state()[Model::PX], 1e-6);  // straight line: nearly step-independent
  EXPECT_NEAR(a.covariance()(0, 0), b.covariance()(0, 0), 1e-5 * a.covariance()(0, 0));
}

TEST(Propagator, IntervalInputIsTheTrapezoid) {
  EngineConfig c;
  Propagator<Model> p(c);
  p.hold(0.0, Model::Input{0.2, 0.0, 0.1});
  const auto u = p.interval_input(0.02, Model::Input{0.4, 0.0, 0.3});
  EXPECT_DOUBLE_EQ(u.ax, 0.3);
  EXPECT_DOUBLE_EQ(u.yaw_rate, 0.2);
  const auto late = p.interval_input(5.0, Model::Input{0.4, 0.0, 0.3});  // after the timeout: the held one
  EXPECT_DOUBLE_EQ(late.ax, 0.2);
}

// ---- ImuLeveller ----
TEST(ImuLeveller, LevelHullIsTheBodyFrame) {
  const LevelledImu l = level_imu(Eigen::Vector3d(0.2, -0.1, 9.81), Eigen::Vector3d(0, 0, 0.05), Eigen::Vector3d::UnitZ());
  EXPECT_DOUBLE_EQ(l.ax, 0.2);
  EXPECT_DOUBLE_EQ(l.ay, -0.1);
  EXPECT_DOUBLE_EQ(l.yaw_rate, 0.05);
}

TEST(ImuLeveller, RemovesGravityFromARolledAndPitchedHull) {
  // A hull at rest with roll 5 deg and pitch 3 deg (VNYMR convention): the body sees gravity's
  // reaction tilted, 0.86 m/s^2 on y and 0.51 m/s^2 on x; levelled, nothing is left.
  const Eigen::Quaterniond q = attitude_ned_frd_to_enu_flu(40.0, 3.0, 5.0);
  const Eigen::Vector3d f_body = q.conjugate() * Eigen::Vector3d(0, 0, 9.81);  // specific force at rest
  EXPECT_GT(std::abs(f_body.y()), 0.8);
  const LevelledImu l = level_imu(f_body, Eigen::Vector3d::Zero(), up_in_body(q));
  EXPECT_NEAR(l.ax, 0.0, 1e-12);
  EXPECT_NEAR(l.ay, 0.0, 1e-12);
  // and a forward acceleration of 0.5 m/s^2 in the level frame comes out as such
  const double yaw = std::atan2((q * Eigen::Vector3d::UnitX()).y(), (q * Eigen::Vector3d::UnitX()).x());
  const Eigen::Vector3d a_level(0.5 * std::cos(yaw), 0.5 * std::sin(yaw), 0.0);
  const LevelledImu m = level_imu(q.conjugate() * (a_level + Eigen::Vector3d(0, 0, 9.81)), Eigen::Vector3d::Zero(), up_in_body(q));
  EXPECT_NEAR(m.ax, 0.5, 1e-12);
  EXPECT_NEAR(m.ay, 0.0, 1e-12);
}

TEST(ImuLeveller, YawRateIsTheHeadingRateNotTheBodyZRate) {
  // Turning at 0.1 rad/s about the vertical while rolled 10 deg: the body z gyro sees 0.1 cos(10).
  const double roll = deg2rad(10.0), pitch = deg2rad(-2.0), psi_dot = 0.1;
  const Eigen::Quaterniond q(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()));
  const Eigen::Vector3d w_body = q.conjugate() * Eigen::Vector3d(0, 0, psi_dot);  // steady turn, constant tilt
  const LevelledImu l = level_imu(Eigen::Vector3d(0, 0, 9.81), w_body, up_in_body(q));
  EXPECT_NEAR(l.yaw_rate, psi_dot, 1e-12);
  EXPECT_GT(std::abs(w_body.z() - psi_dot), 1e-3);
}

TEST(ImuLeveller, TiltEstimatorFindsAConstantTiltWithoutDeviceAttitude) {
  const Eigen::Quaterniond q = attitude_ned_frd_to_enu_flu(0.0, 2.0, -4.0);
  const Eigen::Vector3d f_body = q.conjugate() * Eigen::Vector3d(0, 0, 9.81);
  TiltEstimator est(5.0);
  for (int k = 0; k < 2000; ++k) est.update(k * 0.02, f_body, Eigen::Vector3d::Zero());
  EXPECT_NEAR((est.up() - up_in_body(q)).norm(), 0.0, 1e-6);
}

// ---- GpsPolicy ----
TEST(GpsPolicy, NonMeasurementsOnEverySentenceType) {
  GpsPolicy p(GpsConfig{}, PlausibilityConfig{});
  GpsFix f;
  f.position_valid = true;
  f.lat_deg = 50.8;
  f.lon_deg = -1.3;
  for (Origin o : {Origin::gga, Origin::rmc, Origin::gll, Origin::other}) {
    f.origin = o;
    f.quality = FixQuality::estimated;
    EXPECT_EQ(p.unusable(f), SampleOutcome::gps_not_measured);
    f.quality = FixQuality::manual;
    EXPECT_EQ(p.unusable(f), SampleOutcome::gps_not_measured);
    f.quality = FixQuality::simulation;
    EXPECT_EQ(p.unusable(f), SampleOutcome::gps_not_measured);
    f.quality = FixQuality::rtk_fixed;
    EXPECT_FALSE(p.unusable(f));
  }
  GpsVelocity v;
  v.speed_mps = 2.0;
  v.course_true_deg = 90.0;
  v.quality = FixQuality::estimated;
  Eigen::Vector2d z;
  EXPECT_EQ(p.unusable(v, z), SampleOutcome::velocity_not_measured);
  v.quality = FixQuality::gps;
  v.speed_mps = 51000.0;  // 99 000 kn
  EXPECT_EQ(p.unusable(v, z), SampleOutcome::velocity_implausible);
}

TEST(GpsPolicy, NoiseAndFloorPerQualityClass) {
  GpsConfig g;
  GpsPolicy p(g, PlausibilityConfig{});
  GpsFix f;
  f.hdop = 1.0;
  f.quality = FixQuality::gps;
  EXPECT_DOUBLE_EQ(p.std_en(f).x(), g.std_m_at_hdop1);
  f.quality = FixQuality::dgps;
  EXPECT_DOUBLE_EQ(p.std_en(f).x(), g.dgps_factor * g.std_m_at_hdop1);
  f.quality = FixQuality::rtk_float;
  EXPECT_DOUBLE_EQ(p.std_en(f).x(), g.rtk_float_std_m);
  f.quality = FixQuality::rtk_fixed;
  EXPECT_DOUBLE_EQ(p.std_en(f).x(), 0.05);
  f.std_en_m = Eigen::Vector2d(0.001, 0.02);  // a receiver's own figure is floored by its class
  EXPECT_DOUBLE_EQ(p.std_en(f).x(), g.rtk_fixed_min_std_m);
  EXPECT_DOUBLE_EQ(p.std_en(f).y(), 0.02);
  f.std_en_m.reset();
  f.quality = FixQuality::gps;
  GpsNoise gst;
  gst.t = f.t;
  gst.std_lat_m = 0.1;
  gst.std_lon_m = 0.1;
  p.note_gst(gst);
  EXPECT_DOUBLE_EQ(p.std_en(f).x(), g.min_std_m);  // GST floored by the autonomous class
}

TEST(GpsPolicy, EpochsByUtcAndPreferredTypes) {
  GpsPolicy p(GpsConfig{}, PlausibilityConfig{});
  GpsFix gga;
  gga.origin = Origin::gga;
  gga.position_valid = true;
  gga.t = 0.0;
  gga.utc_s = 100.0;
  ASSERT_FALSE(p.unusable(gga));
  EXPECT_FALSE(p.redundant(gga));
  p.note_used(gga);
  GpsFix next = gga;
  next.t = 0.05;
  next.utc_s = 100.05;  // 20 Hz: another epoch
  EXPECT_FALSE(p.redundant(next));
  GpsFix dup = gga;
  dup.t = 0.06;  // the same UTC again
  EXPECT_TRUE(p.redundant(dup));
  GpsFix rmc = gga;
  rmc.origin = Origin::rmc;
  rmc.t = 1.0;
  rmc.utc_s = 101.0;
  EXPECT_TRUE(p.redundant(rmc));  // GGA flows: RMC positions are redundant
  GpsFix gga6 = gga;
  gga6.t = 4.0;
  gga6.quality = FixQuality::estimated;
  EXPECT_EQ(p.unusable(gga6), SampleOutcome::gps_not_measured);  // not used, but refreshes the window
  rmc.t = 4.1;
  rmc.utc_s = 104.0;
  EXPECT_TRUE(p.redundant(rmc));
}

TEST(GpsPolicy, ImplausibleJumpFromTheLastUsedFix) {
  GpsPolicy p(GpsConfig{}, PlausibilityConfig{});
  const Eigen::Vector2d sd(2.5, 2.5);
  EXPECT_FALSE(p.implausible(0.0, Eigen::Vector2d(1e6, 0), sd));  // no reference yet
  p.note_position(0.0, Eigen::Vector2d::Zero(), sd);
  EXPECT_FALSE(p.implausible(1.0, Eigen::Vector2d(40.0, 0), sd));  // 30 m/s * 1 s + 3 sigma = 45 m
  EXPECT_TRUE(p.implausible(1.0, Eigen::Vector2d(60.0, 0), sd));
  EXPECT_FALSE(p.implausible(100.0, Eigen::Vector2d(2000.0, 0), sd));
}

// ---- CompassPolicy ----
TEST(CompassPolicy, OneTypePerCompassAndTheVariationInForce) {
  CompassConfig c;
  c.magnetic_variation_deg = 1.0;
  CompassPolicy p(c);
  CompassHeading hdm;
  hdm.origin = Origin::hdm;
  hdm.heading_deg = 100.0;
  hdm.t = 0.0;
  EXPECT_FALSE(p.redundant(hdm));
  EXPECT_DOUBLE_EQ(p.true_heading_deg(hdm), 101.0);
  EXPECT_EQ(p.variation().source, VariationSource::configured);
  p.note_gps_variation(-2.0);
  EXPECT_DOUBLE_EQ(p.true_heading_deg(hdm), 98.0);
  EXPECT_EQ(p.variation().source, VariationSource::gps);
  CompassHeading hdg = hdm;
  hdg.origin = Origin::hdg;
  hdg.variation_deg = 3.0;
  hdg.t = 0.1;
  EXPECT_FALSE(p.redundant(hdg));
  EXPECT_DOUBLE_EQ(p.true_heading_deg(hdg), 103.0);
  EXPECT_EQ(p.variation().source, VariationSource::sentence);
  hdm.t = 0.2;
  EXPECT_TRUE(p.redundant(hdm));  // HDG flows: the HDM of the same compass is redundant
  CompassHeading hdt = hdm;
  hdt.origin = Origin::hdt;
  hdt.is_true = true;
  hdt.t = 0.3;
  EXPECT_FALSE(p.redundant(hdt));
  hdg.t = 0.35;
  EXPECT_TRUE(p.redundant(hdg));
  hdt.t = 0.3;  // the same reading again
  EXPECT_TRUE(p.redundant(hdt));
}

// A GNSS compass's HDT: its baseline's mounting subtracted, its own sigma; other types unchanged.
TEST(CompassPolicy, HdtHasItsMountOffsetAndItsOwnSigma) {
  CompassConfig c;
  CompassHeading hdt;
  hdt.origin = Origin::hdt;
  hdt.is_true = true;
  hdt.heading_deg = 10.0;
  CompassHeading hdg = hdt;
  hdg.origin = Origin::hdg;
  hdg.is_true = false;
  CompassHeading front_end = hdt;  // a front end's true heading (ROS)
  front_end.origin = Origin::other;
  {
    CompassPolicy p(c);  // the defaults change nothing
    EXPECT_EQ(p.true_heading_deg(hdt), 10.0);
    EXPECT_EQ(p.std_deg(hdt), c.std_deg);
  }
  c.mount_offset_deg = 70.0;  // the baseline points 70 deg to starboard of the bow
  c.hdt_std_deg = 0.3;
  CompassPolicy p(c);
  EXPECT_DOUBLE_EQ(p.true_heading_deg(hdt), 300.0);
  EXPECT_DOUBLE_EQ(p.std_deg(hdt), 0.3);
  EXPECT_DOUBLE_EQ(p.true_heading_deg(hdg), 10.0);
  EXPECT_DOUBLE_EQ(p.std_deg(hdg), 1.5);
  EXPECT_DOUBLE_EQ(p.true_heading_deg(front_end), 10.0);
  EXPECT_DOUBLE_EQ(p.std_deg(front_end), 1.5);
  c.mount_offset_deg = -63.0;
  hdt.heading_deg = 350.0;
  EXPECT_DOUBLE_EQ(CompassPolicy(c).true_heading_deg(hdt), 53.0);
}

// ---- Initialiser ----
TEST(Initialiser, NeedsConsistentFixesAndAHeading) {
  EngineConfig c;
  Initialiser<Model> init(c);
  const LocalTangentPlane plane(50.8, -1.3);
  Model::State x;
  Model::StateCov P;
  const Eigen::Vector2d sd(2.5, 2.5);
  init.offer_fix(0.0, 50.8, -1.3, sd);
  init.offer_fix(1.0, 50.8, -1.2, sd);  // 7 km away in a second: starts a new run
  init.offer_fix(2.0, 50.8, -1.2, sd);
  init.offer_yaw(2.0, 0.5, 0.02);
  EXPECT_FALSE(init.build(2.0, plane, x, P));
  init.offer_fix(3.0, 50.80001, -1.2, sd);
  ASSERT_TRUE(init.build(3.0, plane, x, P));
  EXPECT_NEAR(x[Model::PX], plane.to_en(50.80001, -1.2).x(), 1e-9);
  EXPECT_DOUBLE_EQ(x[Model::THETA], 0.5);
  EXPECT_DOUBLE_EQ(P(Model::PX, Model::PX), 6.25);
  EXPECT_DOUBLE_EQ(P(Model::BAX, Model::BAX), c.init.accel_bias_std_mps2 * c.init.accel_bias_std_mps2);
  EXPECT_FALSE(init.build(10.0, plane, x, P));  // the fix is too old by then
}

TEST(Initialiser, HeadingFromCourseWhenNoCompassSpeaks) {
  EngineConfig c;
  c.init.confirm_fixes = 1;
  Initialiser<Model> init(c);
  const LocalTangentPlane plane(50.8, -1.3);
  Model::State x;
  Model::StateCov P;
  init.offer_fix(0.0, 50.8, -1.3, Eigen::Vector2d(2.5, 2.5));
  init.offer_velocity(0.0, Eigen::Vector2d(0.0, 3.0));  // 3 m/s north
  EXPECT_FALSE(init.build(0.0, plane, x, P));            // wait for a compass first
  init.offer_fix(c.init.compass_wait_s, 50.8, -1.3, Eigen::Vector2d(2.5, 2.5));
  init.offer_velocity(c.init.compass_wait_s, Eigen::Vector2d(0.0, 3.0));
  ASSERT_TRUE(init.build(c.init.compass_wait_s, plane, x, P));
  EXPECT_NEAR(x[Model::THETA], M_PI / 2, 1e-12);
}

// ---- GatedChannel ----
TEST(GatedChannel, ResetsOnlyAfterAnAgreeingRun) {
  using Meas = GpsPosition<double, Model>;
  GatedChannel<Meas> ch(0.9995, 3, 30.0);
  Filter f = filter_at(Model::State::Zero());
  const Eigen::Matrix2d R = Eigen::Matrix2d::Identity() * 4.0;
  EXPECT_EQ(ch.update(f, 0.0, Eigen::Vector2d(0.5, 0.0), R), ChannelResult::used);
  // crafted fixes, each far from the last: never followed
  for (int k = 1; k <= 10; ++k)
    EXPECT_NE(ch.update(f, k, Eigen::Vector2d(1e5 * k, 0.0), R), ChannelResult::reset);
  EXPECT_LT(std::abs(f.state()[Model::PX]), 1.0);
  // the receiver is consistently 60 m off: after three agreeing rejections, reset to it
  EXPECT_EQ(ch.update(f, 11, Eigen::Vector2d(60.0, 0.0), R), ChannelResult::refused);
  EXPECT_EQ(ch.update(f, 12, Eigen::Vector2d(61.0, 0.0), R), ChannelResult::refused);
  EXPECT_EQ(ch.update(f, 13, Eigen::Vector2d(62.0, 0.0), R), ChannelResult::reset);
  EXPECT_DOUBLE_EQ(f.state()[Model::PX], 62.0);
  EXPECT_DOUBLE_EQ(f.covariance()(0, 0), 4.0);
  EXPECT_DOUBLE_EQ(f.covariance()(0, 2), 0.0);
}

// ---- NavStateBuilder ----
TEST(NavStateBuilder, FlagsAndValues) {
  EngineConfig c;
  NavStateBuilder b(c);
  Model::State x = Model::State::Zero();
  x[Model::PX] = 10.0;
  x[Model::THETA] = M_PI / 2;  // north
  const NavCovariance P = NavCovariance::Identity() * 4.0;
  const LocalTangentPlane plane(50.8, -1.3);
  AidingStatus a;
  a.gps_used_t = 9.0;
  a.compass_used_t = 0.0;
  a.imu_fresh = true;
  const NavState s = b.build<Model>(x, P, 10.0, &plane, a);
  EXPECT_TRUE(s.valid());
  EXPECT_TRUE(s.flags & kNavGpsAided);
  EXPECT_FALSE(s.flags & kNavCompassAided);
  EXPECT_TRUE(s.flags & kNavImuOk);
  EXPECT_DOUBLE_EQ(s.heading_deg, 0.0);
  EXPECT_DOUBLE_EQ(s.std_east_m, 2.0);
  EXPECT_NEAR(plane.to_en(s.lat_deg, s.lon_deg).x(), 10.0, 1e-8);
  a.stale = true;
  EXPECT_FALSE(b.build<Model>(x, P, 10.0, &plane, a).valid());
  EXPECT_FALSE(b.build<Model>(x, P, 10.0, nullptr, a).valid());
  a.stale = false;
  a.gps_used_t = 0.0;
  EXPECT_TRUE(b.build<Model>(x, P, 10.0, &plane, a).dead_reckoning());
}

// ---- counters ----
TEST(EngineCounters, EveryOutcomeHasItsOwnCounter) {
  EngineCounters c;
  for (std::size_t i = 0; i < kNumSampleOutcomes; ++i) ++c[static_cast<SampleOutcome>(i)];
  EXPECT_EQ(c.samples(), kNumSampleOutcomes);
  for (std::size_t i = 0; i < kNumSampleOutcomes; ++i) EXPECT_EQ(c[static_cast<SampleOutcome>(i)], 1u);
  EXPECT_EQ(c.gps_resets + c.time_resets + c.initialisations, 0u);  // events are not samples
}

// The counter table: every field of EngineCounters is named once, under a name that no other counter
// has, and the summary prints one line per group with every counter of the group.
TEST(EngineCounters, TheTableNamesEveryFieldOnce) {
  std::vector<CounterInfo> all(std::begin(kOutcomes), std::end(kOutcomes));
  all.insert(all.end(), std::begin(kEvents), std::end(kEvents));
  std::set<std::string> names;
  for (std::size_t i = 0; i < all.size(); ++i) {
    names.insert(all[i].name);
    for (std::size_t j = 0; j < i; ++j) EXPECT_NE(all[i].field, all[j].field) << all[i].name << " " << all[j].name;
  }
  EXPECT_EQ(names.size(), kNumSampleOutcomes + kNumEngineEvents);
  EXPECT_STREQ(to_string(SampleOutcome::gps_gated), "gps_gated");
  EXPECT_STREQ(to_string(SampleOutcome::filter_faults), "filter_faults");

  EngineCounters c;
  std::uint64_t v = 1;
  for (const CounterInfo& k : all) c.*k.field = v++;
  std::ostringstream os;
  write_engine_counters(os, c);
  const std::string text = os.str();
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), static_cast<long>(CounterGroup::count_));
  EXPECT_NE(text.find("engine: gps fixes used 4, no fix 5,"), std::string::npos) << text;
  EXPECT_NE(text.find(", resets " + std::to_string(c.gps_resets) + "\n"), std::string::npos) << text;
  for (const CounterInfo& k : all)
    EXPECT_NE(text.find(std::string(k.label) + " " + std::to_string(c.*k.field)), std::string::npos) << k.name;
}

// ---- the output grid ----
TEST(TimeGrid, ATimeOnAGridPointIsOnItThoughComputedInFloatingPoint) {
  const TimeGrid g(10.0);
  for (std::int64_t k = -100000; k <= 100000; k += 7) {
    const double t = g.time(k);
    EXPECT_EQ(g.at_or_after(t), k);
    EXPECT_EQ(g.interval(t), k);
    EXPECT_EQ(g.interval(0.1 * static_cast<double>(k)), k);  // the same time by another rounding
    EXPECT_EQ(g.at_or_after(t + 1e-6), k + 1);
    EXPECT_EQ(g.interval(t - 1e-6), k - 1);
  }
  const TimeGrid fifty(50.0);  // a ROS stamp of a 1 kHz IMU: 20 ms ticks, read from nanoseconds
  for (std::int64_t ns = 0; ns < 10'000'000'000; ns += 1'000'000)
    EXPECT_EQ(fifty.interval(static_cast<double>(ns) * 1e-9), ns / 20'000'000) << ns;
}

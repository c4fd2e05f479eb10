// Hull motion at sea (sim/hull.hpp) against closed forms and against the derivatives of its own
// attitude and position: a level hull is the track, a rolled hull's accelerometer sees g sin(roll),
// body rates are the rotation's derivative (so a rolled z gyro is not the yaw rate), the specific
// force is the second derivative of the IMU's position minus g, a cross current crabs the hull by
// atan(c / v), trim follows the speed through the water, heel is outwards and lagged, waves have
// their amplitude.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "usv_fusion/core/frames.hpp"
#include "usv_fusion/nmea/decoder.hpp"
#include "usv_fusion/sim/at_sea.hpp"
#include "usv_fusion/sim/hull.hpp"
#include "usv_fusion/sim/scenarios.hpp"
#include "usv_fusion/sim/sensors.hpp"

using namespace usv_fusion;
using namespace usv_fusion::sim;

namespace {

constexpr double kG = 9.81;

HullMotion hull_of(const Scenario& sc, const SimConfig& c) {
  return HullMotion(make_trajectory(sc), c.hull, c.current, sc.motion.cruise_speed_mps);
}

/// A straight, level, constant-speed hull heading `heading_deg`, then rolled/pitched by hand.
HullState straight(double heading_deg, double speed) {
  TruthState s;
  s.yaw_rad = heading_deg_to_yaw(heading_deg);
  s.speed_mps = speed;
  s.vel_en = speed * Eigen::Vector2d(std::cos(s.yaw_rad), std::sin(s.yaw_rad));
  return level_hull(s);
}

/// Times at least `margin` away from every segment boundary of the trajectory.
std::vector<double> smooth_times(const Trajectory& traj, int n, double margin) {
  std::vector<double> t;
  for (int i = 0; i < n; ++i) {
    const double x = traj.duration() * (i + 0.5) / n;
    bool ok = x > margin && x < traj.duration() - margin;
    for (const auto& s : traj.segments())
      ok = ok && std::abs(x - s.t0) > margin && std::abs(x - (s.t0 + s.duration)) > margin;
    if (ok) t.push_back(x);
  }
  return t;
}

Eigen::Vector3d vee(const Eigen::Matrix3d& m) {  // skew-symmetric part -> vector
  return 0.5 * Eigen::Vector3d(m(2, 1) - m(1, 2), m(0, 2) - m(2, 0), m(1, 0) - m(0, 1));
}

}  // namespace

TEST(SimHull, LevelHullWithoutCurrentIsTheTrackBitForBit) {
  const Scenario sc = scenario2();
  const HullMotion hull = hull_of(sc, SimConfig{});
  for (double t = 0.0; t < hull.duration(); t += 0.37) {
    const HullState h = hull.at(t);
    const TruthState s = hull.trajectory().at(t);
    ASSERT_TRUE(h.level);
    EXPECT_EQ(h.yaw_rad, s.yaw_rad);
    EXPECT_EQ(h.yaw_rate_rps, s.yaw_rate_rps);
    EXPECT_EQ(h.accel_forward_mps2, s.accel_forward_mps2);
    EXPECT_EQ(h.accel_left_mps2, s.accel_left_mps2);
    EXPECT_EQ(h.heading_deg(), s.heading_deg());
    EXPECT_EQ(h.roll_rad, 0.0);
    EXPECT_EQ(h.pitch_rad, 0.0);
    EXPECT_EQ(h.heave_m, 0.0);
  }
}

TEST(SimHull, ConstantRollGivesGSinRollOnTheBodyYAxis) {
  for (double roll_deg : {-6.0, 3.0, 5.0}) {
    HullState h = straight(40.0, 4.0);
    h.level = false;
    h.roll_rad = deg2rad(roll_deg);
    const Eigen::Vector3d f = h.specific_force_frd(Eigen::Vector3d::Zero(), kG);
    // FRD: starboard down tilts the y (right) axis down, against the upward specific force.
    EXPECT_NEAR(f.x(), 0.0, 1e-12);
    EXPECT_NEAR(f.y(), -kG * std::sin(h.roll_rad), 1e-12) << roll_deg;
    EXPECT_NEAR(f.z(), -kG * std::cos(h.roll_rad), 1e-12);
    // Through the VNYMR writer and the project's decoder (FLU): a_left = +g sin(roll).
    ImuParams p;
    p.accel_sigma_mps2 = p.accel_bias_sigma_mps2 = 0.0;
    p.gravity_mps2 = kG;
    ImuModel imu(p, -1.0, 1);
    nmea::SentenceWriter w;
    nmea::SampleDecoder dec;
    const auto r = dec.decode(nmea::write_vnymr(w, imu.measure(h, 0.02)), 0.0);
    ASSERT_TRUE(r.ok());
    const auto& s = std::get<ImuSample>(r.samples[0]);
    EXPECT_NEAR(s.accel_mps2.y(), kG * std::sin(h.roll_rad), 1e-3);
    EXPECT_NEAR(s.accel_mps2.z(), kG * std::cos(h.roll_rad), 1e-3);
  }
  // Bow up: the forward axis tilts up, f_x = g sin(pitch).
  HullState h = straight(200.0, 4.0);
  h.level = false;
  h.pitch_rad = deg2rad(3.0);
  const Eigen::Vector3d f = h.specific_force_frd(Eigen::Vector3d::Zero(), kG);
  EXPECT_NEAR(f.x(), kG * std::sin(h.pitch_rad), 1e-12);
  EXPECT_NEAR(f.y(), 0.0, 1e-12);
}

TEST(SimHull, RolledHullInATurnSplitsTheYawRateBetweenItsGyros) {
  // Constant roll phi, yaw rate w (ENU, CCW): FRD body rate (0, -w sin phi, -w cos phi), so the
  // body z gyro reads w cos(phi), not w.
  HullState h = straight(90.0, 5.0);
  h.level = false;
  h.roll_rad = deg2rad(5.0);
  h.yaw_rate_rps = 0.05;
  const Eigen::Vector3d w = h.body_rate_frd();
  EXPECT_NEAR(w.x(), 0.0, 1e-15);
  EXPECT_NEAR(w.y(), -0.05 * std::sin(h.roll_rad), 1e-15);
  EXPECT_NEAR(w.z(), -0.05 * std::cos(h.roll_rad), 1e-15);
  EXPECT_GT(std::abs(w.z() + 0.05), 1e-4);  // not the yaw rate
}

TEST(SimHull, BodyRatesAndAngularAccelerationsAreTheRotationsDerivatives) {
  const Scenario sc = scenario2();
  AtSeaEffects fx = AtSeaEffects::standard();
  const HullMotion hull = hull_of(sc, at_sea_config(7, fx));
  const double dt = 1e-4;
  double worst_w = 0.0, worst_dw = 0.0;
  for (double t : smooth_times(hull.trajectory(), 400, 0.01)) {
    const HullState h = hull.at(t), hp = hull.at(t + dt), hm = hull.at(t - dt);
    ASSERT_FALSE(h.level);
    // [w]x = R^T dR/dt.
    const Eigen::Matrix3d dR = (hp.r_ned_frd() - hm.r_ned_frd()) / (2.0 * dt);
    const Eigen::Vector3d w_num = vee(h.r_ned_frd().transpose() * dR);
    worst_w = std::max(worst_w, (w_num - h.body_rate_frd()).norm());
    const Eigen::Vector3d dw_num = (hp.body_rate_frd() - hm.body_rate_frd()) / (2.0 * dt);
    worst_dw = std::max(worst_dw, (dw_num - h.body_angular_accel_frd()).norm());
  }
  EXPECT_LT(worst_w, 1e-8);   // rates ~0.1 rad/s (measured 3e-10)
  EXPECT_LT(worst_dw, 1e-8);  // angular accelerations ~0.1 rad/s^2 (measured 3e-10)
}

TEST(SimHull, SpecificForceIsTheImuPositionsSecondDerivativeMinusGravity) {
  const Scenario sc = scenario2();
  const HullMotion hull = hull_of(sc, at_sea_config(11, AtSeaEffects::every()));
  const Eigen::Vector3d r(0.3, -0.2, -0.4);  // IMU forward, to port and above the roll centre
  const double dt = 1e-3;
  // Position of the IMU in NED relative to the reference point at t (small numbers, no cancellation).
  auto pos = [&](const HullState& h, const HullState& h0) -> Eigen::Vector3d {
    const Eigen::Vector2d d = h.track.pos_en - h0.track.pos_en;
    return Eigen::Vector3d(d.y(), d.x(), -h.heave_m) + h.r_ned_frd() * r;
  };
  double worst_f = 0.0, worst_v = 0.0;
  for (double t : smooth_times(hull.trajectory(), 400, 0.01)) {
    const HullState h = hull.at(t), hp = hull.at(t + dt), hm = hull.at(t - dt);
    const Eigen::Vector3d a = (pos(hp, h) - 2.0 * pos(h, h) + pos(hm, h)) / (dt * dt);
    const Eigen::Vector3d f = h.r_ned_frd().transpose() * (a - Eigen::Vector3d(0, 0, kG));
    worst_f = std::max(worst_f, (f - h.specific_force_frd(r, kG)).norm());
    const Eigen::Vector3d v = (pos(hp, h) - pos(hm, h)) / (2.0 * dt);
    worst_v = std::max(worst_v, (v - h.point_velocity_ned(r)).norm());
  }
  EXPECT_LT(worst_f, 5e-5);  // of ~10 m/s^2 (measured 4e-6, the finite difference)
  EXPECT_LT(worst_v, 1e-6);  // measured 5e-8
}

TEST(SimHull, CrossCurrentCrabsTheHullByAtanOfCurrentOverSpeed) {
  const Scenario sc = scenario1();  // one straight leg, 196.5 deg, 4 m/s
  SimConfig c;
  const double course = hull_of(sc, c).at(100.0).course_deg();
  c.current = {0.5, 0.5, course + 90.0, course + 90.0};  // setting to starboard, constant
  const HullMotion hull = hull_of(sc, c);
  const double crab = rad2deg(std::atan2(0.5, 4.0));  // 7.125 deg
  for (double t : {10.0, 500.0, 1300.0}) {
    const HullState h = hull.at(t);
    EXPECT_NEAR(h.course_deg(), course, 1e-9);
    // Pointing upstream (to port of the track) by the crab angle.
    EXPECT_NEAR(std::remainder(h.heading_deg() - (course - crab), 360.0), 0.0, 1e-9);
    EXPECT_NEAR(h.water_vel_en.norm(), std::hypot(4.0, 0.5), 1e-9);
    EXPECT_NEAR(h.yaw_rate_rps, 0.0, 1e-12);
    EXPECT_NEAR(h.accel_forward_mps2, 0.0, 1e-12);
  }
  // A slowly turning stream turns the hull: yaw rate and acceleration agree with differences.
  c.current = {0.3, 0.6, 40.0, 60.0};
  const HullMotion turning = hull_of(sc, c);
  const double dt = 1e-3;
  for (double t : {200.0, 700.0}) {
    const HullState h = turning.at(t), hp = turning.at(t + dt), hm = turning.at(t - dt);
    EXPECT_NEAR(wrap_pi(hp.yaw_rad - hm.yaw_rad) / (2 * dt), h.yaw_rate_rps, 1e-9);
    EXPECT_NEAR((hp.yaw_rate_rps - hm.yaw_rate_rps) / (2 * dt), h.yaw_accel_rps2, 1e-10);
  }
}

TEST(SimHull, TrimFollowsTheSpeedThroughTheWater) {
  const Scenario sc = scenario1();
  SimConfig c;
  c.hull.trim_deg = 3.0;  // at the cruise speed, 4 m/s
  EXPECT_NEAR(rad2deg(hull_of(sc, c).at(300.0).pitch_rad), 3.0, 1e-12);
  const double course = hull_of(sc, c).at(300.0).course_deg();
  c.current = {0.5, 0.5, course + 180.0, course + 180.0};  // head-on stream: 4.5 m/s through the water
  EXPECT_NEAR(rad2deg(hull_of(sc, c).at(300.0).pitch_rad), 3.0 * 4.5 / 4.0, 1e-9);
  c.current = {0.5, 0.5, course, course};  // following stream: 3.5 m/s
  EXPECT_NEAR(rad2deg(hull_of(sc, c).at(300.0).pitch_rad), 3.0 * 3.5 / 4.0, 1e-9);
}

TEST(SimHull, HeelIsOutwardsAndLagsTheTurn) {
  const Scenario sc = scenario2();  // turn 1: 21.3 deg to starboard from t = 351.1 s for 7.1 s
  SimConfig c;
  c.hull.heel_deg_per_mps2 = 10.0;
  c.hull.heel_lag_s = 1.5;
  const HullMotion hull = hull_of(sc, c);
  const Segment* turn = nullptr;
  for (const auto& s : hull.trajectory().segments())
    if (s.kind == Segment::Kind::turn) { turn = &s; break; }
  ASSERT_NE(turn, nullptr);
  ASSERT_LT(turn->yaw_rate, 0.0);  // starboard
  const double a = turn->v0 * turn->yaw_rate;  // left-positive centripetal acceleration (< 0)
  const double k = deg2rad(10.0), tau = 1.5;
  for (double u : {0.5, 3.0, turn->duration - 0.1}) {  // inside the turn
    const HullState h = hull.at(turn->t0 + u);
    EXPECT_NEAR(h.roll_rad, k * a * (1.0 - std::exp(-u / tau)), 1e-9);
    EXPECT_LT(h.roll_rad, 0.0);  // outwards of a starboard turn: port side down
  }
  const double after = 4.0;
  const HullState h = hull.at(turn->t0 + turn->duration + after);
  EXPECT_NEAR(h.roll_rad, k * a * (std::exp(-after / tau) - std::exp(-(turn->duration + after) / tau)), 1e-9);
  EXPECT_NEAR(hull.at(turn->t0 - 1.0).roll_rad, 0.0, 1e-15);
  EXPECT_NEAR(hull.at(turn->t0 + turn->duration + 60.0).roll_rad, 0.0, 1e-9);
}

TEST(SimHull, WavesHaveTheirEquivalentAmplitude) {
  // Three components of well-separated periods: over the run, RMS = amplitude / sqrt(2), with
  // amplitude = sqrt(sum a_k^2) (the meaning of AtSeaRanges' amplitudes); cross terms average out
  // to < 0.5 % over 2200 s.
  SimConfig c;
  c.hull.roll_waves = {{3.0, 5.1, 0.3}, {2.0, 6.4, 2.0}, {1.0, 7.7, 4.0}};
  c.hull.pitch_waves = {{1.5, 5.6, 1.0}, {1.0, 7.3, 5.0}};
  c.hull.heave_waves = {{0.3, 6.0, 0.0}};
  const HullMotion hull = hull_of(scenario2(), c);
  double rr = 0, pp = 0, zz = 0, r_max = 0;
  int n = 0;
  for (double t = 0.0; t < hull.duration(); t += 0.05, ++n) {
    const HullState h = hull.at(t);
    rr += h.roll_rad * h.roll_rad;
    pp += h.pitch_rad * h.pitch_rad;
    zz += h.heave_m * h.heave_m;
    r_max = std::max(r_max, std::abs(h.roll_rad));
  }
  const double roll_a = deg2rad(std::sqrt(14.0)), pitch_a = deg2rad(std::sqrt(3.25));
  EXPECT_NEAR(equivalent_amplitude(c.hull.roll_waves), std::sqrt(14.0), 1e-12);
  EXPECT_NEAR(std::sqrt(2.0 * rr / n), roll_a, 0.005 * roll_a);
  EXPECT_NEAR(std::sqrt(2.0 * pp / n), pitch_a, 0.005 * pitch_a);
  EXPECT_NEAR(std::sqrt(2.0 * zz / n), 0.3, 0.005 * 0.3);
  EXPECT_LE(r_max, deg2rad(6.0) + 1e-12);  // never beyond the sum of the components
  EXPECT_GT(r_max, deg2rad(5.0));          // and close to it at some time
}

TEST(SimHull, LevelImuFormulaIsTheGeneralOneAtZeroAttitude) {
  // The planar path of ImuModel (used bit for bit for the paper's level hull) agrees with
  // f_b = R^T (a_n - g_n) and the Euler-rate formula at zero roll and pitch, current included.
  const Scenario sc = scenario2();
  SimConfig c;
  c.current = {0.4, 0.6, 30.0, 50.0};
  const HullMotion hull = hull_of(sc, c);
  for (double t = 1.0; t < hull.duration(); t += 13.7) {
    HullState h = hull.at(t);
    ASSERT_TRUE(h.level);
    const Eigen::Vector3d planar_f = ImuModel::ideal_accel_frd(h, kG), planar_w = ImuModel::ideal_gyro_frd(h);
    h.level = false;
    EXPECT_LT((h.specific_force_frd(Eigen::Vector3d::Zero(), kG) - planar_f).norm(), 1e-12) << t;
    EXPECT_LT((h.body_rate_frd() - planar_w).norm(), 1e-15) << t;
  }
}

TEST(SimHull, BadParametersAreAClearError) {
  const Scenario sc = scenario1();
  SimConfig c;
  c.hull.roll_waves = {{3.0, 0.0, 0.0}};
  EXPECT_THROW(hull_of(sc, c), std::invalid_argument);
  c = SimConfig{};
  c.hull.heel_lag_s = -1.0;
  EXPECT_THROW(hull_of(sc, c), std::invalid_argument);
  c = SimConfig{};
  c.current.speed_start_mps = -0.1;
  EXPECT_THROW(hull_of(sc, c), std::invalid_argument);
}

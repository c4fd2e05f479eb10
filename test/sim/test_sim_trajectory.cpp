// Truth trajectory: geometry through the waypoints, and kinematic consistency (integrating the
// body accelerations and yaw rate, the paper's process-model inputs, reproduces the track).
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "usv_fusion/sim/scenarios.hpp"
#include "usv_fusion/sim/trajectory.hpp"

using namespace usv_fusion;
using namespace usv_fusion::sim;

namespace {

// Integrate yaw_rate and the FLU body accelerations (rotated to ENU by yaw, eq. 1) with the
// trapezoidal rule from the truth's initial state; return the largest position, velocity and yaw
// errors against the closed-form truth along the way. With aligned steps, every step lies inside
// one segment (the yaw rate and acceleration are piecewise constant), so only the O(dt^2)
// discretisation error remains; unaligned steps (the IMU's fixed 50 Hz) also straddle the steps
// in yaw rate at turn entry and exit.
struct IntegrationError { double max_pos_m = 0.0, max_yaw_rad = 0.0, max_vel_mps = 0.0; };

Eigen::Vector2d nav_accel(double y, const TruthState& s) {
  const double c = std::cos(y), sn = std::sin(y);
  return {c * s.accel_forward_mps2 - sn * s.accel_left_mps2, sn * s.accel_forward_mps2 + c * s.accel_left_mps2};
}

struct Integrator {
  Eigen::Vector2d p, v;
  double yaw;
  IntegrationError e;
  void step(const TruthState& prev, const TruthState& cur, double dt) {
    const double yaw_next = yaw + 0.5 * (prev.yaw_rate_rps + cur.yaw_rate_rps) * dt;
    const Eigen::Vector2d v_next = v + 0.5 * (nav_accel(yaw, prev) + nav_accel(yaw_next, cur)) * dt;
    p += 0.5 * (v + v_next) * dt;
    v = v_next;
    yaw = yaw_next;
    e.max_pos_m = std::max(e.max_pos_m, (p - cur.pos_en).norm());
    e.max_vel_mps = std::max(e.max_vel_mps, (v - cur.vel_en).norm());
    e.max_yaw_rad = std::max(e.max_yaw_rad, std::abs(wrap_pi(yaw - cur.yaw_rad)));
  }
};

IntegrationError integrate_aligned(const Trajectory& traj, double dt) {
  const TruthState s0 = traj.at(0.0);
  Integrator in{s0.pos_en, s0.vel_en, s0.yaw_rad, {}};
  for (const auto& seg : traj.segments()) {
    const long n = std::max(1L, static_cast<long>(std::ceil(seg.duration / dt)));
    const double h = seg.duration / static_cast<double>(n);
    for (long k = 1; k <= n; ++k)
      in.step(seg.at(static_cast<double>(k - 1) * h), seg.at(static_cast<double>(k) * h), h);
  }
  return in.e;
}

IntegrationError integrate_fixed_rate(const Trajectory& traj, double dt) {
  TruthState prev = traj.at(0.0);
  Integrator in{prev.pos_en, prev.vel_en, prev.yaw_rad, {}};
  const long n = static_cast<long>(traj.duration() / dt);
  for (long k = 1; k <= n; ++k) {
    const TruthState cur = traj.at(static_cast<double>(k) * dt);
    in.step(prev, cur, dt);
    prev = cur;
  }
  return in.e;
}

LocalTangentPlane solent() { return LocalTangentPlane(50.77, -1.29, 0.0); }

}  // namespace

TEST(SimTrajectory, IntegratedBodyAccelerationsReproduceTruthTrack) {
  for (const auto& sc : paper_scenarios()) {
    const Trajectory traj = make_trajectory(sc);
    // 100 Hz steps aligned to the segments: the truth's accelerations and yaw rate integrate
    // back to its own track to millimetres over the whole run.
    const IntegrationError e = integrate_aligned(traj, 0.01);
    EXPECT_LT(e.max_pos_m, 2e-3) << sc.name;
    EXPECT_LT(e.max_vel_mps, 1e-5) << sc.name;
    EXPECT_LT(e.max_yaw_rad, 1e-9) << sc.name;
    // At the IMU's fixed 50 Hz (steps straddling the turn entries/exits) it stays within metres.
    const IntegrationError e50 = integrate_fixed_rate(traj, 0.02);
    EXPECT_LT(e50.max_pos_m, 5.0) << sc.name;
    EXPECT_LT(e50.max_yaw_rad, 2e-3) << sc.name;
  }
}

TEST(SimTrajectory, StartRampHasConsistentForwardAcceleration) {
  MotionConfig m;
  m.cruise_speed_mps = 5.0;
  m.initial_speed_mps = 0.0;
  m.accel_mps2 = 0.25;
  const Trajectory traj(solent(), std::vector<Eigen::Vector2d>{{0, 0}, {1000, 0}, {1000, 1000}}, m);
  EXPECT_NEAR(traj.at(0.0).speed_mps, 0.0, 1e-12);
  EXPECT_NEAR(traj.at(10.0).speed_mps, 2.5, 1e-9);
  EXPECT_NEAR(traj.at(10.0).accel_forward_mps2, 0.25, 1e-12);
  EXPECT_NEAR(traj.at(10.0).pos_en.x(), 12.5, 1e-9);
  EXPECT_NEAR(traj.at(30.0).accel_forward_mps2, 0.0, 1e-12);
  EXPECT_NEAR(traj.at(30.0).speed_mps, 5.0, 1e-9);
  const IntegrationError e = integrate_aligned(traj, 0.01);
  EXPECT_LT(e.max_pos_m, 1e-3);
  EXPECT_LT(e.max_vel_mps, 1e-6);
}

TEST(SimTrajectory, VelocityIsDerivativeOfPositionAndTurnAccelIsCentripetal) {
  const Trajectory traj = make_trajectory(scenario2());
  const double h = 1e-4;
  for (double t = 1.0; t < traj.duration() - 1.0; t += 3.7) {
    const TruthState s = traj.at(t);
    const Eigen::Vector2d fd = (traj.at(t + h).pos_en - traj.at(t - h).pos_en) / (2 * h);
    EXPECT_LT((fd - s.vel_en).norm(), 1e-5) << t;
    EXPECT_NEAR(s.vel_en.norm(), s.speed_mps, 1e-9);
    EXPECT_NEAR(std::atan2(s.vel_en.y(), s.vel_en.x()), s.yaw_rad, 1e-9);  // no sideslip
    EXPECT_NEAR(s.accel_left_mps2, s.speed_mps * s.yaw_rate_rps, 1e-12);
  }
}

TEST(SimTrajectory, PathPassesWaypointsWithTangentFillets) {
  for (const auto& sc : paper_scenarios()) {
    const Trajectory traj = make_trajectory(sc);
    const auto& plane = traj.plane();
    const Eigen::Vector2d first = plane.to_en(sc.waypoints.front());
    const Eigen::Vector2d last = plane.to_en(sc.waypoints.back());
    EXPECT_LT((traj.at(0.0).pos_en - first).norm(), 1e-9) << sc.name;
    EXPECT_LT((traj.at(traj.duration()).pos_en - last).norm(), 1e-6) << sc.name;
    // Interior waypoints: the closest approach of an arc of radius R cutting a corner of turn
    // angle d is R (1 / cos(d/2) - 1).
    const double r = sc.motion.cruise_speed_mps / deg2rad(sc.motion.turn_rate_dps);
    for (std::size_t i = 1; i + 1 < sc.waypoints.size(); ++i) {
      const Eigen::Vector2d a = plane.to_en(sc.waypoints[i - 1]), b = plane.to_en(sc.waypoints[i]),
                            c = plane.to_en(sc.waypoints[i + 1]);
      const double turn = wrap_pi(std::atan2((c - b).y(), (c - b).x()) - std::atan2((b - a).y(), (b - a).x()));
      double closest = 1e9;
      for (double t = 0.0; t <= traj.duration(); t += 0.01)
        closest = std::min(closest, (traj.at(t).pos_en - b).norm());
      EXPECT_NEAR(closest, r * (1.0 / std::cos(0.5 * turn) - 1.0), 0.05) << sc.name << " wp " << i;
    }
  }
}

TEST(SimTrajectory, PaperScenariosHaveTheDocumentedShape) {
  const Trajectory t1 = make_trajectory(scenario1());
  ASSERT_EQ(t1.segments().size(), 1u);  // one straight leg
  EXPECT_EQ(t1.segments()[0].kind, Segment::Kind::straight);
  EXPECT_NEAR(t1.at(500.0).speed_mps, 4.0, 1e-12);
  EXPECT_GT(t1.duration(), 20 * 60.0);
  EXPECT_LT(t1.duration(), 40 * 60.0);

  const Trajectory t2 = make_trajectory(scenario2());
  int turns = 0;
  for (const auto& s : t2.segments()) turns += s.kind == Segment::Kind::turn;
  EXPECT_EQ(turns, 2);
  EXPECT_GT(t2.duration(), 20 * 60.0);
  EXPECT_LT(t2.duration(), 40 * 60.0);
}

TEST(SimTrajectory, BadWaypointsAreClearErrors) {
  MotionConfig m;
  EXPECT_THROW(Trajectory(solent(), std::vector<Eigen::Vector2d>{{0, 0}}, m), std::invalid_argument);
  EXPECT_THROW(Trajectory(solent(), std::vector<Eigen::Vector2d>{{0, 0}, {0, 0}}, m), std::invalid_argument);
  // A 90 deg turn needs a fillet of R = 5 / 0.0524 = 95 m; a 50 m leg cannot hold it.
  EXPECT_THROW(Trajectory(solent(), std::vector<Eigen::Vector2d>{{0, 0}, {50, 0}, {50, 500}}, m), std::invalid_argument);
  m.cruise_speed_mps = 0.0;
  EXPECT_THROW(Trajectory(solent(), std::vector<Eigen::Vector2d>{{0, 0}, {100, 0}}, m), std::invalid_argument);
  try {
    MotionConfig ok;
    Trajectory(solent(), std::vector<Eigen::Vector2d>{{0, 0}, {0, 0}}, ok);
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("zero length"), std::string::npos);
  }
}

TEST(SimTrajectory, AtClampsOutsideTheRun) {
  const Trajectory t = make_trajectory(scenario1());
  EXPECT_EQ(t.at(-5.0).pos_en, t.at(0.0).pos_en);
  EXPECT_EQ(t.at(t.duration() + 100.0).pos_en, t.at(t.duration()).pos_en);
}

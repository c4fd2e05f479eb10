#pragma once
// Truth trajectory from waypoints: straight legs joined by circular turns at a finite yaw rate
// (tangent fillets), with an optional constant-acceleration ramp from the initial speed to the
// cruise speed on the first leg. Planar, no sideslip: the body x axis points along the velocity,
// so yaw = course and the body accelerations are exactly a_forward = dv/dt, a_left = v * yaw_rate
// (the inputs of the paper's process model, eq. 4). Evaluated in closed form at any time.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "usv_fusion/core/angles.hpp"
#include "usv_fusion/core/geodesy.hpp"

namespace usv_fusion::sim {

/// How the vehicle moves between waypoints.
struct MotionConfig {
  double cruise_speed_mps = 5.0;
  double initial_speed_mps = 5.0;   // < cruise: accelerate on the first leg
  double accel_mps2 = 0.25;         // magnitude of the start-up ramp
  double turn_rate_dps = 3.0;       // yaw rate in turns [deg/s]; radius = v / rate
};

/// Kinematic truth at one instant, in the ENU plane of the trajectory's datum.
struct TruthState {
  double t = 0.0;
  Eigen::Vector2d pos_en = Eigen::Vector2d::Zero();  // east, north [m]
  Eigen::Vector2d vel_en = Eigen::Vector2d::Zero();  // ve, vn [m/s]
  double speed_mps = 0.0;
  double yaw_rad = 0.0;             // ENU yaw, CCW from East, (-pi, pi]
  double yaw_rate_rps = 0.0;        // CCW positive (FLU z up)
  double accel_forward_mps2 = 0.0;  // body FLU x
  double accel_left_mps2 = 0.0;     // body FLU y
  double heading_deg() const { return yaw_to_heading_deg(yaw_rad); }  // true, CW from North
};

/// One piece of the path: constant along-track acceleration and constant yaw rate
/// (never both non-zero: ramps are straight, turns are at constant speed).
struct Segment {
  enum class Kind { straight, turn };
  Kind kind = Kind::straight;
  double t0 = 0.0, duration = 0.0;
  Eigen::Vector2d p0 = Eigen::Vector2d::Zero();
  double yaw0 = 0.0;      // unwrapped
  double v0 = 0.0;
  double accel = 0.0;     // straight only
  double yaw_rate = 0.0;  // turn only, signed

  TruthState at(double tau) const {
    TruthState s;
    s.t = t0 + tau;
    if (kind == Kind::straight) {
      const double dist = v0 * tau + 0.5 * accel * tau * tau;
      const Eigen::Vector2d u(std::cos(yaw0), std::sin(yaw0));
      s.speed_mps = v0 + accel * tau;
      s.pos_en = p0 + dist * u;
      s.vel_en = s.speed_mps * u;
      s.yaw_rad = wrap_pi(yaw0);
      s.accel_forward_mps2 = accel;
    } else {
      const double yaw = yaw0 + yaw_rate * tau;
      const double r = v0 / yaw_rate;  // signed radius
      s.speed_mps = v0;
      s.pos_en = p0 + r * Eigen::Vector2d(std::sin(yaw) - std::sin(yaw0), std::cos(yaw0) - std::cos(yaw));
      s.vel_en = v0 * Eigen::Vector2d(std::cos(yaw), std::sin(yaw));
      s.yaw_rad = wrap_pi(yaw);
      s.yaw_rate_rps = yaw_rate;
      s.accel_left_mps2 = v0 * yaw_rate;
    }
    return s;
  }
};

class Trajectory {
 public:
  /// Waypoints in lat/lon, mapped to the plane with `plane.to_en`. Throws std::invalid_argument
  /// with a message naming the problem (fewer than two waypoints, a zero-length leg, a turn
  /// whose fillet does not fit in its legs, non-positive speeds or rates).
  Trajectory(const LocalTangentPlane& plane, const std::vector<LatLon>& waypoints, const MotionConfig& motion)
      : plane_(plane) {
    std::vector<Eigen::Vector2d> en;
    en.reserve(waypoints.size());
    for (const auto& w : waypoints) en.push_back(plane.to_en(w));
    build(en, motion);
  }

  /// Waypoints directly in the plane's (east, north) [m].
  Trajectory(const LocalTangentPlane& plane, const std::vector<Eigen::Vector2d>& waypoints_en, const MotionConfig& motion)
      : plane_(plane) {
    build(waypoints_en, motion);
  }

  double duration() const { return duration_; }
  const std::vector<Segment>& segments() const { return segments_; }
  const LocalTangentPlane& plane() const { return plane_; }

  /// Truth at time t, clamped to [0, duration].
  TruthState at(double t) const {
    t = std::clamp(t, 0.0, duration_);
    auto it = std::upper_bound(segments_.begin(), segments_.end(), t,
                               [](double x, const Segment& s) { return x < s.t0; });
    const Segment& s = (it == segments_.begin()) ? segments_.front() : *(it - 1);
    TruthState st = s.at(std::min(t - s.t0, s.duration));
    st.t = t;
    return st;
  }

  /// lat/lon of a point of the plane (on the datum-height surface).
  LatLon lat_lon(const Eigen::Vector2d& en) const { return plane_.from_en(en); }

 private:
  void build(const std::vector<Eigen::Vector2d>& w, const MotionConfig& m) {
    if (w.size() < 2) throw std::invalid_argument("Trajectory: need at least two waypoints");
    if (!(m.cruise_speed_mps > 0.0)) throw std::invalid_argument("Trajectory: cruise_speed_mps must be > 0");
    if (!(m.turn_rate_dps > 0.0)) throw std::invalid_argument("Trajectory: turn_rate_dps must be > 0");
    if (!(m.initial_speed_mps >= 0.0) || m.initial_speed_mps > m.cruise_speed_mps)
      throw std::invalid_argument("Trajectory: initial_speed_mps must be in [0, cruise_speed_mps]");
    if (m.initial_speed_mps < m.cruise_speed_mps && !(m.accel_mps2 > 0.0))
      throw std::invalid_argument("Trajectory: accel_mps2 must be > 0 to reach cruise speed");

    const std::size_t n = w.size();
    std::vector<double> heading(n - 1), length(n - 1), fillet(n, 0.0), turn(n, 0.0);
    for (std::size_t i = 0; i + 1 < n; ++i) {
      const Eigen::Vector2d d = w[i + 1] - w[i];
      length[i] = d.norm();
      if (!(length[i] > 1e-6))
        throw std::invalid_argument("Trajectory: leg " + std::to_string(i) + " has zero length");
      heading[i] = std::atan2(d.y(), d.x());
    }
    const double v = m.cruise_speed_mps;
    const double rate = deg2rad(m.turn_rate_dps);
    const double radius = v / rate;
    for (std::size_t i = 1; i + 1 < n; ++i) {
      turn[i] = wrap_pi(heading[i] - heading[i - 1]);
      if (std::abs(turn[i]) > deg2rad(175.0))
        throw std::invalid_argument("Trajectory: turn at waypoint " + std::to_string(i) + " is too sharp (> 175 deg)");
      fillet[i] = radius * std::tan(0.5 * std::abs(turn[i]));
    }

    double t = 0.0;
    Eigen::Vector2d p = w[0];
    double yaw = heading[0];
    auto push = [&](Segment s) {
      s.t0 = t;
      s.p0 = p;
      s.yaw0 = yaw;
      segments_.push_back(s);
      const TruthState end = s.at(s.duration);
      t += s.duration;
      p = end.pos_en;
      yaw = s.yaw0 + s.yaw_rate * s.duration;  // keep unwrapped
    };

    for (std::size_t i = 0; i + 1 < n; ++i) {
      double straight = length[i] - fillet[i] - fillet[i + 1];
      if (straight < -1e-9)
        throw std::invalid_argument("Trajectory: leg " + std::to_string(i) +
                                    " is too short for its turns at this speed and turn rate");
      straight = std::max(straight, 0.0);
      yaw += wrap_pi(heading[i] - yaw);  // snap to the leg heading, keeping yaw continuous
      if (i == 0 && m.initial_speed_mps < v) {
        const double ramp_t = (v - m.initial_speed_mps) / m.accel_mps2;
        const double ramp_d = m.initial_speed_mps * ramp_t + 0.5 * m.accel_mps2 * ramp_t * ramp_t;
        if (ramp_d > straight)
          throw std::invalid_argument("Trajectory: first leg too short for the start-up ramp");
        Segment r;
        r.kind = Segment::Kind::straight;
        r.duration = ramp_t;
        r.v0 = m.initial_speed_mps;
        r.accel = m.accel_mps2;
        push(r);
        straight -= ramp_d;
      }
      if (straight > 0.0) {
        Segment s;
        s.kind = Segment::Kind::straight;
        s.duration = straight / v;
        s.v0 = v;
        push(s);
      }
      if (i + 2 < n && turn[i + 1] != 0.0) {
        Segment c;
        c.kind = Segment::Kind::turn;
        c.v0 = v;
        c.yaw_rate = turn[i + 1] > 0.0 ? rate : -rate;
        c.duration = std::abs(turn[i + 1]) / rate;
        push(c);
      }
    }
    if (segments_.empty()) throw std::invalid_argument("Trajectory: empty path");
    duration_ = t;
  }

  LocalTangentPlane plane_;
  std::vector<Segment> segments_;
  double duration_ = 0.0;
};

}  // namespace usv_fusion::sim

#pragma once
// The hull at sea along its ground track: heading, attitude and heave, with their first and
// second time derivatives, in closed form at any time (so the IMU sees exactly the derivatives
// of the motion the truth describes).
//
//   Track     the Trajectory over ground (an autopilot holding the survey line or route).
//   Current   c(t): the hull moves through the water with v_water = v_ground - c, and points
//             along v_water (no leeway), so its heading differs from the course over ground.
//   Roll      phi   = heel + sum of wave components; heel = k_heel * L(t), L the track's
//             centripetal acceleration (left positive) through a first-order lag. The hull heels
//             OUTWARDS in a turn (a turn to port, L > 0, rolls it to starboard, phi > 0): the
//             behaviour of a small displacement hull, whose lateral resistance acts below its
//             centre of mass. (A planing hull banks inwards: use a negative k_heel.)
//   Pitch     theta = trim + sum of wave components; trim bow-up, proportional to the speed
//             through the water (trim_deg at trim_ref_speed_mps).
//   Heave     z (up) = sum of wave components.
//
// Attitude: 3-2-1 Euler angles of the body FRD frame in NED (yaw = true heading, pitch > 0 bow
// up, roll > 0 starboard down), the convention of VNYMR and of frames.hpp:
//   R_ned_frd = Rz(yaw) Ry(pitch) Rx(roll).
// Body rate (FRD) from the Euler rates:
//   p = roll' - yaw' sin(pitch)
//   q = pitch' cos(roll) + yaw' sin(roll) cos(pitch)
//   r = -pitch' sin(roll) + yaw' cos(roll) cos(pitch)
// so a rolled hull's z gyro is not the yaw rate. Specific force at a point r_b (FRD, from the
// reference point, the roll/pitch centre that the track describes):
//   f_b = R^T (a_ref + R (w' x r_b + w x (w x r_b)) - g_n),   g_n = (0, 0, g).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "usv_fusion/core/angles.hpp"
#include "usv_fusion/sim/trajectory.hpp"

namespace usv_fusion::sim {

/// One sinusoid a sin(2 pi t / period + phase).
struct WaveComponent {
  double amplitude = 0.0;  // deg (roll, pitch) or m (heave)
  double period_s = 6.0;
  double phase_rad = 0.0;
};

/// Sea-keeping of the hull. Every part defaults to off (a level hull, the paper's condition).
struct HullParams {
  std::vector<WaveComponent> roll_waves, pitch_waves, heave_waves;  // empty: none
  double trim_deg = 0.0;             // bow-up trim at trim_ref_speed_mps through the water (0: off)
  double trim_ref_speed_mps = 0.0;   // speed of trim_deg; 0: the scenario's cruise speed
  double heel_deg_per_mps2 = 0.0;    // heel per m/s^2 of centripetal acceleration, outwards > 0 (0: off)
  double heel_lag_s = 1.5;           // time constant of the heel's response (0: instantaneous)

  bool level() const {
    return roll_waves.empty() && pitch_waves.empty() && heave_waves.empty() && trim_deg == 0.0 &&
           heel_deg_per_mps2 == 0.0;
  }
};

/// Tidal stream over ground: speed and set (the direction it flows towards, degrees clockwise
/// from true North), each linear in time from the start to the end of the run.
struct CurrentParams {
  double speed_start_mps = 0.0, speed_end_mps = 0.0;
  double set_start_deg = 0.0, set_end_deg = 0.0;
  bool active() const { return speed_start_mps != 0.0 || speed_end_mps != 0.0; }
};

/// The hull's rotation and angular motion at one instant, computed once for all the quantities
/// that need them (HullState::kinematics()).
struct HullKinematics {
  Eigen::Matrix3d r_ned_frd = Eigen::Matrix3d::Identity();  // body FRD -> NED
  Eigen::Vector3d rate_frd = Eigen::Vector3d::Zero();       // angular rate, FRD [rad/s]
  Eigen::Vector3d accel_frd = Eigen::Vector3d::Zero();      // its time derivative [rad/s^2]
};

/// The hull at one instant. Angles in radians; ENU for the plane quantities.
struct HullState {
  TruthState track;                                     // ground track: position, ground velocity, course
  Eigen::Vector2d current_en = Eigen::Vector2d::Zero();  // c (east, north) [m/s]
  Eigen::Vector2d water_vel_en = Eigen::Vector2d::Zero();  // v_ground - c
  double yaw_rad = 0.0;          // hull heading as ENU yaw (CCW from East), (-pi, pi]
  double yaw_rate_rps = 0.0;     // about the vertical, CCW positive
  double yaw_accel_rps2 = 0.0;
  double accel_forward_mps2 = 0.0, accel_left_mps2 = 0.0;  // ground acceleration on the hull's level axes
  double roll_rad = 0.0, roll_rate_rps = 0.0, roll_accel_rps2 = 0.0;     // FRD/NED, starboard down > 0
  double pitch_rad = 0.0, pitch_rate_rps = 0.0, pitch_accel_rps2 = 0.0;  // bow up > 0
  double heave_m = 0.0, heave_rate_mps = 0.0, heave_accel_mps2 = 0.0;    // up
  bool level = true;  // roll, pitch and heave identically zero over the run

  double t() const { return track.t; }
  /// True heading of the hull, degrees clockwise from North, [0, 360).
  double heading_deg() const { return yaw_to_heading_deg(yaw_rad); }
  /// Course over ground, degrees clockwise from North, [0, 360).
  double course_deg() const { return wrap_360(rad2deg(std::atan2(track.vel_en.x(), track.vel_en.y()))); }
  /// 3-2-1 yaw of FRD in NED (the true heading) and its rates.
  double yaw_ned_rad() const { return kPi<double> / 2.0 - yaw_rad; }

  /// R_ned_frd = Rz(yaw) Ry(pitch) Rx(roll), the body rate from the Euler-angle rates (header
  /// comment) and its time derivative; one set of sines and cosines for all three.
  HullKinematics kinematics() const {
    const double sr = std::sin(roll_rad), cr = std::cos(roll_rad);
    const double sp = std::sin(pitch_rad), cp = std::cos(pitch_rad);
    const double sy = std::sin(yaw_ned_rad()), cy = std::cos(yaw_ned_rad());
    HullKinematics k;
    k.r_ned_frd << cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr,  //
        sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr,             //
        -sp, cp * sr, cp * cr;
    const double rd = roll_rate_rps, pd = pitch_rate_rps, yd = -yaw_rate_rps;  // NED yaw rate
    const double rdd = roll_accel_rps2, pdd = pitch_accel_rps2, ydd = -yaw_accel_rps2;
    k.rate_frd = {rd - yd * sp, pd * cr + yd * sr * cp, -pd * sr + yd * cr * cp};
    k.accel_frd = {rdd - ydd * sp - yd * cp * pd,
                   pdd * cr - pd * sr * rd + ydd * sr * cp + yd * (cr * cp * rd - sr * sp * pd),
                   -pdd * sr - pd * cr * rd + ydd * cr * cp + yd * (-sr * cp * rd - cr * sp * pd)};
    return k;
  }

  Eigen::Matrix3d r_ned_frd() const { return kinematics().r_ned_frd; }
  /// Angular rate of the body, FRD [rad/s], from the Euler-angle rates (header comment).
  Eigen::Vector3d body_rate_frd() const { return kinematics().rate_frd; }
  /// Time derivative of body_rate_frd() [rad/s^2].
  Eigen::Vector3d body_angular_accel_frd() const { return kinematics().accel_frd; }

  /// Acceleration of the reference point in NED [m/s^2]: the track's ground acceleration plus heave.
  Eigen::Vector3d accel_ned() const {
    const double c = std::cos(track.yaw_rad), s = std::sin(track.yaw_rad);
    const double ae = c * track.accel_forward_mps2 - s * track.accel_left_mps2;
    const double an = s * track.accel_forward_mps2 + c * track.accel_left_mps2;
    return {an, ae, -heave_accel_mps2};
  }

  /// Acceleration in NED of a point fixed to the hull at r_frd from the reference point.
  Eigen::Vector3d point_accel_ned(const Eigen::Vector3d& r_frd, const HullKinematics& k) const {
    return accel_ned() + k.r_ned_frd * (k.accel_frd.cross(r_frd) + k.rate_frd.cross(k.rate_frd.cross(r_frd)));
  }
  Eigen::Vector3d point_accel_ned(const Eigen::Vector3d& r_frd) const { return point_accel_ned(r_frd, kinematics()); }

  /// Specific force in FRD at r_frd: f = R^T (a - g_n).
  Eigen::Vector3d specific_force_frd(const Eigen::Vector3d& r_frd, double g, const HullKinematics& k) const {
    return k.r_ned_frd.transpose() * (point_accel_ned(r_frd, k) - Eigen::Vector3d(0.0, 0.0, g));
  }
  Eigen::Vector3d specific_force_frd(const Eigen::Vector3d& r_frd, double g) const {
    return specific_force_frd(r_frd, g, kinematics());
  }

  /// Offset (NED) and velocity (NED) of a point fixed to the hull at r_frd.
  Eigen::Vector3d point_offset_ned(const Eigen::Vector3d& r_frd) const { return r_ned_frd() * r_frd; }
  Eigen::Vector3d point_velocity_ned(const Eigen::Vector3d& r_frd) const {
    const HullKinematics k = kinematics();
    const Eigen::Vector3d v(track.vel_en.y(), track.vel_en.x(), -heave_rate_mps);
    return v + k.r_ned_frd * k.rate_frd.cross(r_frd);
  }
};

/// The hull's motion along a trajectory (header comment). Owns its trajectory.
class HullMotion {
 public:
  /// cruise_speed_mps: the speed of trim_deg when HullParams::trim_ref_speed_mps is 0.
  HullMotion(Trajectory trajectory, HullParams hull, CurrentParams current, double cruise_speed_mps)
      : traj_(std::move(trajectory)), hull_(std::move(hull)), current_(current), level_(hull_.level()) {
    auto bad = [](const std::string& what) { throw std::invalid_argument("HullMotion: " + what); };
    for (const auto* waves : {&hull_.roll_waves, &hull_.pitch_waves, &hull_.heave_waves})
      for (const auto& w : *waves)
        if (!(w.period_s > 0.0) || !std::isfinite(w.amplitude) || !std::isfinite(w.phase_rad))
          bad("a wave component needs a period > 0 and a finite amplitude and phase");
    if (!(hull_.heel_lag_s >= 0.0) || !std::isfinite(hull_.heel_deg_per_mps2) || !std::isfinite(hull_.trim_deg))
      bad("heel_lag_s must be >= 0, heel and trim finite");
    const double vref = hull_.trim_ref_speed_mps > 0.0 ? hull_.trim_ref_speed_mps : cruise_speed_mps;
    if (hull_.trim_deg != 0.0 && !(vref > 0.0)) bad("trim needs a reference speed > 0");
    trim_per_mps_ = hull_.trim_deg != 0.0 ? deg2rad(hull_.trim_deg) / vref : 0.0;
    if (!(current_.speed_start_mps >= 0.0) || !(current_.speed_end_mps >= 0.0) ||
        !std::isfinite(current_.set_start_deg) || !std::isfinite(current_.set_end_deg))
      bad("current speeds must be >= 0 and sets finite");
    for (const auto& s : traj_.segments())
      if (s.kind == Segment::Kind::turn) turns_.push_back({s.t0, s.t0 + s.duration, s.v0 * s.yaw_rate});
  }

  const Trajectory& trajectory() const { return traj_; }
  const HullParams& hull() const { return hull_; }
  const CurrentParams& current() const { return current_; }
  double duration() const { return traj_.duration(); }

  /// Current over ground at t and its first two derivatives (east, north).
  void current_at(double t, Eigen::Vector2d& c, Eigen::Vector2d& dc, Eigen::Vector2d& ddc) const {
    const double T = traj_.duration() > 0.0 ? traj_.duration() : 1.0;
    const double ds = (current_.speed_end_mps - current_.speed_start_mps) / T;
    const double dd = deg2rad(current_.set_end_deg - current_.set_start_deg) / T;
    const double s = current_.speed_start_mps + ds * t;
    const double d = deg2rad(current_.set_start_deg) + dd * t;
    const Eigen::Vector2d u(std::sin(d), std::cos(d)), du(std::cos(d), -std::sin(d));  // du/dd
    c = s * u;
    dc = ds * u + s * dd * du;
    ddc = 2.0 * ds * dd * du - s * dd * dd * u;
  }

  /// The hull at time t (clamped to the run, as the trajectory is). Without `attitude`, only the
  /// track, current and heading (roll, pitch and heave left at zero, `level` as it is): what the
  /// compass without heeling error, GPS without lever arm and the scoring need, at less cost.
  HullState at(double t, bool attitude = true) const {
    HullState h;
    h.track = traj_.at(t);
    const TruthState& s = h.track;
    t = s.t;
    h.level = level_;
    // Ground acceleration (ENU) and its derivative: it turns with the track at the track's yaw rate.
    const double cy = std::cos(s.yaw_rad), sy = std::sin(s.yaw_rad);
    const Eigen::Vector2d ag(cy * s.accel_forward_mps2 - sy * s.accel_left_mps2,
                             sy * s.accel_forward_mps2 + cy * s.accel_left_mps2);
    const Eigen::Vector2d dag = s.yaw_rate_rps * Eigen::Vector2d(-ag.y(), ag.x());
    Eigen::Vector2d vw = s.vel_en, aw = ag, daw = dag;
    if (!current_.active()) {
      // No current: the hull points along the track; its values are the track's, bit for bit.
      h.water_vel_en = s.vel_en;
      h.yaw_rad = s.yaw_rad;
      h.yaw_rate_rps = s.yaw_rate_rps;
      h.accel_forward_mps2 = s.accel_forward_mps2;
      h.accel_left_mps2 = s.accel_left_mps2;
    } else {
      Eigen::Vector2d c, dc, ddc;
      current_at(t, c, dc, ddc);
      h.current_en = c;
      vw = s.vel_en - c;
      aw = ag - dc;
      daw = dag - ddc;
      h.water_vel_en = vw;
      const double v2 = vw.squaredNorm();
      if (v2 > 1e-12) {
        h.yaw_rad = std::atan2(vw.y(), vw.x());
        h.yaw_rate_rps = (vw.x() * aw.y() - vw.y() * aw.x()) / v2;
        h.yaw_accel_rps2 = (vw.x() * daw.y() - vw.y() * daw.x()) / v2 - 2.0 * h.yaw_rate_rps * vw.dot(aw) / v2;
      } else {
        h.yaw_rad = s.yaw_rad;  // drifting with the stream: no defined heading, keep the track's
      }
      const double c2 = std::cos(h.yaw_rad), s2 = std::sin(h.yaw_rad);
      h.accel_forward_mps2 = c2 * ag.x() + s2 * ag.y();
      h.accel_left_mps2 = -s2 * ag.x() + c2 * ag.y();
    }
    if (level_ || !attitude) return h;

    // Trim: k |v_w|, with |v_w|' = v.a / |v| and |v_w|'' = (a.a + v.a') / |v| - (v.a)^2 / |v|^3.
    double roll = 0.0, droll = 0.0, ddroll = 0.0, pitch = 0.0, dpitch = 0.0, ddpitch = 0.0;
    if (trim_per_mps_ != 0.0) {
      const double sp = vw.norm();
      if (sp > 1e-9) {
        const double va = vw.dot(aw);
        pitch += trim_per_mps_ * sp;
        dpitch += trim_per_mps_ * va / sp;
        ddpitch += trim_per_mps_ * ((aw.squaredNorm() + vw.dot(daw)) / sp - va * va / (sp * sp * sp));
      }
    }
    // Heel: k L(t), L the lagged centripetal acceleration.
    if (hull_.heel_deg_per_mps2 != 0.0) {
      const double k = deg2rad(hull_.heel_deg_per_mps2);
      double L = 0.0, dL = 0.0, ddL = 0.0;
      lagged_lateral(t, L, dL, ddL);
      roll += k * L;
      droll += k * dL;
      ddroll += k * ddL;
    }
    add_waves(hull_.roll_waves, t, deg2rad(1.0), roll, droll, ddroll);
    add_waves(hull_.pitch_waves, t, deg2rad(1.0), pitch, dpitch, ddpitch);
    add_waves(hull_.heave_waves, t, 1.0, h.heave_m, h.heave_rate_mps, h.heave_accel_mps2);
    h.roll_rad = roll;
    h.roll_rate_rps = droll;
    h.roll_accel_rps2 = ddroll;
    h.pitch_rad = pitch;
    h.pitch_rate_rps = dpitch;
    h.pitch_accel_rps2 = ddpitch;
    return h;
  }

 private:
  struct Turn {
    double t0, t1, a_left;  // a turn segment and its centripetal acceleration (left > 0)
  };

  static void add_waves(const std::vector<WaveComponent>& waves, double t, double scale, double& x, double& dx,
                        double& ddx) {
    for (const auto& w : waves) {
      const double om = 2.0 * kPi<double> / w.period_s;
      const double ph = om * t + w.phase_rad;
      const double a = w.amplitude * scale, s = std::sin(ph), c = std::cos(ph);
      x += a * s;
      dx += a * om * c;
      ddx -= a * om * om * s;
    }
  }

  /// Centripetal acceleration of the track through a first-order lag (time constant heel_lag_s),
  /// summed over the turns: each turn is a step up at t0 and down at t1.
  void lagged_lateral(double t, double& L, double& dL, double& ddL) const {
    const double tau = hull_.heel_lag_s;
    for (const auto& tn : turns_) {
      if (t <= tn.t0 || (tau > 0.0 && t - tn.t1 > 50.0 * tau)) continue;  // not yet, or decayed below 1e-21
      if (!(tau > 0.0)) {
        if (t < tn.t1) L += tn.a_left;
        continue;
      }
      const double e0 = std::exp(-(t - tn.t0) / tau);
      if (t < tn.t1) {
        L += tn.a_left * (1.0 - e0);
        dL += tn.a_left * e0 / tau;
        ddL -= tn.a_left * e0 / (tau * tau);
      } else {
        const double d = std::exp(-(t - tn.t1) / tau) - e0;
        L += tn.a_left * d;
        dL -= tn.a_left * d / tau;
        ddL += tn.a_left * d / (tau * tau);
      }
    }
  }

  Trajectory traj_;
  HullParams hull_;
  CurrentParams current_;
  bool level_;
  double trim_per_mps_ = 0.0;
  std::vector<Turn> turns_;
};

}  // namespace usv_fusion::sim

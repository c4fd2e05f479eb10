#pragma once
// The 3-D form of the paper's eq. 1, done once (docs/design.md, Attitude at sea). The hull rolls and
// pitches, so the body FLU specific force f_b is rotated into the heading-aligned level frame
// (x along the hull's horizontal projection, y to its left, z up) by the tilt R_t = Ry(pitch) Rx(roll):
//     a_h = R_t f_b + g e_z     (gravity lives on z only, so the horizontal part is R_t f_b)
// and the yaw rate is the heading rate  psi' = (w_y sin(roll) + w_z cos(roll)) / cos(pitch),
// not the body z rate. The planar model (eq. 4) then rotates (a_h.x, a_h.y) by the heading.
//
// The tilt is the device's own (ImuSample::orientation, e.g. VNYMR's pitch and roll; its yaw is
// never used), or, for a device without attitude (VNIMU), estimated by TiltEstimator: the gyro
// propagates the up vector and the specific force pulls it towards gravity with a time constant.
// Everything is written with the body-frame up vector u = R_t^T e_z = (-sin p, cos p sin r, cos p cos r).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "usv_fusion/core/samples.hpp"
#include "usv_fusion/engine/config/engine_config.hpp"

namespace usv_fusion {

/// Levelled IMU reading: what the planar model takes.
struct LevelledImu {
  double ax = 0.0, ay = 0.0;  // horizontal acceleration along / across the hull [m/s^2]
  double yaw_rate = 0.0;      // heading rate [rad/s], counter-clockwise
};

/// The body-frame up vector of an orientation R_enu_flu (its third row).
inline Eigen::Vector3d up_in_body(const Eigen::Quaterniond& r_enu_flu) {
  return r_enu_flu.toRotationMatrix().row(2).transpose();
}

/// f_b, w_b (FLU) levelled with the body-frame up vector `up` (unit).
inline LevelledImu level_imu(const Eigen::Vector3d& f, const Eigen::Vector3d& w, const Eigen::Vector3d& up) {
  const double cp2 = std::max(1.0 - up.x() * up.x(), 1e-6);  // cos^2(pitch); a hull never stands on end
  const double cp = std::sqrt(cp2);
  LevelledImu out;
  out.ax = cp * f.x() - up.x() * (up.y() * f.y() + up.z() * f.z()) / cp;  // row 1 of R_t
  out.ay = (up.z() * f.y() - up.y() * f.z()) / cp;                        // row 2 of R_t
  out.yaw_rate = (w.y() * up.y() + w.z() * up.z()) / cp2;                  // psi'
  return out;
}

/// Roll and pitch of a device without attitude: u' = -w x u (the up vector is fixed in the level
/// frame), nudged towards f / |f| (gravity's reaction) while |f| is close to g.
class TiltEstimator {
 public:
  explicit TiltEstimator(double time_constant_s) : tau_(time_constant_s) {}

  const Eigen::Vector3d& update(double t, const Eigen::Vector3d& f, const Eigen::Vector3d& w) {
    const double fn = f.norm();
    if (!initialised_) {
      if (fn > 1.0) up_ = f / fn;
      initialised_ = fn > 1.0;
      t_ = t;
      return up_;
    }
    const double dt = std::clamp(t - t_, 0.0, 1.0);
    t_ = t;
    up_ -= w.cross(up_) * dt;
    if (std::abs(fn - kG) < 0.1 * kG) up_ += (f / fn - up_) * std::min(1.0, dt / tau_);
    up_.normalize();
    return up_;
  }
  void reset() { initialised_ = false; up_ = Eigen::Vector3d::UnitZ(); }
  const Eigen::Vector3d& up() const { return up_; }

 private:
  static constexpr double kG = 9.80665;
  double tau_;
  bool initialised_ = false;
  double t_ = 0.0;
  Eigen::Vector3d up_ = Eigen::Vector3d::UnitZ();
};

/// ImuSample -> LevelledImu by the configured rule (imu.level, imu.use_device_attitude).
class ImuLeveller {
 public:
  explicit ImuLeveller(const ImuConfig& c) : cfg_(c), tilt_(c.tilt_time_constant_s) {}

  LevelledImu operator()(const ImuSample& s) {
    if (!cfg_.level) return LevelledImu{s.accel_mps2.x(), s.accel_mps2.y(), s.gyro_rps.z()};  // eq. 1 in 2-D
    if (cfg_.use_device_attitude && s.orientation) return level_imu(s.accel_mps2, s.gyro_rps, up_in_body(*s.orientation));
    return level_imu(s.accel_mps2, s.gyro_rps, tilt_.update(s.t, s.accel_mps2, s.gyro_rps));
  }
  void reset() { tilt_.reset(); }

 private:
  ImuConfig cfg_;
  TiltEstimator tilt_;
};

}  // namespace usv_fusion

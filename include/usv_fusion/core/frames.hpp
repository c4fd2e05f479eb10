#pragma once
// Frame conversions at the device boundary, in one place (docs/design.md, Frames):
//   body FRD (VectorNav)  -> body FLU (REP-103):  x stays, y and z change sign
//   NED                   -> ENU:                  swap x/y, negate z
//   VNYMR attitude (yaw, pitch, roll; 3-2-1 Euler of FRD in NED) -> rotation FLU -> ENU
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

#include "usv_fusion/core/angles.hpp"

namespace usv_fusion {

/// FRD -> FLU for a body vector: a_left = -a_right, w_up = -w_down.
inline Eigen::Vector3d frd_to_flu(const Eigen::Vector3d& v) { return {v.x(), -v.y(), -v.z()}; }

/// Rotation body FLU -> local level ENU from a 3-2-1 Euler attitude of the FRD body in NED
/// (VectorNav yaw/pitch/roll, degrees as sent):
///   R_ned_frd = Rz(yaw) Ry(pitch) Rx(roll),   R_enu_flu = T_enu_ned R_ned_frd T_frd_flu.
/// Roll and pitch keep their sign (FLU roll about x forward is the same rotation; pitch
/// bow-up is positive in NED/FRD and negative about FLU's y-left axis, which T takes care of).
inline Eigen::Quaterniond attitude_ned_frd_to_enu_flu(double yaw_deg, double pitch_deg, double roll_deg) {
  const Eigen::Matrix3d r_ned_frd = (Eigen::AngleAxisd(deg2rad(yaw_deg), Eigen::Vector3d::UnitZ()) *
                                     Eigen::AngleAxisd(deg2rad(pitch_deg), Eigen::Vector3d::UnitY()) *
                                     Eigen::AngleAxisd(deg2rad(roll_deg), Eigen::Vector3d::UnitX()))
                                        .toRotationMatrix();
  Eigen::Matrix3d t_enu_ned;
  t_enu_ned << 0, 1, 0, 1, 0, 0, 0, 0, -1;
  const Eigen::Matrix3d t_frd_flu = Eigen::Vector3d(1, -1, -1).asDiagonal();
  Eigen::Quaterniond q(t_enu_ned * r_ned_frd * t_frd_flu);
  q.normalize();
  return q;
}

}  // namespace usv_fusion

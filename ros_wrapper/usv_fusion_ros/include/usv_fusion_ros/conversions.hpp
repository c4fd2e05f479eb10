#pragma once
// Translation between ROS messages and the usv_fusion library, and nothing else:
//   messages in  -> samples.hpp (GpsFix, GpsVelocity, CompassHeading, ImuSample), Origin::other
//   NavState out -> nav_msgs/Odometry, the odom -> base_link transform, sensor_msgs/NavSatFix.
// Pure functions: no node handle, no tf lookup (the node passes the mounting rotation it looked
// up), no filtering decision. A message that cannot be translated is refused with a Refusal
// reason, which the node counts; everything else goes to the engine, which counts it too.
#include <geometry_msgs/QuaternionStamped.h>
#include <geometry_msgs/TransformStamped.h>
#include <geometry_msgs/TwistStamped.h>
#include <nav_msgs/Odometry.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/NavSatFix.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include <usv_fusion/core/angles.hpp>
#include <usv_fusion/core/nav_state.hpp>
#include <usv_fusion/core/samples.hpp>

namespace usv_fusion_ros {

/// Why a message was not turned into a sample (counted per topic by the node).
enum class Refusal : std::uint8_t {
  none = 0,
  no_stamp,           // header.stamp is zero: the filter is driven by stamps, there is no time to use
  bad_covariance,     // a covariance the message declares known is negative or not finite
  bad_orientation,    // a quaternion that is not finite or not of unit length
  missing_field,      // sensor_msgs/Imu without angular velocity or linear acceleration (covariance[0] = -1)
  no_transform,       // the message's frame has no transform to the base frame (yet)
  kCount
};
inline constexpr std::size_t kNumRefusals = static_cast<std::size_t>(Refusal::kCount);

inline const char* refusal_name(Refusal r) {
  switch (r) {
    case Refusal::none: return "none";
    case Refusal::no_stamp: return "no_stamp";
    case Refusal::bad_covariance: return "bad_covariance";
    case Refusal::bad_orientation: return "bad_orientation";
    case Refusal::missing_field: return "missing_field";
    case Refusal::no_transform: return "no_transform";
    case Refusal::kCount: break;
  }
  return "?";
}

/// How a geometry_msgs/QuaternionStamped heading encodes the heading.
enum class HeadingConvention : std::uint8_t {
  enu,      // REP-103: the quaternion is the sensor's orientation in ENU (yaw CCW from East)
  compass,  // nmea_navsat_driver: compass degrees (CW from true North) put straight into the yaw
};

/// Variance written for a component the planar filter does not estimate (z, roll, pitch and
/// their rates): "unknown" to a consumer, never a false claim of certainty.
inline constexpr double kUnknownVariance = 1e6;

// ---- inputs --------------------------------------------------------------------------------

inline bool finite_unit(const geometry_msgs::Quaternion& q) {
  const double n2 = q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w;
  return std::isfinite(n2) && std::abs(n2 - 1.0) < 1e-3;
}

inline Eigen::Quaterniond to_eigen(const geometry_msgs::Quaternion& q) {
  return Eigen::Quaterniond(q.w, q.x, q.y, q.z).normalized();
}

/// Yaw of a rotation (z of the z-y'-x'' Euler angles): the heading of its x axis, CCW from x.
inline double yaw_of(const Eigen::Quaterniond& q) {
  return std::atan2(2.0 * (q.w() * q.z() + q.x() * q.y()), 1.0 - 2.0 * (q.y() * q.y() + q.z() * q.z()));
}

/// NavSatStatus -> the library's fix quality. nmea_navsat_driver reports GGA quality 2 as
/// SBAS_FIX and the RTK qualities 4 and 5 as GBAS_FIX; GBAS is taken as RTK float, the weaker.
inline usv_fusion::FixQuality fix_quality(std::int8_t status) {
  using S = sensor_msgs::NavSatStatus;
  switch (status) {
    case S::STATUS_FIX: return usv_fusion::FixQuality::gps;
    case S::STATUS_SBAS_FIX: return usv_fusion::FixQuality::dgps;
    case S::STATUS_GBAS_FIX: return usv_fusion::FixQuality::rtk_float;
    default: return usv_fusion::FixQuality::invalid;
  }
}

/// sensor_msgs/NavSatFix -> GpsFix. STATUS_NO_FIX (or any status below it) gives a fix without a
/// position, which the engine counts as gps_no_fix and never uses. A covariance whose type is not
/// UNKNOWN becomes std_en_m (ENU: east = [0], north = [4]).
inline Refusal to_fix(const sensor_msgs::NavSatFix& m, double t, usv_fusion::GpsFix& out) {
  usv_fusion::GpsFix f;
  f.t = t;
  f.origin = usv_fusion::Origin::other;
  f.lat_deg = m.latitude;
  f.lon_deg = m.longitude;
  f.quality = fix_quality(m.status.status);
  f.position_valid = m.status.status >= sensor_msgs::NavSatStatus::STATUS_FIX;
  if (std::isfinite(m.altitude)) f.alt_m = m.altitude;
  if (f.position_valid && m.position_covariance_type != sensor_msgs::NavSatFix::COVARIANCE_TYPE_UNKNOWN) {
    const double ve = m.position_covariance[0], vn = m.position_covariance[4];
    if (!(std::isfinite(ve) && std::isfinite(vn) && ve >= 0.0 && vn >= 0.0)) return Refusal::bad_covariance;
    f.std_en_m = Eigen::Vector2d(std::sqrt(ve), std::sqrt(vn));
  }
  out = f;
  return Refusal::none;
}

/// geometry_msgs/TwistStamped as nmea_navsat_driver publishes it (linear.x East, linear.y North,
/// m/s, whatever the frame_id) -> GpsVelocity with vel_en_mps, and speed/course that say the same.
inline Refusal to_velocity(const geometry_msgs::TwistStamped& m, double t, usv_fusion::GpsVelocity& out) {
  usv_fusion::GpsVelocity v;
  v.t = t;
  v.origin = usv_fusion::Origin::other;
  const Eigen::Vector2d en(m.twist.linear.x, m.twist.linear.y);
  v.vel_en_mps = en;
  v.speed_mps = en.norm();  // NaN stays NaN: the engine counts it as non_finite
  v.course_true_deg = usv_fusion::wrap_360(usv_fusion::rad2deg(std::atan2(en.x(), en.y())));
  out = v;
  return Refusal::none;
}

/// geometry_msgs/QuaternionStamped -> true CompassHeading of the base frame. mount_yaw_rad is the
/// yaw of the sensor frame in the base frame (0 when they coincide).
inline Refusal to_heading(const geometry_msgs::QuaternionStamped& m, double t, HeadingConvention conv,
                          double mount_yaw_rad, usv_fusion::CompassHeading& out) {
  if (!finite_unit(m.quaternion)) return Refusal::bad_orientation;
  const double q_yaw = yaw_of(to_eigen(m.quaternion));
  // The sensor's ENU yaw; with the compass convention the quaternion's yaw holds heading degrees.
  const double sensor_yaw =
      conv == HeadingConvention::enu ? q_yaw : usv_fusion::heading_deg_to_yaw(usv_fusion::rad2deg(q_yaw));
  usv_fusion::CompassHeading h;
  h.t = t;
  h.origin = usv_fusion::Origin::other;
  h.is_true = true;
  h.heading_deg = usv_fusion::yaw_to_heading_deg(usv_fusion::wrap_pi(sensor_yaw - mount_yaw_rad));
  out = h;
  return Refusal::none;
}

/// sensor_msgs/Imu (REP-103/145: FLU-type body frame, specific force with gravity, orientation in
/// ENU) -> ImuSample in the base frame. q_base_imu rotates vectors of the message's frame into
/// the base frame. The orientation is passed on when given (covariance[0] != -1); the library
/// levels the specific force with its roll and pitch. Drivers send a zero (or otherwise not unit)
/// quaternion while their covariance says it is given: the rates and acceleration still count,
/// the orientation is left out and *orientation_invalid set, for the node to count.
inline Refusal to_imu(const sensor_msgs::Imu& m, double t, const Eigen::Quaterniond& q_base_imu,
                      usv_fusion::ImuSample& out, bool* orientation_invalid = nullptr) {
  if (orientation_invalid) *orientation_invalid = false;
  if (m.angular_velocity_covariance[0] == -1.0 || m.linear_acceleration_covariance[0] == -1.0)
    return Refusal::missing_field;
  usv_fusion::ImuSample s;
  s.t = t;
  s.origin = usv_fusion::Origin::other;
  const Eigen::Matrix3d r = q_base_imu.toRotationMatrix();
  s.accel_mps2 = r * Eigen::Vector3d(m.linear_acceleration.x, m.linear_acceleration.y, m.linear_acceleration.z);
  s.gyro_rps = r * Eigen::Vector3d(m.angular_velocity.x, m.angular_velocity.y, m.angular_velocity.z);
  if (m.orientation_covariance[0] != -1.0) {
    if (finite_unit(m.orientation)) {
      // R_enu_base = R_enu_imu * R_imu_base
      s.orientation = (to_eigen(m.orientation) * q_base_imu.conjugate()).normalized();
    } else if (orientation_invalid) {
      *orientation_invalid = true;
    }
  }
  out = s;
  return Refusal::none;
}

// ---- outputs -------------------------------------------------------------------------------

struct Frames {
  std::string odom = "odom";
  std::string base = "base_link";
};

inline geometry_msgs::Quaternion yaw_quaternion(double yaw) {
  geometry_msgs::Quaternion q;
  q.x = 0.0;
  q.y = 0.0;
  q.z = std::sin(0.5 * yaw);
  q.w = std::cos(0.5 * yaw);
  return q;
}

/// The ENU velocity in the base frame (x forward, y left) and its covariance, to first order in
/// the yaw error: v_b = R(yaw)^T v_enu, J = d v_b / d [ve, vn, yaw].
inline void body_velocity(const usv_fusion::NavState& s, Eigen::Vector2d& v_body, Eigen::Matrix2d& cov) {
  const double c = std::cos(s.yaw_rad), sn = std::sin(s.yaw_rad);
  v_body = Eigen::Vector2d(c * s.ve_mps + sn * s.vn_mps, -sn * s.ve_mps + c * s.vn_mps);
  Eigen::Matrix<double, 2, 3> J;
  J << c, sn, v_body.y(),  //
      -sn, c, -v_body.x();
  Eigen::Matrix3d P;  // covariance of [ve, vn, yaw]
  using L = usv_fusion::NavLayout;
  const int idx[3] = {L::VX, L::VY, L::THETA};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) P(i, j) = s.covariance(idx[i], idx[j]);
  cov = J * P * J.transpose();
}

/// NavState -> nav_msgs/Odometry: pose in the odom frame (ENU about the engine's origin), twist in
/// the base frame (nav_msgs' rule). yaw_rate_rps/yaw_rate_var: the body yaw rate to report (the
/// library's NavState carries none) and its variance (kUnknownVariance when not known).
inline void to_odometry(const usv_fusion::NavState& s, const ros::Time& stamp, const Frames& f, double yaw_rate_rps,
                        double yaw_rate_var, nav_msgs::Odometry& o) {
  o.header.stamp = stamp;
  o.header.frame_id = f.odom;
  o.child_frame_id = f.base;
  o.pose.pose.position.x = s.east_m;
  o.pose.pose.position.y = s.north_m;
  o.pose.pose.position.z = 0.0;
  o.pose.pose.orientation = yaw_quaternion(s.yaw_rad);
  // Row-major 6x6 over (x, y, z, roll, pitch, yaw): the nav block's position and heading; z, roll
  // and pitch are not estimated.
  auto& pc = o.pose.covariance;
  pc.fill(0.0);
  using L = usv_fusion::NavLayout;
  constexpr int kNone = -1;
  const int pose_idx[6] = {L::PX, L::PY, kNone, kNone, kNone, L::THETA};
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) {
      if (pose_idx[i] != kNone && pose_idx[j] != kNone) pc[6 * i + j] = s.covariance(pose_idx[i], pose_idx[j]);
    }
  pc[6 * 2 + 2] = pc[6 * 3 + 3] = pc[6 * 4 + 4] = kUnknownVariance;

  Eigen::Vector2d vb;
  Eigen::Matrix2d vc;
  body_velocity(s, vb, vc);
  o.twist.twist.linear.x = vb.x();
  o.twist.twist.linear.y = vb.y();
  o.twist.twist.linear.z = 0.0;
  o.twist.twist.angular.x = 0.0;
  o.twist.twist.angular.y = 0.0;
  o.twist.twist.angular.z = yaw_rate_rps;
  auto& tc = o.twist.covariance;
  tc.fill(0.0);
  tc[0] = vc(0, 0);
  tc[1] = tc[6] = vc(0, 1);
  tc[7] = vc(1, 1);
  tc[6 * 2 + 2] = tc[6 * 3 + 3] = tc[6 * 4 + 4] = kUnknownVariance;
  tc[6 * 5 + 5] = yaw_rate_var;
}

/// NavState -> the transform odom -> base (planar: z = 0, roll = pitch = 0).
inline void to_transform(const usv_fusion::NavState& s, const ros::Time& stamp, const Frames& f,
                         geometry_msgs::TransformStamped& t) {
  t.header.stamp = stamp;
  t.header.frame_id = f.odom;
  t.child_frame_id = f.base;
  t.transform.translation.x = s.east_m;
  t.transform.translation.y = s.north_m;
  t.transform.translation.z = 0.0;
  t.transform.rotation = yaw_quaternion(s.yaw_rad);
}

/// NavState -> sensor_msgs/NavSatFix of the fused position. The filter is planar: altitude is NaN
/// (the message's "not available") and its variance kUnknownVariance. The status tells a GPS-aided
/// position (STATUS_FIX) from dead reckoning (STATUS_NO_FIX: no fix used within gps.timeout_s;
/// the position is the prediction, its covariance growing), so that a consumer that takes only
/// fixes, as navsat_transform does, does not take a prediction for one.
inline void to_navsatfix(const usv_fusion::NavState& s, const ros::Time& stamp, const std::string& frame,
                         sensor_msgs::NavSatFix& m) {
  m.header.stamp = stamp;
  m.header.frame_id = frame;
  m.status.status = (s.flags & usv_fusion::kNavGpsAided) && !s.dead_reckoning() ? sensor_msgs::NavSatStatus::STATUS_FIX
                                                                               : sensor_msgs::NavSatStatus::STATUS_NO_FIX;
  m.status.service = sensor_msgs::NavSatStatus::SERVICE_GPS;
  m.latitude = s.lat_deg;
  m.longitude = s.lon_deg;
  m.altitude = std::numeric_limits<double>::quiet_NaN();
  const Eigen::Matrix2d pc = usv_fusion::NavLayout::position.cov(s.covariance);  // east, north
  m.position_covariance = {pc(0, 0), pc(0, 1), 0.0,  //
                           pc(1, 0), pc(1, 1), 0.0,  //
                           0.0, 0.0, kUnknownVariance};
  m.position_covariance_type = sensor_msgs::NavSatFix::COVARIANCE_TYPE_KNOWN;
}

}  // namespace usv_fusion_ros

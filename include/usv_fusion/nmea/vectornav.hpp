#pragma once
// VectorNav ASCII output: $VNYMR (yaw/pitch/roll, mag, accel, gyro) and $VNIMU (mag, accel,
// gyro, temperature, pressure). Values as sent, in the sensor's FRD body frame; frd_to_flu()
// (frames.hpp) is the one place that converts to the FLU body frame (docs/design.md, Frames).
#include <Eigen/Core>

#include "usv_fusion/core/frames.hpp"

#include "usv_fusion/nmea/fields.hpp"
#include "usv_fusion/nmea/gps.hpp"
#include "usv_fusion/nmea/sentence.hpp"

namespace usv_fusion::nmea {

struct VnymrMessage {
  double yaw_deg = 0.0, pitch_deg = 0.0, roll_deg = 0.0;  // attitude as sent
  Eigen::Vector3d mag_gauss = Eigen::Vector3d::Zero();    // FRD [gauss]
  Eigen::Vector3d accel_mps2 = Eigen::Vector3d::Zero();   // FRD [m/s^2]
  Eigen::Vector3d gyro_rps = Eigen::Vector3d::Zero();     // FRD [rad/s]
};

struct VnimuMessage {
  Eigen::Vector3d mag_gauss = Eigen::Vector3d::Zero();    // FRD [gauss]
  Eigen::Vector3d accel_mps2 = Eigen::Vector3d::Zero();   // FRD [m/s^2]
  Eigen::Vector3d gyro_rps = Eigen::Vector3d::Zero();     // FRD [rad/s]
  double temp_c = 0.0;
  double pressure_kpa = 0.0;
};


namespace detail {
/// Every VectorNav field is required: the device never leaves one empty.
inline Error vn_field(std::string_view f, double& out) {
  if (f.empty()) return Error::missing_field;
  return parse_decimal(f, out) ? Error::none : Error::bad_field;
}
inline Error vn_fields(const Fields& f, std::size_t first, std::size_t count, double* out) {
  FirstError err;
  for (std::size_t i = 0; i < count; ++i) err(vn_field(f[first + i], out[i]));
  return err.e;
}
}  // namespace detail

/// $VNYMR,yaw,pitch,roll,magX,magY,magZ,accX,accY,accZ,gyrX,gyrY,gyrZ
inline Error parse_vnymr(const Sentence& s, VnymrMessage& m) {
  Fields f;
  if (Error e = detail::split_min(s, f, 12); e != Error::none) return e;
  double v[12];
  if (Error e = detail::vn_fields(f, 0, 12, v); e != Error::none) return e;
  m.yaw_deg = v[0];
  m.pitch_deg = v[1];
  m.roll_deg = v[2];
  m.mag_gauss = {v[3], v[4], v[5]};
  m.accel_mps2 = {v[6], v[7], v[8]};
  m.gyro_rps = {v[9], v[10], v[11]};
  return Error::none;
}

/// $VNIMU,magX,magY,magZ,accX,accY,accZ,gyrX,gyrY,gyrZ,temp,pressure
inline Error parse_vnimu(const Sentence& s, VnimuMessage& m) {
  Fields f;
  if (Error e = detail::split_min(s, f, 11); e != Error::none) return e;
  double v[11];
  if (Error e = detail::vn_fields(f, 0, 11, v); e != Error::none) return e;
  m.mag_gauss = {v[0], v[1], v[2]};
  m.accel_mps2 = {v[3], v[4], v[5]};
  m.gyro_rps = {v[6], v[7], v[8]};
  m.temp_c = v[9];
  m.pressure_kpa = v[10];
  return Error::none;
}

}  // namespace usv_fusion::nmea

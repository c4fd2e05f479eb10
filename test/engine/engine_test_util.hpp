#pragma once
// A small straight-line truth and its noisy sensors, for FusionEngine behaviour tests.
#include <cmath>
#include <random>
#include <vector>

#include "usv_fusion/core/angles.hpp"
#include "usv_fusion/core/geodesy.hpp"
#include "usv_fusion/core/samples.hpp"

namespace usv_fusion::testing {

/// A true compass heading [deg] received at t.
inline CompassHeading true_heading(double t, double heading_deg) {
  CompassHeading h;
  h.t = t;
  h.heading_deg = heading_deg;
  h.is_true = true;
  return h;
}

struct LineScenario {
  double lat0 = 50.80, lon0 = -1.30;  // the Solent
  double heading_deg = 30.0;          // true, clockwise from North
  double speed = 4.0;                 // m/s
  double gps_std = 2.5, compass_std_deg = 1.5, accel_std = 0.05, gyro_std = 0.002;
  unsigned seed = 1;

  LocalTangentPlane plane() const { return LocalTangentPlane(lat0, lon0, 0.0); }
  Eigen::Vector2d truth_en(double t) const {
    const double c = deg2rad(heading_deg);
    return Eigen::Vector2d(speed * t * std::sin(c), speed * t * std::cos(c));
  }
  Eigen::Vector2d truth_v() const {
    const double c = deg2rad(heading_deg);
    return Eigen::Vector2d(speed * std::sin(c), speed * std::cos(c));
  }

  /// A GGA-like fix received at t_rx of the truth at t plus offset (metres east, north).
  GpsFix fix(double t_rx, double t, const Eigen::Vector2d& offset = Eigen::Vector2d::Zero()) const {
    const LatLon ll = plane().from_en(truth_en(t) + offset);
    GpsFix f;
    f.t = t_rx;
    f.utc_s = 36000.0 + t;
    f.lat_deg = ll.lat_deg;
    f.lon_deg = ll.lon_deg;
    f.position_valid = true;
    f.origin = Origin::gga;
    f.quality = FixQuality::gps;
    f.num_sats = 9;
    f.hdop = 1.0;
    f.alt_m = 3.0;
    return f;
  }

  /// Samples from t0 to t1 in time order: IMU 50 Hz, compass 10 Hz, GPS fix + velocity 1 Hz.
  std::vector<SensorSample> samples(double t0, double t1) const {
    std::mt19937 rng(seed);
    std::normal_distribution<double> n(0.0, 1.0);
    std::vector<SensorSample> out;
    const int k0 = static_cast<int>(std::lround(t0 * 50)), k1 = static_cast<int>(std::lround(t1 * 50));
    for (int k = k0; k <= k1; ++k) {
      const double t = k / 50.0;
      ImuSample imu;
      imu.t = t;
      imu.accel_mps2 = Eigen::Vector3d(accel_std * n(rng), accel_std * n(rng), 9.81);
      imu.gyro_rps = Eigen::Vector3d(0, 0, gyro_std * n(rng));
      out.emplace_back(imu);
      if (k % 5 == 0) {
        out.emplace_back(true_heading(t + 0.001, wrap_360(heading_deg + compass_std_deg * n(rng))));
      }
      if (k % 50 == 0) {
        const Eigen::Vector2d noise = gps_std * Eigen::Vector2d(n(rng), n(rng));
        out.emplace_back(fix(t + 0.002, t, noise));
        GpsVelocity v;
        v.t = t + 0.003;
        const Eigen::Vector2d vel = truth_v() + 0.1 * Eigen::Vector2d(n(rng), n(rng));
        v.speed_mps = vel.norm();
        v.course_true_deg = wrap_360(rad2deg(std::atan2(vel.x(), vel.y())));
        out.emplace_back(v);
      }
    }
    return out;
  }
};

}  // namespace usv_fusion::testing

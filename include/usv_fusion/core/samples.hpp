#pragma once
// Typed sensor samples: what the input layer (nmea/, log.hpp) hands to FusionEngine.
// SI units and REP-103 frames (docs/design.md, Frames); t is the receive time in seconds
// on one monotonic time base. An absent field is std::nullopt, never zero.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <limits>
#include <optional>
#include <variant>

#include "usv_fusion/core/angles.hpp"

namespace usv_fusion {

/// How the receiver obtained a fix: GGA field 6, or the FAA mode letter of RMC/GLL/VTG (NMEA 2.3+)
/// mapped onto the same scale (faa_mode_quality). Only gps..rtk_float are measurements.
enum class FixQuality : std::uint8_t {
  invalid = 0, gps = 1, dgps = 2, pps = 3, rtk_fixed = 4, rtk_float = 5,
  estimated = 6, manual = 7, simulation = 8
};

/// True for a quality that is a measured position (not none, dead reckoning, manual, simulated).
constexpr bool is_measurement(FixQuality q) {
  return q == FixQuality::gps || q == FixQuality::dgps || q == FixQuality::pps || q == FixQuality::rtk_fixed ||
         q == FixQuality::rtk_float;
}

/// FAA mode letter -> quality: A gps, D dgps, P pps (precise), R rtk_fixed, F rtk_float,
/// E estimated (dead reckoning), M manual, S simulation, N invalid; anything else: nullopt.
constexpr std::optional<FixQuality> faa_mode_quality(char mode) {
  switch (mode) {
    case 'A': return FixQuality::gps;
    case 'D': return FixQuality::dgps;
    case 'P': return FixQuality::pps;
    case 'R': return FixQuality::rtk_fixed;
    case 'F': return FixQuality::rtk_float;
    case 'E': return FixQuality::estimated;
    case 'M': return FixQuality::manual;
    case 'S': return FixQuality::simulation;
    case 'N': return FixQuality::invalid;
    default: return std::nullopt;
  }
}

/// The sentence (or front end) a sample came from. The engine's per-source policies key on it:
/// GGA is preferred over RMC/GLL for one epoch, one heading sentence type is used per epoch.
enum class Origin : std::uint8_t { other = 0, gga, rmc, gll, vtg, gst, hdt, hdm, hdg, vnymr, vnimu };

/// A position fix (GGA, RMC, GLL, or a front end's fix). lat/lon are valid only when has_position().
struct GpsFix {
  double t = 0.0;                       // receive time [s]
  std::optional<double> utc_s;          // UTC seconds of the day of the fix epoch, as sent
  double lat_deg = std::numeric_limits<double>::quiet_NaN();  // WGS-84 latitude, North positive
  double lon_deg = std::numeric_limits<double>::quiet_NaN();  // WGS-84 longitude, East positive
  bool position_valid = false;          // lat/lon present and the receiver does not say "no fix"
  Origin origin = Origin::other;        // gga, rmc, gll (other: a front end such as ROS NavSatFix)
  std::optional<FixQuality> quality;    // GGA quality or RMC/GLL FAA mode; absent when not sent
  std::optional<int> num_sats;          // GGA only
  std::optional<double> hdop;           // GGA (or GSA)
  std::optional<double> alt_m;          // above mean sea level, GGA only
  std::optional<Eigen::Vector2d> std_en_m;   // receiver-reported 1-sigma (east, north), e.g. NavSatFix covariance
  std::optional<double> mag_variation_deg;   // RMC magnetic variation, East positive
  bool has_position() const { return position_valid; }
};

/// Ground velocity from RMC or VTG: speed over ground and true course over ground.
struct GpsVelocity {
  double t = 0.0;
  std::optional<double> utc_s;            // UTC of the epoch when the sentence carries it (RMC)
  double speed_mps = 0.0;                 // always present in a GpsVelocity
  std::optional<double> course_true_deg;  // degrees clockwise from true North; absent when the receiver leaves it empty
  Origin origin = Origin::other;          // rmc, vtg (other: a front end)
  std::optional<FixQuality> quality;      // from the FAA mode letter when sent
  std::optional<Eigen::Vector2d> vel_en_mps;  // a front end's ENU velocity (ROS TwistStamped); overrides speed/course
};

/// Position noise reported by the receiver (GST), 1-sigma.
struct GpsNoise {
  double t = 0.0;
  double std_lat_m = 0.0;
  double std_lon_m = 0.0;
  std::optional<double> std_alt_m;
};

/// Compass heading (HDT, HDM, HDG). heading_deg is clockwise from North; it is true when
/// is_true, else magnetic (any deviation the sentence carried already applied) with the variation
/// still to add: variation_deg when present, else the configured one (true_heading_deg below).
struct CompassHeading {
  double t = 0.0;
  double heading_deg = 0.0;
  bool is_true = false;
  Origin origin = Origin::other;        // hdt, hdm, hdg (other: a front end)
  std::optional<double> deviation_deg;  // East positive, as sent (HDG); informative, already applied
  std::optional<double> variation_deg;  // East positive, as sent (HDG)
};

/// True heading of a compass sample [deg, 0..360): magnetic + variation (East positive), with the
/// sentence's variation when it carried one, else `configured_variation_deg`.
inline double true_heading_deg(const CompassHeading& h, double configured_variation_deg) {
  if (h.is_true) return h.heading_deg;
  return magnetic_to_true_deg(h.heading_deg, 0.0, h.variation_deg.value_or(configured_variation_deg));
}

/// IMU sample in the FLU body frame (converted from the device's FRD at the parser, frames.hpp).
/// orientation, when the device sends one, rotates body FLU vectors into the local level ENU
/// frame; the engine uses only its roll and pitch (to level the specific force), never its yaw.
struct ImuSample {
  double t = 0.0;
  Eigen::Vector3d accel_mps2 = Eigen::Vector3d::Zero();  // specific force, FLU [m/s^2]
  Eigen::Vector3d gyro_rps = Eigen::Vector3d::Zero();    // angular rate, FLU [rad/s]
  std::optional<Eigen::Vector3d> mag_gauss;               // FLU [gauss] (VNYMR, VNIMU)
  std::optional<Eigen::Quaterniond> orientation;          // R_enu_flu (VNYMR, ROS Imu); absent: estimate tilt
  Origin origin = Origin::other;                          // vnymr, vnimu (other: a front end)
};

using SensorSample = std::variant<GpsFix, GpsVelocity, GpsNoise, CompassHeading, ImuSample>;

inline double sample_time(const SensorSample& s) {
  return std::visit([](const auto& v) { return v.t; }, s);
}

}  // namespace usv_fusion

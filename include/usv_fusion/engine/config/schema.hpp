#pragma once
// Every configuration key once: section, name, the field it sets, its allowed range and a line of
// documentation. The YAML loader (yaml.hpp), the validation (validation.hpp), the
// ROS node's parameters and the documented file config/usv_fusion.yaml all follow this list, so
// a key has one name and one range everywhere.
//
//   visit_config(config, visitor) calls, in file order, one of
//     visitor(const KeyInfo&, bool& value)
//     visitor(const KeyInfo&, int& value)      with info.range the allowed closed range
//     visitor(const KeyInfo&, double& value)   with info.range (ends open or closed)
//   (const references when `config` is const).
#include <cmath>
#include <cstdio>
#include <string>

#include "usv_fusion/engine/config/engine_config.hpp"

namespace usv_fusion {

/// Allowed values of a number: [lo, hi], either end open.
struct KeyRange {
  double lo = -INFINITY, hi = INFINITY;
  bool lo_open = false, hi_open = false;
  bool contains(double v) const {
    return std::isfinite(v) && (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  }
  /// "(0, 100]" etc. Numbers in the shortest form that reads back (%g).
  std::string to_string() const {
    char b[96];
    std::snprintf(b, sizeof b, "%c%g, %g%c", lo_open ? '(' : '[', lo, hi, hi_open ? ')' : ']');
    return b;
  }
};

struct KeyInfo {
  const char* section;
  const char* key;
  KeyRange range;   // unused for bool keys
  const char* doc;
  std::string name() const { return std::string(section) + "." + key; }
};

namespace detail {
constexpr KeyRange positive(double hi) { return KeyRange{0.0, hi, true, false}; }     // (0, hi]
constexpr KeyRange closed(double lo, double hi) { return KeyRange{lo, hi, false, false}; }
}  // namespace detail

/// Calls v(info, field) for every key of c, in the documented order (see file comment).
template <class Config, class Visitor> void visit_config(Config& c, Visitor&& v) {
  using detail::closed;
  using detail::positive;
  // datum
  v(KeyInfo{"datum", "use_configured", {}, "false: the first confirmed fix is the ENU origin"}, c.datum.use_configured);
  v(KeyInfo{"datum", "lat_deg", closed(-90, 90), "configured ENU origin, WGS-84 latitude"}, c.datum.lat_deg);
  v(KeyInfo{"datum", "lon_deg", closed(-180, 180), "configured ENU origin, longitude"}, c.datum.lon_deg);
  v(KeyInfo{"datum", "alt_m", closed(-1000, 10000), "height of the ENU plane above the ellipsoid"}, c.datum.alt_m);
  // gps
  v(KeyInfo{"gps", "std_m_at_hdop1", positive(100), "autonomous fix: 1-sigma per axis at HDOP 1"}, c.gps.std_m_at_hdop1);
  v(KeyInfo{"gps", "min_std_m", positive(100), "autonomous fix: floor of the 1-sigma"}, c.gps.min_std_m);
  v(KeyInfo{"gps", "dgps_factor", positive(1), "DGPS/PPS: std = factor * autonomous std"}, c.gps.dgps_factor);
  v(KeyInfo{"gps", "dgps_min_std_m", positive(100), "DGPS/PPS: floor"}, c.gps.dgps_min_std_m);
  v(KeyInfo{"gps", "rtk_float_std_m", positive(100), "RTK float: 1-sigma per axis"}, c.gps.rtk_float_std_m);
  v(KeyInfo{"gps", "rtk_float_min_std_m", positive(100), "RTK float: floor (GST)"}, c.gps.rtk_float_min_std_m);
  v(KeyInfo{"gps", "rtk_fixed_std_m", positive(100), "RTK fixed: 1-sigma per axis"}, c.gps.rtk_fixed_std_m);
  v(KeyInfo{"gps", "rtk_fixed_min_std_m", positive(100), "RTK fixed: floor (GST)"}, c.gps.rtk_fixed_min_std_m);
  v(KeyInfo{"gps", "hdop_when_absent", positive(100), "HDOP assumed for RMC/GLL fixes"}, c.gps.hdop_when_absent);
  v(KeyInfo{"gps", "min_sats", closed(0, 64), "fewer satellites: fix not used"}, c.gps.min_sats);
  v(KeyInfo{"gps", "max_hdop", positive(100), "larger HDOP: fix not used"}, c.gps.max_hdop);
  v(KeyInfo{"gps", "gst_max_age_s", closed(0, 60), "a GST this recent replaces the HDOP model"}, c.gps.gst_max_age_s);
  v(KeyInfo{"gps", "timeout_s", positive(3600), "no usable fix for longer: dead reckoning"}, c.gps.timeout_s);
  v(KeyInfo{"gps", "same_epoch_s", closed(0, 1), "without UTC: one type's sentences this close are one epoch"},
    c.gps.same_epoch_s);
  v(KeyInfo{"gps", "prefer_window_s", closed(0, 60), "GGA over RMC/GLL, RMC over VTG while it flows"},
    c.gps.prefer_window_s);
  v(KeyInfo{"gps", "latency_s", closed(0, 1), "receive time minus measurement time of a fix"}, c.gps.latency_s);
  v(KeyInfo{"gps", "align_utc", {}, "one measurement time per UTC epoch"}, c.gps.align_utc);
  v(KeyInfo{"gps", "error_std_m", positive(100), "time-correlated fix error, 1-sigma per axis"}, c.gps.error_std_m);
  v(KeyInfo{"gps", "error_tau_s", positive(1e5), "its correlation time"}, c.gps.error_tau_s);
  v(KeyInfo{"gps", "use_velocity", {}, "RMC/VTG speed and course as a measurement"}, c.gps.use_velocity);
  v(KeyInfo{"gps", "velocity_std_mps", positive(100), "velocity 1-sigma per axis"}, c.gps.velocity_std_mps);
  v(KeyInfo{"gps", "min_speed_for_course_mps", closed(0, 100), "below: course meaningless"},
    c.gps.min_speed_for_course_mps);
  // compass
  v(KeyInfo{"compass", "std_deg", positive(180), "heading 1-sigma"}, c.compass.std_deg);
  v(KeyInfo{"compass", "magnetic_variation_deg", closed(-180, 180),
            "East positive; used when neither the sentence nor RMC carries one"},
    c.compass.magnetic_variation_deg);
  v(KeyInfo{"compass", "timeout_s", positive(3600), "no heading for longer: not compass-aided"}, c.compass.timeout_s);
  v(KeyInfo{"compass", "hdt_std_deg", closed(0, 180), "HDT (GNSS compass) 1-sigma; 0: std_deg"}, c.compass.hdt_std_deg);
  v(KeyInfo{"compass", "mount_offset_deg", closed(-180, 180), "HDT antenna baseline clockwise from the bow"},
    c.compass.mount_offset_deg);
  // imu
  v(KeyInfo{"imu", "accel_psd", positive(1e3), "white acceleration PSD per axis [m^2/s^3]"}, c.imu.accel_psd);
  v(KeyInfo{"imu", "yaw_rate_psd", positive(1e3), "yaw-rate PSD [rad^2/s]"}, c.imu.yaw_rate_psd);
  v(KeyInfo{"imu", "timeout_s", positive(5), "an IMU reading is held at most this long"}, c.imu.timeout_s);
  v(KeyInfo{"imu", "accel_psd_without_imu", positive(1e3), "acceleration PSD while the IMU is missing"},
    c.imu.accel_psd_without_imu);
  v(KeyInfo{"imu", "yaw_rate_psd_without_imu", positive(1e3), "yaw-rate PSD while the IMU is missing"},
    c.imu.yaw_rate_psd_without_imu);
  v(KeyInfo{"imu", "accel_bias_psd", positive(1), "accelerometer bias random walk [m^2/s^5]"}, c.imu.accel_bias_psd);
  v(KeyInfo{"imu", "yaw_rate_bias_psd", positive(1), "yaw-rate bias random walk [rad^2/s^3]"},
    c.imu.yaw_rate_bias_psd);
  v(KeyInfo{"imu", "max_accel_mps2", positive(1e4), "specific force beyond this: corrupt"}, c.imu.max_accel_mps2);
  v(KeyInfo{"imu", "max_rate_rps", positive(1e3), "angular rate beyond this: corrupt"}, c.imu.max_rate_rps);
  v(KeyInfo{"imu", "level", {}, "level the specific force (false: the paper's 2-D eq. 1)"}, c.imu.level);
  v(KeyInfo{"imu", "use_device_attitude", {}, "level with the device's roll and pitch when sent"},
    c.imu.use_device_attitude);
  v(KeyInfo{"imu", "tilt_time_constant_s", closed(0.1, 1000), "estimated tilt: gravity correction time"},
    c.imu.tilt_time_constant_s);
  v(KeyInfo{"imu", "batch_s", closed(0, 0.5), "IMU intervals per predict, at most this long (0: one predict per sample)"},
    c.imu.batch_s);
  // plausibility
  v(KeyInfo{"plausibility", "max_speed_mps", positive(1000), "speed over ground a vessel can have"},
    c.plausibility.max_speed_mps);
  v(KeyInfo{"plausibility", "max_accel_mps2", positive(1000), "levelled horizontal acceleration"},
    c.plausibility.max_accel_mps2);
  v(KeyInfo{"plausibility", "max_turn_rate_dps", positive(3600), "yaw rate about the vertical"},
    c.plausibility.max_turn_rate_dps);
  // gate
  v(KeyInfo{"gate", "probability", KeyRange{0, 1, true, true}, "chi-square quantile of the gate"}, c.gate.probability);
  v(KeyInfo{"gate", "max_consecutive_rejections", closed(1, 1000), "then reset, if the rejected agree"},
    c.gate.max_consecutive_rejections);
  // init
  v(KeyInfo{"init", "velocity_std_mps", positive(100), "initial velocity 1-sigma"}, c.init.velocity_std_mps);
  v(KeyInfo{"init", "heading_from_cog_min_speed_mps", closed(0, 100), "no compass: heading from COG above"},
    c.init.heading_from_cog_min_speed_mps);
  v(KeyInfo{"init", "compass_wait_s", closed(0, 3600), "wait this long for a compass before COG"},
    c.init.compass_wait_s);
  v(KeyInfo{"init", "accel_bias_std_mps2", positive(10), "initial accelerometer bias 1-sigma"},
    c.init.accel_bias_std_mps2);
  v(KeyInfo{"init", "yaw_rate_bias_std_rps", positive(1), "initial yaw-rate bias 1-sigma"},
    c.init.yaw_rate_bias_std_rps);
  v(KeyInfo{"init", "confirm_fixes", closed(1, 100), "consistent fixes before a (re)initialisation"},
    c.init.confirm_fixes);
  // timing
  v(KeyInfo{"timing", "max_predict_step_s", closed(1e-3, 1), "prediction sub-step"}, c.timing.max_predict_step_s);
  v(KeyInfo{"timing", "backward_tolerance_s", closed(0, 1), "older samples applied at filter time"},
    c.timing.backward_tolerance_s);
  v(KeyInfo{"timing", "jump_s", closed(0.1, 3600), "a sample this far ahead is a time jump"}, c.timing.jump_s);
  v(KeyInfo{"timing", "jump_confirm_samples", closed(1, 1000), "agreeing samples that confirm a jump"},
    c.timing.jump_confirm_samples);
  v(KeyInfo{"timing", "time_reset_s", positive(1e6), "a confirmed jump back beyond this: new time base"},
    c.timing.time_reset_s);
  v(KeyInfo{"timing", "max_gap_s", positive(86400), "silence beyond this: re-initialise"}, c.timing.max_gap_s);
  v(KeyInfo{"timing", "max_horizon_s", positive(60), "state_at predicts at most this far"}, c.timing.max_horizon_s);
  v(KeyInfo{"timing", "history_s", positive(5), "how late a measurement may be fused at its time"},
    c.timing.history_s);
  // ukf
  // alpha from 1e-4 (Merwe's lower bound): below it N + lambda = alpha^2 (N + kappa) is lost to
  // rounding in lambda (eq. 14's weights become infinite), and below 1e-162 alpha^2 underflows.
  v(KeyInfo{"ukf", "alpha", closed(1e-4, 10), "Merwe sigma-point spread"}, c.ukf.alpha);
  v(KeyInfo{"ukf", "beta", closed(0, 10), "prior knowledge of the distribution (2: Gaussian)"}, c.ukf.beta);
  v(KeyInfo{"ukf", "kappa", closed(-4, 100), "secondary scaling"}, c.ukf.kappa);
  v(KeyInfo{"ukf", "covariance_interval", closed(1, 50), "predicts per factorisation of P (1: every predict)"},
    c.ukf.covariance_interval);
}

/// The section names, in file order.
inline constexpr const char* kConfigSections[] = {"datum", "gps",  "compass", "imu",  "plausibility",
                                                  "gate",  "init", "timing",  "ukf"};

}  // namespace usv_fusion

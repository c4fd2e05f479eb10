#pragma once
// FusionEngine configuration: one struct. The defaults (the "embedded defaults") are for the sensors
// a small USV carries at sea: a consumer GPS whose error is mostly time-correlated (1.5 m white
// per axis at HDOP 1 plus a 1.25 m Gauss-Markov part over ~2 min) and received ~0.2 s after its
// epoch, a marine electronic compass (~1.5 deg) and a VN-100-class MEMS IMU whose own attitude
// (used to level it) wanders by a few tenths of a degree. engine/config/presets.hpp has the
// paper's Section V sensors (white GPS noise, no latency) as paper_conditions().
// Every field is listed once, with its range, in engine/config/schema.hpp; the YAML loader,
// the validation and the ROS node's parameters all read that list, so the names agree.

namespace usv_fusion {

struct DatumConfig {
  bool use_configured = false;  // false: the first confirmed fix becomes the ENU origin
  double lat_deg = 0.0;
  double lon_deg = 0.0;
  double alt_m = 0.0;           // height of the ENU plane (ellipsoidal); 0 when not configured
};

/// Position noise per fix-quality class: std = a model value, never below the class's floor
/// (GST-reported noise is floored by the same class floor).
struct GpsConfig {
  double std_m_at_hdop1 = 1.5;      // autonomous fix: white 1-sigma per horizontal axis at HDOP 1 (scales with HDOP)
  double min_std_m = 0.5;           // autonomous floor
  double dgps_factor = 0.5;         // DGPS/PPS: std = factor * autonomous std
  double dgps_min_std_m = 0.25;     // DGPS/PPS floor
  double rtk_float_std_m = 0.5;     // RTK float std (per axis)
  double rtk_float_min_std_m = 0.1; // RTK float floor (for GST)
  double rtk_fixed_std_m = 0.05;    // RTK fixed std (per axis)
  double rtk_fixed_min_std_m = 0.01;  // RTK fixed floor (for GST)
  double hdop_when_absent = 1.5;    // RMC/GLL carry no HDOP: assume this
  int min_sats = 4;                 // fewer: the fix is not used (counted)
  double max_hdop = 10.0;           // larger: not used (counted)
  double gst_max_age_s = 1.5;       // a GST this recent replaces the HDOP model
  double timeout_s = 3.0;           // no usable fix for longer: dead reckoning flagged
  double same_epoch_s = 0.02;       // without UTC: two sentences of one type this close in receive time are one epoch
  double prefer_window_s = 2.5;     // GGA preferred over RMC/GLL, RMC over VTG, while it flows within this
  double latency_s = 0.2;           // receive time minus measurement time of a fix (its constant part)
  double error_std_m = 1.25;        // time-correlated part of the fix error, 1-sigma per axis (error-state models)
  double error_tau_s = 120.0;       // its correlation time
  bool align_utc = true;            // sentences of one UTC epoch share one measurement time (measurement_time.hpp)
  bool use_velocity = true;         // RMC/VTG speed and course as a velocity measurement
  double velocity_std_mps = 0.15;   // 1-sigma per axis
  double min_speed_for_course_mps = 0.3;  // below this a course is meaningless: only speed ~ 0 is used
};

struct CompassConfig {
  double std_deg = 1.5;                  // 1-sigma
  double magnetic_variation_deg = 0.0;   // East positive: used when neither the sentence nor RMC carries one
  double timeout_s = 2.0;
  // HDT, the sentence of a GNSS (dual-antenna) compass:
  double hdt_std_deg = 0.0;              // its own 1-sigma; 0: std_deg
  double mount_offset_deg = 0.0;         // its antenna baseline clockwise from the bow: subtracted from every HDT
};

struct ImuConfig {
  double accel_psd = 2.0e-4;   // continuous white-noise acceleration PSD per axis [m^2/s^3] (noise, unmodelled motion)
  double yaw_rate_psd = 2.0e-6;  // yaw-rate PSD [rad^2/s]
  double timeout_s = 0.5;      // an IMU reading is held at most this long; then the no-IMU model
  double accel_psd_without_imu = 0.05;    // used while the IMU is missing (manoeuvres unknown)
  double yaw_rate_psd_without_imu = 1e-3;
  double accel_bias_psd = 1e-4;      // random walk of the accelerometer bias, incl. the levelling attitude's wander [m^2/s^5]
  double yaw_rate_bias_psd = 1e-10;  // random walk of the yaw-rate bias [rad^2/s^3]
  double max_accel_mps2 = 50.0;  // a specific-force magnitude beyond this is corrupt (rejected)
  double max_rate_rps = 10.0;    // an angular-rate magnitude beyond this is corrupt (rejected)
  bool level = true;             // rotate the specific force into the level frame (false: the paper's 2-D eq. 1)
  bool use_device_attitude = true;  // level with the device's roll/pitch when it sends them (VNYMR)
  double tilt_time_constant_s = 10.0;  // otherwise estimate the tilt: gyro, corrected towards gravity with this
  double batch_s = 0.1;  // IMU intervals gathered into one predict over at most this (engine/imu_batch.hpp); 0: every sample
};

/// What a small surface vessel can do: values beyond these are rejected as implausible.
struct PlausibilityConfig {
  double max_speed_mps = 30.0;      // speed over ground (58 kn); also fix-to-fix
  double max_accel_mps2 = 15.0;     // levelled horizontal acceleration
  double max_turn_rate_dps = 90.0;  // yaw rate about the vertical
};

struct GateConfig {
  double probability = 0.9995;     // chi-square quantile of the Mahalanobis gate (per measurement dimension)
  int max_consecutive_rejections = 5;  // then reset to the measurement, if the rejected ones agree with each other
};

struct InitConfig {
  double velocity_std_mps = 2.0;   // initial velocity uncertainty (velocity from GPS when known)
  double heading_from_cog_min_speed_mps = 1.0;  // no compass: initialise heading from course over ground
  double compass_wait_s = 5.0;     // how long to wait for a compass before using course over ground
  double accel_bias_std_mps2 = 0.05;   // initial IMU bias uncertainty (bias-estimating engine)
  double yaw_rate_bias_std_rps = 0.005;
  int confirm_fixes = 3;           // consecutive mutually consistent fixes before a (re)initialisation
};

struct TimingConfig {
  double max_predict_step_s = 0.05;   // longer predictions are split into steps of at most this
  double backward_tolerance_s = 0.05; // a sample this much older than the filter is applied at filter time
  double jump_s = 2.0;                // a sample this far ahead of (or time_reset_s behind) the engine is a time jump:
  int jump_confirm_samples = 3;       //   it is believed only when this many samples agree (or a fix's UTC agrees)
  double time_reset_s = 5.0;          // a confirmed jump back larger than this is a new time base (re-initialise)
  double max_gap_s = 60.0;            // no input at all for longer: re-initialise
  double max_horizon_s = 2.0;         // state_at predicts at most this far past the last sample; further: stale
  double history_s = 1.0;             // how late a measurement may be and still be fused at its time
};

struct UkfConfig {
  double alpha = 1.0;   // Merwe scaled sigma points; alpha 1, kappa 0: lambda = 0, no negative weights (filter/sigma_points.hpp)
  double beta = 2.0;
  double kappa = 0.0;
  int covariance_interval = 5;  // predicts per factorisation of P (filter/ukf.hpp); 5: every 0.5 s of 0.1 s IMU batches
};

struct EngineConfig {
  DatumConfig datum;
  GpsConfig gps;
  CompassConfig compass;
  ImuConfig imu;
  PlausibilityConfig plausibility;
  GateConfig gate;
  InitConfig init;
  TimingConfig timing;
  UkfConfig ukf;
};

}  // namespace usv_fusion

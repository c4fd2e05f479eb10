#pragma once
// Sensor emulation: noise and bias models of the GPS receiver, the electronic compass and the
// VectorNav VN-100 IMU. Every parameter is explicit, with its default and unit, here and in
// docs/scenarios.md. The models turn the hull's truth (HullState, sim/hull.hpp) into measured
// numbers; the simulator applies faults and writes the sentences (nmea/sentence_writer.hpp).
//
// The defaults are the paper's Section V conditions (white noise, level hull, constant biases);
// every at-sea effect (sim/at_sea.hpp) is a parameter here that defaults to off, and with all of
// them off the models produce the same numbers, bit for bit, as before they existed.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>

#include "usv_fusion/core/angles.hpp"
#include "usv_fusion/nmea/sentence_writer.hpp"
#include "usv_fusion/sim/hull.hpp"
#include "usv_fusion/sim/random.hpp"
#include "usv_fusion/sim/trajectory.hpp"

namespace usv_fusion::sim {

/// First-order Gauss-Markov process, stepped exactly: x(k+1) = phi x(k) + sigma sqrt(1 - phi^2) w,
/// phi = exp(-dt / tau), started from its stationary distribution N(0, sigma^2). Its
/// autocorrelation is sigma^2 exp(-|lag| / tau). One variate per step, always (streams stay aligned).
class GaussMarkov {
 public:
  GaussMarkov() = default;
  GaussMarkov(double sigma, double tau_s, Rng& rng) : sigma_(sigma), tau_(tau_s), x_(rng.normal(sigma)) {}
  double step(double dt, Rng& rng) {
    const double phi = (dt > 0.0 && tau_ > 0.0) ? std::exp(-dt / tau_) : 1.0;
    x_ = phi * x_ + rng.normal(sigma_ * std::sqrt(1.0 - phi * phi));
    return x_;
  }
  double value() const { return x_; }

 private:
  double sigma_ = 0.0, tau_ = 1.0, x_ = 0.0;
};

/// The level hull of a track without current (the paper's condition).
inline HullState level_hull(const TruthState& s) {
  HullState h;
  h.track = s;
  h.water_vel_en = s.vel_en;
  h.yaw_rad = s.yaw_rad;
  h.yaw_rate_rps = s.yaw_rate_rps;
  h.accel_forward_mps2 = s.accel_forward_mps2;
  h.accel_left_mps2 = s.accel_left_mps2;
  return h;
}

/// GPS receiver (GGA + RMC each epoch, GST optionally). Consumer-grade, ~2.5 m per axis at HDOP 1.
struct GpsParams {
  double rate_hz = 1.0;
  double sigma_per_axis_m = 2.5;     // white horizontal error, per axis (east, north), at HDOP 1
  double markov_sigma_m = 0.0;       // first-order Gauss-Markov component, steady-state std per axis (off)
  double markov_tau_s = 120.0;       // its correlation time
  double hdop = 1.0;                 // reported HDOP (mean when it varies); the white error scales with it
  double hdop_amplitude = 0.0;       // slow variation: hdop + amplitude sin(2 pi t / period + phase) (off)
  double hdop_period_s = 900.0;
  double hdop_phase_rad = 0.0;
  int num_sats = 10;                 // reported satellites in use
  double antenna_alt_msl_m = 1.5;    // true antenna height above mean sea level
  double sigma_alt_m = 4.0;          // white vertical error (GGA altitude only)
  double geoid_sep_m = 47.0;         // geoid above ellipsoid, GGA field 11 (Solent ~47 m)
  double sigma_velocity_mps = 0.1;   // white error on ve and vn; SOG/COG are computed from them
  double latency_s = 0.0;            // receive time minus the fix's epoch (its UTC)
  Eigen::Vector3d antenna_lever_arm_frd = Eigen::Vector3d::Zero();  // antenna from the hull's reference point, FRD [m] (off)
  bool emit_gst = false;             // also send GST (the receiver's own 1-sigma), after RMC
  int minute_decimals = 5;           // ddmm.mmmmm: 1e-5 min = 1.9 cm in latitude
  const char* talker = "GP";
};

/// Marine electronic compass, HDG sentence (magnetic sensor heading, deviation, variation).
struct CompassParams {
  double rate_hz = 10.0;
  double sigma_deg = 1.5;            // white heading noise
  double bias_deg = 0.0;             // constant misalignment (off)
  double markov_sigma_deg = 0.0;     // slow disturbance (first-order Gauss-Markov), steady-state std (off)
  double markov_tau_s = 60.0;        // its correlation time
  double heeling_residual = 0.0;     // fraction of the hull's tilt the compass fails to compensate (off)
  double dip_deg = 66.2;             // magnetic dip (inclination), for the heeling error; the Solent ~66 deg
  double variation_deg = -1.0;       // magnetic variation, East positive: the Solent ~1.0 deg W
  double deviation_sin_deg = 0.5;    // deviation = sin_coef * sin(heading) + cos_coef * cos(heading)
  double deviation_cos_deg = -0.3;   //   (reported in the HDG deviation field, so it cancels out)
  const char* talker = "HC";
};

/// VectorNav VN-100 class IMU on a boat, VNYMR in the device's FRD frame, mounted aligned with
/// the hull. The bias is drawn once per seed, N(0, bias_sigma^2) per axis, and then random-walks
/// (when the walk is on).
struct ImuParams {
  double rate_hz = 50.0;
  double accel_sigma_mps2 = 0.05;    // white noise per sample per axis (incl. hull vibration)
  double accel_bias_sigma_mps2 = 0.02;
  double accel_bias_walk = 0.0;      // random walk of the accel bias [m/s^2 / sqrt(s)] (off)
  double gyro_sigma_rps = 0.002;     // white noise per sample per axis
  double gyro_bias_sigma_rps = 5e-4;
  double gyro_bias_walk = 0.0;       // random walk of the gyro bias [rad/s / sqrt(s)] (off)
  double gravity_mps2 = 9.81;        // local g (Solent ~9.811)
  double mag_horizontal_gauss = 0.195;  // Earth field, horizontal intensity (Solent ~19.5 uT)
  double mag_down_gauss = 0.443;        // vertical (down) intensity (~44.3 uT)
  double mag_sigma_gauss = 0.002;
  double yaw_sigma_deg = 1.0;        // device's own attitude solution (magnetic yaw): white part
  double pitch_roll_sigma_deg = 0.1; //   pitch and roll: white part
  double yaw_markov_sigma_deg = 0.0;       // slow (Gauss-Markov) part of the yaw error (off)
  double pitch_roll_markov_sigma_deg = 0.0;  // slow part of the pitch and roll errors (off)
  double attitude_markov_tau_s = 30.0;     // their correlation time
  Eigen::Vector3d lever_arm_frd = Eigen::Vector3d::Zero();  // IMU from the hull's roll/pitch centre, FRD [m] (off)
};

// ---- GPS -----------------------------------------------------------------------------------

struct GpsMeasurement {
  Eigen::Vector2d pos_en = Eigen::Vector2d::Zero();     // measured antenna position, in the plane [m]
  Eigen::Vector2d error_en = Eigen::Vector2d::Zero();   // receiver error: white + markov (measured - antenna)
  Eigen::Vector2d markov_en = Eigen::Vector2d::Zero();  // its correlated (Gauss-Markov) part
  Eigen::Vector2d white_en = Eigen::Vector2d::Zero();   // its white part
  Eigen::Vector2d lever_en = Eigen::Vector2d::Zero();   // antenna - reference point (lever arm)
  Eigen::Vector2d vel_en = Eigen::Vector2d::Zero();     // measured ve, vn
  Eigen::Vector2d vel_white_en = Eigen::Vector2d::Zero();  // their white error (before the lever arm's motion)
  double sog_mps = 0.0;
  double cog_deg = 0.0;                                 // true, CW from North, [0, 360)
  double alt_msl_m = 0.0;
  double hdop = 1.0;                                    // as reported (GGA, 0.1 resolution when it varies)
  double std_per_axis_m = 0.0;                          // the receiver's 1-sigma per axis (GST)
};

class GpsModel {
 public:
  GpsModel(const GpsParams& p, std::uint64_t seed)
      : p_(p), white_(seed, RngStream::gps), markov_rng_(seed, RngStream::gps_markov) {
    markov_ = Eigen::Vector2d(markov_rng_.normal(p_.markov_sigma_m), markov_rng_.normal(p_.markov_sigma_m));
  }

  /// HDOP at time t as the receiver reports it (1 decimal when it varies; never below 0.5).
  double hdop_at(double t) const {
    if (p_.hdop_amplitude == 0.0) return p_.hdop;
    const double h = p_.hdop + p_.hdop_amplitude * std::sin(2.0 * kPi<double> * t / p_.hdop_period_s + p_.hdop_phase_rad);
    return std::max(0.5, std::round(h * 10.0) / 10.0);
  }

  /// One epoch; dt is the time since the previous epoch (drives the Gauss-Markov step).
  /// Always draws the same number of variates, so outages do not shift later noise.
  GpsMeasurement measure(const HullState& h, double dt) {
    if (dt > 0.0 && p_.markov_tau_s > 0.0) {
      const double phi = std::exp(-dt / p_.markov_tau_s);
      const double q = p_.markov_sigma_m * std::sqrt(1.0 - phi * phi);
      markov_ = phi * markov_ + Eigen::Vector2d(markov_rng_.normal(q), markov_rng_.normal(q));
    }
    const TruthState& truth = h.track;
    GpsMeasurement m;
    m.hdop = hdop_at(truth.t);
    const double s = p_.sigma_per_axis_m * m.hdop;
    m.white_en = Eigen::Vector2d(white_.normal(s), white_.normal(s));
    m.markov_en = markov_;
    m.error_en = m.white_en + markov_;
    m.std_per_axis_m = std::sqrt(s * s + p_.markov_sigma_m * p_.markov_sigma_m);
    m.pos_en = truth.pos_en + m.error_en;
    m.vel_en = truth.vel_en + Eigen::Vector2d(white_.normal(p_.sigma_velocity_mps), white_.normal(p_.sigma_velocity_mps));
    m.vel_white_en = m.vel_en - truth.vel_en;
    if (!p_.antenna_lever_arm_frd.isZero(0.0)) {  // the antenna moves with the hull's attitude
      const Eigen::Vector3d off = h.point_offset_ned(p_.antenna_lever_arm_frd);
      const Eigen::Vector3d vel = h.point_velocity_ned(p_.antenna_lever_arm_frd);
      m.lever_en = Eigen::Vector2d(off.y(), off.x());
      m.pos_en += m.lever_en;
      m.vel_en += Eigen::Vector2d(vel.y(), vel.x()) - truth.vel_en;
    }
    m.sog_mps = m.vel_en.norm();
    m.cog_deg = wrap_360(rad2deg(std::atan2(m.vel_en.x(), m.vel_en.y())));
    m.alt_msl_m = p_.antenna_alt_msl_m + white_.normal(p_.sigma_alt_m);
    return m;
  }
  GpsMeasurement measure(const TruthState& truth, double dt) { return measure(level_hull(truth), dt); }

  const GpsParams& params() const { return p_; }

 private:
  GpsParams p_;
  Rng white_, markov_rng_;
  Eigen::Vector2d markov_ = Eigen::Vector2d::Zero();
};

// ---- Compass -------------------------------------------------------------------------------

struct CompassMeasurement {
  double heading_mag_deg = 0.0;  // what the sensor sends, [0, 360)
  double deviation_deg = 0.0;    // East positive
  double variation_deg = 0.0;    // East positive
  double disturbance_deg = 0.0;  // the slow (Gauss-Markov) part of its error
  double heeling_error_deg = 0.0;
  double true_heading_deg() const { return magnetic_to_true_deg(heading_mag_deg, deviation_deg, variation_deg); }
};

/// Heading error of a compass that levels its field measurement with only (1 - residual) of the
/// hull's roll and pitch, for a field of dip `dip_rad`, at magnetic heading `mag_heading_rad`.
inline double compass_heeling_error_rad(double mag_heading_rad, double roll_rad, double pitch_rad, double dip_rad,
                                        double residual) {
  const Eigen::Vector3d m_ned(std::cos(dip_rad), 0.0, std::sin(dip_rad));  // magnetic NED, unit field
  const Eigen::Matrix3d r = (Eigen::AngleAxisd(mag_heading_rad, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(pitch_rad, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(roll_rad, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  const double k = 1.0 - residual;
  const Eigen::Vector3d lev = Eigen::AngleAxisd(k * pitch_rad, Eigen::Vector3d::UnitY()) *
                              (Eigen::AngleAxisd(k * roll_rad, Eigen::Vector3d::UnitX()) * (r.transpose() * m_ned));
  return wrap_pi(std::atan2(-lev.y(), lev.x()) - mag_heading_rad);
}

class CompassModel {
 public:
  CompassModel(const CompassParams& p, std::uint64_t seed)
      : p_(p), rng_(seed, RngStream::compass), markov_rng_(seed, RngStream::compass_markov),
        disturbance_(p.markov_sigma_deg, p.markov_tau_s, markov_rng_) {}

  /// true = magnetic + deviation + variation (docs/design.md, Headings), so the sensor heading is
  /// true - deviation - variation, plus bias, disturbance, heeling error and noise.
  /// dt: time since the previous reading (drives the disturbance).
  CompassMeasurement measure(const HullState& h, double dt) {
    const double hdg = h.heading_deg();
    CompassMeasurement m;
    m.deviation_deg = p_.deviation_sin_deg * std::sin(deg2rad(hdg)) + p_.deviation_cos_deg * std::cos(deg2rad(hdg));
    m.variation_deg = p_.variation_deg;
    double extra = 0.0;  // exactly 0 with the at-sea effects off: x + 0.0 == x
    if (p_.markov_sigma_deg > 0.0) extra += m.disturbance_deg = disturbance_.step(dt, markov_rng_);
    if (p_.heeling_residual != 0.0) {
      const double mag = deg2rad(hdg - m.deviation_deg - m.variation_deg);
      m.heeling_error_deg = rad2deg(compass_heeling_error_rad(mag, h.roll_rad, h.pitch_rad, deg2rad(p_.dip_deg), p_.heeling_residual));
      extra += m.heeling_error_deg;
    }
    m.heading_mag_deg = wrap_360(hdg - m.deviation_deg - m.variation_deg + p_.bias_deg + extra + rng_.normal(p_.sigma_deg));
    return m;
  }
  CompassMeasurement measure(const TruthState& truth, double dt = 0.0) { return measure(level_hull(truth), dt); }

  const CompassParams& params() const { return p_; }

 private:
  CompassParams p_;
  Rng rng_, markov_rng_;
  GaussMarkov disturbance_;
};

// ---- IMU (VN-100, FRD) ---------------------------------------------------------------------

class ImuModel {
 public:
  ImuModel(const ImuParams& p, double variation_deg, std::uint64_t seed)
      : p_(p), variation_deg_(variation_deg), rng_(seed, RngStream::imu), walk_rng_(seed, RngStream::imu_bias_walk),
        att_rng_(seed, RngStream::imu_attitude) {
    Rng b(seed, RngStream::imu_bias);
    for (int i = 0; i < 3; ++i) accel_bias_frd_[i] = b.normal(p_.accel_bias_sigma_mps2);
    for (int i = 0; i < 3; ++i) gyro_bias_frd_[i] = b.normal(p_.gyro_bias_sigma_rps);
    initial_accel_bias_frd_ = accel_bias_frd_;
    initial_gyro_bias_frd_ = gyro_bias_frd_;
    yaw_err_ = GaussMarkov(p_.yaw_markov_sigma_deg, p_.attitude_markov_tau_s, att_rng_);
    pitch_err_ = GaussMarkov(p_.pitch_roll_markov_sigma_deg, p_.attitude_markov_tau_s, att_rng_);
    roll_err_ = GaussMarkov(p_.pitch_roll_markov_sigma_deg, p_.attitude_markov_tau_s, att_rng_);
  }

  /// Ideal FRD specific force and rate of a level hull (its hull-frame accelerations and yaw rate):
  /// f_FRD = (a_forward, -a_left, -g), w_FRD = (0, 0, -yaw_rate_up).
  static Eigen::Vector3d ideal_accel_frd(const TruthState& s, double g) {
    return {s.accel_forward_mps2, -s.accel_left_mps2, -g};
  }
  static Eigen::Vector3d ideal_gyro_frd(const TruthState& s) { return {0.0, 0.0, -s.yaw_rate_rps}; }
  static Eigen::Vector3d ideal_accel_frd(const HullState& h, double g) {
    return {h.accel_forward_mps2, -h.accel_left_mps2, -g};
  }
  static Eigen::Vector3d ideal_gyro_frd(const HullState& h) { return {0.0, 0.0, -h.yaw_rate_rps}; }

  /// One sample; dt is the time since the previous one (drives the bias walk and attitude error).
  nmea::VnymrData measure(const HullState& h, double dt) {
    if (dt > 0.0 && (p_.accel_bias_walk > 0.0 || p_.gyro_bias_walk > 0.0)) {
      const double sq = std::sqrt(dt);
      for (int i = 0; i < 3; ++i) accel_bias_frd_[i] += walk_rng_.normal(p_.accel_bias_walk * sq);
      for (int i = 0; i < 3; ++i) gyro_bias_frd_[i] += walk_rng_.normal(p_.gyro_bias_walk * sq);
    }
    double yaw_e = 0.0, pitch_e = 0.0, roll_e = 0.0;  // exactly 0 with the slow errors off
    if (p_.yaw_markov_sigma_deg > 0.0 || p_.pitch_roll_markov_sigma_deg > 0.0) {
      yaw_e = yaw_err_.step(dt, att_rng_);
      pitch_e = pitch_err_.step(dt, att_rng_);
      roll_e = roll_err_.step(dt, att_rng_);
    }
    nmea::VnymrData d;
    const double hdg_true = h.heading_deg();
    // The device's yaw is magnetic (VectorNav default), in (-180, 180].
    d.yaw_deg = rad2deg(wrap_pi(deg2rad(hdg_true - variation_deg_ + yaw_e + rng_.normal(p_.yaw_sigma_deg))));
    d.pitch_deg = rad2deg(h.pitch_rad) + pitch_e + rng_.normal(p_.pitch_roll_sigma_deg);
    d.roll_deg = rad2deg(wrap_pi(h.roll_rad)) + roll_e + rng_.normal(p_.pitch_roll_sigma_deg);
    // Earth field in NED with declination D = variation, in the body.
    const double dec = deg2rad(variation_deg_), psi = deg2rad(hdg_true);
    const double fn = p_.mag_horizontal_gauss * std::cos(dec), fe = p_.mag_horizontal_gauss * std::sin(dec);
    // What the device measures at its mounting point (lever_arm_frd), before noise and bias.
    Eigen::Vector3d mag, f, w;
    if (h.level && p_.lever_arm_frd.isZero(0.0)) {  // the planar formulas, term for term
      mag = Eigen::Vector3d(fn * std::cos(psi) + fe * std::sin(psi), -fn * std::sin(psi) + fe * std::cos(psi), p_.mag_down_gauss);
      f = ideal_accel_frd(h, p_.gravity_mps2);
      w = ideal_gyro_frd(h);
    } else {
      const HullKinematics k = h.kinematics();
      mag = k.r_ned_frd.transpose() * Eigen::Vector3d(fn, fe, p_.mag_down_gauss);
      f = h.specific_force_frd(p_.lever_arm_frd, p_.gravity_mps2, k);
      w = k.rate_frd;
    }
    for (int i = 0; i < 3; ++i) d.mag_gauss[i] = mag[i] + rng_.normal(p_.mag_sigma_gauss);
    for (int i = 0; i < 3; ++i) d.accel_mps2[i] = f[i] + accel_bias_frd_[i] + rng_.normal(p_.accel_sigma_mps2);
    for (int i = 0; i < 3; ++i) d.gyro_rps[i] = w[i] + gyro_bias_frd_[i] + rng_.normal(p_.gyro_sigma_rps);
    return d;
  }
  nmea::VnymrData measure(const TruthState& truth, double dt = 0.0) { return measure(level_hull(truth), dt); }

  /// The biases now (after any random walk), in the device's FRD frame.
  const Eigen::Vector3d& accel_bias_frd() const { return accel_bias_frd_; }
  const Eigen::Vector3d& gyro_bias_frd() const { return gyro_bias_frd_; }
  /// The biases drawn for this seed at the start.
  const Eigen::Vector3d& initial_accel_bias_frd() const { return initial_accel_bias_frd_; }
  const Eigen::Vector3d& initial_gyro_bias_frd() const { return initial_gyro_bias_frd_; }
  const ImuParams& params() const { return p_; }

 private:
  ImuParams p_;
  double variation_deg_;
  Rng rng_, walk_rng_, att_rng_;
  Eigen::Vector3d accel_bias_frd_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d gyro_bias_frd_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d initial_accel_bias_frd_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d initial_gyro_bias_frd_ = Eigen::Vector3d::Zero();
  GaussMarkov yaw_err_, pitch_err_, roll_err_;
};

}  // namespace usv_fusion::sim

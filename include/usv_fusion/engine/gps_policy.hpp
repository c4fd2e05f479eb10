#pragma once
// GpsPolicy: which GPS samples are measurements, what their noise is, and which repeat an epoch.
//   - A fix or velocity whose quality (GGA field 6 or the FAA mode of RMC/GLL/VTG) is not a
//     measurement (estimated/dead reckoning, manual, simulated, invalid) is rejected, on every
//     sentence type. Fixes with fewer than gps.min_sats or HDOP above gps.max_hdop too.
//   - R per quality class: autonomous std_m_at_hdop1 * HDOP, DGPS/PPS dgps_factor times that,
//     RTK float / fixed their own values; each class has its own floor, which also bounds a
//     receiver-reported std (NavSatFix covariance) and a recent GST.
//   - One epoch, one use: the UTC of the sentence is the epoch key; without UTC, two sentences
//     of one type closer than gps.same_epoch_s. Across types, GGA is preferred over RMC/GLL and
//     RMC over VTG while the preferred type flows (gps.prefer_window_s); every GGA refreshes
//     that window, used or not.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <optional>

#include "usv_fusion/core/angles.hpp"
#include "usv_fusion/core/samples.hpp"
#include "usv_fusion/engine/config/engine_config.hpp"
#include "usv_fusion/engine/counters.hpp"

namespace usv_fusion {

class GpsPolicy {
 public:
  GpsPolicy(const GpsConfig& g, const PlausibilityConfig& p) : c_(g), max_speed_(p.max_speed_mps) {}

  // ---- position ----
  /// Why the fix is not a usable measurement, or nullopt.
  std::optional<SampleOutcome> unusable(const GpsFix& s) {
    if (s.origin == Origin::gga) last_gga_t_ = s.t;
    if (s.quality && !is_measurement(*s.quality))
      return *s.quality == FixQuality::invalid ? SampleOutcome::gps_no_fix : SampleOutcome::gps_not_measured;
    if (!s.has_position()) return SampleOutcome::gps_no_fix;
    if (s.num_sats && *s.num_sats < c_.min_sats) return SampleOutcome::gps_low_quality;
    if (s.hdop && !(*s.hdop <= c_.max_hdop)) return SampleOutcome::gps_low_quality;
    return std::nullopt;
  }

  /// The fix repeats an epoch already used, or a preferred sentence type is flowing.
  bool redundant(const GpsFix& s) const {
    const bool secondary = s.origin == Origin::rmc || s.origin == Origin::gll;
    if (secondary && last_gga_t_ && std::abs(s.t - *last_gga_t_) < c_.prefer_window_s) return true;
    return last_fix_ && same_epoch(*last_fix_, s.t, s.utc_s);
  }
  void note_used(const GpsFix& s) { last_fix_ = Epoch{s.t, s.utc_s}; }

  /// A fix at plane position z (1-sigma sd) farther from the last fix the filter used than the
  /// vessel could have gone since: plausibility.max_speed_mps * dt + 3 sigma.
  bool implausible(double t, const Eigen::Vector2d& z, const Eigen::Vector2d& sd) const {
    if (!last_position_) return false;
    const double sigma = std::sqrt(sd.squaredNorm() + last_position_->var);
    return (z - last_position_->z).norm() > max_speed_ * std::abs(t - last_position_->t) + 3.0 * sigma;
  }
  /// The filter used (or started from) a fix at z: the reference for implausible().
  void note_position(double t, const Eigen::Vector2d& z, const Eigen::Vector2d& sd) {
    last_position_ = Position{t, z, sd.squaredNorm()};
  }

  /// 1-sigma (east, north) of a usable fix.
  Eigen::Vector2d std_en(const GpsFix& s) const {
    const FixQuality q = s.quality.value_or(FixQuality::gps);
    const double floor = class_floor(q);
    auto floored = [floor](const Eigen::Vector2d& v) { return v.cwiseMax(floor); };
    if (s.std_en_m && s.std_en_m->allFinite() && (s.std_en_m->array() > 0).all()) return floored(*s.std_en_m);
    if (gst_ && std::abs(s.t - gst_->t) <= c_.gst_max_age_s && gst_->std_lat_m > 0 && gst_->std_lon_m > 0)
      return floored(Eigen::Vector2d(gst_->std_lon_m, gst_->std_lat_m));
    const double autonomous = c_.std_m_at_hdop1 * s.hdop.value_or(c_.hdop_when_absent);
    double sd = autonomous;
    switch (q) {
      case FixQuality::dgps:
      case FixQuality::pps: sd = c_.dgps_factor * autonomous; break;
      case FixQuality::rtk_fixed: sd = c_.rtk_fixed_std_m; break;
      case FixQuality::rtk_float: sd = c_.rtk_float_std_m; break;
      default: break;
    }
    return Eigen::Vector2d::Constant(std::max(sd, floor));
  }

  void note_gst(const GpsNoise& n) { gst_ = n; }

  // ---- velocity ----
  /// Why the velocity is not usable (z untouched), or nullopt with z the ENU velocity.
  std::optional<SampleOutcome> unusable(const GpsVelocity& s, Eigen::Vector2d& z) const {
    if (s.quality && !is_measurement(*s.quality)) return SampleOutcome::velocity_not_measured;
    Eigen::Vector2d v;
    if (s.vel_en_mps) {
      v = *s.vel_en_mps;
    } else if (s.course_true_deg) {
      const double c = deg2rad(*s.course_true_deg);
      v = Eigen::Vector2d(s.speed_mps * std::sin(c), s.speed_mps * std::cos(c));  // ENU from speed and course
    } else if (s.speed_mps < c_.min_speed_for_course_mps) {
      v.setZero();  // no course because (nearly) stationary
    } else {
      return SampleOutcome::velocity_unusable;
    }
    if (!(v.norm() <= max_speed_)) return SampleOutcome::velocity_implausible;
    z = v;
    return std::nullopt;
  }

  bool redundant(const GpsVelocity& s) const {
    if (s.origin == Origin::vtg && last_rmc_vel_t_ && std::abs(s.t - *last_rmc_vel_t_) < c_.prefer_window_s)
      return true;
    return last_vel_ && same_epoch(*last_vel_, s.t, s.utc_s);
  }
  void note_seen(const GpsVelocity& s) {
    if (s.origin == Origin::rmc) last_rmc_vel_t_ = s.t;
  }
  void note_used(const GpsVelocity& s) { last_vel_ = Epoch{s.t, s.utc_s}; }

  double velocity_std() const { return c_.velocity_std_mps; }

  /// After a re-initialisation: forget epochs, GST and the last used position.
  void reset() {
    last_gga_t_.reset();
    last_rmc_vel_t_.reset();
    last_fix_.reset();
    last_vel_.reset();
    last_position_.reset();
    gst_.reset();
  }

 private:
  struct Epoch {
    double t;
    std::optional<double> utc_s;
  };
  struct Position {
    double t;
    Eigen::Vector2d z;
    double var;
  };

  bool same_epoch(const Epoch& last, double t, const std::optional<double>& utc_s) const {
    if (utc_s && last.utc_s) return std::abs(std::remainder(*utc_s - *last.utc_s, 86400.0)) < 1e-3;
    return std::abs(t - last.t) < c_.same_epoch_s;
  }

  double class_floor(FixQuality q) const {
    switch (q) {
      case FixQuality::dgps:
      case FixQuality::pps: return c_.dgps_min_std_m;
      case FixQuality::rtk_fixed: return c_.rtk_fixed_min_std_m;
      case FixQuality::rtk_float: return c_.rtk_float_min_std_m;
      default: return c_.min_std_m;
    }
  }

  GpsConfig c_;
  double max_speed_;
  std::optional<double> last_gga_t_, last_rmc_vel_t_;
  std::optional<Epoch> last_fix_, last_vel_;
  std::optional<Position> last_position_;
  std::optional<GpsNoise> gst_;
};

}  // namespace usv_fusion

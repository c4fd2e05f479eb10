#pragma once
// Initialiser: pending measurements -> the initial state and covariance (and, without a
// configured datum, the ENU origin).
//   - Position: init.confirm_fixes consecutive fixes that agree with each other (each within
//     plausibility.max_speed_mps * dt + 3 sigma of the one before). One wild fix, or a crafted
//     series that jumps, never becomes the origin or the state; this also holds after every
//     re-initialisation.
//   - Heading: a compass reading within compass.timeout_s; or, when no compass has spoken
//     init.compass_wait_s after the first fix, the course over ground at speed.
//   - Velocity: a recent GPS velocity, else zero with init.velocity_std_mps.
//   - Biases (UsvBiasModel): zero with init.*_bias_std.
#include <Eigen/Core>
#include <cmath>
#include <optional>

#include "usv_fusion/core/angles.hpp"
#include "usv_fusion/core/geodesy.hpp"
#include "usv_fusion/engine/config/engine_config.hpp"

namespace usv_fusion {

template <class Model> class Initialiser {
 public:
  using State = typename Model::State;
  using StateCov = typename Model::StateCov;

  explicit Initialiser(const EngineConfig& c) : c_(c) {}

  void offer_fix(double t, double lat_deg, double lon_deg, const Eigen::Vector2d& std_en) {
    const Fix f{t, lat_deg, lon_deg, std_en};
    if (fix_ && agrees(*fix_, f)) {
      ++agreeing_;
    } else {
      agreeing_ = 1;
    }
    fix_ = f;
    if (!first_fix_t_) first_fix_t_ = t;
  }
  void offer_velocity(double t, const Eigen::Vector2d& v_en) { vel_ = Vel{t, v_en}; }
  void offer_yaw(double t, double yaw, double std) { yaw_ = Yaw{t, yaw, std}; }

  /// The fix the state would start from (valid when position_confirmed()).
  double lat_deg() const { return fix_->lat_deg; }
  double lon_deg() const { return fix_->lon_deg; }
  bool position_confirmed(double t) const {
    return fix_ && agreeing_ >= c_.init.confirm_fixes && t - fix_->t <= c_.gps.timeout_s;
  }

  /// Initial state and covariance at time t in `plane`, or false while something is missing.
  bool build(double t, const LocalTangentPlane& plane, State& x, StateCov& P) const {
    if (!position_confirmed(t)) return false;
    const bool vel_recent = vel_ && t - vel_->t <= c_.gps.timeout_s;
    double yaw, yaw_sd;
    if (yaw_ && t - yaw_->t <= c_.compass.timeout_s) {
      yaw = yaw_->yaw;
      yaw_sd = yaw_->std;
    } else if (vel_recent && first_fix_t_ && t - *first_fix_t_ >= c_.init.compass_wait_s &&
               vel_->v.norm() >= c_.init.heading_from_cog_min_speed_mps) {
      yaw = std::atan2(vel_->v.y(), vel_->v.x());  // course over ground as heading
      yaw_sd = deg2rad(10.0);
    } else {
      return false;
    }
    x.setZero();
    Model::position.of(x) = plane.to_en(fix_->lat_deg, fix_->lon_deg);
    x[Model::THETA] = yaw;
    P.setZero();
    P(Model::PX, Model::PX) = fix_->std.x() * fix_->std.x();
    P(Model::PY, Model::PY) = fix_->std.y() * fix_->std.y();
    const double vsd = vel_recent ? c_.gps.velocity_std_mps : c_.init.velocity_std_mps;
    if (vel_recent) Model::velocity.of(x) = vel_->v;
    P(Model::VX, Model::VX) = P(Model::VY, Model::VY) = vsd * vsd;
    P(Model::THETA, Model::THETA) = yaw_sd * yaw_sd;
    if constexpr (Model::kHasGpsError) {  // the fix is p + g: p = z, g = 0, correlated (Var p = R + s^2)
      const double s2 = c_.gps.error_std_m * c_.gps.error_std_m;
      for (int a = 0; a < 2; ++a) {
        P(Model::PX + a, Model::PX + a) += s2;
        P(Model::GE + a, Model::GE + a) = s2;
        P(Model::PX + a, Model::GE + a) = P(Model::GE + a, Model::PX + a) = -s2;
      }
    }
    if constexpr (Model::kHasImuBias) {
      const double ab = c_.init.accel_bias_std_mps2, wb = c_.init.yaw_rate_bias_std_rps;
      P(Model::BAX, Model::BAX) = P(Model::BAY, Model::BAY) = ab * ab;
      P(Model::BW, Model::BW) = wb * wb;
    }
    return true;
  }

  /// Time of the fix the state starts from, and of the heading (-inf when from COG).
  double fix_time() const { return fix_->t; }
  double yaw_time() const { return yaw_ ? yaw_->t : -INFINITY; }

  void reset() {
    fix_.reset();
    vel_.reset();
    yaw_.reset();
    first_fix_t_.reset();
    agreeing_ = 0;
  }

 private:
  struct Fix {
    double t, lat_deg, lon_deg;
    Eigen::Vector2d std;
  };
  struct Vel {
    double t;
    Eigen::Vector2d v;
  };
  struct Yaw {
    double t, yaw, std;
  };

  bool agrees(const Fix& a, const Fix& b) const {
    const Eigen::Vector2d d = LocalTangentPlane(a.lat_deg, a.lon_deg).to_en(b.lat_deg, b.lon_deg);
    const double sigma = std::sqrt(a.std.squaredNorm() + b.std.squaredNorm());
    return d.norm() <= c_.plausibility.max_speed_mps * std::abs(b.t - a.t) + 3.0 * sigma;
  }

  EngineConfig c_;
  std::optional<Fix> fix_;
  std::optional<Vel> vel_;
  std::optional<Yaw> yaw_;
  std::optional<double> first_fix_t_;
  int agreeing_ = 0;
};

}  // namespace usv_fusion

#pragma once
// ImuBatch: consecutive IMU intervals gathered into one model input, so that the filter predicts
// once per batch (imu.batch_s) instead of once per IMU sample, as PX4's EKF2 down-samples its IMU
// to the filter rate. The engine flushes the batch before any other sample touches the filter.
//
// Over the batch's intervals i (length dt_i, input u_i: the trapezoidal hold of the propagator) it
// sums, in the frame of the heading at the batch's start (eq. 1 per interval, at its midpoint):
//     phi   = sum w_i dt_i                            heading change
//     dv    = sum R(phi_i + w_i dt_i / 2) a_i dt_i    velocity change, phi_i: the change before i
// and gives the constant input over the whole span T that reproduces both in one step of the
// model's midpoint discretisation (models/usv_model.hpp):
//     w = phi / T,  a = R(-phi / 2) dv / T
// so the heading and velocity increments are the per-sample ones exactly (biases aside: the model
// subtracts them from the batch's mean input, a second-order difference for T <= 0.1 s); the
// position increment differs by about |da| T^2 / 12, millimetres at sea.
#include <cmath>

#include "usv_fusion/models/usv_model.hpp"

namespace usv_fusion {

/// How far a batch may run past imu.batch_s: the rounding of its end time. 50 Hz samples at
/// log times (microseconds in decimal, then binary) give spans of 0.1 s +- a few ulp of t, so
/// an exact comparison ended 40 % of the batches one sample early, and the compass at the same
/// time flushed a one-sample batch (three predicts per 0.1 s instead of two). 1 us is the log's
/// resolution and 4 ulp of t at 10^9 s.
inline constexpr double kBatchSlackS = 1e-6;

template <class Model> class ImuBatch {
 public:
  using Input = typename Model::Input;

  bool pending() const { return span_ > 0.0; }
  /// The filter's time: the batch's start (meaningful while pending()).
  double start() const { return t0_; }
  /// start() while pending(), else t.
  double start_or(double t) const { return pending() ? t0_ : t; }
  double span() const { return span_; }
  /// A sample at t would make the pending batch longer than batch_s (past its rounding,
  /// kBatchSlackS): the batch is full and is predicted first.
  bool full_before(double t, double batch_s) const { return pending() && t - t0_ > batch_s + kBatchSlackS; }
  void clear() {
    span_ = phi_ = dvx_ = dvy_ = 0.0;
  }

  /// Adds the interval (t_begin, t_begin + dt] with input u; t_begin is the batch's end (or, for
  /// the first interval, its start).
  void add(double t_begin, double dt, const Input& u) {
    if (!pending()) t0_ = t_begin;
    double c, s;
    small_angle_cos_sin(phi_ + 0.5 * u.yaw_rate * dt, c, s);
    dvx_ += (c * u.ax - s * u.ay) * dt;
    dvy_ += (s * u.ax + c * u.ay) * dt;
    phi_ += u.yaw_rate * dt;
    span_ += dt;
  }

  /// The constant input over span() equivalent to the intervals added (see the file comment).
  Input input() const {
    Input u;
    double c, s;
    small_angle_cos_sin(-0.5 * phi_, c, s);
    u.ax = (c * dvx_ - s * dvy_) / span_;
    u.ay = (s * dvx_ + c * dvy_) / span_;
    u.yaw_rate = phi_ / span_;
    return u;
  }

 private:
  double t0_ = 0.0, span_ = 0.0, phi_ = 0.0, dvx_ = 0.0, dvy_ = 0.0;
};

}  // namespace usv_fusion

#pragma once
// Propagator: moves a filter through time (eqs. 6-11) with the IMU input it holds.
//   - The last levelled IMU reading is held for at most imu.timeout_s after it arrived. A span
//     is split there: the held part is predicted in sub-steps of timing.max_predict_step_s with
//     IMU-grade process noise, the rest with the no-IMU model (zero motion input, i.e. constant
//     velocity) and its larger noise, in one step (that model is linear, so one step is exact).
//   - The interval that ends at a new IMU reading uses the mean of the held and the new one.
//   - predict_bounded() is the output path (state_at): at most two steps whatever the horizon.
//   - predict_batch(): an IMU batch (engine/imu_batch.hpp) in one step, the step its input was made for.
#include <algorithm>
#include <cmath>
#include <limits>

#include "usv_fusion/engine/config/engine_config.hpp"
#include "usv_fusion/filter/status.hpp"
#include "usv_fusion/models/usv_model.hpp"

namespace usv_fusion {

template <class Model> class Propagator {
 public:
  using Input = typename Model::Input;
  using StateCov = typename Model::StateCov;
  using Noise = NoiseDensities<typename Model::Scalar>;

  Propagator() : Propagator(EngineConfig{}) {}
  explicit Propagator(const EngineConfig& c)
      : step_(c.timing.max_predict_step_s), timeout_(c.imu.timeout_s),
        with_imu_{c.imu.accel_psd, c.imu.yaw_rate_psd, c.imu.accel_bias_psd, c.imu.yaw_rate_bias_psd,
                  c.gps.error_std_m, c.gps.error_tau_s},
        without_imu_{c.imu.accel_psd_without_imu, c.imu.yaw_rate_psd_without_imu, c.imu.accel_bias_psd,
                     c.imu.yaw_rate_bias_psd, c.gps.error_std_m, c.gps.error_tau_s} {}

  /// True while the held IMU reading may drive the model at time t.
  bool fresh(double t) const { return have_ && t - last_t_ <= timeout_; }

  /// The input for the interval that ends at an IMU reading u at time t (trapezoidal hold).
  Input interval_input(double t, const Input& u) const {
    if (!fresh(t)) return held_;
    return Input{0.5 * (held_.ax + u.ax), 0.5 * (held_.ay + u.ay), 0.5 * (held_.yaw_rate + u.yaw_rate)};
  }

  const Input& held() const { return held_; }

  /// The IMU reading u at time t is now the held input.
  void hold(double t, const Input& u) {
    held_ = u;
    last_t_ = t;
    have_ = true;
  }
  void reset() {
    have_ = false;
    held_ = Input{};
  }

  /// Predicts f from t0 to t1 (t1 >= t0) with the held input.
  template <class Filter> bool predict(Filter& f, double t0, double t1) const { return predict(f, t0, t1, held_); }

  /// The same with input u over the held part.
  template <class Filter> bool predict(Filter& f, double t0, double t1, const Input& u) const {
    const double t_held = held_until(t0, t1);
    if (t_held > t0) {
      const double span = t_held - t0;
      const int n = std::max(1, static_cast<int>(std::ceil(span / step_ - 1e-9)));
      const double h = span / n;
      const StateCov Q = Model::process_noise(h, with_imu_);
      const Input ui = with_decay(u, h);
      for (int i = 0; i < n; ++i)
        if (f.predict(h, ui, Q) != FilterStatus::ok) return false;
    }
    return predict_without_imu(f, t1 - t_held);
  }

  /// The output path: the held part in one step, the rest in one step.
  template <class Filter> bool predict_bounded(Filter& f, double t0, double t1) const {
    return predict_bounded(f, t0, t1, held_);
  }
  /// The same with input u over the held part.
  template <class Filter> bool predict_bounded(Filter& f, double t0, double t1, const Input& u) const {
    const double t_held = held_until(t0, t1);
    if (t_held > t0 &&
        f.predict(t_held - t0, with_decay(u, t_held - t0), Model::process_noise(t_held - t0, with_imu_)) != FilterStatus::ok)
      return false;
    return predict_without_imu(f, t1 - t_held);
  }

  /// An IMU batch [t0, t1] with its input u, in one step: u reproduces the batch's heading and velocity
  /// increments in exactly one step of the model's midpoint discretisation, and sub-steps of
  /// max_predict_step_s would not (the velocity's by about phi^2 / 32 relative, phi the batch's turn).
  template <class Filter> bool predict_batch(Filter& f, double t0, double t1, const Input& u) const {
    return predict_bounded(f, t0, t1, u);
  }

  /// The end of the span [t0, t1]'s part that the held reading may drive.
  double held_until(double t0, double t1) const {
    if (!have_) return t0;
    return std::clamp(last_t_ + timeout_, t0, t1);
  }

 private:
  template <class Filter> bool predict_without_imu(Filter& f, double dt) const {
    if (!(dt > 0.0)) return true;
    return f.predict(dt, with_decay(Model::zero_motion_input(f.state()), dt), Model::process_noise(dt, without_imu_)) ==
           FilterStatus::ok;
  }

  /// u with the decay of Gauss-Markov error states over dt (models without them ignore it).
  Input with_decay(Input u, double dt) const {
    if constexpr (Model::kHasGpsError) u.gps_error_decay = std::exp(-dt / with_imu_.gps_error_tau_s);
    return u;
  }

  double step_, timeout_;
  Noise with_imu_, without_imu_;
  bool have_ = false;
  double last_t_ = -std::numeric_limits<double>::infinity();
  Input held_{};
};

}  // namespace usv_fusion

#pragma once
// The paper's planar model (eq. 2, 4) augmented with the IMU's slowly varying biases:
//   x = [px, py, vx, vy, theta, bax, bay, bw]
// bax, bay: body (FLU) accelerometer bias [m/s^2]; bw: yaw-rate bias [rad/s]. The kinematics are
// UsvModel's with the bias-corrected input a - b, w - bw; the biases are random walks.
// Why beyond the paper: an uncorrected accelerometer bias b walks the position by b t^2 / 2 while
// GPS is missing (0.02 m/s^2 -> 9 m in 30 s), and a gyro bias lags the heading between compass
// readings. With GPS velocity and compass updates both biases are observable within seconds.
// The measurement models (measurements.hpp) apply unchanged: the first five states keep their layout.
#include <Eigen/Core>

#include "usv_fusion/models/usv_model.hpp"

namespace usv_fusion {

template <typename Scalar_> struct UsvBiasModel : BiasLayout {
  using Scalar = Scalar_;
  using Paper = UsvModel<Scalar>;
  static constexpr int kStateDim = kinematic.kSize;
  static constexpr bool kSigmaPairs = true;  // f_sigma_set: one sin/cos per sigma pair (filter/sigma_pairs.hpp)
  using State = Eigen::Matrix<Scalar, kStateDim, 1>;
  using StateCov = Eigen::Matrix<Scalar, kStateDim, kStateDim>;
  using Input = typename Paper::Input;

  /// The bias-corrected input; no input (u.present false): no motion, and the biases do not act.
  static Input corrected(const State& x, const Input& u) { return corrected_head(x, u); }
  /// The same for any state that starts with this layout (UsvGpsErrorModel).
  template <class V> static Input corrected_head(const V& x, const Input& u) {
    if (!u.present) return Input{0, 0, 0, false};
    return Input{u.ax - x[BAX], u.ay - x[BAY], u.yaw_rate - x[BW]};
  }

  /// eq. 4 (UsvModel::f) with the bias-corrected input; biases held.
  static State f(const State& x, const Input& u, Scalar dt) {
    State y = x;
    Paper::step_into(x, corrected(x, u), dt, y);
    return y;
  }

  /// For propagate_sigma_pairs (filter/sigma_pairs.hpp): theta_mid of f and f with its
  /// cos/sin. The same for any state that starts with this layout (UsvGpsErrorModel).
  template <class V> static Scalar mid_heading_head(const V& x, const Input& u, Scalar dt) {
    return x[THETA] + Scalar(0.5) * corrected_head(x, u).yaw_rate * dt;
  }
  template <class V> static void f_rotated_head(const V& x, const Input& u, Scalar dt, Scalar c, Scalar s, V& y) {
    const Input uc = corrected_head(x, u);
    y = x;
    Paper::step_rotated(x, uc, dt, MidpointRotation<Scalar>(c, s, uc), y);
  }
  static Scalar mid_heading(const State& x, const Input& u, Scalar dt) { return mid_heading_head(x, u, dt); }
  static void f_rotated(const State& x, const Input& u, Scalar dt, Scalar c, Scalar s, State& y) {
    f_rotated_head(x, u, dt, c, s, y);
  }
  template <int K> static void f_sigma_set(Eigen::Matrix<Scalar, kStateDim, 2 * K + 1>& Y, const Input& u, Scalar dt) {
    propagate_sigma_pairs<UsvBiasModel, K>(Y, u, dt);
  }
  static void carry_noise(StateCov& Q, const Input&, Scalar dt) { carry_cv_noise(Q, dt); }

  /// UsvModel's Q for the kinematics plus random-walk PSDs for the biases.
  static StateCov process_noise(Scalar dt, Scalar accel_psd, Scalar yaw_rate_psd, Scalar accel_bias_psd,
                                Scalar yaw_rate_bias_psd) {
    StateCov Q = StateCov::Zero();
    set_process_noise(Q, dt, NoiseDensities<Scalar>{accel_psd, yaw_rate_psd, accel_bias_psd, yaw_rate_bias_psd});
    return Q;
  }
  static StateCov process_noise(Scalar dt, const NoiseDensities<Scalar>& q) {
    StateCov Q = StateCov::Zero();
    set_process_noise(Q, dt, q);
    return Q;
  }
  /// process_noise()'s non-zero entries written into a zeroed Q whose top-left 8 x 8 is this layout.
  template <class Mat> static void set_process_noise(Mat& Q, Scalar dt, const NoiseDensities<Scalar>& q) {
    Paper::set_process_noise(Q, dt, q.accel_psd, q.yaw_rate_psd);
    Q(BAX, BAX) = Q(BAY, BAY) = q.accel_bias_psd * dt;
    Q(BW, BW) = q.yaw_rate_bias_psd * dt;
  }

  /// No IMU: no motion input, and the bias states do not act on the kinematics.
  static Input zero_motion_input(const State&) { return Input{0, 0, 0, false}; }

  static State add(const State& x, const State& dx) { return Paper::add_wrapped(x, dx); }
  static State residual(const State& a, const State& b) { return Paper::residual_wrapped(a, b); }

  /// df/dx for the EKF.
  static StateCov jacobian(const State& x, const Input& u, Scalar dt) {
    const Input c = corrected(x, u);
    StateCov F = StateCov::Identity();
    nav.cov(F) = Paper::jacobian(typename Paper::State(nav.of(x)), c, dt);
    const MidpointRotation<Scalar> r(x[THETA], c, dt);
    const Scalar cs = r.c, sn = r.s, anx = r.anx, any = r.any;
    const Scalar dt2 = Scalar(0.5) * dt * dt;
    // d a_n / d bax = -(cos, sin); d a_n / d bay = -(-sin, cos); d a_n / d bw = (-any, anx) * (-dt/2)
    const Scalar dax[2] = {-cs, -sn}, day[2] = {sn, -cs}, dbw[2] = {any * Scalar(0.5) * dt, -anx * Scalar(0.5) * dt};
    for (int i = 0; i < 2; ++i) {
      F(PX + i, BAX) = dax[i] * dt2;
      F(PX + i, BAY) = day[i] * dt2;
      F(PX + i, BW) = dbw[i] * dt2;
      F(VX + i, BAX) = dax[i] * dt;
      F(VX + i, BAY) = day[i] * dt;
      F(VX + i, BW) = dbw[i] * dt;
    }
    F(THETA, BW) = -dt;
    if (!u.present) F.template block<kNavDim, imu_bias.kSize>(PX, BAX).setZero();
    return F;
  }

  static bool input_finite(const Input& u) { return Paper::input_finite(u); }
};

}  // namespace usv_fusion

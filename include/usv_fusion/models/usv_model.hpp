#pragma once
// The paper's planar USV model: state eq. 2, kinematics eq. 4 with the IMU's body
// acceleration rotated into ENU by eq. 1. Static functions only (a compile-time policy
// for Ukf<Model> / Ekf<Model>); templated on the scalar.
//
// Discretisation (one IMU interval dt, input held constant over it):
//   theta_mid = theta + w dt / 2                       heading at the interval's midpoint
//   a_n       = R(theta_mid) a_b                       eq. 1
//   p        += v dt + a_n dt^2 / 2
//   v        += a_n dt
//   theta    += w dt   (wrapped to (-pi, pi])
// Why: it is second order (local error O(dt^3)) for a turning boat, exact for constant
// rate with straight-line acceleration (w = 0), costs one sin/cos pair per sigma point, and
// the midpoint heading removes the first-order lag a rotation at the start heading would
// have in turns (its velocity error vs. the exact rotating-acceleration integral is about
// (w dt)^2 / 24 relative, ~4e-6 at 50 Hz and 0.5 rad/s).
#include <Eigen/Core>
#include <cmath>

#include "usv_fusion/core/angles.hpp"
#include "usv_fusion/filter/sigma_pairs.hpp"
#include "usv_fusion/models/state_layout.hpp"

namespace usv_fusion {

/// IMU input: levelled acceleration along and across the hull (FLU x, y in the local level
/// frame) [m/s^2] and the yaw rate about the vertical [rad/s] (engine/imu_leveller.hpp).
template <typename Scalar> struct ImuInput {
  Scalar ax = 0, ay = 0, yaw_rate = 0;
  bool present = true;  // false: no IMU reading (no motion input; bias states do not act)
  Scalar gps_error_decay = 1;  // exp(-dt / tau) of a model's Gauss-Markov GPS error states (UsvGpsErrorModel)
};

/// White-noise densities of the process model (the bias entries are used by UsvBiasModel only).
template <typename Scalar> struct NoiseDensities {
  Scalar accel_psd = 0;          // acceleration per ENU axis [m^2/s^3]
  Scalar yaw_rate_psd = 0;       // [rad^2/s]
  Scalar accel_bias_psd = 0;     // accelerometer bias random walk [m^2/s^5]
  Scalar yaw_rate_bias_psd = 0;  // yaw-rate bias random walk [rad^2/s^3]
  Scalar gps_error_std_m = 1;    // Gauss-Markov GPS error: steady-state 1-sigma per axis (UsvGpsErrorModel)
  Scalar gps_error_tau_s = 120;  // and its time constant
};

/// eq. 1 at the interval's midpoint heading: theta_mid = theta + w dt / 2, a_n = R(theta_mid) a_b.
template <typename Scalar> struct MidpointRotation {
  Scalar c, s;      // cos, sin of theta_mid
  Scalar anx, any;  // the rotated acceleration
  MidpointRotation(Scalar theta, const ImuInput<Scalar>& u, Scalar dt) {
    const Scalar th_mid = theta + Scalar(0.5) * u.yaw_rate * dt;
    c = std::cos(th_mid);
    s = std::sin(th_mid);
    anx = c * u.ax - s * u.ay;  // eq. 1
    any = s * u.ax + c * u.ay;
  }
  /// The same from the cosine and sine of theta_mid, computed elsewhere (propagate_sigma_pairs).
  MidpointRotation(Scalar cos_mid, Scalar sin_mid, const ImuInput<Scalar>& u) : c(cos_mid), s(sin_mid) {
    anx = c * u.ax - s * u.ay;  // eq. 1
    any = s * u.ax + c * u.ay;
  }
};

/// Q <- F Q F' for the constant-velocity part of one step (p += v dt) of a model of this family: the
/// process noise of earlier steps carried through this one (filter/ukf.hpp, covariance interval).
template <class Mat, typename Scalar> inline void carry_cv_noise(Mat& Q, Scalar dt) {
  enum : int { PX = NavLayout::PX, PY = NavLayout::PY, VX = NavLayout::VX, VY = NavLayout::VY };
  Q.row(PX) += dt * Q.row(VX);
  Q.row(PY) += dt * Q.row(VY);
  Q.col(PX) += dt * Q.col(VX);
  Q.col(PY) += dt * Q.col(VY);
}

template <typename Scalar_> struct UsvModel : NavLayout {
  using Scalar = Scalar_;
  static constexpr int kStateDim = kNavDim;  // eq. 2: [px, py, vx, vy, theta]
  static constexpr bool kSigmaPairs = true;  // f_sigma_set: one sin/cos per sigma pair (filter/sigma_pairs.hpp)
  using State = Eigen::Matrix<Scalar, kStateDim, 1>;
  using StateCov = Eigen::Matrix<Scalar, kStateDim, kStateDim>;
  using Input = ImuInput<Scalar>;

  /// Process model: eq. 4 discretised as described at the top of this file.
  static State f(const State& x, const Input& u, Scalar dt) {
    State y;
    step_into(x, u, dt, y);
    return y;
  }

  /// f() written into the first five entries of y, for any state vector that starts with this
  /// layout (UsvBiasModel keeps its bias entries in y as they are).
  template <class V> static void step_into(const V& x, const Input& u, Scalar dt, V& y) {
    step_rotated(x, u, dt, MidpointRotation<Scalar>(x[THETA], u, dt), y);
  }
  /// step_into() with the midpoint rotation r given.
  template <class V> static void step_rotated(const V& x, const Input& u, Scalar dt, const MidpointRotation<Scalar>& r, V& y) {
    const Scalar dt2 = Scalar(0.5) * dt * dt;
    y[PX] = x[PX] + x[VX] * dt + r.anx * dt2;
    y[PY] = x[PY] + x[VY] * dt + r.any * dt2;
    y[VX] = x[VX] + r.anx * dt;
    y[VY] = x[VY] + r.any * dt;
    y[THETA] = wrap_pi(x[THETA] + u.yaw_rate * dt);
  }

  /// For propagate_sigma_pairs: theta_mid of f at x, and f with its cos/sin.
  static Scalar mid_heading(const State& x, const Input& u, Scalar dt) { return x[THETA] + Scalar(0.5) * u.yaw_rate * dt; }
  static void f_rotated(const State& x, const Input& u, Scalar dt, Scalar c, Scalar s, State& y) {
    step_rotated(x, u, dt, MidpointRotation<Scalar>(c, s, u), y);
  }
  /// f over a sigma set in place (propagate_sigma_pairs), and the noise carried through a step.
  template <int K> static void f_sigma_set(Eigen::Matrix<Scalar, kStateDim, 2 * K + 1>& Y, const Input& u, Scalar dt) {
    propagate_sigma_pairs<UsvModel, K>(Y, u, dt);
  }
  static void carry_noise(StateCov& Q, const Input&, Scalar dt) { carry_cv_noise(Q, dt); }

  /// The input that produces no motion: zero acceleration and rate (used while the IMU is missing).
  static Input zero_motion_input(const State&) { return Input{0, 0, 0, false}; }

  /// Discrete Q for white acceleration noise (PSD accel_psd [m^2/s^3], same per ENU axis)
  /// and white yaw-rate noise (PSD yaw_rate_psd [rad^2/s]).
  static StateCov process_noise(Scalar dt, Scalar accel_psd, Scalar yaw_rate_psd) {
    StateCov Q = StateCov::Zero();
    set_process_noise(Q, dt, accel_psd, yaw_rate_psd);
    return Q;
  }
  /// process_noise()'s non-zero entries written into a zeroed Q of any model that starts with this
  /// layout (UsvBiasModel, UsvGpsErrorModel): no block temporaries, once per predict.
  template <class Mat> static void set_process_noise(Mat& Q, Scalar dt, Scalar accel_psd, Scalar yaw_rate_psd) {
    const Scalar qpp = accel_psd * dt * dt * dt / Scalar(3);
    const Scalar qpv = accel_psd * dt * dt / Scalar(2);
    const Scalar qvv = accel_psd * dt;
    Q(PX, PX) = Q(PY, PY) = qpp;
    Q(PX, VX) = Q(VX, PX) = qpv;
    Q(PY, VY) = Q(VY, PY) = qpv;
    Q(VX, VX) = Q(VY, VY) = qvv;
    Q(THETA, THETA) = yaw_rate_psd * dt;
  }
  static StateCov process_noise(Scalar dt, const NoiseDensities<Scalar>& q) {
    return process_noise(dt, q.accel_psd, q.yaw_rate_psd);
  }

  // ---- manifold policy: the heading lives on the circle, the rest is Euclidean ----
  /// x (+) dx, heading wrapped to (-pi, pi].
  static State add(const State& x, const State& dx) { return add_wrapped(x, dx); }
  /// a (-) b, heading difference wrapped to (-pi, pi].
  static State residual(const State& a, const State& b) { return residual_wrapped(a, b); }
  /// The same for any state vector that starts with this layout (UsvBiasModel).
  template <class V> static V add_wrapped(const V& x, const V& dx) {
    V y = x + dx;
    y[THETA] = wrap_pi(y[THETA]);
    return y;
  }
  template <class V> static V residual_wrapped(const V& a, const V& b) {
    const Scalar dth = a[THETA] - b[THETA];
    // One vector expression (no scalar store into the result, which would stall the packet loads
    // that read it next): a - b, with the heading entry moved onto (-pi, pi].
    return a - b + V::Unit(THETA) * (wrap_pi(dth) - dth);
  }

  /// df/dx of f() above, for the EKF.
  static StateCov jacobian(const State& x, const Input& u, Scalar dt) {
    const MidpointRotation<Scalar> r(x[THETA], u, dt);
    // d a_n / d theta = (-any, anx)
    StateCov F = StateCov::Identity();
    const Scalar dt2 = Scalar(0.5) * dt * dt;
    F(PX, VX) = dt;
    F(PY, VY) = dt;
    F(PX, THETA) = -r.any * dt2;
    F(PY, THETA) = r.anx * dt2;
    F(VX, THETA) = -r.any * dt;
    F(VY, THETA) = r.anx * dt;
    return F;
  }

  static bool input_finite(const Input& u) {
    return std::isfinite(u.ax) && std::isfinite(u.ay) && std::isfinite(u.yaw_rate);
  }
};

}  // namespace usv_fusion

#pragma once
// UsvBiasModel with the GPS receiver's time-correlated position error as two more states:
//   x = [px, py, vx, vy, theta, bax, bay, bw, ge, gn]
// ge, gn: first-order Gauss-Markov error (east, north) of the receiver's fixes, time constant
// tau and steady-state 1-sigma sigma: g(t+dt) = phi g(t) + w, phi = exp(-dt/tau),
// Var(w) = sigma^2 (1 - phi^2). A fix measures p + g (GpsPositionWithError). Why: consumer
// receivers' errors are correlated over minutes (multipath, ionosphere); a filter that takes them
// for white noise is over-confident and follows them. With the error as a state, the velocity
// aiding (whose errors are not correlated that way) separates part of it, and the covariance
// tells the truth.
#include <Eigen/Core>
#include <cmath>

#include "usv_fusion/models/usv_bias_model.hpp"

namespace usv_fusion {

template <typename Scalar_> struct UsvGpsErrorModel : GpsErrorLayout {
  using Scalar = Scalar_;
  using Kinematic = UsvBiasModel<Scalar>;
  static constexpr int kStateDim = GE + gps_error.kSize;
  static constexpr bool kSigmaPairs = true;  // f_sigma_set: one sin/cos per sigma pair (filter/sigma_pairs.hpp)
  static constexpr int kLinearTail = gps_error.kSize;  // ge, gn: linear, and in f of no other state (filter/ukf.hpp)
  using State = Eigen::Matrix<Scalar, kStateDim, 1>;
  using StateCov = Eigen::Matrix<Scalar, kStateDim, kStateDim>;
  using Input = typename Kinematic::Input;

  /// eq. 4 with the bias-corrected input (UsvBiasModel), the GPS error decayed by u.gps_error_decay.
  static State f(const State& x, const Input& u, Scalar dt) {
    State y = x;
    UsvModel<Scalar>::step_into(x, Kinematic::corrected_head(x, u), dt, y);
    y[GE] = u.gps_error_decay * x[GE];
    y[GN] = u.gps_error_decay * x[GN];
    return y;
  }

  /// For propagate_sigma_pairs (filter/sigma_pairs.hpp): f() with the cos/sin of its midpoint heading given.
  static Scalar mid_heading(const State& x, const Input& u, Scalar dt) { return Kinematic::mid_heading_head(x, u, dt); }
  static void f_rotated(const State& x, const Input& u, Scalar dt, Scalar c, Scalar s, State& y) {
    Kinematic::f_rotated_head(x, u, dt, c, s, y);
    y[GE] = u.gps_error_decay * x[GE];
    y[GN] = u.gps_error_decay * x[GN];
  }
  template <int K> static void f_sigma_set(Eigen::Matrix<Scalar, kStateDim, 2 * K + 1>& Y, const Input& u, Scalar dt) {
    propagate_sigma_pairs<UsvGpsErrorModel, K>(Y, u, dt);
  }
  /// The noise carried through a step: the kinematics' constant-velocity part, the error's decay.
  static void carry_noise(StateCov& Q, const Input& u, Scalar dt) {
    carry_cv_noise(Q, dt);
    Q.row(GE) *= u.gps_error_decay;
    Q.row(GN) *= u.gps_error_decay;
    Q.col(GE) *= u.gps_error_decay;
    Q.col(GN) *= u.gps_error_decay;
  }

  static StateCov process_noise(Scalar dt, const NoiseDensities<Scalar>& q) {
    StateCov Q = StateCov::Zero();
    Kinematic::set_process_noise(Q, dt, q);
    const Scalar phi = std::exp(-dt / q.gps_error_tau_s);
    Q(GE, GE) = Q(GN, GN) = q.gps_error_std_m * q.gps_error_std_m * (Scalar(1) - phi * phi);
    return Q;
  }

  static Input zero_motion_input(const State& x) { return Kinematic::zero_motion_input(typename Kinematic::State(kinematic.of(x))); }
  static State add(const State& x, const State& dx) { return UsvModel<Scalar>::add_wrapped(x, dx); }
  static State residual(const State& a, const State& b) { return UsvModel<Scalar>::residual_wrapped(a, b); }

  /// The tail's transition (the diagonal of Phi): g' = phi g.
  static Eigen::Matrix<Scalar, 2, 1> tail_transition(const Input& u, Scalar) {
    return Eigen::Matrix<Scalar, 2, 1>::Constant(u.gps_error_decay);
  }

  static StateCov jacobian(const State& x, const Input& u, Scalar dt) {
    StateCov F = StateCov::Identity();
    kinematic.cov(F) = Kinematic::jacobian(typename Kinematic::State(kinematic.of(x)), u, dt);
    F(GE, GE) = F(GN, GN) = u.gps_error_decay;
    return F;
  }
  static bool input_finite(const Input& u) { return Kinematic::input_finite(u) && std::isfinite(u.gps_error_decay); }
};

}  // namespace usv_fusion

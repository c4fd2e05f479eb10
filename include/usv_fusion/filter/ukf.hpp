#pragma once
// Unscented Kalman filter on a compile-time Model (e.g. UsvModel<double>), paper eqs. 6-24.
// Fixed-size Eigen only; no heap allocation after construction. Every Cholesky is checked;
// P is symmetrised after every step and kept positive definite: a step that would break it
// returns a fault and leaves the state unchanged.
//
// Model: Scalar, kStateDim, State, StateCov, Input, f(x,u,dt), add(x,dx), residual(a,b),
//        input_finite(u).
// Meas:  kDim, State, Vector, Cov, h(x), residual(a,b), add(z,dz); optional kLinear + H().
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <type_traits>

#include "usv_fusion/filter/checks.hpp"
#include "usv_fusion/filter/innovation.hpp"
#include "usv_fusion/filter/status.hpp"
#include "usv_fusion/filter/sigma_points.hpp"

namespace usv_fusion {

template <class Model> class Ukf {
 public:
  using Scalar = typename Model::Scalar;
  static constexpr int kN = Model::kStateDim;
  static constexpr int kNumSigmas = 2 * kN + 1;
  using State = typename Model::State;
  using StateCov = typename Model::StateCov;
  using Input = typename Model::Input;
  using Params = UkfParams<Scalar>;
  using Weights = MerweWeights<Scalar, kN>;
  using SigmaMatrix = Eigen::Matrix<Scalar, kN, kNumSigmas>;

  /// Throws std::invalid_argument for invalid parameters (see MerweWeights::make).
  explicit Ukf(Params params = {}) : params_(params), w_(Weights::make(params)) {
    x_.setZero();
    P_.setIdentity();
    L_.setIdentity();
  }

  /// Set the state. P is symmetrised; returns fault_not_pd / fault_non_finite (and then
  /// every later predict/update faults until the next good reset) if it cannot be used.
  FilterStatus reset(const State& x, const StateCov& P) {
    x_ = x;
    P_ = P;
    const FilterStatus st = detail::check_state(x_, P_, L_);
    factor_ok_ = st == FilterStatus::ok;
    return st;
  }

  const State& state() const { return x_; }
  const StateCov& covariance() const { return P_; }
  const Params& params() const { return params_; }
  const Weights& weights() const { return w_; }

  /// Time update over dt with input u and process noise Q (eqs. 6-11).
  FilterStatus predict(Scalar dt, const Input& u, const StateCov& Q) {
    if (!std::isfinite(dt) || !Q.allFinite() || !Model::input_finite(u)) return FilterStatus::fault_non_finite;
    if (dt < Scalar(0)) return FilterStatus::bad_input;
    if (!factor_ok_) return FilterStatus::fault_not_pd;
    SigmaMatrix X;
    merwe_sigma_points<Model>(x_, L_, w_.gamma, X);                // eqs. 6-8
    for (int i = 0; i < kNumSigmas; ++i) X.col(i) = Model::f(State(X.col(i)), u, dt);  // eq. 9
    const State m = sigma_mean<Model>(X, w_.wm);                    // eq. 10
    StateCov P = Q;                                                 // eq. 11
    for (int i = 0; i < kNumSigmas; ++i) {
      const State d = Model::residual(State(X.col(i)), m);
      P.noalias() += w_.wc[i] * (d * d.transpose());
    }
    return commit(m, P);
  }

  /// Measurement update (eqs. 15-24) with the exact linear fast path when Meas::kLinear,
  /// otherwise sigma points regenerated from the current m-, P- (never stale ones).
  /// nis > gate_nis: rejected, state unchanged. Any fault: state unchanged.
  template <class Meas>
  UpdateResult<Scalar, Meas::kDim> update(const typename Meas::Vector& z, const typename Meas::Cov& R,
                                          Scalar gate_nis = std::numeric_limits<Scalar>::infinity()) {
    if constexpr (detail::is_linear_measurement<Meas>::value) {
      return update_linear<Meas>(z, R, gate_nis);
    } else {
      return update_sigma<Meas>(z, R, gate_nis);
    }
  }

  /// The paper's sigma-point update, eqs. 15-24, for any measurement model.
  template <class Meas>
  UpdateResult<Scalar, Meas::kDim> update_sigma(const typename Meas::Vector& z, const typename Meas::Cov& R,
                                                Scalar gate_nis = std::numeric_limits<Scalar>::infinity()) {
    check_meas<Meas>();
    constexpr int M = Meas::kDim;
    using MVec = typename Meas::Vector;
    using MCov = typename Meas::Cov;
    UpdateResult<Scalar, M> res;
    if (!detail::update_inputs_finite(z, R, gate_nis)) return res;  // fault_non_finite
    if (!factor_ok_) return fail(res, FilterStatus::fault_not_pd);
    SigmaMatrix X;
    merwe_sigma_points<Model>(x_, L_, w_.gamma, X);                 // eqs. 15-17
    Eigen::Matrix<Scalar, M, kNumSigmas> Y;
    for (int i = 0; i < kNumSigmas; ++i) Y.col(i) = Meas::h(State(X.col(i)));  // eq. 18
    const MVec mu = sigma_mean<Meas>(Y, w_.wm);                     // eq. 19
    MCov S = R;                                                     // eq. 20
    Eigen::Matrix<Scalar, kN, M> C = Eigen::Matrix<Scalar, kN, M>::Zero();  // eq. 21
    for (int i = 0; i < kNumSigmas; ++i) {
      const MVec dy = Meas::residual(MVec(Y.col(i)), mu);
      const State dx = Model::residual(State(X.col(i)), x_);
      S.noalias() += w_.wc[i] * (dy * dy.transpose());
      C.noalias() += w_.wc[i] * (dx * dy.transpose());
    }
    return correct<Meas>(z, mu, S, C, gate_nis, res);
  }

  /// Exact update for a linear measurement z = H x (angle residuals wrapped): mu = h(m),
  /// S = H P H' + R, C = P H'. Equal to update_sigma for such models (test_ukf.cpp).
  template <class Meas>
  UpdateResult<Scalar, Meas::kDim> update_linear(const typename Meas::Vector& z, const typename Meas::Cov& R,
                                                 Scalar gate_nis = std::numeric_limits<Scalar>::infinity()) {
    check_meas<Meas>();
    static_assert(detail::is_linear_measurement<Meas>::value, "update_linear needs Meas::kLinear and Meas::H()");
    constexpr int M = Meas::kDim;
    UpdateResult<Scalar, M> res;
    if (!detail::update_inputs_finite(z, R, gate_nis)) return res;  // fault_non_finite
    if (!factor_ok_) return fail(res, FilterStatus::fault_not_pd);
    const Eigen::Matrix<Scalar, M, kN> H = Meas::H();
    const typename Meas::Vector mu = Meas::h(x_);
    const Eigen::Matrix<Scalar, kN, M> C = P_ * H.transpose();
    typename Meas::Cov S = H * C + R;
    return correct<Meas>(z, mu, S, C, gate_nis, res);
  }

 private:
  template <class Meas> static constexpr void check_meas() {
    static_assert(std::is_same<typename Meas::State, State>::value, "measurement model is for another state");
  }
  template <class R> static R& fail(R& res, FilterStatus s) {
    res.status = s;
    return res;
  }

  // Common tail of both updates: gate (filter/innovation.hpp), eqs. 22-24 and the commit.
  template <class Meas, class Res>
  Res& correct(const typename Meas::Vector& z, const typename Meas::Vector& mu, typename Meas::Cov& S,
               const Eigen::Matrix<Scalar, kN, Meas::kDim>& C, Scalar gate_nis, Res& res) {
    Eigen::LLT<typename Meas::Cov> llt;
    if (!detail::gate_innovation<Meas>(z, mu, S, gate_nis, res, llt)) return res;
    // K = C S^-1 (eq. 22), computed as (S^-1 C')'.
    const Eigen::Matrix<Scalar, kN, Meas::kDim> K = llt.solve(C.transpose()).transpose();
    const State m = Model::add(x_, K * res.innovation);            // eq. 23
    const StateCov P = P_ - K * S * K.transpose();                  // eq. 24
    res.status = commit(m, P);
    return res;
  }

  // Store (m, P) if P is finite and SPD after symmetrisation; keep its factor for the next step.
  FilterStatus commit(const State& m, StateCov P) {
    StateCov L;
    if (const FilterStatus st = detail::check_state(m, P, L); st != FilterStatus::ok) return st;
    x_ = m;
    P_ = P;
    L_ = L;
    return FilterStatus::ok;
  }

  Params params_;
  Weights w_;
  State x_;
  StateCov P_;
  StateCov L_;  // lower Cholesky factor of P_, valid when factor_ok_
  bool factor_ok_ = true;
};

}  // namespace usv_fusion

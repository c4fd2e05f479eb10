#pragma once
// Extended Kalman filter with the same public API as Ukf<Model>, built from the same model
// templates (Model::f, Model::jacobian; Meas::h, Meas::jacobian, residual/add). It exists for
// the paper's UKF-vs-EKF comparison. Same guarantees: fixed-size, no heap, checked
// factorisations, symmetric SPD P or an explicit fault with the state unchanged.
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <type_traits>

#include "usv_fusion/filter/checks.hpp"
#include "usv_fusion/filter/innovation.hpp"
#include "usv_fusion/filter/status.hpp"

namespace usv_fusion {

/// The EKF has no tuning parameters; the type exists so generic code can write Filter::Params.
template <typename Scalar> struct EkfParams {};

template <class Model> class Ekf {
 public:
  using Scalar = typename Model::Scalar;
  static constexpr int kN = Model::kStateDim;
  using State = typename Model::State;
  using StateCov = typename Model::StateCov;
  using Input = typename Model::Input;
  using Params = EkfParams<Scalar>;

  /// A filter at x = 0, P = I until reset().
  explicit Ekf(Params = {}) {
    x_.setZero();
    P_.setIdentity();
  }

  /// Set the state, as Ukf::reset: P is symmetrised; fault_not_pd / fault_non_finite when it cannot be used.
  FilterStatus reset(const State& x, const StateCov& P) {
    x_ = x;
    P_ = P;
    StateCov L;
    const FilterStatus st = detail::check_state(x_, P_, L);
    cov_ok_ = st == FilterStatus::ok;
    return st;
  }

  /// The mean and its covariance after the last step.
  const State& state() const { return x_; }
  const StateCov& covariance() const { return P_; }

  /// x = f(x, u, dt) (eq. 4 discretised), P = F P F' + Q with F = df/dx at the prior x.
  FilterStatus predict(Scalar dt, const Input& u, const StateCov& Q) {
    if (!std::isfinite(dt) || !Q.allFinite() || !Model::input_finite(u)) return FilterStatus::fault_non_finite;
    if (dt < Scalar(0)) return FilterStatus::bad_input;
    if (!cov_ok_) return FilterStatus::fault_not_pd;
    const StateCov F = Model::jacobian(x_, u, dt);
    const State m = Model::f(x_, u, dt);
    StateCov P = Q;
    P.noalias() += F * P_ * F.transpose();
    return commit(m, P);
  }

  /// EKF update with H = Meas::jacobian(x-); Joseph-form covariance. Gate and faults as Ukf.
  template <class Meas>
  UpdateResult<Scalar, Meas::kDim> update(const typename Meas::Vector& z, const typename Meas::Cov& R,
                                          Scalar gate_nis = std::numeric_limits<Scalar>::infinity()) {
    static_assert(std::is_same<typename Meas::State, State>::value, "measurement model is for another state");
    constexpr int M = Meas::kDim;
    using MCov = typename Meas::Cov;
    UpdateResult<Scalar, M> res;
    if (!detail::update_inputs_finite(z, R, gate_nis)) return res;  // fault_non_finite
    if (!cov_ok_) {
      res.status = FilterStatus::fault_not_pd;
      return res;
    }
    const Eigen::Matrix<Scalar, M, kN> H = Meas::jacobian(x_);
    const Eigen::Matrix<Scalar, kN, M> PHt = P_ * H.transpose();
    MCov S = H * PHt + R;
    Eigen::LLT<MCov> llt;
    if (!detail::gate_innovation<Meas>(z, Meas::h(x_), S, gate_nis, res, llt)) return res;
    const Eigen::Matrix<Scalar, kN, M> K = llt.solve(PHt.transpose()).transpose();
    const State m = Model::add(x_, K * res.innovation);
    const StateCov IKH = StateCov::Identity() - K * H;
    const StateCov P = IKH * P_ * IKH.transpose() + K * R * K.transpose();
    res.status = commit(m, P);
    return res;
  }

 private:
  FilterStatus commit(const State& m, StateCov P) {
    StateCov L;
    if (const FilterStatus st = detail::check_state(m, P, L); st != FilterStatus::ok) return st;
    x_ = m;
    P_ = P;
    return FilterStatus::ok;
  }

  State x_;
  StateCov P_;
  bool cov_ok_ = true;
};

}  // namespace usv_fusion

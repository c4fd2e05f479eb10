#pragma once
// Measurement models for the paper's USV state (eq. 2). Each is a compile-time policy:
//   kDim, Vector, Cov, Jacobian    sizes
//   h(x)                           predicted measurement
//   residual(a, b), add(z, dz)     manifold policy (angles wrapped); Ukf takes the mean of
//                                  measurement sigma points as add(Y0, sum_i Wm_i residual(Yi, Y0))
//   jacobian(x)                    dh/dx for the EKF
//   kLinear = true, H()            "h(x) = H x up to the angle wrap": Ukf may take its exact
//                                  linear fast path (proven equal to the sigma-point path in
//                                  test/filter/ukf_typed_suite.hpp)
// Every model here selects components of the state, so one template implements them all; the
// heading component (Model::THETA) is the only angle and is wrapped to (-pi, pi] in one place.
#include <Eigen/Core>
#include <type_traits>

#include "usv_fusion/core/angles.hpp"
#include "usv_fusion/models/usv_model.hpp"

namespace usv_fusion {

namespace detail {
/// z = [x[Idx]...]. Model is the paper's UsvModel or any model that keeps its PX, PY, VX, VY,
/// THETA layout (e.g. UsvBiasModel).
template <class M, int... Idx> struct StateSelection {
  using Model = M;
  using Scalar = typename M::Scalar;
  using State = typename Model::State;
  static constexpr int kDim = sizeof...(Idx);
  static constexpr bool kLinear = true;
  using Vector = Eigen::Matrix<Scalar, kDim, 1>;
  using Cov = Eigen::Matrix<Scalar, kDim, kDim>;
  using Jacobian = Eigen::Matrix<Scalar, kDim, Model::kStateDim>;
  static constexpr int kIndex[kDim] = {Idx...};

  static Vector h(const State& x) { return Vector(x[Idx]...); }
  static Vector residual(const Vector& a, const Vector& b) { return wrap_angles(a - b); }
  static Vector add(const Vector& z, const Vector& dz) { return wrap_angles(z + dz); }
  static Jacobian H() {
    Jacobian J = Jacobian::Zero();
    for (int i = 0; i < kDim; ++i) J(i, kIndex[i]) = Scalar(1);
    return J;
  }
  static Jacobian jacobian(const State&) { return H(); }

 private:
  static Vector wrap_angles(Vector v) {
    for (int i = 0; i < kDim; ++i)
      if (kIndex[i] == Model::THETA) v[i] = wrap_pi(v[i]);
    return v;
  }
};
}  // namespace detail

/// GPS position in the local ENU plane: z = [px, py] (eq. 5, rows 1-2).
template <typename Scalar, class M = UsvModel<Scalar>>
struct GpsPosition : detail::StateSelection<M, M::PX, M::PY> {};

/// Compass yaw: z = [theta] (ENU yaw, rad; eq. 5 row 3). Residual wrapped to (-pi, pi].
template <typename Scalar, class M = UsvModel<Scalar>>
struct CompassYaw : detail::StateSelection<M, M::THETA> {};

/// GPS position and compass yaw together: z = [px, py, theta], the paper's eq. 5.
template <typename Scalar, class M = UsvModel<Scalar>>
struct GpsPositionYaw : detail::StateSelection<M, M::PX, M::PY, M::THETA> {};

/// GPS ground velocity (from RMC/VTG speed and course) in ENU: z = [vx, vy]. Beyond the paper.
template <typename Scalar, class M = UsvModel<Scalar>>
struct GpsVelocityEnu : detail::StateSelection<M, M::VX, M::VY> {};

/// GPS position of a model with GPS error states (UsvGpsErrorModel): z = [px + ge, py + gn].
template <typename Scalar, class M>
struct GpsPositionWithError : detail::StateSelection<M, M::PX, M::PY> {
  using Base = detail::StateSelection<M, M::PX, M::PY>;
  static typename Base::Vector h(const typename Base::State& x) {
    return typename Base::Vector(x[M::PX] + x[M::GE], x[M::PY] + x[M::GN]);
  }
  static typename Base::Jacobian H() {
    typename Base::Jacobian J = Base::H();
    J(0, M::GE) = J(1, M::GN) = Scalar(1);
    return J;
  }
  static typename Base::Jacobian jacobian(const typename Base::State&) { return H(); }
};

/// The GPS position measurement of a model: with its error states when the model has them.
template <class M> using GpsPositionOf =
    std::conditional_t<M::kHasGpsError, GpsPositionWithError<typename M::Scalar, M>, GpsPosition<typename M::Scalar, M>>;

}  // namespace usv_fusion

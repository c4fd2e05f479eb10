#pragma once
// The state layout of the models, by name. Every model's state is a prefix of one layout: the
// paper's navigation states (eq. 2) first, then the IMU's biases, then the GPS receiver's
// correlated error. A model takes the layout of its states (NavLayout, BiasLayout, GpsErrorLayout)
// as a base, so Model::PX, Model::position, Model::kAngleIndex mean the same states in every
// model; the measurement models, the engine and the outputs read blocks by name, not by index.
#include <Eigen/Core>

namespace usv_fusion {

/// Size consecutive states from Start: a named block of a state vector and of its covariance.
template <int Start, int Size> struct StateBlock {
  static constexpr int kStart = Start, kSize = Size;
  /// The block of a state vector x (a view of x: writable when x is).
  template <class V> auto of(V& x) const { return x.template segment<Size>(Start); }
  /// The block's covariance: the Size x Size diagonal block of P (a view of P).
  template <class M> auto cov(M& P) const { return P.template block<Size, Size>(Start, Start); }
};

/// The paper's state (eq. 2): position and velocity in the local ENU plane, and the ENU yaw.
struct NavLayout {
  enum : int { PX = 0, PY = 1, VX = 2, VY = 3, THETA = 4 };
  static constexpr int kNavDim = 5;
  /// The one angle of the state: residual() and add() wrap it, the rest is Euclidean.
  static constexpr int kAngleIndex = THETA;
  static constexpr bool kHasImuBias = false, kHasGpsError = false;
  static constexpr StateBlock<PX, 2> position{};
  static constexpr StateBlock<VX, 2> velocity{};
  static constexpr StateBlock<THETA, 1> heading{};
  /// [px, py, vx, vy, theta]: the block every output reports (NavState::covariance).
  static constexpr StateBlock<PX, kNavDim> nav{};
};

/// NavLayout and the IMU's biases: accelerometer along and across the hull (FLU) and yaw rate.
struct BiasLayout : NavLayout {
  enum : int { BAX = 5, BAY = 6, BW = 7 };
  static constexpr bool kHasImuBias = true;
  static constexpr StateBlock<BAX, 2> accel_bias{};
  static constexpr StateBlock<BAX, 3> imu_bias{};
  /// The states a model with IMU biases keeps before any others.
  static constexpr StateBlock<PX, 8> kinematic{};
};

/// BiasLayout and the GPS receiver's correlated position error, east and north.
struct GpsErrorLayout : BiasLayout {
  enum : int { GE = 8, GN = 9 };
  static constexpr bool kHasGpsError = true;
  static constexpr StateBlock<GE, 2> gps_error{};
};

}  // namespace usv_fusion

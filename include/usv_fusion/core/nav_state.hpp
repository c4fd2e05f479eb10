#pragma once
// NavState: what FusionEngine yields, the output of the data flow (docs/design.md).
#include <Eigen/Core>
#include <cstdint>

#include "usv_fusion/models/state_layout.hpp"

namespace usv_fusion {

/// Status flags of a NavState (bit set).
enum NavFlags : std::uint32_t {
  kNavInitialised = 1u << 0,   // origin, position and heading are known
  kNavGpsAided = 1u << 1,      // a GPS fix was used within gps.timeout_s
  kNavCompassAided = 1u << 2,  // a compass heading was used within compass.timeout_s
  kNavImuOk = 1u << 3,         // an IMU sample arrived within imu.timeout_s
  kNavDeadReckoning = 1u << 4, // initialised, but GPS aiding is missing
  kNavFault = 1u << 5,         // the filter reported a fault since the last (re)initialisation
  kNavStale = 1u << 6,         // state_at past timing.max_horizon_s: not predicted; values are the last state's
};

/// The covariance of the nav block [px, py, vx, vy, theta] (NavLayout), the first states of every model.
using NavCovariance = Eigen::Matrix<double, NavLayout::kNavDim, NavLayout::kNavDim>;

struct NavState {
  double t = 0.0;               // engine time (receive time base) [s]
  std::uint32_t flags = 0;      // NavFlags
  double lat_deg = 0.0, lon_deg = 0.0;   // WGS-84
  double east_m = 0.0, north_m = 0.0;    // local ENU about the origin
  double ve_mps = 0.0, vn_mps = 0.0;     // ENU velocity
  double yaw_rad = 0.0;                  // ENU yaw, CCW from East, (-pi, pi]
  double heading_deg = 0.0;              // true heading, clockwise from North, [0, 360)
  double std_east_m = 0.0, std_north_m = 0.0, std_ve_mps = 0.0, std_vn_mps = 0.0, std_heading_deg = 0.0;
  NavCovariance covariance = NavCovariance::Zero();  // of the nav block, indexed by NavLayout::PX ...
  double origin_lat_deg = 0.0, origin_lon_deg = 0.0;
  Eigen::Vector2d accel_bias_mps2 = Eigen::Vector2d::Zero();  // estimated IMU biases (FLU), zero when
  double yaw_rate_bias_rps = 0.0;                              // the engine's model has none

  /// Initialised and not stale: a state to navigate by.
  bool valid() const { return (flags & kNavInitialised) != 0 && (flags & kNavStale) == 0; }
  bool dead_reckoning() const { return (flags & kNavDeadReckoning) != 0; }
};

}  // namespace usv_fusion

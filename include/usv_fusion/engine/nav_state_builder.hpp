#pragma once
// NavStateBuilder: the filter's state as the NavState every front end outputs, with its flags.
#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

#include "usv_fusion/core/angles.hpp"
#include "usv_fusion/core/geodesy.hpp"
#include "usv_fusion/core/nav_state.hpp"
#include "usv_fusion/engine/config/engine_config.hpp"
#include "usv_fusion/models/state_layout.hpp"

namespace usv_fusion {

/// When each aiding source was last used, and what else the flags need.
struct AidingStatus {
  double gps_used_t = -std::numeric_limits<double>::infinity();
  double compass_used_t = -std::numeric_limits<double>::infinity();
  bool imu_fresh = false;
  bool fault = false;  // a filter fault since the last (re)initialisation, or in this prediction
  bool stale = false;  // the requested time is beyond the prediction horizon
};

class NavStateBuilder {
 public:
  explicit NavStateBuilder(const EngineConfig& c) : gps_timeout_(c.gps.timeout_s), compass_timeout_(c.compass.timeout_s) {}

  /// NavState of x and P, the covariance of its nav block, at time t; only t is set
  /// when there is no plane (not initialised).
  template <class Model>
  NavState build(const typename Model::State& x, const NavCovariance& P, double t, const LocalTangentPlane* plane,
                 const AidingStatus& a) const {
    static_assert(std::is_base_of_v<NavLayout, Model>, "NavCovariance is the model's nav block");
    NavState s;
    s.t = t;
    if (!plane) return s;
    if (!x.allFinite() || !P.allFinite()) {
      s.flags = kNavFault;
      return s;
    }
    s.flags = kNavInitialised;
    s.flags |= (t - a.gps_used_t <= gps_timeout_) ? kNavGpsAided : kNavDeadReckoning;
    if (t - a.compass_used_t <= compass_timeout_) s.flags |= kNavCompassAided;
    if (a.imu_fresh) s.flags |= kNavImuOk;
    if (a.fault) s.flags |= kNavFault;
    if (a.stale) s.flags |= kNavStale;
    s.east_m = x[Model::PX];
    s.north_m = x[Model::PY];
    s.ve_mps = x[Model::VX];
    s.vn_mps = x[Model::VY];
    s.yaw_rad = wrap_pi(x[Model::THETA]);
    s.heading_deg = yaw_to_heading_deg(s.yaw_rad);
    s.covariance = P;
    if constexpr (Model::kHasImuBias) {
      s.accel_bias_mps2 = Model::accel_bias.of(x);
      s.yaw_rate_bias_rps = x[Model::BW];
    }
    auto sd = [&P](int i) { return std::sqrt(std::max(0.0, P(i, i))); };
    s.std_east_m = sd(Model::PX);
    s.std_north_m = sd(Model::PY);
    s.std_ve_mps = sd(Model::VX);
    s.std_vn_mps = sd(Model::VY);
    s.std_heading_deg = rad2deg(sd(Model::THETA));
    const LatLon ll = plane->from_en(Eigen::Vector2d(s.east_m, s.north_m));
    s.lat_deg = ll.lat_deg;
    s.lon_deg = ll.lon_deg;
    s.origin_lat_deg = plane->lat0_deg();
    s.origin_lon_deg = plane->lon0_deg();
    return s;
  }

 private:
  double gps_timeout_, compass_timeout_;
};

}  // namespace usv_fusion

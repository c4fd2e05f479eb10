#pragma once
// The information bound of the at-sea position criterion. The floor of a run is the RMS of the GPS
// error's correlated (Gauss-Markov) part g over its fixes: no filter can tell g from motion, so a
// filter's position RMSE is compared with it. Whether a run comes out above or below the floor is
// partly chance: optimal_position_rmse() runs, on the run's own realised errors, the optimal
// Kalman filter for the simulated error model (each run's sigma_g, tau, white std and velocity
// noise exactly), per axis and epoch:
//   error of the estimate  e(k+1) = e(k) + (v_m - v) dt        (the velocity aiding's white error)
//   GM error               g(k+1) = phi g(k) + w,  phi = exp(-dt / tau), Var w = sigma_g^2 (1 - phi^2)
//   fix                    z - p  = g + w_fix                   (Var w_fix = (sigma x HDOP)^2)
// state [e, g_hat], H = [1 1] on the innovation g + w_fix - e - g_hat. It is the best any filter
// can do with these sensors (an IMU tells nothing about g); even it exceeds the floor on some runs.
#include <cmath>
#include <vector>

#include "usv_fusion/sim/sensors.hpp"
#include "usv_fusion/sim/simulator.hpp"

namespace usv_fusion::eval {

/// The 2-D position RMSE of the optimal filter over the epochs with a position (the floor's epochs).
/// 0 when there are none.
inline double optimal_position_rmse(const std::vector<sim::GpsErrorSample>& epochs, const sim::GpsParams& p) {
  const double sg2 = p.markov_sigma_m * p.markov_sigma_m, sv = p.sigma_velocity_mps;
  double sum_sq = 0.0;
  std::size_t n = 0;
  for (int axis = 0; axis < 2; ++axis) {
    bool started = false;
    double e = 0, gh = 0, p11 = 0, p12 = 0, p22 = 0, t_last = 0, vel_err = 0;
    for (const sim::GpsErrorSample& k : epochs) {
      if (!k.has_position) continue;
      const double g = k.markov_en[axis], w = k.white_en[axis];
      const double sw = p.sigma_per_axis_m * k.hdop;
      if (!started) {  // the first fix: p_hat = z, g_hat = 0
        e = g + w;
        gh = 0.0;
        p11 = sw * sw + sg2;
        p12 = -sg2;
        p22 = sg2;
        started = true;
      } else {
        const double dt = k.t_fix - t_last;
        const double phi = p.markov_tau_s > 0.0 ? std::exp(-dt / p.markov_tau_s) : 0.0;
        e += vel_err * dt;  // predicted with the last velocity measurement
        gh *= phi;
        p11 += (sv * dt) * (sv * dt);
        p12 *= phi;
        p22 = phi * phi * p22 + sg2 * (1.0 - phi * phi);
        const double innov = g + w - e - gh;
        const double s = p11 + 2.0 * p12 + p22 + sw * sw;
        const double h1 = p11 + p12, h2 = p12 + p22;  // P H'
        const double k1 = h1 / s, k2 = h2 / s;
        e += k1 * innov;
        gh += k2 * innov;
        p11 -= k1 * h1;
        p12 -= k1 * h2;
        p22 -= k2 * h2;
      }
      t_last = k.t_fix;
      vel_err = k.vel_white_en[axis];
      sum_sq += e * e;
      if (axis == 0) ++n;
    }
  }
  return n ? std::sqrt(sum_sq / static_cast<double>(n)) : 0.0;
}

}  // namespace usv_fusion::eval

#pragma once
// "At sea": the effects a small USV meets in the Solent, each switchable on its own,
// and a SimConfig drawn per seed with every parameter inside documented ranges
// (docs/scenarios.md, "At sea"). Deterministic per seed; every parameter is drawn for every
// seed in a fixed order whatever the effects, so switching one effect off leaves the others'
// parameters (and, through the separate noise streams, their noise) exactly as they were.
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "usv_fusion/core/angles.hpp"
#include "usv_fusion/sim/random.hpp"
#include "usv_fusion/sim/simulator.hpp"

namespace usv_fusion::sim {

/// One boolean per effect. Off everywhere: the at-sea noise levels with white GPS error, a
/// level hull, no current, no latency, constant HDOP and biases.
struct AtSeaEffects {
  bool waves = false;                // roll, pitch and heave from waves
  bool trim = false;                 // bow-up trim proportional to speed through the water
  bool heel = false;                 // heel (outwards) in turns, proportional to the lateral acceleration
  bool current = false;              // tidal stream: heading differs from course over ground
  bool gps_correlated = false;       // GPS error Gauss-Markov + white; off: all white, same variance
  bool gps_hdop = false;             // HDOP varies slowly (the white part scales with it; GGA reports it)
  bool gps_latency = false;          // fixes received 0.1-0.3 s after their UTC epoch
  bool compass_disturbance = false;  // slow (Gauss-Markov) compass error on top of the white noise
  bool compass_heeling = false;      // heeling error of an imperfectly tilt-compensated compass
  bool imu_bias_walk = false;        // accelerometer and gyro biases random-walk from their start values
  bool imu_attitude_error = false;   // slow error of the VN-100's own attitude solution
  bool lever_arms = false;           // IMU off the roll/pitch centre, GPS antenna on a mast

  /// None of the effects.
  static AtSeaEffects none() { return {}; }
  /// "All effects": everything except the two optional extras (compass_heeling, lever_arms),
  /// which the at-sea criteria were not stated for.
  static AtSeaEffects standard() {
    AtSeaEffects e;
    e.waves = e.trim = e.heel = e.current = true;
    e.gps_correlated = e.gps_hdop = e.gps_latency = true;
    e.compass_disturbance = true;
    e.imu_bias_walk = e.imu_attitude_error = true;
    return e;
  }
  /// Every effect, extras included.
  static AtSeaEffects every() {
    AtSeaEffects e = standard();
    e.compass_heeling = e.lever_arms = true;
    return e;
  }

  struct Named {
    const char* name;
    bool AtSeaEffects::*flag;
  };
  static constexpr Named kNames[] = {
      {"waves", &AtSeaEffects::waves},
      {"trim", &AtSeaEffects::trim},
      {"heel", &AtSeaEffects::heel},
      {"current", &AtSeaEffects::current},
      {"gps_correlated", &AtSeaEffects::gps_correlated},
      {"gps_hdop", &AtSeaEffects::gps_hdop},
      {"gps_latency", &AtSeaEffects::gps_latency},
      {"compass_disturbance", &AtSeaEffects::compass_disturbance},
      {"compass_heeling", &AtSeaEffects::compass_heeling},
      {"imu_bias_walk", &AtSeaEffects::imu_bias_walk},
      {"imu_attitude_error", &AtSeaEffects::imu_attitude_error},
      {"lever_arms", &AtSeaEffects::lever_arms},
  };

  bool operator==(const AtSeaEffects& o) const {
    for (const auto& n : kNames)
      if (this->*n.flag != o.*n.flag) return false;
    return true;
  }
  bool operator!=(const AtSeaEffects& o) const { return !(*this == o); }

  /// The effects that are on, comma separated ("none" when none is).
  std::string to_string() const {
    std::string s;
    for (const auto& n : kNames)
      if (this->*n.flag) s += (s.empty() ? "" : ",") + std::string(n.name);
    return s.empty() ? "none" : s;
  }

  /// Parses a comma-separated list: effect names, "all" (standard()), "every", "none", and
  /// "-name" to switch one off, applied left to right ("all,-waves,-trim"). Throws
  /// std::invalid_argument naming an unknown entry and listing the known ones.
  static AtSeaEffects parse(std::string_view list) {
    AtSeaEffects e;
    std::size_t i = 0;
    while (i <= list.size()) {
      std::size_t j = list.find(',', i);
      if (j == std::string_view::npos) j = list.size();
      std::string_view tok = list.substr(i, j - i);
      while (!tok.empty() && tok.front() == ' ') tok.remove_prefix(1);
      while (!tok.empty() && tok.back() == ' ') tok.remove_suffix(1);
      i = j + 1;
      if (tok.empty()) continue;
      bool on = true;
      if (tok.front() == '-' || tok.front() == '+') {
        on = tok.front() == '+';
        tok.remove_prefix(1);
      }
      if (tok == "all" || tok == "standard") { e = on ? standard() : none(); continue; }
      if (tok == "every") { e = on ? every() : none(); continue; }
      if (tok == "none") { e = none(); continue; }
      bool found = false;
      for (const auto& n : kNames)
        if (tok == n.name) { e.*n.flag = on; found = true; }
      if (!found) {
        std::string known = "all, every, none";
        for (const auto& n : kNames) known += std::string(", ") + n.name;
        throw std::invalid_argument("unknown at-sea effect '" + std::string(tok) + "' (known: " + known + ")");
      }
    }
    return e;
  }
};

/// A closed interval [lo, hi] that a parameter is drawn from, uniformly.
struct Range {
  double lo = 0.0, hi = 0.0;
  double draw(Rng& r) const { return r.uniform(lo, hi); }
  bool contains(double v) const { return v >= lo && v <= hi; }
};

/// The ranges of every at-sea parameter (the Solent's where they are known; ours, documented in
/// docs/scenarios.md, where it does not).
struct AtSeaRanges {
  // Waves: kWaveComponents sinusoids per degree of freedom; the amplitude is that of the
  // equivalent single sinusoid (sqrt(2) x RMS), split over the components by random weights.
  Range roll_amplitude_deg{3.0, 6.0};
  Range pitch_amplitude_deg{1.0, 3.0};
  Range heave_amplitude_m{0.1, 0.4};
  Range wave_period_s{5.0, 8.0};
  Range wave_weight{0.5, 1.0};        // relative weight of a component before normalisation
  // Trim and heel.
  Range trim_deg{2.0, 4.0};           // bow-up at the scenario's cruise speed through the water
  Range heel_deg_per_mps2{6.0, 12.0};  // outwards; 0.2-0.3 m/s^2 turns: 1.3-3.7 deg
  Range heel_lag_s{1.0, 2.0};
  // Current (tidal stream): speed at the start and at the end, set at the start and its change.
  Range current_speed_mps{0.3, 0.6};
  Range current_set_deg{0.0, 360.0};
  Range current_set_change_deg{-20.0, 20.0};
  // GPS.
  Range gps_markov_sigma_m{1.0, 1.5};  // per axis, steady state
  Range gps_markov_tau_s{60.0, 180.0};
  double gps_white_sigma_m = 1.0;      // per axis at HDOP 1
  Range hdop_mean{0.9, 1.3};
  Range hdop_amplitude{0.1, 0.3};
  Range hdop_period_s{600.0, 1200.0};
  Range gps_latency_s{0.1, 0.3};
  Range mast_height_m{1.5, 2.5};       // antenna above the roll/pitch centre (lever_arms)
  // Compass.
  Range compass_white_sigma_deg{1.0, 1.5};
  Range compass_markov_sigma_deg{0.5, 1.0};
  Range compass_markov_tau_s{30.0, 120.0};
  Range compass_heeling_residual{0.05, 0.15};
  // IMU.
  Range accel_bias_walk{1e-4, 3e-4};   // m/s^2 / sqrt(s): 4-13 mm/s^2 over 30 min
  Range gyro_bias_walk{3e-6, 1e-5};    // rad/s / sqrt(s): 0.13-0.42 mrad/s over 30 min
  Range attitude_markov_sigma_deg{0.3, 0.5};  // VN-100 pitch/roll slow error (white 0.1 deg on top)
  Range yaw_markov_sigma_deg{0.5, 1.5};
  Range attitude_markov_tau_s{20.0, 60.0};
  double imu_lever_forward_m = 0.3, imu_lever_down_m = -0.4;  // IMU 0.3 m forward of and 0.4 m above the roll centre
  double antenna_lever_forward_m = -0.5;                       // antenna 0.5 m aft
};

inline constexpr int kWaveComponents = 3;

/// The at-sea SimConfig of a seed: the paper's defaults, then every parameter drawn from
/// `ranges` (one stream, fixed order), then the effects switched off restored to their off
/// values. Use the same seed for Simulator(scenario, config, seed).
inline SimConfig at_sea_config(std::uint64_t seed, const AtSeaEffects& fx = AtSeaEffects::standard(),
                               const AtSeaRanges& rg = {}) {
  SimConfig c;
  Rng r(seed, RngStream::at_sea_params);
  auto waves = [&](Range amplitude) {
    const double a = amplitude.draw(r);
    std::vector<WaveComponent> w(kWaveComponents);
    double norm = 0.0;
    for (auto& x : w) {
      x.amplitude = rg.wave_weight.draw(r);
      norm += x.amplitude * x.amplitude;
      x.period_s = rg.wave_period_s.draw(r);
      x.phase_rad = r.uniform(0.0, 2.0 * kPi<double>);
    }
    for (auto& x : w) x.amplitude *= a / std::sqrt(norm);
    return w;
  };
  // Draw everything, always, in this order.
  const auto roll_w = waves(rg.roll_amplitude_deg);
  const auto pitch_w = waves(rg.pitch_amplitude_deg);
  const auto heave_w = waves(rg.heave_amplitude_m);
  const double trim = rg.trim_deg.draw(r);
  const double heel = rg.heel_deg_per_mps2.draw(r);
  const double heel_lag = rg.heel_lag_s.draw(r);
  const double cur0 = rg.current_speed_mps.draw(r), cur1 = rg.current_speed_mps.draw(r);
  const double set0 = rg.current_set_deg.draw(r), dset = rg.current_set_change_deg.draw(r);
  const double gm_sigma = rg.gps_markov_sigma_m.draw(r), gm_tau = rg.gps_markov_tau_s.draw(r);
  const double hdop = rg.hdop_mean.draw(r), hdop_amp = rg.hdop_amplitude.draw(r);
  const double hdop_period = rg.hdop_period_s.draw(r), hdop_phase = r.uniform(0.0, 2.0 * kPi<double>);
  const double latency = rg.gps_latency_s.draw(r);
  const double mast = rg.mast_height_m.draw(r);
  const double cmp_white = rg.compass_white_sigma_deg.draw(r);
  const double cmp_gm = rg.compass_markov_sigma_deg.draw(r), cmp_tau = rg.compass_markov_tau_s.draw(r);
  const double cmp_heel = rg.compass_heeling_residual.draw(r);
  const double acc_walk = rg.accel_bias_walk.draw(r), gyr_walk = rg.gyro_bias_walk.draw(r);
  const double att_gm = rg.attitude_markov_sigma_deg.draw(r), yaw_gm = rg.yaw_markov_sigma_deg.draw(r);
  const double att_tau = rg.attitude_markov_tau_s.draw(r);

  if (fx.waves) {
    c.hull.roll_waves = roll_w;
    c.hull.pitch_waves = pitch_w;
    c.hull.heave_waves = heave_w;
  }
  if (fx.trim) c.hull.trim_deg = trim;
  if (fx.heel) c.hull.heel_deg_per_mps2 = heel;
  c.hull.heel_lag_s = heel_lag;
  if (fx.current) c.current = {cur0, cur1, set0, set0 + dset};

  c.gps.hdop = hdop;
  if (fx.gps_correlated) {
    c.gps.sigma_per_axis_m = rg.gps_white_sigma_m;
    c.gps.markov_sigma_m = gm_sigma;
    c.gps.markov_tau_s = gm_tau;
  } else {  // the same per-axis variance at the mean HDOP, all of it white
    c.gps.sigma_per_axis_m = std::sqrt(rg.gps_white_sigma_m * rg.gps_white_sigma_m + gm_sigma * gm_sigma / (hdop * hdop));
    c.gps.markov_sigma_m = 0.0;
  }
  if (fx.gps_hdop) {
    c.gps.hdop_amplitude = hdop_amp;
    c.gps.hdop_period_s = hdop_period;
    c.gps.hdop_phase_rad = hdop_phase;
  }
  if (fx.gps_latency) c.gps.latency_s = latency;

  c.compass.sigma_deg = cmp_white;
  if (fx.compass_disturbance) {
    c.compass.markov_sigma_deg = cmp_gm;
    c.compass.markov_tau_s = cmp_tau;
  }
  if (fx.compass_heeling) c.compass.heeling_residual = cmp_heel;

  if (fx.imu_bias_walk) {
    c.imu.accel_bias_walk = acc_walk;
    c.imu.gyro_bias_walk = gyr_walk;
  }
  if (fx.imu_attitude_error) {
    c.imu.pitch_roll_markov_sigma_deg = att_gm;
    c.imu.yaw_markov_sigma_deg = yaw_gm;
    c.imu.attitude_markov_tau_s = att_tau;
  }
  if (fx.lever_arms) {
    c.imu.lever_arm_frd = Eigen::Vector3d(rg.imu_lever_forward_m, 0.0, rg.imu_lever_down_m);
    c.gps.antenna_lever_arm_frd = Eigen::Vector3d(rg.antenna_lever_forward_m, 0.0, -mast);
  }
  return c;
}

/// sqrt(2) x the RMS of a sum of wave components of distinct periods: the amplitude of the
/// equivalent single sinusoid (what AtSeaRanges' wave amplitudes mean).
inline double equivalent_amplitude(const std::vector<WaveComponent>& w) {
  double s = 0.0;
  for (const auto& c : w) s += c.amplitude * c.amplitude;
  return std::sqrt(s);
}

}  // namespace usv_fusion::sim

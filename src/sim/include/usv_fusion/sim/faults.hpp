#pragma once
// Fault injection for the simulator: GPS outages, GPS position jumps, compass heading jumps.
#include <cmath>
#include <stdexcept>
#include <vector>

namespace usv_fusion::sim {

/// No usable GPS in [t_start_s, t_end_s) (fix time): either silence (no GGA/RMC at all) or,
/// with send_no_fix, a no-fix GGA (quality 0, empty position) and a void RMC (status V).
struct GpsOutage {
  double t_start_s = 0.0;
  double t_end_s = 0.0;
  bool send_no_fix = false;
};

/// The first GPS fix at or after t_s is offset by offset_m towards bearing_deg (CW from North).
struct GpsJump {
  double t_s = 0.0;
  double offset_m = 60.0;
  double bearing_deg = 45.0;
};

/// The first compass reading at or after t_s is offset by offset_deg.
struct CompassJump {
  double t_s = 0.0;
  double offset_deg = 45.0;
};

struct FaultConfig {
  std::vector<GpsOutage> gps_outages;
  std::vector<GpsJump> gps_jumps;
  std::vector<CompassJump> compass_jumps;
  bool empty() const { return gps_outages.empty() && gps_jumps.empty() && compass_jumps.empty(); }
};

/// The jumps-and-outage fault set: five GPS jumps of 60 m, five compass jumps of 45 deg, one 30 s GPS
/// outage (silent), spread over a run of duration_s (>= 300 s) so that none overlaps another:
///   GPS jumps at 12, 24, 36, 48, 60 % of the run, bearings 0, 72, 144, 216, 288 deg;
///   compass jumps at 18, 30, 42, 54, 66 %, alternately +45 and -45 deg;
///   the outage from 80 % of the run for 30 s.
/// Times are whole seconds, so they fall exactly on 1 Hz GPS epochs.
inline FaultConfig jumps_and_outage_faults(double duration_s) {
  if (!(duration_s >= 300.0)) throw std::invalid_argument("jumps_and_outage_faults: the run must last at least 300 s");
  FaultConfig f;
  for (int i = 0; i < 5; ++i) {
    f.gps_jumps.push_back({std::floor(duration_s * (0.12 + 0.12 * i)), 60.0, 72.0 * i});
    f.compass_jumps.push_back({std::floor(duration_s * (0.18 + 0.12 * i)), (i % 2 == 0) ? 45.0 : -45.0});
  }
  const double t0 = std::floor(duration_s * 0.80);
  f.gps_outages.push_back({t0, t0 + 30.0, false});
  return f;
}

}  // namespace usv_fusion::sim

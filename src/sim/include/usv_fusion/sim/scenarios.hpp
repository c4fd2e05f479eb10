#pragma once
// The paper's two scenarios (Section V, Figs. 6 and 10) in real coordinates, on water in the
// Solent, UK, and a survey pattern off the Isle of Wight. Waypoints were placed from
// chart knowledge to about +-200 m and are documented in docs/scenarios.md; they are for
// simulation only, not for navigation.
#include <string>
#include <vector>

#include "usv_fusion/core/geodesy.hpp"
#include "usv_fusion/sim/trajectory.hpp"

namespace usv_fusion::sim {

struct Scenario {
  std::string name;
  std::string description;
  std::vector<LatLon> waypoints;
  std::vector<std::string> waypoint_names;
  MotionConfig motion;
  Geodetic datum;  // ENU origin of the truth (the first waypoint, at the ellipsoid, h = 0)
};

/// Scenario 1: out of Southampton Water to East Cowes on one straight line at constant speed.
/// 5.4 km at 4 m/s (7.8 kn): about 22.5 min.
inline Scenario scenario1() {
  Scenario s;
  s.name = "scenario1";
  s.description = "Out of Southampton Water (off Calshot) to East Cowes: one straight leg, constant speed";
  s.waypoints = {{50.8150, -1.2700}, {50.7680, -1.2920}};
  s.waypoint_names = {"Southampton Water entrance, between Calshot and Hill Head",
                      "Cowes harbour approach, off East Cowes"};
  s.motion.cruise_speed_mps = 4.0;
  s.motion.initial_speed_mps = 4.0;
  s.motion.turn_rate_dps = 3.0;
  s.datum = {s.waypoints.front().lat_deg, s.waypoints.front().lon_deg, 0.0};
  return s;
}

/// Scenario 2: along the Solent's Isle of Wight coast, east from Cowes towards Spithead, with two
/// turns (21 deg to starboard off East Cowes, 55 deg to port off Wootton/Ryde).
/// 13.2 km at 6 m/s (11.7 kn): about 37 min.
inline Scenario scenario2() {
  Scenario s;
  s.name = "scenario2";
  s.description = "Along the Solent coast from Cowes towards Spithead with two turns, constant speed";
  s.waypoints = {{50.7720, -1.2950}, {50.7700, -1.2650}, {50.7470, -1.1950}, {50.7700, -1.1250}};
  s.waypoint_names = {"off Cowes harbour entrance", "off Old Castle Point, East Cowes",
                      "off Wootton Creek / Ryde Middle", "off Gilkicker Point, Spithead"};
  s.motion.cruise_speed_mps = 6.0;
  s.motion.initial_speed_mps = 6.0;
  s.motion.turn_rate_dps = 3.0;
  s.datum = {s.waypoints.front().lat_deg, s.waypoints.front().lon_deg, 0.0};
  return s;
}

inline std::vector<Scenario> paper_scenarios() { return {scenario1(), scenario2()}; }

/// Survey: a 30-minute lawn-mower pattern in Sandown Bay, off the Isle of Wight's east
/// coast, on open water 1.4-2.5 km from the shore. Six north-south lines of 850 m, 0.00141 deg of
/// longitude (99.7 m) apart, run alternately north and south at 3 m/s (5.8 kn), joined by two
/// 90-degree turns at 4 deg/s (radius 43 m, lateral acceleration 0.21 m/s^2).
/// 1804.5 s (30.1 min). Placed from chart knowledge, for simulation only.
inline Scenario survey() {
  Scenario s;
  s.name = "survey";
  s.description = "Lawn-mower survey in Sandown Bay, Isle of Wight: six 850 m N-S lines 100 m apart at 3 m/s";
  s.waypoints.clear();
  for (int i = 0; i < 6; ++i) {
    const double lon = -1.13500 + 0.00141 * i;
    const bool north = i % 2 == 0;
    s.waypoints.push_back({north ? 50.64000 : 50.64764, lon});
    s.waypoints.push_back({north ? 50.64764 : 50.64000, lon});
    const std::string line = "line " + std::to_string(i + 1);
    s.waypoint_names.push_back(line + (north ? " start (south end)" : " start (north end)"));
    s.waypoint_names.push_back(line + (north ? " end (north end)" : " end (south end)"));
  }
  s.motion.cruise_speed_mps = 3.0;
  s.motion.initial_speed_mps = 3.0;
  s.motion.turn_rate_dps = 4.0;
  s.datum = {s.waypoints.front().lat_deg, s.waypoints.front().lon_deg, 0.0};
  return s;
}

/// The paper's two scenarios and the survey.
inline std::vector<Scenario> all_scenarios() { return {scenario1(), scenario2(), survey()}; }

/// The scenario's truth trajectory on its datum's tangent plane.
inline Trajectory make_trajectory(const Scenario& s) {
  return Trajectory(LocalTangentPlane(s.datum.lat_deg, s.datum.lon_deg, s.datum.h_m), s.waypoints, s.motion);
}

}  // namespace usv_fusion::sim

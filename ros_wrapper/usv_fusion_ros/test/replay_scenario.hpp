#pragma once
// The rostest's world: a short run in the Solent off Cowes (three legs, a 45 deg and a 115 deg turn
// to starboard, about 4.5 minutes at 5 m/s) from the library's simulator, with its sensor log
// (GGA + RMC at 1 Hz, HDG at 10 Hz, VNYMR at 100 Hz) decoded by the library's own SampleDecoder.
// The test node turns these samples into the ROS messages a driver would publish.
#include <string>
#include <vector>

#include <usv_fusion/nmea/decoder.hpp>
#include <usv_fusion/sim/scenarios.hpp>
#include <usv_fusion/sim/simulator.hpp>

namespace usv_fusion_ros::test {

inline usv_fusion::sim::Scenario replay_scenario() {
  usv_fusion::sim::Scenario s;
  s.name = "cowes_three_legs";
  s.description = "Off Cowes: 450 m East, 400 m South-East, 450 m West-South-West at 5 m/s";
  s.waypoints = {{50.7720, -1.2950}, {50.7720, -1.2886}, {50.76946, -1.28458}, {50.76808, -1.29058}};
  s.waypoint_names = {"off Cowes", "off East Cowes", "Old Castle Point", "back west"};
  s.motion.cruise_speed_mps = 5.0;
  s.motion.initial_speed_mps = 5.0;
  s.motion.turn_rate_dps = 3.0;
  s.datum = {s.waypoints.front().lat_deg, s.waypoints.front().lon_deg, 0.0};
  return s;
}

inline usv_fusion::sim::SimConfig replay_sim_config() {
  usv_fusion::sim::SimConfig c;
  c.imu.rate_hz = 100.0;
  c.gps.latency_s = 0.005;  // fixes arrive between IMU samples, so no two messages share a stamp
  return c;
}

/// One log line with the samples the library decodes from it.
struct ReplayRecord {
  double t = 0.0;
  std::string source;
  std::string sentence;
  std::vector<usv_fusion::SensorSample> samples;
};

inline std::vector<ReplayRecord> replay_records(const usv_fusion::sim::Simulator& sim) {
  std::vector<ReplayRecord> out;
  usv_fusion::nmea::SampleDecoder decoder;
  sim.run([](const usv_fusion::sim::TruthSample&) {},
          [&](double t, const char* source, std::string_view sentence) {
            ReplayRecord r;
            r.t = t;
            r.source = source;
            r.sentence = std::string(sentence);
            const auto d = decoder.decode(sentence, t);
            for (int i = 0; i < d.count; ++i) r.samples.push_back(d.samples[static_cast<std::size_t>(i)]);
            out.push_back(std::move(r));
          });
  return out;
}

}  // namespace usv_fusion_ros::test

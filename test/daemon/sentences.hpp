#pragma once
// Sentences and logs for the daemon's tests, from the library's own writers and simulator.
#include <fstream>
#include <string>
#include <vector>

#include "usv_fusion/nmea/sentence_writer.hpp"
#include "usv_fusion/replay/log.hpp"
#include "usv_fusion/sim/scenarios.hpp"
#include "usv_fusion/sim/simulator.hpp"

namespace daemon_test {

/// A valid GGA whose UTC is 10:00:00 + i seconds.
inline std::string gga(int i) {
  usv_fusion::nmea::SentenceWriter w;
  usv_fusion::nmea::GgaData d;
  d.utc_s = 36000.0 + i;
  d.lat_deg = 50.8;
  d.lon_deg = -1.27;
  d.num_sats = 9;
  return std::string(usv_fusion::nmea::write_gga(w, d));
}

/// A valid HDT with heading i mod 360 (and a tenth).
inline std::string hdt(int i) {
  usv_fusion::nmea::SentenceWriter w;
  usv_fusion::nmea::HdtData d;
  d.heading_true_deg = (i % 360) + 0.1 * (i % 10);
  return std::string(usv_fusion::nmea::write_hdt(w, d));
}

/// The first `seconds` of scenario 1 (seed 3) as records, in receive-time order.
inline std::vector<usv_fusion::sim::LogRecord> scenario_records(double seconds, std::uint64_t seed = 3) {
  usv_fusion::sim::SimConfig cfg;
  cfg.truth_lat_lon = false;
  usv_fusion::sim::Simulator s(usv_fusion::sim::scenario1(), cfg, seed);
  std::vector<usv_fusion::sim::LogRecord> out;
  s.run([](const usv_fusion::sim::TruthSample&) {}, [&](double t, const char* src, std::string_view line) {
    if (t < seconds) out.push_back({t, src, std::string(line)});
  });
  return out;
}

/// Writes records as a timestamped log.
inline void write_log(const std::string& path, const std::vector<usv_fusion::sim::LogRecord>& recs) {
  std::ofstream out(path, std::ios::binary);
  usv_fusion::LogWriter w(out);
  for (const auto& r : recs) w.write(r.t, r.source, r.sentence);
}

}  // namespace daemon_test

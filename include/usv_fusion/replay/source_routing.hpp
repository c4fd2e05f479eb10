#pragma once
// The source token of a sentence logged without one (raw NMEA, "<stamp> <sentence>"), from its
// type and talker: position, velocity and satellite sentences are "gps", headings and rates of
// turn "compass", VectorNav ("$VN...") "imu", anything else "other" (not checked against its
// samples). The token names the sensor in the replay's checks only; the sentence decides what
// is fused.
#include <array>
#include <string_view>

#include "usv_fusion/nmea/sentence.hpp"

namespace usv_fusion {

struct SourceRoute {
  std::string_view type;    // sentence type ("GGA"), or talker ("VN") when by_talker
  std::string_view source;  // the token
  bool by_talker = false;
};

/// The default routing table: the first row that matches.
inline constexpr std::array<SourceRoute, 19> kDefaultSourceRoutes{{
    {"VN", "imu", true},       {"GGA", "gps"}, {"RMC", "gps"}, {"GLL", "gps"}, {"VTG", "gps"},
    {"GST", "gps"},            {"GSA", "gps"}, {"GSV", "gps"}, {"GNS", "gps"}, {"ZDA", "gps"},
    {"GBS", "gps"},            {"GRS", "gps"}, {"DTM", "gps"}, {"HDT", "compass"},
    {"HDG", "compass"},        {"HDM", "compass"}, {"THS", "compass"}, {"ROT", "compass"},
    {"VHW", "compass"},
}};

/// The source token of a sentence ("other" when no row matches or the address is malformed).
inline std::string_view routed_source(std::string_view sentence) {
  nmea::Sentence s;
  if (!nmea::peek_address(sentence, s)) return "other";
  for (const SourceRoute& r : kDefaultSourceRoutes)
    if ((r.by_talker ? s.talker : s.type) == r.type) return r.source;
  return "other";
}

}  // namespace usv_fusion

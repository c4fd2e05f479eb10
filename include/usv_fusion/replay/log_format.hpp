#pragma once
// The formats of a sensor log (docs/logs.md):
//   usv      <t> <source> <sentence>: receive times on one monotonic base (the project's own logs);
//   nmea     raw sentences, no times: times from the sentences' UTC (replay/nmea_timer.hpp);
//   stamped  <stamp> <sentence> or <stamp> <source> <sentence>: an ISO-8601 UTC time or a Unix
//            time (replay/time_stamp.hpp), the source from the sentence when absent;
//   automatic: the first line that is not a comment or blank decides.
#include <cstdint>
#include <optional>
#include <string_view>

#include "usv_fusion/replay/time_stamp.hpp"

namespace usv_fusion {

enum class LogFormat : std::uint8_t { automatic, usv, nmea, stamped };

constexpr const char* to_string(LogFormat f) {
  switch (f) {
    case LogFormat::automatic: return "auto";
    case LogFormat::usv: return "usv";
    case LogFormat::nmea: return "nmea";
    case LogFormat::stamped: return "stamped";
  }
  return "unknown";
}

/// "auto", "usv", "nmea" or "stamped".
constexpr std::optional<LogFormat> parse_log_format(std::string_view s) {
  for (LogFormat f : {LogFormat::automatic, LogFormat::usv, LogFormat::nmea, LogFormat::stamped})
    if (s == to_string(f)) return f;
  return std::nullopt;
}

/// The format a line (not blank, not a comment, leading blanks removed) is written in; nullopt
/// when it is none of them (stray text: the next line decides).
inline std::optional<LogFormat> detect_log_format(std::string_view line) {
  if (line.empty()) return std::nullopt;
  if (line[0] == '$' || line[0] == '!') return LogFormat::nmea;
  const std::size_t end = line.find_first_of(" \t");
  if (end == std::string_view::npos) return std::nullopt;
  const std::string_view first = line.substr(0, end);
  if (parse_iso8601(first)) return LogFormat::stamped;
  double t = 0.0;
  if (!nmea::parse_decimal(first, t)) return std::nullopt;
  const std::size_t next = line.find_first_not_of(" \t", end);
  if (next == std::string_view::npos) return std::nullopt;
  return (line[next] == '$' || line[next] == '!') ? LogFormat::stamped : LogFormat::usv;
}

}  // namespace usv_fusion

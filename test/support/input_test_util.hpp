#pragma once
// Helpers for the input-layer tests: sentences with a correct checksum, readable error names
// in GoogleTest messages.
#include <ostream>
#include <string>

#include <usv_fusion/replay/log.hpp>
#include <usv_fusion/nmea/checksum.hpp>
#include <usv_fusion/nmea/error.hpp>

namespace usv_fusion::nmea {
// GoogleTest prints the token ("bad_coordinate") instead of a byte.
inline void PrintTo(Error e, std::ostream* os) { *os << to_string(e); }
}  // namespace usv_fusion::nmea

namespace usv_fusion {
inline void PrintTo(LogError e, std::ostream* os) { *os << to_string(e); }
}  // namespace usv_fusion

namespace usv_fusion::test {
/// start + body + "*hh" with the correct checksum.
inline std::string with_cs(const std::string& body, char start = '$') {
  const unsigned c = nmea::checksum(body);
  return std::string(1, start) + body + "*" + nmea::hex_digit_upper(c >> 4) + nmea::hex_digit_upper(c);
}
}  // namespace usv_fusion::test

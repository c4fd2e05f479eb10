#pragma once
// Why an NMEA sentence was rejected: one named reason per failure class, so that every rejected byte is counted by why.
#include <cstddef>
#include <cstdint>

namespace usv_fusion::nmea {

enum class Error : std::uint8_t {
  none = 0,
  framing,              // does not start with '$' or '!', or nothing after the start character
  too_long,             // longer than kMaxSentenceLength (sentence.hpp)
  non_printable,        // a byte outside 0x20..0x7E inside the sentence
  cut_off,              // a '$' or '!' inside the sentence: it was cut off by the next one
  no_checksum,          // no '*' (accepted with DecodeOptions::lenient_checksum)
  empty_checksum,       // '*' with nothing after it
  short_checksum,       // one hex digit after '*'
  long_checksum,        // three or more characters after '*'
  bad_checksum_format,  // two characters after '*', not both hex digits
  checksum,             // well-formed checksum that does not match the XOR of the body
  bad_address,          // talker/type field malformed (e.g. "$GP,", lower case, too short)
  too_many_fields,      // more fields than kMaxFields
  missing_field,        // a field the sentence type requires is absent or empty
  bad_field,            // a required field present but not parseable / out of range (fields.hpp)
  bad_coordinate,       // latitude/longitude not a position on Earth (minutes >= 60, > 90 / 180
                        // degrees, e.g. "8960.0000,N" sent before a fix) or its N/S/E/W malformed
  unsupported,          // valid framing and checksum, but a type this library does not decode
  count_                // number of values (not an error)
};

inline constexpr std::size_t kNumErrors = static_cast<std::size_t>(Error::count_);

/// Short reason token, as printed by nmea_dump ("checksum", "no_checksum", ...).
constexpr const char* to_string(Error e) {
  switch (e) {
    case Error::none: return "none";
    case Error::framing: return "framing";
    case Error::too_long: return "too_long";
    case Error::non_printable: return "non_printable";
    case Error::cut_off: return "cut_off";
    case Error::no_checksum: return "no_checksum";
    case Error::empty_checksum: return "empty_checksum";
    case Error::short_checksum: return "short_checksum";
    case Error::long_checksum: return "long_checksum";
    case Error::bad_checksum_format: return "bad_checksum_format";
    case Error::checksum: return "checksum";
    case Error::bad_address: return "bad_address";
    case Error::too_many_fields: return "too_many_fields";
    case Error::missing_field: return "missing_field";
    case Error::bad_field: return "bad_field";
    case Error::bad_coordinate: return "bad_coordinate";
    case Error::unsupported: return "unsupported";
    case Error::count_: break;
  }
  return "unknown";
}

}  // namespace usv_fusion::nmea

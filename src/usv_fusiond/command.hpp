#pragma once
// The control protocol's command line parser (no I/O, no allocation): one ASCII command per line,
//   AUTH <token> | START | STOP | STATUS | GET | STREAM nmea|json|off [HZ] | QUIT
// HZ is a plain decimal from kMinStreamHz to kMaxStreamHz; without it, every state.
// Words are separated by blanks; the command word and the stream format are case-insensitive.
// Every failure has a reason token, sent back as "ERR <reason>".
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "usv_fusiond/parse_util.hpp"

namespace usv_fusiond {

enum class Verb : std::uint8_t { auth, start, stop, status, get, stream, quit };
enum class StreamFormat : std::uint8_t { off = 0, nmea = 1, json = 2 };

inline const char* to_string(StreamFormat f) {
  switch (f) {
    case StreamFormat::off: return "off";
    case StreamFormat::nmea: return "nmea";
    case StreamFormat::json: return "json";
  }
  return "?";
}

enum class CommandError : std::uint8_t {
  none = 0,
  empty,               // a blank line: not a command (no reply)
  non_ascii,           // a byte outside printable ASCII (blanks allowed)
  unknown_command,
  missing_argument,
  too_many_arguments,
  bad_argument,
};

inline const char* to_string(CommandError e) {
  switch (e) {
    case CommandError::none: return "none";
    case CommandError::empty: return "empty";
    case CommandError::non_ascii: return "non_ascii";
    case CommandError::unknown_command: return "unknown_command";
    case CommandError::missing_argument: return "missing_argument";
    case CommandError::too_many_arguments: return "too_many_arguments";
    case CommandError::bad_argument: return "bad_argument";
  }
  return "unknown";
}

struct Command {
  Verb verb = Verb::status;
  std::string_view token;                 // AUTH (a view into the line)
  StreamFormat format = StreamFormat::off;  // STREAM
  double hz = 0.0;                        // STREAM: 0 = every state the daemon produces
};

// A stream's rate range. The subscription word carries the rate in mHz, and 0 there means "every
// state", so nothing below one mHz may be accepted.
inline constexpr double kMinStreamHz = 0.001;
inline constexpr double kMaxStreamHz = 1000.0;
inline bool valid_stream_hz(double hz) { return hz >= kMinStreamHz && hz <= kMaxStreamHz; }
inline constexpr std::size_t kMaxWords = 3;

/// Parses one line (without its line ending; a trailing CR is tolerated).
inline CommandError parse_command(std::string_view line, Command& out) {
  out = Command{};
  while (!line.empty() && (line.back() == '\r' || line.back() == '\n')) line.remove_suffix(1);
  for (char c : line) {
    const auto u = static_cast<unsigned char>(c);
    if (!(u == '\t' || (u >= 0x20 && u <= 0x7E))) return CommandError::non_ascii;
  }
  std::string_view words[kMaxWords + 1];
  std::size_t n = 0;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && is_space(line[i])) ++i;
    if (i == line.size()) break;
    std::size_t j = i;
    while (j < line.size() && !is_space(line[j])) ++j;
    if (n == kMaxWords) return CommandError::too_many_arguments;
    words[n++] = line.substr(i, j - i);
    i = j;
  }
  if (n == 0) return CommandError::empty;
  const std::string_view v = words[0];
  auto no_args = [&](Verb verb) {
    if (n > 1) return CommandError::too_many_arguments;
    out.verb = verb;
    return CommandError::none;
  };
  if (iequals(v, "START")) return no_args(Verb::start);
  if (iequals(v, "STOP")) return no_args(Verb::stop);
  if (iequals(v, "STATUS")) return no_args(Verb::status);
  if (iequals(v, "GET")) return no_args(Verb::get);
  if (iequals(v, "QUIT")) return no_args(Verb::quit);
  if (iequals(v, "AUTH")) {
    if (n < 2) return CommandError::missing_argument;
    if (n > 2) return CommandError::too_many_arguments;
    out.verb = Verb::auth;
    out.token = words[1];
    return CommandError::none;
  }
  if (iequals(v, "STREAM")) {
    if (n < 2) return CommandError::missing_argument;
    out.verb = Verb::stream;
    if (iequals(words[1], "nmea")) out.format = StreamFormat::nmea;
    else if (iequals(words[1], "json")) out.format = StreamFormat::json;
    else if (iequals(words[1], "off")) out.format = StreamFormat::off;
    else return CommandError::bad_argument;
    if (n == 3) {
      if (out.format == StreamFormat::off) return CommandError::too_many_arguments;
      double hz = 0.0;
      if (!parse_positive_decimal(words[2], hz) || !valid_stream_hz(hz)) return CommandError::bad_argument;
      out.hz = hz;
    }
    return CommandError::none;
  }
  return CommandError::unknown_command;
}

}  // namespace usv_fusiond

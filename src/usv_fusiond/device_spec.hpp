#pragma once
// The device argument of --gps/--compass/--imu (no I/O):
//   PATH[@BAUD]        serial device or pseudo-terminal, raw 8N1 at BAUD (default per sensor)
//   tcp:HOST:PORT      NMEA over TCP: a client of a gpsd-style or multiplexer feed
//   log:PATH[@Nx]      a timestamped log (log.hpp), this sensor's lines, at N times real time
// A '@' in a path that is not followed by a baud rate (or Nx for a log) belongs to the path.
#include <cstdint>
#include <string>
#include <string_view>

#include "usv_fusiond/endpoint.hpp"
#include "usv_fusiond/parse_util.hpp"

namespace usv_fusiond {

enum class SourceKind { serial, tcp, log };

inline const char* to_string(SourceKind k) {
  switch (k) {
    case SourceKind::serial: return "serial";
    case SourceKind::tcp: return "tcp";
    case SourceKind::log: return "log";
  }
  return "?";
}

struct DeviceSpec {
  SourceKind kind = SourceKind::serial;
  std::string path;       // serial/pty device or log file
  unsigned baud = 0;      // serial
  Endpoint endpoint;      // tcp
  double speed = 1.0;     // log: 1 = real time
  std::string text;       // as given
};

/// The rates termios can set (POSIX plus the Linux extensions).
inline bool is_standard_baud(std::uint64_t b) {
  static constexpr std::uint64_t k[] = {50,     75,     110,    134,    150,    200,    300,    600,
                                        1200,   1800,   2400,   4800,   9600,   19200,  38400,  57600,
                                        115200, 230400, 460800, 500000, 576000, 921600, 1000000, 1152000,
                                        1500000, 2000000, 2500000, 3000000, 3500000, 4000000};
  for (auto v : k)
    if (v == b) return true;
  return false;
}

inline constexpr double kMaxLogSpeed = 10000.0;

/// Parses a device argument; default_baud applies to a serial path given without @BAUD.
inline bool parse_device_spec(std::string_view text, unsigned default_baud, DeviceSpec& out, std::string& error) {
  error.clear();
  out = DeviceSpec{};
  out.text = std::string(text);
  if (text.empty()) return error = "empty device", false;
  if (text.substr(0, 4) == "tcp:") {
    out.kind = SourceKind::tcp;
    std::string e;
    if (!parse_endpoint(text.substr(4), out.endpoint, e, false)) return error = "tcp:HOST:PORT: " + e, false;
    return true;
  }
  if (text.substr(0, 4) == "log:") {
    out.kind = SourceKind::log;
    std::string_view path = text.substr(4);
    const auto at = path.rfind('@');
    if (at != std::string_view::npos && at + 2 <= path.size() && (path.back() == 'x' || path.back() == 'X')) {
      double speed = 0.0;
      if (!parse_positive_decimal(path.substr(at + 1, path.size() - at - 2), speed) || speed > kMaxLogSpeed)
        return error = "log:PATH@Nx: N must be a number above 0 and at most 10000", false;
      out.speed = speed;
      path = path.substr(0, at);
    }
    if (path.empty()) return error = "log: needs a file", false;
    out.path = std::string(path);
    return true;
  }
  out.kind = SourceKind::serial;
  std::string_view path = text;
  out.baud = default_baud;
  const auto at = path.rfind('@');
  if (at != std::string_view::npos) {
    const std::string_view b = path.substr(at + 1);
    bool digits = !b.empty();
    for (char c : b) digits = digits && c >= '0' && c <= '9';
    if (digits) {
      std::uint64_t baud = 0;
      if (!parse_unsigned(b, 4000000, baud) || !is_standard_baud(baud))
        return error = "unsupported baud rate '" + std::string(b) + "' (use a standard rate such as 4800, 9600, 38400, 115200)", false;
      out.baud = static_cast<unsigned>(baud);
      path = path.substr(0, at);
    }
  }
  if (path.empty()) return error = "empty device path", false;
  for (char c : path)
    if (static_cast<unsigned char>(c) < 0x20) return error = "control character in device path", false;
  out.path = std::string(path);
  return true;
}

}  // namespace usv_fusiond

#pragma once
// HOST:PORT for --listen and for NMEA-over-TCP sources: "127.0.0.1:7000", "boat.local:10110",
// "[::1]:7000", "0.0.0.0:0" (port 0: the system picks one). No I/O: resolution and the
// loopback check of resolved names happen in the daemon.
#include <cstdint>
#include <string>
#include <string_view>

#include "usv_fusiond/parse_util.hpp"

namespace usv_fusiond {

struct Endpoint {
  std::string host;  // without the brackets of an IPv6 literal
  std::uint16_t port = 0;
};

inline bool valid_host_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' || c == '-' ||
         c == '_';
}

/// Parses HOST:PORT. On failure returns false with a reason in `error`.
inline bool parse_endpoint(std::string_view text, Endpoint& out, std::string& error, bool allow_port_zero = true) {
  error.clear();
  std::string_view host, port;
  if (!text.empty() && text.front() == '[') {
    const auto close = text.find(']');
    if (close == std::string_view::npos) return error = "missing ']' after an IPv6 address", false;
    host = text.substr(1, close - 1);
    if (close + 1 >= text.size() || text[close + 1] != ':') return error = "expected ':PORT' after ']'", false;
    port = text.substr(close + 2);
    if (host.empty()) return error = "empty IPv6 address", false;
    for (char c : host) {
      const bool hex = (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f') || (c >= 'A' && c <= 'F');
      if (!hex && c != ':' && c != '.') return error = "invalid character in IPv6 address", false;
    }
  } else {
    const auto colon = text.rfind(':');
    if (colon == std::string_view::npos) return error = "expected HOST:PORT", false;
    host = text.substr(0, colon);
    port = text.substr(colon + 1);
    if (host.empty()) return error = "empty host", false;
    if (host.size() > 253) return error = "host name too long", false;
    for (char c : host)
      if (!valid_host_char(c)) return error = "invalid character in host (IPv6 needs [brackets])", false;
  }
  std::uint64_t p = 0;
  if (!parse_unsigned(port, 65535, p)) return error = "port must be a number from 0 to 65535", false;
  if (p == 0 && !allow_port_zero) return error = "port 0 is not allowed here", false;
  out.host = std::string(host);
  out.port = static_cast<std::uint16_t>(p);
  return true;
}

/// Loopback by its text alone: "localhost", 127.0.0.0/8, ::1. (The daemon also resolves
/// other names and checks every address.)
inline bool is_loopback_literal(std::string_view host) {
  if (iequals(host, "localhost") || host == "::1" || host == "0:0:0:0:0:0:0:1") return true;
  if (host.size() > 4 && host.substr(0, 4) == "127.") {
    int dots = 0;
    for (char c : host) {
      if (c == '.') ++dots;
      else if (c < '0' || c > '9') return false;
    }
    return dots == 3;
  }
  return false;
}

}  // namespace usv_fusiond

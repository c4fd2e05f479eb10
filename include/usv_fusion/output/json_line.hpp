#pragma once
// NavState -> one JSON object on one line (the daemon's stream and GET reply; any front end
// that wants JSON lines). The fields are fuse_log's CSV columns (output/csv.hpp), under the same
// names and with the same decimals, then the flags as a number and as named booleans:
//   {"t":..,"lat":..,"lon":..,"east":..,"north":..,"ve":..,"vn":..,"heading_deg":..,
//    "std_east":..,"std_north":..,"std_heading_deg":..,"std_ve":..,"std_vn":..,"flags":N,
//    "initialised":b,"gps_aided":b,"compass_aided":b,"imu_ok":b,"dead_reckoning":b,"fault":b,"stale":b}
// Before initialisation the navigation fields are null (never a silent zero); so is any value
// that is not finite. A stale state (kNavStale) carries the last state's values, as the CSV
// does, with "stale":true. Written into a fixed buffer: no allocation.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstring>
#include <string_view>

#include "usv_fusion/core/nav_state.hpp"

namespace usv_fusion::output {

class NavJsonWriter {
 public:
  static constexpr std::size_t kCapacity = 768;

  /// The object for s, without a line ending.
  std::string_view write(const NavState& s) {
    len_ = 0;
    put("{");
    number("t", s.t, 3, true);
    const bool v = (s.flags & kNavInitialised) != 0;
    number("lat", s.lat_deg, 9, v);
    number("lon", s.lon_deg, 9, v);
    number("east", s.east_m, 3, v);
    number("north", s.north_m, 3, v);
    number("ve", s.ve_mps, 4, v);
    number("vn", s.vn_mps, 4, v);
    number("heading_deg", s.heading_deg, 3, v);
    number("std_east", s.std_east_m, 3, v);
    number("std_north", s.std_north_m, 3, v);
    number("std_heading_deg", s.std_heading_deg, 3, v);
    number("std_ve", s.std_ve_mps, 4, v);
    number("std_vn", s.std_vn_mps, 4, v);
    char buf[32];
    const int n = std::snprintf(buf, sizeof buf, "\"flags\":%u", static_cast<unsigned>(s.flags));
    put(",");
    put(std::string_view(buf, static_cast<std::size_t>(n)));
    boolean("initialised", s.flags & kNavInitialised);
    boolean("gps_aided", s.flags & kNavGpsAided);
    boolean("compass_aided", s.flags & kNavCompassAided);
    boolean("imu_ok", s.flags & kNavImuOk);
    boolean("dead_reckoning", s.flags & kNavDeadReckoning);
    boolean("fault", s.flags & kNavFault);
    boolean("stale", s.flags & kNavStale);
    put("}");
    return std::string_view(buf_.data(), len_);
  }

 private:
  void put(std::string_view s) {
    const std::size_t n = std::min(s.size(), buf_.size() - len_);
    std::memcpy(buf_.data() + len_, s.data(), n);
    len_ += n;
  }
  void key(const char* k) {
    if (len_ > 1) put(",");
    put("\"");
    put(k);
    put("\":");
  }
  void number(const char* k, double v, int decimals, bool present) {
    key(k);
    if (!present || !std::isfinite(v)) {
      put("null");
      return;
    }
    char buf[48];
    const int n = std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
    put(std::string_view(buf, n > 0 ? static_cast<std::size_t>(n) : 0));
  }
  void boolean(const char* k, std::uint32_t bit) {
    key(k);
    put(bit ? "true" : "false");
  }

  std::array<char, kCapacity> buf_{};
  std::size_t len_ = 0;
};

}  // namespace usv_fusion::output

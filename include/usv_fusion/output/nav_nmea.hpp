#pragma once
// NavState -> fused NMEA 0183 sentences for chart plotters and autopilots (OpenCPN reads NMEA
// over TCP): $INGGA (position, fix quality), $INRMC (position, speed and course over ground),
// $INHDT (true heading) and $INVTG (course and speed), each with its checksum.
//
// The state's time is the receive time base (monotonic seconds); the sentences carry UTC, which
// the caller supplies (the daemon maps its monotonic clock onto the system clock). Composition
// goes into fixed buffers: no allocation, no iostreams.
#include <array>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <string_view>

#include "usv_fusion/core/angles.hpp"
#include "usv_fusion/core/nav_state.hpp"
#include "usv_fusion/nmea/sentence_writer.hpp"

namespace usv_fusion::output {

/// UTC as NMEA writes it: seconds of the day and the civil date.
struct UtcTime {
  double seconds_of_day = 0.0;
  int day = 1, month = 1, year = 1970;
};

/// UTC from seconds since the Unix epoch (proleptic Gregorian calendar, no leap seconds, as
/// POSIX time is).
inline UtcTime utc_from_unix(double unix_s) {
  UtcTime u;
  if (!std::isfinite(unix_s) || unix_s < 0.0) return u;
  const double days_f = std::floor(unix_s / 86400.0);
  u.seconds_of_day = unix_s - days_f * 86400.0;
  // Days since 1970-01-01 -> civil date, counting in 400-year eras that start on 1 March.
  long z = static_cast<long>(days_f) + 719468;  // days since 0000-03-01
  const long era = z / 146097;
  const long doe = z - era * 146097;                                    // [0, 146096]
  const long yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;  // [0, 399]
  const long doy = doe - (365 * yoe + yoe / 4 - yoe / 100);             // [0, 365], from 1 March
  const long mp = (5 * doy + 2) / 153;                                  // [0, 11], March = 0
  u.day = static_cast<int>(doy - (153 * mp + 2) / 5 + 1);
  u.month = static_cast<int>(mp < 10 ? mp + 3 : mp - 9);
  u.year = static_cast<int>(yoe + era * 400 + (u.month <= 2 ? 1 : 0));
  return u;
}

/// GGA fix quality of a fused state: 1 while GPS-aided, 6 (estimated) when dead reckoning,
/// 0 when the state is not valid (before initialisation, or stale: NavState::valid()).
inline int nav_fix_quality(const NavState& s) {
  if (!s.valid()) return 0;
  return (s.flags & kNavGpsAided) ? 1 : 6;
}

/// FAA mode letter (NMEA 2.3) of a fused state: A aided, E estimated (dead reckoning), N not valid.
inline char nav_faa_mode(const NavState& s) {
  if (!s.valid()) return 'N';
  return (s.flags & kNavGpsAided) ? 'A' : 'E';
}

/// Course over ground from the ENU velocity, degrees clockwise from true North, [0, 360).
inline double nav_course_deg(const NavState& s) { return wrap_360(rad2deg(std::atan2(s.ve_mps, s.vn_mps))); }
inline double nav_speed_mps(const NavState& s) { return std::hypot(s.ve_mps, s.vn_mps); }

struct NavNmeaOptions {
  std::string_view talker = "IN";  // integrated navigation
  int minute_decimals = 5;         // ddmm.mmmmm: 1.9 cm in latitude
};

namespace detail {
/// An angle rounded to `decimals` and wrapped, so that 359.96 with one decimal prints 0.0, not 360.0.
inline double round_wrap_360(double deg, int decimals) {
  const double scale = std::pow(10.0, decimals);
  double r = std::round(wrap_360(deg) * scale) / scale;
  if (r >= 360.0) r -= 360.0;
  return r;
}
inline std::string_view address(char (&buf)[6], std::string_view talker, const char* type) {
  buf[0] = !talker.empty() ? talker[0] : 'I';
  buf[1] = talker.size() > 1 ? talker[1] : 'N';
  buf[2] = type[0];
  buf[3] = type[1];
  buf[4] = type[2];
  buf[5] = 0;
  return std::string_view(buf, 5);
}
}  // namespace detail

/// $INGGA,utc,lat,N,lon,E,quality,,,,,,,, : satellites, HDOP and altitude are not known to the
/// fusion and are left empty. A state that is not valid: quality 0 and empty position.
inline std::string_view write_nav_gga(nmea::SentenceWriter& w, const NavState& s, const UtcTime& utc,
                                      const NavNmeaOptions& o = {}) {
  char addr[6];
  w.begin(detail::address(addr, o.talker, "GGA")).utc_time(utc.seconds_of_day, 2);
  if (s.valid()) w.latitude(s.lat_deg, o.minute_decimals).longitude(s.lon_deg, o.minute_decimals);
  else w.empty(4);
  return w.integer(nav_fix_quality(s)).empty(8).finish();
}

/// $INRMC,utc,status,lat,N,lon,E,sog_kn,cog,ddmmyy,,,mode : status A (mode A or E) for a valid
/// state, V (mode N) otherwise. The magnetic variation is left empty.
inline std::string_view write_nav_rmc(nmea::SentenceWriter& w, const NavState& s, const UtcTime& utc,
                                      const NavNmeaOptions& o = {}) {
  char addr[6];
  w.begin(detail::address(addr, o.talker, "RMC")).utc_time(utc.seconds_of_day, 2).character(s.valid() ? 'A' : 'V');
  if (s.valid()) {
    w.latitude(s.lat_deg, o.minute_decimals).longitude(s.lon_deg, o.minute_decimals)
        .fixed(nav_speed_mps(s) * nmea::kKnotsPerMps, 3).fixed(detail::round_wrap_360(nav_course_deg(s), 2), 2);
  } else {
    w.empty(6);
  }
  return w.date(utc.day, utc.month, utc.year).empty(2).character(nav_faa_mode(s)).finish();
}

/// $INHDT,heading,T : the fused true heading; the heading field is empty for a state that is not valid.
inline std::string_view write_nav_hdt(nmea::SentenceWriter& w, const NavState& s, const NavNmeaOptions& o = {}) {
  if (!s.valid()) {
    char addr[6];
    return w.begin(detail::address(addr, o.talker, "HDT")).empty().character('T').finish();
  }
  nmea::HdtData d;
  d.talker = o.talker;
  d.heading_true_deg = detail::round_wrap_360(s.heading_deg, 1);
  return nmea::write_hdt(w, d);
}

/// $INVTG,cog,T,,M,sog_kn,N,sog_kmh,K,mode : empty course and speed for a state that is not valid.
inline std::string_view write_nav_vtg(nmea::SentenceWriter& w, const NavState& s, const NavNmeaOptions& o = {}) {
  if (!s.valid()) {
    char addr[6];
    return w.begin(detail::address(addr, o.talker, "VTG")).empty().character('T').empty().character('M')
        .empty().character('N').empty().character('K').character('N').finish();
  }
  nmea::VtgData d;
  d.talker = o.talker;
  d.cog_true_deg = detail::round_wrap_360(nav_course_deg(s), 2);
  d.sog_mps = nav_speed_mps(s);
  d.mode = nav_faa_mode(s);
  return nmea::write_vtg(w, d);
}

/// The four sentences of one state, each ended by CR LF, in one fixed buffer:
/// GGA, RMC, HDT, VTG. compose() returns the whole block, or an empty view if any sentence
/// could not be written (a non-finite value: never a silently wrong number).
class NavNmeaComposer {
 public:
  static constexpr std::size_t kCapacity = 4 * nmea::SentenceWriter::kCapacity;

  explicit NavNmeaComposer(NavNmeaOptions options = {}) : opt_(options) {}

  std::string_view compose(const NavState& s, const UtcTime& utc) {
    len_ = 0;
    bool ok = append(write_nav_gga(w_, s, utc, opt_)) && append(write_nav_rmc(w_, s, utc, opt_)) &&
              append(write_nav_hdt(w_, s, opt_)) && append(write_nav_vtg(w_, s, opt_));
    if (!ok) return {};
    return std::string_view(buf_.data(), len_);
  }

 private:
  bool append(std::string_view sentence) {
    if (sentence.empty() || len_ + sentence.size() + 2 > buf_.size()) return false;
    std::memcpy(buf_.data() + len_, sentence.data(), sentence.size());
    len_ += sentence.size();
    buf_[len_++] = '\r';
    buf_[len_++] = '\n';
    return true;
  }

  NavNmeaOptions opt_;
  nmea::SentenceWriter w_;
  std::array<char, kCapacity> buf_{};
  std::size_t len_ = 0;
};

}  // namespace usv_fusion::output

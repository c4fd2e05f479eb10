#pragma once
// Time stamps as loggers write them, to Unix time (seconds since 1970-01-01T00:00:00Z):
//   - ISO-8601: YYYY-MM-DDTHH:MM:SS[.fff...] then Z, +hh:mm, -hh:mm, +hhmm or nothing (UTC);
//   - Unix time: decimal seconds, [+]digits[.digits].
// Anything else is not a time stamp (nullopt), never a value.
#include <cstdint>
#include <optional>
#include <string_view>

#include "usv_fusion/nmea/fields.hpp"

namespace usv_fusion {

/// Days from 1970-01-01 to the proleptic Gregorian date (H. Hinnant's days_from_civil).
constexpr std::int64_t days_from_civil(std::int64_t y, unsigned m, unsigned d) {
  y -= m <= 2;
  const std::int64_t era = (y >= 0 ? y : y - 399) / 400;
  const auto yoe = static_cast<unsigned>(y - era * 400);
  const unsigned doy = (153 * (m > 2 ? m - 3 : m + 9) + 2) / 5 + d - 1;
  const unsigned doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + static_cast<std::int64_t>(doe) - 719468;
}

constexpr bool is_leap_year(std::int64_t y) { return (y % 4 == 0 && y % 100 != 0) || y % 400 == 0; }

constexpr unsigned days_in_month(std::int64_t y, unsigned m) {
  constexpr unsigned kDays[12] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  return m == 2 && is_leap_year(y) ? 29 : kDays[m - 1];
}

namespace detail {
/// n digits at s[at..] as a number; false unless all are digits.
constexpr bool digits_at(std::string_view s, std::size_t at, std::size_t n, unsigned& out) {
  if (s.size() < at + n) return false;
  out = 0;
  for (std::size_t i = at; i < at + n; ++i) {
    if (s[i] < '0' || s[i] > '9') return false;
    out = out * 10 + static_cast<unsigned>(s[i] - '0');
  }
  return true;
}
}  // namespace detail

/// An ISO-8601 UTC date and time (see the file comment) as Unix time.
inline std::optional<double> parse_iso8601(std::string_view s) {
  unsigned y, mo, d, h, mi, sec;
  if (!detail::digits_at(s, 0, 4, y) || s.size() < 19 || s[4] != '-' || !detail::digits_at(s, 5, 2, mo) ||
      s[7] != '-' || !detail::digits_at(s, 8, 2, d) || (s[10] != 'T' && s[10] != 't') ||
      !detail::digits_at(s, 11, 2, h) || s[13] != ':' || !detail::digits_at(s, 14, 2, mi) || s[16] != ':' ||
      !detail::digits_at(s, 17, 2, sec))
    return std::nullopt;
  if (y < 1970 || mo < 1 || mo > 12 || d < 1 || d > days_in_month(y, mo) || h > 23 || mi > 59 || sec > 60)
    return std::nullopt;
  std::size_t i = 19;
  double frac = 0.0;
  if (i < s.size() && s[i] == '.') {
    std::size_t j = i + 1;
    while (j < s.size() && s[j] >= '0' && s[j] <= '9') ++j;
    if (j == i + 1 || !nmea::parse_decimal(s.substr(i, j - i), frac)) return std::nullopt;  // ".983"
    i = j;
  }
  double offset_s = 0.0;  // local time minus UTC
  const std::string_view zone = s.substr(i);
  if (zone == "Z" || zone == "z" || zone.empty()) {
  } else if (zone[0] == '+' || zone[0] == '-') {
    unsigned zh = 0, zm = 0;
    const bool colon = zone.size() == 6 && zone[3] == ':';
    if (!detail::digits_at(zone, 1, 2, zh) || !(zone.size() == 3 || colon || zone.size() == 5) ||
        (zone.size() > 3 && !detail::digits_at(zone, colon ? 4 : 3, 2, zm)) || zh > 23)
      return std::nullopt;
    if (zone.size() == 3) zm = 0;
    if (zm > 59) return std::nullopt;
    offset_s = (zone[0] == '-' ? -1.0 : 1.0) * (zh * 3600.0 + zm * 60.0);
  } else {
    return std::nullopt;
  }
  const double day = static_cast<double>(days_from_civil(y, mo, d));
  return day * 86400.0 + h * 3600.0 + mi * 60.0 + sec + frac - offset_s;
}

/// Unix time in decimal seconds: [+]digits[.digits], no sign, exponent, inf or nan.
inline std::optional<double> parse_unix_time(std::string_view s) {
  if (!s.empty() && s[0] == '+') s.remove_prefix(1);
  if (s.empty() || s[0] < '0' || s[0] > '9') return std::nullopt;
  double t = 0.0;
  if (!nmea::parse_decimal(s, t)) return std::nullopt;
  return t;
}

/// Either form.
inline std::optional<double> parse_time_stamp(std::string_view s) {
  if (auto t = parse_iso8601(s)) return t;
  return parse_unix_time(s);
}

}  // namespace usv_fusion

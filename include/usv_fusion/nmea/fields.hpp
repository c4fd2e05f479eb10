#pragma once
// Field-level parsing for NMEA 0183: numbers, UTC time, latitude/longitude, E/W signs.
// Rule for every helper: an empty field gives std::nullopt and Error::none (absent, never
// zero); a field that is present but malformed gives Error::bad_field (a latitude/longitude:
// Error::bad_coordinate) and leaves `out` empty, so a value never comes from a field that
// failed to parse. Whether that error rejects the sentence or only drops an informative field
// is the sentence parser's decision (gps.hpp). No locale, no allocation.
#include <charconv>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string_view>
#include <system_error>

#include "usv_fusion/nmea/error.hpp"

namespace usv_fusion::nmea {

inline constexpr double kKnotToMps = 1852.0 / 3600.0;
inline constexpr double kKmhToMps = 1000.0 / 3600.0;

namespace detail {
inline constexpr double kPow10[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                    1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                                    1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
}  // namespace detail

/// Parse a plain decimal number: [+-]digits[.digits] (a leading or trailing '.' is allowed,
/// at least one digit). No exponent, no "inf"/"nan", no spaces. Correctly rounded: exact
/// integer mantissa / power of ten when both are exact doubles, std::from_chars otherwise.
inline bool parse_decimal(std::string_view s, double& out) {
  const char* p = s.data();
  const char* const end = p + s.size();
  if (p == end) return false;
  bool neg = false;
  if (*p == '+' || *p == '-') {
    neg = (*p == '-');
    ++p;
  }
  const char* const num = p;  // first digit or '.'
  // Integer part, then fraction part; past 19 digits mant wraps and only the slow path is used.
  std::uint64_t mant = 0;
  unsigned d = 0;
  while (p != end && (d = static_cast<unsigned char>(*p) - '0') < 10) {
    mant = mant * 10 + d;
    ++p;
  }
  int nfrac = 0;
  const bool dot = p != end && *p == '.';
  if (dot) {
    const char* const frac = ++p;
    while (p != end && (d = static_cast<unsigned char>(*p) - '0') < 10) {
      mant = mant * 10 + d;
      ++p;
    }
    nfrac = static_cast<int>(p - frac);
  }
  if (p != end) return false;
  const int ndigits = static_cast<int>(p - num) - (dot ? 1 : 0);
  if (ndigits == 0) return false;
  if (ndigits <= 19 && mant <= (std::uint64_t{1} << 53) && nfrac <= 22) {
    double v = static_cast<double>(mant) / detail::kPow10[nfrac];
    out = neg ? -v : v;
    return true;
  }
  // Slow path (more than ~15 significant digits): from_chars accepts only '-' as a sign.
  double v = 0.0;
  auto r = std::from_chars(num, end, v, std::chars_format::fixed);
  if (r.ec != std::errc() || r.ptr != end) return false;
  out = neg ? -v : v;
  return true;
}

/// Parse an unsigned decimal integer of 1..9 digits.
inline bool parse_uint(std::string_view s, int& out) {
  if (s.empty() || s.size() > 9) return false;
  int v = 0;
  for (char c : s) {
    const unsigned d = static_cast<unsigned char>(c) - '0';
    if (d >= 10) return false;
    v = v * 10 + static_cast<int>(d);
  }
  out = v;
  return true;
}

/// Optional decimal field.
inline Error opt_decimal(std::string_view f, std::optional<double>& out) {
  out.reset();
  if (f.empty()) return Error::none;
  double v;
  if (!parse_decimal(f, v)) return Error::bad_field;
  out = v;
  return Error::none;
}

/// Optional decimal field that must lie in [lo, hi].
inline Error opt_decimal_in(std::string_view f, double lo, double hi, std::optional<double>& out) {
  Error e = opt_decimal(f, out);
  if (e == Error::none && out && !(*out >= lo && *out <= hi)) {
    out.reset();
    return Error::bad_field;
  }
  return e;
}

/// Optional unsigned integer field that must be <= hi.
inline Error opt_uint(std::string_view f, int hi, std::optional<int>& out) {
  out.reset();
  if (f.empty()) return Error::none;
  int v;
  if (!parse_uint(f, v) || v > hi) return Error::bad_field;
  out = v;
  return Error::none;
}

/// Optional single-character field restricted to `allowed`; '\0' when empty.
inline Error opt_char(std::string_view f, std::string_view allowed, char& out) {
  out = '\0';
  if (f.empty()) return Error::none;
  if (f.size() != 1 || allowed.find(f[0]) == std::string_view::npos) return Error::bad_field;
  out = f[0];
  return Error::none;
}

/// UTC time of day, exactly "hhmmss" or "hhmmss." followed by one or more digits, as seconds of
/// the day (hh <= 23, mm <= 59, ss <= 60: 60.x is a leap second). Anything else ("1234.5",
/// "123456.", "+23456", "12345") is bad_field.
inline Error opt_utc(std::string_view f, std::optional<double>& out) {
  out.reset();
  if (f.empty()) return Error::none;
  if (f.size() < 6 || f.size() == 7) return Error::bad_field;  // "hhmmss" or "hhmmss.d..."
  int hh, mm, ss;
  if (!parse_uint(f.substr(0, 2), hh) || !parse_uint(f.substr(2, 2), mm) || !parse_uint(f.substr(4, 2), ss))
    return Error::bad_field;
  double frac = 0.0;
  if (f.size() > 6) {
    if (f[6] != '.') return Error::bad_field;
    const std::string_view digits = f.substr(7);
    for (char c : digits)
      if (c < '0' || c > '9') return Error::bad_field;
    if (!parse_decimal(f.substr(6), frac)) return Error::bad_field;  // ".ddd"
  }
  if (hh > 23 || mm > 59 || ss > 60) return Error::bad_field;
  out = hh * 3600.0 + mm * 60.0 + ss + frac;
  return Error::none;
}

/// Latitude "ddmm.mmmm" + N/S (is_lat) or longitude "dddmm.mmmm" + E/W, as signed decimal
/// degrees (North / East positive). Both empty: absent. Any defect of the pair is
/// Error::bad_coordinate, never a value: a value without a valid hemisphere letter, a sign,
/// text that is not a number, minutes >= 60 ("8960.0000,N", which some receivers send before a
/// fix: rejected, not normalised to 90 N) or more than 90 / 180 degrees. A hemisphere letter
/// with an empty value is absent (some receivers keep the letter on a no-fix sentence).
inline Error opt_lat_lon(std::string_view value, std::string_view hemi, bool is_lat,
                         std::optional<double>& out) {
  out.reset();
  if (value.empty()) {
    if (hemi.empty() || hemi == (is_lat ? "N" : "E") || hemi == (is_lat ? "S" : "W"))
      return Error::none;
    return Error::bad_coordinate;
  }
  if (hemi.size() != 1) return Error::bad_coordinate;
  const char h = hemi[0];
  double sign;
  if (is_lat ? h == 'N' : h == 'E') {
    sign = 1.0;
  } else if (is_lat ? h == 'S' : h == 'W') {
    sign = -1.0;
  } else {
    return Error::bad_coordinate;
  }
  if (value[0] == '+' || value[0] == '-') return Error::bad_coordinate;
  const std::size_t dot = value.find('.');
  const std::size_t int_len = (dot == std::string_view::npos) ? value.size() : dot;
  const std::size_t deg_len = is_lat ? 2 : 3;
  // Degrees are the digits before the last two integer digits (leading zeros may be dropped).
  if (int_len < 3 || int_len > deg_len + 2) return Error::bad_coordinate;
  double v;
  if (!parse_decimal(value, v)) return Error::bad_coordinate;
  const double deg = std::floor(v / 100.0);
  const double min = v - deg * 100.0;  // exact: both operands are close in magnitude or small
  if (!(min < 60.0) || deg > (is_lat ? 90.0 : 180.0)) return Error::bad_coordinate;
  const double d = deg + min / 60.0;
  if (d > (is_lat ? 90.0 : 180.0)) return Error::bad_coordinate;
  out = sign * d;
  return Error::none;
}

/// Magnitude + E/W letter as a signed value, East positive (magnetic variation, deviation).
/// Both empty: absent. A value needs its letter (a zero value may omit it).
inline Error opt_east_positive(std::string_view value, std::string_view ew, double max_abs,
                               std::optional<double>& out) {
  out.reset();
  if (value.empty()) return (ew.empty() || ew == "E" || ew == "W") ? Error::none : Error::bad_field;
  double v;
  if (value[0] == '+' || value[0] == '-' || !parse_decimal(value, v) || !(v <= max_abs))
    return Error::bad_field;
  if (ew == "E") {
    out = v;
  } else if (ew == "W") {
    out = -v;
  } else if (ew.empty() && v == 0.0) {
    out = 0.0;
  } else {
    return Error::bad_field;
  }
  return Error::none;
}

}  // namespace usv_fusion::nmea

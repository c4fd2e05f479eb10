#pragma once
// NMEA 0183 / VectorNav ASCII sentence composition into a fixed buffer, with checksum
// (nmea/checksum.hpp). Numbers are written as fixed-point integers (no iostreams, no
// snprintf, no allocation): fast enough for the simulator's 50 Hz IMU stream over a Monte Carlo.
//
// Errors are explicit: a non-finite or out-of-range value, or a sentence that would exceed the
// capacity, sets error(); finish() then returns an empty view. The writer never emits a
// silently wrong number.
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "usv_fusion/nmea/checksum.hpp"

namespace usv_fusion::nmea {

enum class WriteError : std::uint8_t { none = 0, overflow, non_finite, out_of_range };

class SentenceWriter {
 public:
  /// Longest sentence the writer composes, including '$', '*hh' and CR LF. VNYMR is ~125.
  static constexpr std::size_t kCapacity = 200;

  /// Start a sentence: writes '$' and the address ("GPGGA", "VNYMR", ...).
  SentenceWriter& begin(std::string_view address, char start = '$') {
    len_ = 0;
    err_ = WriteError::none;
    put(start);
    append(address);
    return *this;
  }

  /// An empty field (",").
  SentenceWriter& empty() { put(','); return *this; }
  SentenceWriter& empty(int n) { for (int i = 0; i < n; ++i) put(','); return *this; }

  SentenceWriter& text(std::string_view s) { put(','); append(s); return *this; }
  SentenceWriter& character(char c) { put(','); put(c); return *this; }

  /// Integer, zero-padded to at least min_digits.
  SentenceWriter& integer(long long v, int min_digits = 1) {
    put(',');
    if (v < 0) { put('-'); v = -v; }
    put_uint(static_cast<std::uint64_t>(v), min_digits);
    return *this;
  }

  /// Fixed-point decimal: `decimals` digits after the point, at least `min_int_digits` before it
  /// (zero-padded), and an explicit '+' for non-negative values when plus_sign (VectorNav style).
  /// Rounds half away from zero. A value that rounds to zero is written without a minus sign.
  SentenceWriter& fixed(double v, int decimals, int min_int_digits = 1, bool plus_sign = false) {
    put(',');
    put_fixed(v, decimals, min_int_digits, plus_sign);
    return *this;
  }

  /// Latitude as the two fields "ddmm.mmmm,N|S" (minute_decimals digits of minutes).
  SentenceWriter& latitude(double lat_deg, int minute_decimals = 5) {
    if (!(std::abs(lat_deg) <= 90.0)) return bad_pair(std::isfinite(lat_deg));
    angle_dm(std::abs(lat_deg), 2, minute_decimals);
    return character(lat_deg < 0.0 ? 'S' : 'N');
  }

  /// Longitude as the two fields "dddmm.mmmm,E|W".
  SentenceWriter& longitude(double lon_deg, int minute_decimals = 5) {
    if (!(std::abs(lon_deg) <= 180.0)) return bad_pair(std::isfinite(lon_deg));
    angle_dm(std::abs(lon_deg), 3, minute_decimals);
    return character(lon_deg < 0.0 ? 'W' : 'E');
  }

  /// UTC time of day as "hhmmss.ss" (decimals digits of seconds), from seconds of the day;
  /// wraps at 24 h.
  SentenceWriter& utc_time(double utc_s, int decimals = 2) {
    put(',');
    if (!std::isfinite(utc_s) || utc_s < 0.0) { fail(std::isfinite(utc_s) ? WriteError::out_of_range : WriteError::non_finite); return *this; }
    const std::uint64_t scale = pow10(decimals);
    std::uint64_t ticks = static_cast<std::uint64_t>(std::llround(utc_s * static_cast<double>(scale)));
    ticks %= 86400ULL * scale;
    const std::uint64_t whole = ticks / scale, frac = ticks % scale;
    put_uint(whole / 3600, 2);
    put_uint((whole / 60) % 60, 2);
    put_uint(whole % 60, 2);
    if (decimals > 0) { put('.'); put_uint(frac, decimals); }
    return *this;
  }

  /// Date as "ddmmyy".
  SentenceWriter& date(int day, int month, int year) {
    put(',');
    if (day < 1 || day > 31 || month < 1 || month > 12 || year < 0) { fail(WriteError::out_of_range); return *this; }
    put_uint(static_cast<std::uint64_t>(day), 2);
    put_uint(static_cast<std::uint64_t>(month), 2);
    put_uint(static_cast<std::uint64_t>(year % 100), 2);
    return *this;
  }

  /// Append "*hh" (and CR LF when crlf) and return the sentence; empty on any error.
  std::string_view finish(bool crlf = false) {
    if (err_ != WriteError::none || len_ < 1) return {};
    const std::uint8_t c = checksum(std::string_view(buf_.data() + 1, len_ - 1));
    put('*');
    put(hex_digit_upper(c >> 4));
    put(hex_digit_upper(c));
    if (crlf) { put('\r'); put('\n'); }
    if (err_ != WriteError::none) return {};
    return std::string_view(buf_.data(), len_);
  }

  WriteError error() const { return err_; }
  bool ok() const { return err_ == WriteError::none; }

 private:
  static constexpr std::uint64_t pow10(int n) {
    std::uint64_t p = 1;
    for (int i = 0; i < n; ++i) p *= 10;
    return p;
  }

  void fail(WriteError e) { if (err_ == WriteError::none) err_ = e; }

  void put(char c) {
    if (len_ >= kCapacity) { fail(WriteError::overflow); return; }
    buf_[len_++] = c;
  }

  void append(std::string_view s) { for (char c : s) put(c); }

  void put_uint(std::uint64_t v, int min_digits) {
    char tmp[24];
    int n = 0;
    do { tmp[n++] = static_cast<char>('0' + v % 10); v /= 10; } while (v != 0 && n < 24);
    for (int i = n; i < min_digits; ++i) put('0');
    while (n > 0) put(tmp[--n]);
  }

  void put_fixed(double v, int decimals, int min_int_digits, bool plus_sign) {
    if (!std::isfinite(v)) { fail(WriteError::non_finite); return; }
    if (decimals < 0 || decimals > 9) { fail(WriteError::out_of_range); return; }
    const std::uint64_t scale = pow10(decimals);
    const double scaled = std::abs(v) * static_cast<double>(scale);
    if (!(scaled < 9.0e15)) { fail(WriteError::out_of_range); return; }  // exact in int64
    const std::uint64_t ticks = static_cast<std::uint64_t>(std::llround(scaled));
    if (v < 0.0 && ticks != 0) put('-');
    else if (plus_sign) put('+');
    put_uint(ticks / scale, min_int_digits);
    if (decimals > 0) { put('.'); put_uint(ticks % scale, decimals); }
  }

  // Degrees and minutes: the total is rounded once in units of the last minute digit, so the
  // minutes never print as 60.
  void angle_dm(double abs_deg, int deg_digits, int minute_decimals) {
    put(',');
    if (minute_decimals < 0 || minute_decimals > 8) { fail(WriteError::out_of_range); return; }
    const std::uint64_t scale = pow10(minute_decimals);
    const std::uint64_t ticks = static_cast<std::uint64_t>(std::llround(abs_deg * 60.0 * static_cast<double>(scale)));
    const std::uint64_t per_deg = 60 * scale;
    put_uint(ticks / per_deg, deg_digits);
    const std::uint64_t rem = ticks % per_deg;
    put_uint(rem / scale, 2);
    if (minute_decimals > 0) { put('.'); put_uint(rem % scale, minute_decimals); }
  }

  SentenceWriter& bad_pair(bool finite) {
    fail(finite ? WriteError::out_of_range : WriteError::non_finite);
    put(','); put(',');
    return *this;
  }

  std::array<char, kCapacity> buf_{};
  std::size_t len_ = 0;
  WriteError err_ = WriteError::none;
};

// ---- Composers for the sentences the simulator emits ----------------------------------------

/// GGA content. When !has_fix the position, altitude and geoid fields are empty (a no-fix GGA).
struct GgaData {
  std::string_view talker = "GP";
  double utc_s = 0.0;
  bool has_fix = true;
  double lat_deg = 0.0, lon_deg = 0.0;
  int quality = 1;          // 0 invalid, 1 GPS, 2 DGPS, ...
  int num_sats = 0;
  double hdop = 1.0;        // written with 1 decimal; empty when <= 0
  double alt_msl_m = 0.0;
  double geoid_sep_m = 0.0;
  int minute_decimals = 5;
};

inline std::string_view write_gga(SentenceWriter& w, const GgaData& d) {
  char addr[6] = {!d.talker.empty() ? d.talker[0] : 'G', d.talker.size() > 1 ? d.talker[1] : 'P', 'G', 'G', 'A', 0};
  w.begin(std::string_view(addr, 5)).utc_time(d.utc_s, 2);
  if (d.has_fix) w.latitude(d.lat_deg, d.minute_decimals).longitude(d.lon_deg, d.minute_decimals);
  else w.empty(4);
  w.integer(d.has_fix ? d.quality : 0).integer(d.num_sats, 2);
  if (d.hdop > 0.0) w.fixed(d.hdop, 1); else w.empty();
  if (d.has_fix) w.fixed(d.alt_msl_m, 1).character('M').fixed(d.geoid_sep_m, 1).character('M');
  else w.empty(4);
  return w.empty(2).finish();  // age of differential corrections, station id
}

/// RMC content (NMEA 2.3 with the mode field). When !valid: status V and empty position/velocity.
struct RmcData {
  std::string_view talker = "GP";
  double utc_s = 0.0;
  bool valid = true;
  double lat_deg = 0.0, lon_deg = 0.0;
  double sog_mps = 0.0;
  double cog_true_deg = 0.0;   // [0, 360)
  int day = 1, month = 1, year = 2024;
  double mag_var_deg = 0.0;    // East positive; written as magnitude and E/W
  char mode = 'A';             // A autonomous, D differential, N not valid
  int minute_decimals = 5;
};

inline constexpr double kKnotsPerMps = 3600.0 / 1852.0;

inline std::string_view write_rmc(SentenceWriter& w, const RmcData& d) {
  char addr[6] = {!d.talker.empty() ? d.talker[0] : 'G', d.talker.size() > 1 ? d.talker[1] : 'P', 'R', 'M', 'C', 0};
  w.begin(std::string_view(addr, 5)).utc_time(d.utc_s, 2).character(d.valid ? 'A' : 'V');
  if (d.valid) {
    w.latitude(d.lat_deg, d.minute_decimals).longitude(d.lon_deg, d.minute_decimals)
        .fixed(d.sog_mps * kKnotsPerMps, 3).fixed(d.cog_true_deg, 2);
  } else {
    w.empty(6);
  }
  w.date(d.day, d.month, d.year).fixed(std::abs(d.mag_var_deg), 1).character(d.mag_var_deg < 0.0 ? 'W' : 'E');
  return w.character(d.valid ? d.mode : 'N').finish();
}

/// GST: the receiver's error statistics, 1-sigma [m] (added for the simulator's at-sea runs).
struct GstData {
  std::string_view talker = "GP";
  double utc_s = 0.0;
  double rms_m = 0.0;          // RMS of the pseudorange residuals (here: of the position error)
  double std_major_m = 0.0, std_minor_m = 0.0, orient_deg = 0.0;  // error ellipse
  double std_lat_m = 0.0, std_lon_m = 0.0, std_alt_m = 0.0;
};

inline std::string_view write_gst(SentenceWriter& w, const GstData& d) {
  char addr[6] = {!d.talker.empty() ? d.talker[0] : 'G', d.talker.size() > 1 ? d.talker[1] : 'P', 'G', 'S', 'T', 0};
  return w.begin(std::string_view(addr, 5)).utc_time(d.utc_s, 2).fixed(d.rms_m, 2).fixed(d.std_major_m, 2)
      .fixed(d.std_minor_m, 2).fixed(d.orient_deg, 1).fixed(d.std_lat_m, 2).fixed(d.std_lon_m, 2).fixed(d.std_alt_m, 2)
      .finish();
}

/// HDG: magnetic sensor heading, deviation and variation (East positive, written with E/W).
struct HdgData {
  std::string_view talker = "HC";
  double heading_mag_deg = 0.0;  // [0, 360)
  double deviation_deg = 0.0;
  double variation_deg = 0.0;
};

inline std::string_view write_hdg(SentenceWriter& w, const HdgData& d) {
  char addr[6] = {!d.talker.empty() ? d.talker[0] : 'H', d.talker.size() > 1 ? d.talker[1] : 'C', 'H', 'D', 'G', 0};
  return w.begin(std::string_view(addr, 5)).fixed(d.heading_mag_deg, 1)
      .fixed(std::abs(d.deviation_deg), 1).character(d.deviation_deg < 0.0 ? 'W' : 'E')
      .fixed(std::abs(d.variation_deg), 1).character(d.variation_deg < 0.0 ? 'W' : 'E')
      .finish();
}

/// VectorNav VNYMR, all in the device's FRD body frame: yaw/pitch/roll [deg], magnetic field
/// [gauss], acceleration (specific force) [m/s^2], angular rate [rad/s]. Formats as a VN-100
/// sends them: +yyy.yyy, +m.mmmm, +aa.aaa, +g.gggggg.
struct VnymrData {
  double yaw_deg = 0.0, pitch_deg = 0.0, roll_deg = 0.0;
  double mag_gauss[3] = {0.0, 0.0, 0.0};
  double accel_mps2[3] = {0.0, 0.0, 0.0};
  double gyro_rps[3] = {0.0, 0.0, 0.0};
};

inline std::string_view write_vnymr(SentenceWriter& w, const VnymrData& d) {
  w.begin("VNYMR").fixed(d.yaw_deg, 3, 3, true).fixed(d.pitch_deg, 3, 3, true).fixed(d.roll_deg, 3, 3, true);
  for (double m : d.mag_gauss) w.fixed(m, 4, 1, true);
  for (double a : d.accel_mps2) w.fixed(a, 3, 2, true);
  for (double g : d.gyro_rps) w.fixed(g, 6, 1, true);
  return w.finish();
}

/// HDT: true heading [deg, 0..360), one decimal by default.
struct HdtData {
  std::string_view talker = "HE";
  double heading_true_deg = 0.0;
  int decimals = 1;
};

inline std::string_view write_hdt(SentenceWriter& w, const HdtData& d) {
  char addr[6] = {!d.talker.empty() ? d.talker[0] : 'H', d.talker.size() > 1 ? d.talker[1] : 'E', 'H', 'D', 'T', 0};
  return w.begin(std::string_view(addr, 5)).fixed(d.heading_true_deg, d.decimals).character('T').finish();
}

/// VTG (NMEA 2.3 form): true course over ground, speed in knots and km/h, FAA mode. The magnetic
/// course is left empty (it is not known to a writer that has no variation).
struct VtgData {
  std::string_view talker = "GP";
  double cog_true_deg = 0.0;   // [0, 360)
  double sog_mps = 0.0;
  char mode = 'A';             // A autonomous, D differential, E estimated, N not valid
};

inline std::string_view write_vtg(SentenceWriter& w, const VtgData& d) {
  char addr[6] = {!d.talker.empty() ? d.talker[0] : 'G', d.talker.size() > 1 ? d.talker[1] : 'P', 'V', 'T', 'G', 0};
  return w.begin(std::string_view(addr, 5)).fixed(d.cog_true_deg, 2).character('T').empty().character('M')
      .fixed(d.sog_mps * kKnotsPerMps, 3).character('N').fixed(d.sog_mps * 3.6, 3).character('K')
      .character(d.mode).finish();
}

}  // namespace usv_fusion::nmea

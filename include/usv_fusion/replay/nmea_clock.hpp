#pragma once
// The time a raw NMEA capture carries: the UTC of GGA, RMC, GLL and ZDA, and the date of RMC and
// ZDA. UtcClock makes the UTC of the day one continuous clock (a midnight adds a day) and, once
// a date is known, places it on Unix time.
#include <cmath>
#include <cstdint>
#include <optional>
#include <string_view>

#include "usv_fusion/nmea/fields.hpp"
#include "usv_fusion/nmea/sentence.hpp"
#include "usv_fusion/replay/time_stamp.hpp"

namespace usv_fusion {

/// The time fields of one sentence; both empty for a sentence without them, or one that does not
/// validate (checksum, field syntax): a corrupt sentence never sets the clock.
struct SentenceTime {
  std::optional<double> utc_s;          // seconds of the UTC day
  std::optional<std::int64_t> day;      // days since 1970-01-01 (RMC, ZDA)
};

inline SentenceTime sentence_time(std::string_view line, bool lenient_checksum = false) {
  SentenceTime out;
  nmea::Sentence s;
  if (nmea::parse_sentence(line, s, lenient_checksum) != nmea::Error::none || s.proprietary) return out;
  const bool gga = s.type == "GGA", rmc = s.type == "RMC", gll = s.type == "GLL", zda = s.type == "ZDA";
  if (!gga && !rmc && !gll && !zda) return out;
  nmea::Fields f;
  if (nmea::split_fields(s.data, f) != nmea::Error::none) return out;
  std::optional<double> utc;
  if (nmea::opt_utc(f[gll ? 4 : 0], utc) != nmea::Error::none) return out;
  out.utc_s = utc;
  if (!utc) return out;
  int d = 0, m = 0, y = 0;
  if (rmc && f[8].size() == 6 && nmea::parse_uint(f[8].substr(0, 2), d) && nmea::parse_uint(f[8].substr(2, 2), m) &&
      nmea::parse_uint(f[8].substr(4, 2), y)) {
    y += y < 80 ? 2000 : 1900;  // NMEA's two-digit year, as receivers roll it
  } else if (!(zda && nmea::parse_uint(f[1], d) && nmea::parse_uint(f[2], m) && f[3].size() == 4 &&
               nmea::parse_uint(f[3], y))) {
    return out;
  }
  if (m >= 1 && m <= 12 && d >= 1 && static_cast<unsigned>(d) <= days_in_month(y, static_cast<unsigned>(m)) && y >= 1980)
    out.day = days_from_civil(y, static_cast<unsigned>(m), static_cast<unsigned>(d));
  return out;
}

/// UTC of the day -> one continuous clock: seconds from midnight of the first day seen, a day
/// added at each midnight crossed (a UTC more than 12 h before the latest is of the next day,
/// more than 12 h after it of the day before).
class UtcClock {
 public:
  double continuous(double utc_s) {
    if (!have_) {
      have_ = true;
      latest_ = utc_s;
      return utc_s;
    }
    double c = static_cast<double>(day_) * 86400.0 + utc_s;
    if (c < latest_ - 43200.0) {
      ++day_;
      c += 86400.0;
    } else if (c > latest_ + 43200.0) {
      c -= 86400.0;
    }
    if (c > latest_) latest_ = c;
    return c;
  }

  /// A sentence of continuous time c is of the date `day` (days since 1970): the first date
  /// places the clock on Unix time.
  void date(std::int64_t day, double c) {
    if (!day_base_) day_base_ = day - static_cast<std::int64_t>(std::floor(c / 86400.0));
  }

  /// Unix time minus continuous time, once a date is known.
  std::optional<double> unix_offset() const {
    if (!day_base_) return std::nullopt;
    return static_cast<double>(*day_base_) * 86400.0;
  }

 private:
  bool have_ = false;
  std::int64_t day_ = 0;
  double latest_ = 0.0;
  std::optional<std::int64_t> day_base_;
};

}  // namespace usv_fusion

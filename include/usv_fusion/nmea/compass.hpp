#pragma once
// Compass sentence parsers: HDT (true heading), HDM (magnetic heading), HDG (sensor heading
// with deviation and variation, East positive). Headings in degrees clockwise from North.
#include <optional>
#include <string_view>

#include "usv_fusion/core/angles.hpp"
#include "usv_fusion/nmea/fields.hpp"
#include "usv_fusion/nmea/gps.hpp"
#include "usv_fusion/nmea/sentence.hpp"

namespace usv_fusion::nmea {

struct HdtMessage { std::optional<double> heading_true_deg; };
struct HdmMessage { std::optional<double> heading_mag_deg; };

struct HdgMessage {
  std::optional<double> heading_mag_deg;  // magnetic sensor heading, as sent
  std::optional<double> deviation_deg;    // East positive
  std::optional<double> variation_deg;    // East positive
  /// true = magnetic + deviation + variation (angles.hpp), known only with heading and variation.
  std::optional<double> heading_true_deg() const {
    if (!heading_mag_deg || !variation_deg) return std::nullopt;
    return magnetic_to_true_deg(*heading_mag_deg, deviation_deg.value_or(0.0), *variation_deg);
  }
};

namespace detail {
/// $--HDT,heading,T and $--HDM,heading,M: one heading in [0, 360] (wrapped to [0, 360)) and its unit
/// letter, which may be empty. The message is reset once the fields split.
template <class Msg>
Error parse_unit_heading(const Sentence& s, std::string_view unit, Msg& m, std::optional<double> Msg::*heading) {
  Fields f;
  if (Error e = split_min(s, f, 1); e != Error::none) return e;
  m = Msg{};
  if (!(f[1].empty() || f[1] == unit)) return Error::bad_field;
  Error e = opt_decimal_in(f[0], 0.0, 360.0, m.*heading);
  if (m.*heading) m.*heading = wrap_360(*(m.*heading));
  return e;
}
}  // namespace detail

/// $--HDT,heading,T   (an HDT of exactly 0.0 is a heading of North, not absent)
inline Error parse_hdt(const Sentence& s, HdtMessage& m) {
  return detail::parse_unit_heading(s, "T", m, &HdtMessage::heading_true_deg);
}

/// $--HDM,heading,M
inline Error parse_hdm(const Sentence& s, HdmMessage& m) {
  return detail::parse_unit_heading(s, "M", m, &HdmMessage::heading_mag_deg);
}

/// $--HDG,heading,deviation,E/W,variation,E/W
inline Error parse_hdg(const Sentence& s, HdgMessage& m) {
  Fields f;
  if (Error e = detail::split_min(s, f, 1); e != Error::none) return e;
  detail::FirstError err;
  m = HdgMessage{};
  err(opt_decimal_in(f[0], 0.0, 360.0, m.heading_mag_deg));
  err(opt_east_positive(f[1], f[2], 180.0, m.deviation_deg));
  err(opt_east_positive(f[3], f[4], 180.0, m.variation_deg));
  if (err.e != Error::none) m = HdgMessage{};
  else if (m.heading_mag_deg) m.heading_mag_deg = wrap_360(*m.heading_mag_deg);
  return err.e;
}

}  // namespace usv_fusion::nmea

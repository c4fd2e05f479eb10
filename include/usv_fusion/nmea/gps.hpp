#pragma once
// GPS sentence parsers: GGA, RMC, VTG, GLL, GSA, GST -> typed messages, values as sent but in
// SI units where the contract says so (speeds m/s, angles degrees, UTC as seconds of the day).
//
// Fields sit at fixed positions: a field is read from its position and nowhere else, so the
// field count alone decides what a short sentence carries (older NMEA versions end earlier:
// RMC has the magnetic variation's E/W from 11 fields (NMEA 2.0), the mode from 12 (2.3), the
// navigational status from 13 (4.1); fields missing at the end are absent). Nothing is guessed
// from a field's content: the last field of an 11-field RMC is the variation's E/W whether it
// is 'E' or 'W', and a mode letter found there (the Saab R4 ends "...,010611,,A") is not an
// E/W: the variation is dropped and counted, no mode is guessed.
//
// Required and informative fields. A REQUIRED field is one a sample value or its validity is
// taken from; present but malformed or out of range, it rejects the sentence (bad_field,
// bad_coordinate). An INFORMATIVE field only describes the fix; malformed, out of range or
// misplaced, it is left absent and counted (Message::informative_dropped, summed into
// DecodeCounters::informative_dropped) and the sentence is kept. Fields past the last one a
// type defines are informative too (non-empty ones are counted).
//   GGA required: utc, lat + N/S, lon + E/W, quality, satellites, HDOP, altitude.
//       informative: geoid separation, differential age, station. (Unit letters 'M' are not read.)
//   RMC required: utc, status, lat + N/S, lon + E/W, speed, course.
//       informative: date, magnetic variation + E/W, mode, navigational status.
//   GLL required: lat + N/S, lon + E/W, utc, status.  informative: mode.
//   VTG required: true course, speed in knots, speed in km/h, the T/N/K unit letters.
//       informative: magnetic course + its M letter, mode.
//   GSA required: fix type, PDOP, HDOP, VDOP.  informative: selection (M/A), the 12 PRNs.
//       After VDOP: an NMEA 4.11 system ID (an integer 1..6) is decoded; any other value there
//       or later is ignored and counted (GsaMessage::unknown_trailing, DecodeCounters::
//       gsa_unknown_trailing), e.g. the 4th DOP of "$GPGSA,A,3,25,32,,,,,,,,,,,5.1,1.3,4.9,3.3".
// The mode and navigational status are informative because the status field already says
// whether the fix is valid (NMEA 2.3: status is 'V' for every mode but A and D); a valid mode
// still sets the sample's quality (decoder.hpp).
//
// Ranges: the k* constants below, each with its reason. Outside its range a required field is
// bad_field and an informative one is dropped.
#include <cstdint>
#include <optional>

#include "usv_fusion/nmea/fields.hpp"
#include "usv_fusion/nmea/sentence.hpp"

namespace usv_fusion::nmea {

/// Altitude above MSL [m]: below the lowest shore (Dead Sea, -430 m) with room for a poor
/// vertical fix, up to the highest a civil receiver reports (u-blox airborne models: 50 km).
inline constexpr double kMinAltitudeM = -1000.0, kMaxAltitudeM = 50000.0;
/// Geoid separation [m]: the geoid departs at most ~107 m from WGS-84 (EGM2008).
inline constexpr double kMaxGeoidSepM = 200.0;
/// Speed over ground [kn]: twice the COCOM export limit (~1000 kn, 515 m/s) above which civil
/// receivers stop reporting: any vessel and any aircraft receiver, not 99 999 kn.
inline constexpr double kMaxSpeedKn = 2000.0;
/// The same bound in km/h (VTG): 3704 km/h, not 200 000 km/h.
inline constexpr double kMaxSpeedKmh = kMaxSpeedKn * 1.852;
/// Course and heading [deg]: 0..360 inclusive (360 is sent for North by some receivers).
inline constexpr double kMaxCourseDeg = 360.0;
/// HDOP/PDOP/VDOP: receivers send 99.9 or 99.99 for "unknown"; nothing worse is a usable fix.
inline constexpr double kMaxDop = 100.0;
/// Satellites used (GGA): a two-digit field; multi-GNSS receivers report up to ~60.
inline constexpr int kMaxSatellites = 99;
/// Age of differential corrections [s]: a day (informative).
inline constexpr double kMaxDgpsAgeS = 86400.0;
/// Differential reference station ID: RTCM SC-104 station IDs have 10 bits (informative).
inline constexpr int kMaxDgpsStation = 1023;
/// GNSS system IDs of NMEA 4.11 (GSA, GSV, ...): 1 GPS, 2 GLONASS, 3 Galileo, 4 BeiDou, 5 QZSS, 6 NavIC.
inline constexpr int kMinSystemId = 1, kMaxSystemId = 6;

struct GgaMessage {
  std::optional<double> utc_s;
  std::optional<double> lat_deg, lon_deg;  // signed decimal degrees (N, E positive)
  std::optional<int> fix_quality;          // 0..8
  std::optional<int> num_sats;
  std::optional<double> hdop;
  std::optional<double> alt_m;             // above mean sea level
  std::optional<double> geoid_sep_m;
  std::optional<double> dgps_age_s;
  std::optional<int> dgps_station;
  std::uint8_t informative_dropped = 0;    // informative fields left absent (malformed / misplaced)
};

struct RmcMessage {
  std::optional<double> utc_s;
  char status = '\0';                      // 'A' valid, 'V' warning, '\0' absent
  std::optional<double> lat_deg, lon_deg;
  std::optional<double> sog_mps;
  std::optional<double> cog_deg;           // true course over ground
  std::optional<int> date_ddmmyy;
  std::optional<double> mag_var_deg;       // East positive
  char mode = '\0';                        // NMEA 2.3 FAA mode: A D E F M N P R S, '\0' absent
  char nav_status = '\0';                  // NMEA 4.1: S C U V, '\0' absent
  std::uint8_t informative_dropped = 0;
};

struct VtgMessage {
  std::optional<double> cog_true_deg;
  std::optional<double> cog_mag_deg;
  std::optional<double> sog_mps;           // from knots, else from km/h
  char mode = '\0';
  bool old_form = false;                   // NMEA 1.5 form without unit letters
  std::uint8_t informative_dropped = 0;
};

struct GllMessage {
  std::optional<double> lat_deg, lon_deg;
  std::optional<double> utc_s;
  char status = '\0';
  char mode = '\0';
  std::uint8_t informative_dropped = 0;
};

struct GsaMessage {
  char selection = '\0';                   // 'M' manual, 'A' automatic
  std::optional<int> fix_type;             // 1 none, 2 2D, 3 3D
  int num_prns = 0;                        // satellites used (valid non-empty PRN fields)
  std::optional<double> pdop, hdop, vdop;
  std::optional<int> system_id;            // NMEA 4.11: 1 GPS, 2 GLONASS, 3 Galileo, 4 BeiDou, 5 QZSS, 6 NavIC
  std::uint8_t unknown_trailing = 0;       // values after VDOP that are not a system ID (ignored)
  std::uint8_t informative_dropped = 0;
};

struct GstMessage {
  std::optional<double> utc_s;
  std::optional<double> rms;
  std::optional<double> std_major_m, std_minor_m, orient_deg;
  std::optional<double> std_lat_m, std_lon_m, std_alt_m;
};

namespace detail {
inline constexpr std::string_view kFaaModes = "ADEFMNPRS";
/// First error wins; keeps the parsers a flat list of fields.
struct FirstError {
  Error e = Error::none;
  void operator()(Error x) {
    if (e == Error::none) e = x;
  }
};
/// FirstError for required fields, plus a count of informative fields that were dropped.
struct FieldCheck : FirstError {
  std::uint8_t dropped = 0;
  using FirstError::operator();
  void informative(Error x) {
    if (x != Error::none && dropped < 255) ++dropped;
  }
  /// Non-empty fields from `first` on, past the last one the type defines: counted, ignored.
  void extra(const Fields& f, std::size_t first) {
    for (std::size_t i = first; i < f.size(); ++i)
      if (!f[i].empty()) informative(Error::bad_field);
  }
};
inline Error split_min(const Sentence& s, Fields& f, std::size_t min_fields) {
  if (Error e = split_fields(s.data, f); e != Error::none) return e;
  return f.size() < min_fields ? Error::missing_field : Error::none;
}

/// The frame of every field-checked parser: the fields (at least min_fields), a fresh message,
/// body(f, c) checking each field into m through c, and on any error the message reset to empty
/// (never half a message); on success the count of informative fields left absent.
template <class Msg, class Body> Error parse_checked(const Sentence& s, std::size_t min_fields, Msg& m, Body&& body) {
  Fields f;
  if (Error e = split_min(s, f, min_fields); e != Error::none) return e;
  FieldCheck c;
  m = Msg{};
  body(f, c);
  if (c.e != Error::none) m = Msg{};
  else m.informative_dropped = c.dropped;
  return c.e;
}
/// Date "ddmmyy" (day 1..31, month 1..12) as the integer ddmmyy.
inline Error opt_date(std::string_view f, std::optional<int>& out) {
  out.reset();
  if (f.empty()) return Error::none;
  int d, dd, mm;
  if (f.size() != 6 || !parse_uint(f, d) || !parse_uint(f.substr(0, 2), dd) || !parse_uint(f.substr(2, 2), mm) ||
      dd < 1 || dd > 31 || mm < 1 || mm > 12)
    return Error::bad_field;
  out = d;
  return Error::none;
}
}  // namespace detail

/// $--GGA,utc,lat,N,lon,E,quality,nsats,hdop,alt,M,geoid,M,age,station
inline Error parse_gga(const Sentence& s, GgaMessage& m) {
  return detail::parse_checked(s, 6, m, [&m](const Fields& f, detail::FieldCheck& c) {
    c(opt_utc(f[0], m.utc_s));
    c(opt_lat_lon(f[1], f[2], true, m.lat_deg));
    c(opt_lat_lon(f[3], f[4], false, m.lon_deg));
    c(opt_uint(f[5], 8, m.fix_quality));
    c(opt_uint(f[6], kMaxSatellites, m.num_sats));
    c(opt_decimal_in(f[7], 0.0, kMaxDop, m.hdop));
    c(opt_decimal_in(f[8], kMinAltitudeM, kMaxAltitudeM, m.alt_m));
    c.informative(opt_decimal_in(f[10], -kMaxGeoidSepM, kMaxGeoidSepM, m.geoid_sep_m));
    c.informative(opt_decimal_in(f[12], 0.0, kMaxDgpsAgeS, m.dgps_age_s));
    c.informative(opt_uint(f[13], kMaxDgpsStation, m.dgps_station));
    c.extra(f, 14);
  });
}

/// $--RMC,utc,status,lat,N,lon,E,sog_kn,cog,ddmmyy,magvar,E/W,mode,navstatus
/// 8..10 fields: NMEA 1.x/2.0 cut short; 11: 2.0 (variation + E/W); 12: 2.3 (+ mode); 13: 4.1
/// (+ navigational status). A variation without its E/W (10 fields) is kept only when zero.
inline Error parse_rmc(const Sentence& s, RmcMessage& m) {
  return detail::parse_checked(s, 8, m, [&m](const Fields& f, detail::FieldCheck& c) {
    c(opt_utc(f[0], m.utc_s));
    c(opt_char(f[1], "AV", m.status));
    c(opt_lat_lon(f[2], f[3], true, m.lat_deg));
    c(opt_lat_lon(f[4], f[5], false, m.lon_deg));
    c(opt_decimal_in(f[6], 0.0, kMaxSpeedKn, m.sog_mps));
    if (m.sog_mps) *m.sog_mps *= kKnotToMps;
    c(opt_decimal_in(f[7], 0.0, kMaxCourseDeg, m.cog_deg));
    c.informative(detail::opt_date(f[8], m.date_ddmmyy));
    c.informative(opt_east_positive(f[9], f[10], 180.0, m.mag_var_deg));  // f[10] empty below 11 fields
    c.informative(opt_char(f[11], detail::kFaaModes, m.mode));
    c.informative(opt_char(f[12], "SCUV", m.nav_status));
    c.extra(f, 13);
  });
}

/// $--VTG,cog_true,T,cog_mag,M,sog_kn,N,sog_kmh,K,mode   or the old  $--VTG,cog_true,cog_mag,sog_kn,sog_kmh
inline Error parse_vtg(const Sentence& s, VtgMessage& m) {
  return detail::parse_checked(s, 4, m, [&m](const Fields& f, detail::FieldCheck& c) {
    m.old_form = !(f[1] == "T" || f.size() >= 8);
    std::string_view kn_field, kmh_field;
    if (m.old_form) {
      c(opt_decimal_in(f[0], 0.0, kMaxCourseDeg, m.cog_true_deg));
      c.informative(opt_decimal_in(f[1], 0.0, kMaxCourseDeg, m.cog_mag_deg));
      kn_field = f[2];
      kmh_field = f[3];
      c.extra(f, 4);
    } else {
      // Unit letters are checked when present (some receivers leave them empty).
      if (!(f[1].empty() || f[1] == "T") || !(f[5].empty() || f[5] == "N") || !(f[7].empty() || f[7] == "K"))
        c(Error::bad_field);
      c(opt_decimal_in(f[0], 0.0, kMaxCourseDeg, m.cog_true_deg));
      if (!(f[3].empty() || f[3] == "M")) {
        c.informative(Error::bad_field);
      } else {
        c.informative(opt_decimal_in(f[2], 0.0, kMaxCourseDeg, m.cog_mag_deg));
      }
      c.informative(opt_char(f[8], detail::kFaaModes, m.mode));
      kn_field = f[4];
      kmh_field = f[6];
      c.extra(f, 9);
    }
    // Speed from knots, else from km/h (both validated when present).
    double kmh = -1.0;  // < 0: absent
    if (!kmh_field.empty() && !(parse_decimal(kmh_field, kmh) && kmh >= 0.0 && kmh <= kMaxSpeedKmh)) {
      c(Error::bad_field);
      kmh = -1.0;
    }
    c(opt_decimal_in(kn_field, 0.0, kMaxSpeedKn, m.sog_mps));
    if (m.sog_mps) *m.sog_mps *= kKnotToMps;
    else if (kmh >= 0.0) m.sog_mps = kmh * kKmhToMps;
  });
}

/// $--GLL,lat,N,lon,E,utc,status,mode   (4 fields: NMEA 1.x; 6: 2.0; 7: 2.3 with the mode)
inline Error parse_gll(const Sentence& s, GllMessage& m) {
  return detail::parse_checked(s, 4, m, [&m](const Fields& f, detail::FieldCheck& c) {
    c(opt_lat_lon(f[0], f[1], true, m.lat_deg));
    c(opt_lat_lon(f[2], f[3], false, m.lon_deg));
    c(opt_utc(f[4], m.utc_s));
    c(opt_char(f[5], "AV", m.status));
    c.informative(opt_char(f[6], detail::kFaaModes, m.mode));
    c.extra(f, 7);
  });
}

/// $--GSA,sel,fix,prn x12,pdop,hdop,vdop[,system_id (NMEA 4.11) or a receiver's own values]
inline Error parse_gsa(const Sentence& s, GsaMessage& m) {
  return detail::parse_checked(s, 17, m, [&m](const Fields& f, detail::FieldCheck& c) {
    c.informative(opt_char(f[0], "MA", m.selection));
    c(opt_uint(f[1], 3, m.fix_type));
    if (m.fix_type && *m.fix_type < 1) c(Error::bad_field);
    for (std::size_t i = 2; i < 14; ++i) {
      std::optional<int> prn;
      c.informative(opt_uint(f[i], 999, prn));
      if (prn) ++m.num_prns;
    }
    c(opt_decimal_in(f[14], 0.0, kMaxDop, m.pdop));
    c(opt_decimal_in(f[15], 0.0, kMaxDop, m.hdop));
    c(opt_decimal_in(f[16], 0.0, kMaxDop, m.vdop));
    std::uint8_t unknown = 0;
    for (std::size_t i = 17; i < f.size(); ++i) {
      if (f[i].empty()) continue;
      std::optional<int> id;
      if (i == 17 && opt_uint(f[i], kMaxSystemId, id) == Error::none && *id >= kMinSystemId) {
        m.system_id = id;
      } else if (unknown < 255) {
        ++unknown;
      }
    }
    m.unknown_trailing = unknown;
  });
}

/// $--GST,utc,rms,std_major,std_minor,orient,std_lat,std_lon,std_alt
inline Error parse_gst(const Sentence& s, GstMessage& m) {
  Fields f;
  if (Error e = detail::split_min(s, f, 8); e != Error::none) return e;
  detail::FirstError err;
  m = GstMessage{};
  err(opt_utc(f[0], m.utc_s));
  err(opt_decimal_in(f[1], 0.0, 1e9, m.rms));
  err(opt_decimal_in(f[2], 0.0, 1e9, m.std_major_m));
  err(opt_decimal_in(f[3], 0.0, 1e9, m.std_minor_m));
  err(opt_decimal_in(f[4], -360.0, 360.0, m.orient_deg));
  err(opt_decimal_in(f[5], 0.0, 1e9, m.std_lat_m));
  err(opt_decimal_in(f[6], 0.0, 1e9, m.std_lon_m));
  err(opt_decimal_in(f[7], 0.0, 1e9, m.std_alt_m));
  if (err.e != Error::none) m = GstMessage{};
  return err.e;
}

}  // namespace usv_fusion::nmea

#pragma once
// SampleDecoder: one NMEA / VectorNav sentence in, up to two typed samples (samples.hpp) out.
//
// Outcome rules (every sentence is counted exactly once in DecodeCounters):
//   - invalid sentence or field               -> error != none, count 0, rejected[error]++
//   - valid, but a type not decoded here       -> Error::unsupported (GSV, ZDA, RMB, proprietary
//     (GSV, ZDA, proprietary $P..., AIS '!')      $P..., AIS '!', ...), count 0, rejected[unsupported]++
//   - a decoded type (messages.hpp)            -> error none, accepted[type]++, and
//       GGA, GLL -> GpsFix (always; position_valid=false and lat/lon NaN without a fix)
//       RMC      -> GpsFix (always) + GpsVelocity (when valid and speed present)
//       VTG      -> GpsVelocity (when speed present and mode not N/S/M)
//       GST      -> GpsNoise (when std_lat and std_lon present)
//       HDT/HDM/HDG -> CompassHeading (when heading present)
//       VNYMR/VNIMU -> ImuSample in FLU
//       GSA      -> nothing (validated only)
//     a decoded type that yields nothing (all-empty no-fix VTG/HDT, GSA) also bumps no_sample.
#include <array>
#include <cstdint>
#include <limits>
#include <string_view>

#include <usv_fusion/angles.hpp>
#include <usv_fusion/nmea/messages.hpp>
#include <usv_fusion/samples.hpp>

namespace usv_fusion::nmea {

struct DecodeOptions {
  bool lenient_checksum = false;  // accept a sentence without '*hh' (old devices)
};

struct DecodeResult {
  Error error = Error::none;
  int count = 0;                          // valid entries in samples
  std::array<SensorSample, 2> samples{};  // RMC can yield a GpsFix and a GpsVelocity
  bool ok() const { return error == Error::none; }
};

struct DecodeCounters {
  std::array<std::uint64_t, kNumSentenceTypes> accepted{};  // by SentenceType
  std::array<std::uint64_t, kNumErrors> rejected{};         // by Error (index 0 unused)
  std::uint64_t samples = 0;    // samples produced
  std::uint64_t no_sample = 0;  // accepted sentences that produced no sample
  std::uint64_t accepted_of(SentenceType t) const { return accepted[static_cast<std::size_t>(t)]; }
  std::uint64_t rejected_of(Error e) const { return rejected[static_cast<std::size_t>(e)]; }
  std::uint64_t accepted_total() const {
    std::uint64_t n = 0;
    for (auto v : accepted) n += v;
    return n;
  }
  std::uint64_t rejected_total() const {
    std::uint64_t n = 0;
    for (auto v : rejected) n += v;
    return n;
  }
  std::uint64_t total() const { return accepted_total() + rejected_total(); }
};

/// Fix qualities that are a measured position (GGA 1..6); manual (7) and simulation (8) are not.
constexpr bool is_measured_fix(int quality) { return quality >= 1 && quality <= 6; }
/// FAA mode letters that mean a measured position (NMEA 2.3+); '\0' = not sent.
constexpr bool is_measured_mode(char mode) { return mode != 'N' && mode != 'S' && mode != 'M'; }

// --- message -> sample conversions (pure functions, usable on their own) ---

inline GpsFix to_fix(const GgaMessage& m, double t) {
  GpsFix f;
  f.t = t;
  f.utc_s = m.utc_s;
  f.position_valid = m.lat_deg && m.lon_deg && m.fix_quality && is_measured_fix(*m.fix_quality);
  f.lat_deg = m.lat_deg.value_or(std::numeric_limits<double>::quiet_NaN());
  f.lon_deg = m.lon_deg.value_or(std::numeric_limits<double>::quiet_NaN());
  f.origin = Origin::gga;
  if (m.fix_quality) f.quality = static_cast<FixQuality>(*m.fix_quality);
  f.num_sats = m.num_sats;
  f.hdop = m.hdop;
  f.alt_m = m.alt_m;
  return f;
}

inline bool rmc_valid(const RmcMessage& m) {
  return m.status == 'A' && is_measured_mode(m.mode) && m.nav_status != 'V';
}

inline GpsFix to_fix(const RmcMessage& m, double t) {
  GpsFix f;
  f.t = t;
  f.utc_s = m.utc_s;
  f.position_valid = rmc_valid(m) && m.lat_deg && m.lon_deg;
  f.lat_deg = m.lat_deg.value_or(std::numeric_limits<double>::quiet_NaN());
  f.lon_deg = m.lon_deg.value_or(std::numeric_limits<double>::quiet_NaN());
  f.origin = Origin::rmc;
  f.quality = faa_mode_quality(m.mode);
  f.mag_variation_deg = m.mag_var_deg;
  return f;
}

inline GpsFix to_fix(const GllMessage& m, double t) {
  GpsFix f;
  f.t = t;
  f.utc_s = m.utc_s;
  f.position_valid = m.status == 'A' && is_measured_mode(m.mode) && m.lat_deg && m.lon_deg;
  f.lat_deg = m.lat_deg.value_or(std::numeric_limits<double>::quiet_NaN());
  f.lon_deg = m.lon_deg.value_or(std::numeric_limits<double>::quiet_NaN());
  f.origin = Origin::gll;
  f.quality = faa_mode_quality(m.mode);
  return f;
}

/// Magnetic heading when the variation is unknown: deviation applied when sent, is_true=false.
inline std::optional<CompassHeading> to_heading(const HdgMessage& m, double t) {
  if (!m.heading_mag_deg) return std::nullopt;
  CompassHeading h;
  h.t = t;
  h.origin = Origin::hdg;
  h.deviation_deg = m.deviation_deg;
  h.variation_deg = m.variation_deg;
  if (auto tr = m.heading_true_deg()) {
    h.heading_deg = *tr;
    h.is_true = true;
  } else {
    h.heading_deg = magnetic_to_true_deg(*m.heading_mag_deg, m.deviation_deg.value_or(0.0), 0.0);
    h.is_true = false;
  }
  return h;
}

inline ImuSample to_imu(const VnymrMessage& m, double t) {
  ImuSample s;
  s.t = t;
  s.accel_mps2 = frd_to_flu(m.accel_mps2);
  s.gyro_rps = frd_to_flu(m.gyro_rps);
  s.mag_gauss = frd_to_flu(m.mag_gauss);
  s.orientation = attitude_ned_frd_to_enu_flu(m.yaw_deg, m.pitch_deg, m.roll_deg);
  s.origin = Origin::vnymr;
  return s;
}

inline ImuSample to_imu(const VnimuMessage& m, double t) {
  ImuSample s;
  s.t = t;
  s.accel_mps2 = frd_to_flu(m.accel_mps2);
  s.gyro_rps = frd_to_flu(m.gyro_rps);
  s.mag_gauss = frd_to_flu(m.mag_gauss);
  s.origin = Origin::vnimu;
  return s;
}

class SampleDecoder {
 public:
  explicit SampleDecoder(DecodeOptions opt = {}) : opt_(opt) {}

  /// Decode one complete sentence (line ending optional). No heap allocation.
  DecodeResult decode(std::string_view sentence, double t_receive) {
    DecodeResult r;
    Sentence s;
    r.error = parse_sentence(sentence, s, opt_.lenient_checksum);
    if (r.error == Error::none) {
      const SentenceType type = sentence_type(s);
      r.error = decode_type(type, s, t_receive, r);
      if (r.error == Error::none) {
        ++counters_.accepted[static_cast<std::size_t>(type)];
        counters_.samples += static_cast<std::uint64_t>(r.count);
        if (r.count == 0) ++counters_.no_sample;
        return r;
      }
    }
    r.count = 0;
    ++counters_.rejected[static_cast<std::size_t>(r.error)];
    return r;
  }

  const DecodeCounters& counters() const { return counters_; }
  void reset_counters() { counters_ = DecodeCounters{}; }
  const DecodeOptions& options() const { return opt_; }

 private:
  template <class S> static void add(DecodeResult& r, S&& sample) {
    r.samples[static_cast<std::size_t>(r.count++)] = std::forward<S>(sample);
  }

  static Error decode_type(SentenceType type, const Sentence& s, double t, DecodeResult& r) {
    switch (type) {
      case SentenceType::gga: {
        GgaMessage m;
        if (Error e = parse_gga(s, m); e != Error::none) return e;
        add(r, to_fix(m, t));
        return Error::none;
      }
      case SentenceType::rmc: {
        RmcMessage m;
        if (Error e = parse_rmc(s, m); e != Error::none) return e;
        add(r, to_fix(m, t));
        if (rmc_valid(m) && m.sog_mps) {
          GpsVelocity v;
          v.t = t;
          v.utc_s = m.utc_s;
          v.speed_mps = *m.sog_mps;
          v.course_true_deg = m.cog_deg;
          v.origin = Origin::rmc;
          v.quality = faa_mode_quality(m.mode);
          add(r, v);
        }
        return Error::none;
      }
      case SentenceType::vtg: {
        VtgMessage m;
        if (Error e = parse_vtg(s, m); e != Error::none) return e;
        if (m.sog_mps && is_measured_mode(m.mode)) {
          GpsVelocity v;
          v.t = t;
          v.speed_mps = *m.sog_mps;
          v.course_true_deg = m.cog_true_deg;
          v.origin = Origin::vtg;
          v.quality = faa_mode_quality(m.mode);
          add(r, v);
        }
        return Error::none;
      }
      case SentenceType::gll: {
        GllMessage m;
        if (Error e = parse_gll(s, m); e != Error::none) return e;
        add(r, to_fix(m, t));
        return Error::none;
      }
      case SentenceType::gsa: {
        GsaMessage m;
        return parse_gsa(s, m);
      }
      case SentenceType::gst: {
        GstMessage m;
        if (Error e = parse_gst(s, m); e != Error::none) return e;
        if (m.std_lat_m && m.std_lon_m) {
          GpsNoise n;
          n.t = t;
          n.std_lat_m = *m.std_lat_m;
          n.std_lon_m = *m.std_lon_m;
          n.std_alt_m = m.std_alt_m;
          add(r, n);
        }
        return Error::none;
      }
      case SentenceType::hdt: {
        HdtMessage m;
        if (Error e = parse_hdt(s, m); e != Error::none) return e;
        if (m.heading_true_deg) {
          CompassHeading h;
          h.t = t;
          h.heading_deg = *m.heading_true_deg;
          h.is_true = true;
          h.origin = Origin::hdt;
          add(r, h);
        }
        return Error::none;
      }
      case SentenceType::hdm: {
        HdmMessage m;
        if (Error e = parse_hdm(s, m); e != Error::none) return e;
        if (m.heading_mag_deg) {
          CompassHeading h;
          h.t = t;
          h.heading_deg = *m.heading_mag_deg;
          h.is_true = false;
          h.origin = Origin::hdm;
          add(r, h);
        }
        return Error::none;
      }
      case SentenceType::hdg: {
        HdgMessage m;
        if (Error e = parse_hdg(s, m); e != Error::none) return e;
        if (auto h = to_heading(m, t)) add(r, *h);
        return Error::none;
      }
      case SentenceType::vnymr: {
        VnymrMessage m;
        if (Error e = parse_vnymr(s, m); e != Error::none) return e;
        add(r, to_imu(m, t));
        return Error::none;
      }
      case SentenceType::vnimu: {
        VnimuMessage m;
        if (Error e = parse_vnimu(s, m); e != Error::none) return e;
        add(r, to_imu(m, t));
        return Error::none;
      }
      case SentenceType::other: break;
    }
    return Error::unsupported;
  }

  DecodeOptions opt_;
  DecodeCounters counters_;
};

}  // namespace usv_fusion::nmea

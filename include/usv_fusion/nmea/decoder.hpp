#pragma once
// SampleDecoder: one NMEA / VectorNav sentence in, up to two typed samples (samples.hpp) out.
//
// Outcome rules (every sentence is counted exactly once in DecodeCounters):
//   - invalid sentence or required field      -> error != none, count 0, rejected[error]++
//   - valid, but a type not decoded here       -> Error::unsupported (GSV, ZDA, RMB, proprietary
//                                                 $P..., AIS '!', ...), count 0, rejected[unsupported]++
//   - a decoded type (messages.hpp)            -> error none, accepted[type]++, and
//       GGA, GLL -> GpsFix (always; position_valid=false and lat/lon NaN without a fix)
//       RMC      -> GpsFix (always) + GpsVelocity (when the fix is valid and speed present)
//       VTG      -> GpsVelocity (when speed present and the mode, if sent, is a measurement)
//       GST      -> GpsNoise (when std_lat and std_lon present)
//       HDT/HDM/HDG -> CompassHeading (when heading present)
//       VNYMR/VNIMU -> ImuSample in FLU
//       GSA      -> nothing (validated only)
//     a decoded type that yields nothing (all-empty no-fix VTG/HDT, GSA) also bumps no_sample;
//     informative fields left absent (gps.hpp) add to informative_dropped, GSA values after
//     VDOP that are not a system ID to gsa_unknown_trailing.
//
// Fix validity, one rule for every sentence type. quality is the GGA fix quality or the FAA mode
// letter (faa_mode_quality), set on every GpsFix / GpsVelocity whose sentence carries one.
// position_valid = lat and lon present, the receiver does not say void / no fix (RMC, GLL status
// 'A'; RMC navigational status not 'V'; GGA quality sent), and the quality, when sent, is a
// measurement (samples.hpp is_measurement: GPS, DGPS, PPS, RTK fixed / float). So modes E (dead
// reckoning), M (manual), S (simulator), N (none) and GGA qualities 0, 6, 7, 8 never give
// position_valid=true; their quality is still set, so the engine can tell why.
#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <string_view>
#include <type_traits>
#include <utility>

#include "usv_fusion/core/angles.hpp"
#include "usv_fusion/core/samples.hpp"
#include "usv_fusion/nmea/messages.hpp"

namespace usv_fusion::nmea {

struct DecodeOptions {
  bool lenient_checksum = false;  // accept a sentence without '*hh' (old devices)
};

struct DecodeResult {
  Error error = Error::none;
  int count = 0;                          // valid entries in samples
  std::array<SensorSample, 2> samples{};  // RMC can yield a GpsFix and a GpsVelocity
  int informative_dropped = 0;            // informative fields of this sentence left absent (gps.hpp)
  bool ok() const { return error == Error::none; }
};

struct DecodeCounters {
  std::array<std::uint64_t, kNumSentenceTypes> accepted{};  // by SentenceType
  std::array<std::uint64_t, kNumErrors> rejected{};         // by Error (index 0 unused)
  std::uint64_t samples = 0;    // samples produced
  std::uint64_t no_sample = 0;  // accepted sentences that produced no sample
  /// Informative fields (gps.hpp: e.g. RMC variation, mode, date) that were malformed, out of
  /// range or misplaced in accepted sentences: left absent, the sentence kept.
  std::uint64_t informative_dropped = 0;
  /// GSA values after VDOP that are not an NMEA 4.11 system ID (a receiver's own extra value,
  /// e.g. a 4th DOP): ignored, the sentence kept.
  std::uint64_t gsa_unknown_trailing = 0;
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

/// The decoder's one notion of a measured fix: a quality that is a measurement, or none sent
/// (an RMC/GLL/VTG older than NMEA 2.3 has no mode; its status field alone decides).
constexpr bool measured_or_unsent(const std::optional<FixQuality>& q) { return !q || is_measurement(*q); }

/// GGA quality field 0..8 as FixQuality; absent when not sent.
constexpr std::optional<FixQuality> gga_quality(const std::optional<int>& q) {
  if (!q || *q < 0 || *q > 8) return std::nullopt;
  return static_cast<FixQuality>(*q);
}

// --- message -> sample conversions (pure functions, usable on their own) ---

inline GpsFix to_fix(const GgaMessage& m, double t) {
  GpsFix f;
  f.t = t;
  f.utc_s = m.utc_s;
  f.quality = gga_quality(m.fix_quality);
  f.position_valid = m.lat_deg && m.lon_deg && f.quality && is_measurement(*f.quality);
  f.lat_deg = m.lat_deg.value_or(std::numeric_limits<double>::quiet_NaN());
  f.lon_deg = m.lon_deg.value_or(std::numeric_limits<double>::quiet_NaN());
  f.origin = Origin::gga;
  f.num_sats = m.num_sats;
  f.hdop = m.hdop;
  f.alt_m = m.alt_m;
  return f;
}

/// An RMC whose receiver claims a measured fix: status 'A', navigational status not 'V',
/// mode (when sent) a measurement. Its position and velocity are then usable.
inline bool rmc_valid(const RmcMessage& m) {
  return m.status == 'A' && m.nav_status != 'V' && measured_or_unsent(faa_mode_quality(m.mode));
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
  f.quality = faa_mode_quality(m.mode);
  f.position_valid = m.status == 'A' && measured_or_unsent(f.quality) && m.lat_deg && m.lon_deg;
  f.lat_deg = m.lat_deg.value_or(std::numeric_limits<double>::quiet_NaN());
  f.lon_deg = m.lon_deg.value_or(std::numeric_limits<double>::quiet_NaN());
  f.origin = Origin::gll;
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

namespace detail {
/// The rates and forces every VectorNav message carries, FRD to FLU.
template <class Message>
ImuSample imu_body(const Message& m, double t, Origin origin) {
  ImuSample s;
  s.t = t;
  s.accel_mps2 = frd_to_flu(m.accel_mps2);
  s.gyro_rps = frd_to_flu(m.gyro_rps);
  s.mag_gauss = frd_to_flu(m.mag_gauss);
  s.origin = origin;
  return s;
}
}  // namespace detail

inline ImuSample to_imu(const VnymrMessage& m, double t) {
  ImuSample s = detail::imu_body(m, t, Origin::vnymr);
  s.orientation = attitude_ned_frd_to_enu_flu(m.yaw_deg, m.pitch_deg, m.roll_deg);
  return s;
}

inline ImuSample to_imu(const VnimuMessage& m, double t) { return detail::imu_body(m, t, Origin::vnimu); }

/// RMC velocity: a speed with status A and a navigational status other than V (unsafe). A mode that
/// is not a measurement (E, M, S, N) is passed on in `quality`: the engine rejects and counts it
/// (one place decides, for every sentence type).
inline std::optional<GpsVelocity> to_velocity(const RmcMessage& m, double t) {
  if (m.status != 'A' || m.nav_status == 'V' || !m.sog_mps) return std::nullopt;
  GpsVelocity v;
  v.t = t;
  v.utc_s = m.utc_s;
  v.speed_mps = *m.sog_mps;
  v.course_true_deg = m.cog_deg;
  v.origin = Origin::rmc;
  v.quality = faa_mode_quality(m.mode);
  return v;
}

/// VTG velocity: a speed; its mode (when sent) in `quality`, for the engine to judge.
inline std::optional<GpsVelocity> to_velocity(const VtgMessage& m, double t) {
  const auto q = faa_mode_quality(m.mode);
  if (!m.sog_mps) return std::nullopt;
  GpsVelocity v;
  v.t = t;
  v.speed_mps = *m.sog_mps;
  v.course_true_deg = m.cog_true_deg;
  v.origin = Origin::vtg;
  v.quality = q;
  return v;
}

inline std::optional<GpsNoise> to_noise(const GstMessage& m, double t) {
  if (!m.std_lat_m || !m.std_lon_m) return std::nullopt;
  GpsNoise n;
  n.t = t;
  n.std_lat_m = *m.std_lat_m;
  n.std_lon_m = *m.std_lon_m;
  n.std_alt_m = m.std_alt_m;
  return n;
}

namespace detail {
/// A compass sample of a heading sentence that carries one heading (HDT true, HDM magnetic).
inline std::optional<CompassHeading> heading_sample(const std::optional<double>& deg, bool is_true, Origin origin,
                                                    double t) {
  if (!deg) return std::nullopt;
  CompassHeading h;
  h.t = t;
  h.heading_deg = *deg;
  h.is_true = is_true;
  h.origin = origin;
  return h;
}
}  // namespace detail

inline std::optional<CompassHeading> to_heading(const HdtMessage& m, double t) {
  return detail::heading_sample(m.heading_true_deg, true, Origin::hdt, t);
}

inline std::optional<CompassHeading> to_heading(const HdmMessage& m, double t) {
  return detail::heading_sample(m.heading_mag_deg, false, Origin::hdm, t);
}

// --- message -> the samples of one DecodeResult: one overload per message type ---

namespace detail {
template <class S> void add_sample(DecodeResult& r, S&& sample) {
  r.samples[static_cast<std::size_t>(r.count++)] = std::forward<S>(sample);
}
template <class S> void add_sample(DecodeResult& r, std::optional<S>&& sample) {
  if (sample) add_sample(r, std::move(*sample));
}
}  // namespace detail

inline void to_samples(const GgaMessage& m, double t, DecodeResult& r) { detail::add_sample(r, to_fix(m, t)); }
inline void to_samples(const RmcMessage& m, double t, DecodeResult& r) {
  detail::add_sample(r, to_fix(m, t));
  detail::add_sample(r, to_velocity(m, t));
}
inline void to_samples(const VtgMessage& m, double t, DecodeResult& r) { detail::add_sample(r, to_velocity(m, t)); }
inline void to_samples(const GllMessage& m, double t, DecodeResult& r) { detail::add_sample(r, to_fix(m, t)); }
inline void to_samples(const GsaMessage&, double, DecodeResult&) {}  // validated only
inline void to_samples(const GstMessage& m, double t, DecodeResult& r) { detail::add_sample(r, to_noise(m, t)); }
inline void to_samples(const HdtMessage& m, double t, DecodeResult& r) { detail::add_sample(r, to_heading(m, t)); }
inline void to_samples(const HdmMessage& m, double t, DecodeResult& r) { detail::add_sample(r, to_heading(m, t)); }
inline void to_samples(const HdgMessage& m, double t, DecodeResult& r) { detail::add_sample(r, to_heading(m, t)); }
inline void to_samples(const VnymrMessage& m, double t, DecodeResult& r) { detail::add_sample(r, to_imu(m, t)); }
inline void to_samples(const VnimuMessage& m, double t, DecodeResult& r) { detail::add_sample(r, to_imu(m, t)); }

class SampleDecoder {
 public:
  explicit SampleDecoder(DecodeOptions opt = {}) : opt_(opt) {}

  /// Decode one complete sentence (line ending optional). No heap allocation.
  DecodeResult decode(std::string_view sentence, double t_receive) {
    DecodeResult r;
    decode(sentence, t_receive, r);
    return r;
  }

  /// The same into r (its earlier contents replaced; Replay decodes into its line records).
  void decode(std::string_view sentence, double t_receive, DecodeResult& r) {
    r.count = 0;
    r.informative_dropped = 0;
    Sentence s;
    r.error = parse_sentence(sentence, s, opt_.lenient_checksum);
    if (r.error == Error::none) {
      const SentenceType type = sentence_type(s);
      r.error = parse_typed(type, s, [this, &r, t_receive](const auto& m) {
        to_samples(m, t_receive, r);
        r.informative_dropped = informative_dropped(m);
        counters_.informative_dropped += static_cast<std::uint64_t>(r.informative_dropped);
        if constexpr (std::is_same_v<std::decay_t<decltype(m)>, GsaMessage>)
          counters_.gsa_unknown_trailing += m.unknown_trailing;
      });
      if (r.error == Error::none) {
        ++counters_.accepted[static_cast<std::size_t>(type)];
        counters_.samples += static_cast<std::uint64_t>(r.count);
        if (r.count == 0) ++counters_.no_sample;
        return;
      }
    }
    r.count = 0;
    ++counters_.rejected[static_cast<std::size_t>(r.error)];
  }

  const DecodeCounters& counters() const { return counters_; }
  void reset_counters() { counters_ = DecodeCounters{}; }
  const DecodeOptions& options() const { return opt_; }

 private:
  DecodeOptions opt_;
  DecodeCounters counters_;
};

}  // namespace usv_fusion::nmea

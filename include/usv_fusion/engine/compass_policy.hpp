#pragma once
// CompassPolicy: one heading sentence type per compass, and the magnetic variation in force.
//   - A compass may send the same reading as HDT, HDG and HDM. They are not independent, so one
//     type is used: the most informative one seen within compass.timeout_s (HDT or a front end's
//     true heading, then HDG, then HDM); the others are counted as redundant. A second sample of
//     the used type with the same receive time (within 1 ms) is the same reading: redundant too.
//   - Variation (true = magnetic + deviation + variation, East positive; angles.hpp): the
//     sentence's own (HDG), else the GPS's (RMC), else compass.magnetic_variation_deg.
//   - HDT is what a GNSS compass sends: the bearing of its antenna baseline, which need not be
//     the bow's (compass.mount_offset_deg is subtracted), good to a few tenths of a degree
//     (compass.hdt_std_deg). The other types, and a front end's true heading, are unchanged.
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

#include "usv_fusion/core/angles.hpp"
#include "usv_fusion/core/samples.hpp"
#include "usv_fusion/engine/config/engine_config.hpp"

namespace usv_fusion {

enum class VariationSource : std::uint8_t { configured, gps, sentence };

constexpr const char* to_string(VariationSource s) {
  switch (s) {
    case VariationSource::configured: return "configured";
    case VariationSource::gps: return "gps";
    case VariationSource::sentence: return "sentence";
  }
  return "unknown";
}

struct MagneticVariation {
  double deg = 0.0;  // East positive
  VariationSource source = VariationSource::configured;
};

class CompassPolicy {
 public:
  explicit CompassPolicy(const CompassConfig& c) : c_(c) { variation_.deg = c.magnetic_variation_deg; }

  /// True when a more informative heading type of this compass is flowing (the sample is counted,
  /// not fused). Notes the sample's type either way.
  bool redundant(const CompassHeading& h) {
    const auto r = static_cast<std::size_t>(rank(h.origin));
    const bool repeat = std::abs(h.t - last_seen_[r]) < kSameReadingS;
    last_seen_[r] = h.t;
    for (std::size_t better = r + 1; better < kRanks; ++better)
      if (std::abs(h.t - last_seen_[better]) <= c_.timeout_s) return true;
    return repeat;
  }

  /// The RMC's variation (East positive), when the GPS sends one.
  void note_gps_variation(double deg) {
    if (std::isfinite(deg) && std::abs(deg) <= 180.0) gps_variation_ = deg;
  }

  /// True heading [deg] of h with the variation in force; updates variation().
  double true_heading_deg(const CompassHeading& h) {
    if (h.origin == Origin::hdt) return wrap_360(h.heading_deg - c_.mount_offset_deg);
    if (h.is_true) return h.heading_deg;
    if (h.variation_deg) variation_ = MagneticVariation{*h.variation_deg, VariationSource::sentence};
    else if (std::isfinite(gps_variation_)) variation_ = MagneticVariation{gps_variation_, VariationSource::gps};
    else variation_ = MagneticVariation{c_.magnetic_variation_deg, VariationSource::configured};
    return usv_fusion::true_heading_deg(h, variation_.deg);
  }

  /// The 1-sigma of h's heading [deg].
  double std_deg(const CompassHeading& h) const {
    return h.origin == Origin::hdt && c_.hdt_std_deg > 0.0 ? c_.hdt_std_deg : c_.std_deg;
  }

  /// The variation used for the last magnetic heading (the configured one before any).
  const MagneticVariation& variation() const { return variation_; }

  void reset() { last_seen_.fill(-std::numeric_limits<double>::infinity()); }

 private:
  static constexpr std::size_t kRanks = 3;
  static constexpr double kSameReadingS = 1e-3;
  static int rank(Origin o) {
    switch (o) {
      case Origin::hdm: return 0;
      case Origin::hdg: return 1;
      default: return 2;  // HDT, or a front end's true heading
    }
  }

  CompassConfig c_;
  std::array<double, kRanks> last_seen_{-std::numeric_limits<double>::infinity(),
                                        -std::numeric_limits<double>::infinity(),
                                        -std::numeric_limits<double>::infinity()};
  double gps_variation_ = std::numeric_limits<double>::quiet_NaN();
  MagneticVariation variation_;
};

}  // namespace usv_fusion

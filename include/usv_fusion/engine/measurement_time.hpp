#pragma once
// MeasurementTime: when a GPS sentence was measured, on the engine's receive-time clock
// (docs/design.md, Time). A fix is measured at its UTC epoch and received gps.latency_s or more later.
//   - Without UTC: t_measured = t_receive - gps.latency_s.
//   - With UTC (gps.align_utc): the receive clock's offset from UTC is tracked as the running
//     minimum of (t_receive - utc) over the last ~60 s (the least-delayed sentence), so every
//     sentence of one epoch (GGA, RMC, ... sent one after another on a slow serial line) gets the
//     same measurement time: t_measured = utc + min_offset - gps.latency_s. gps.latency_s is then
//     the smallest latency of the receiver (its constant part), which timestamps cannot reveal
//     (receive time and UTC are different clocks): it is configured.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>

#include "usv_fusion/engine/config/engine_config.hpp"

namespace usv_fusion {

class MeasurementTime {
 public:
  explicit MeasurementTime(const GpsConfig& c) : latency_(c.latency_s), align_(c.align_utc) { clear(); }

  /// The measurement time of a GPS sentence received at t (with its UTC of the day when sent).
  double of(double t_receive, const std::optional<double>& utc_s) {
    if (!align_ || !utc_s) return t_receive - latency_;
    double offset = t_receive - *utc_s;
    if (have_ref_) offset += 86400.0 * std::round((ref_offset_ - offset) / 86400.0);  // across midnight
    ref_offset_ = offset;
    have_ref_ = true;
    note(t_receive, offset);
    return *utc_s + min_offset() - latency_;
  }

  void clear() {
    for (auto& b : buckets_) b = Bucket{};
    have_ref_ = false;
  }

 private:
  static constexpr double kBucketS = 5.0;  // 12 buckets: the minimum over the last 55-60 s
  static constexpr std::size_t kBuckets = 12;
  struct Bucket {
    long index = std::numeric_limits<long>::min();
    double min = std::numeric_limits<double>::infinity();
  };

  /// The bucket of time t, bounded so that neither the cast nor newest_ - kBuckets can overflow
  /// for any finite t (UBSan: a receive time of -1e300 did).
  static long bucket_of(double t) {
    constexpr double kMaxIndex = 9.0e15;
    return static_cast<long>(std::clamp(std::floor(t / kBucketS), -kMaxIndex, kMaxIndex));
  }
  void note(double t, double offset) {
    const long k = bucket_of(t);
    const long n = static_cast<long>(kBuckets);
    Bucket& b = buckets_[static_cast<std::size_t>(((k % n) + n) % n)];
    if (b.index != k) b = Bucket{k, offset};
    else b.min = std::min(b.min, offset);
    newest_ = k;
  }
  double min_offset() const {
    double m = std::numeric_limits<double>::infinity();
    for (const Bucket& b : buckets_)
      if (b.index > newest_ - static_cast<long>(kBuckets)) m = std::min(m, b.min);
    return m;
  }

  double latency_;
  bool align_;
  std::array<Bucket, kBuckets> buckets_{};
  long newest_ = 0;
  bool have_ref_ = false;
  double ref_offset_ = 0.0;
};

}  // namespace usv_fusion

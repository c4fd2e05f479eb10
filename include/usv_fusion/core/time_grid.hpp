#pragma once
// TimeGrid: the times k * period of a fixed-rate output, k an integer. The replay emits its rows on
// it; the daemon's streams and the ROS node decimate by it. One rule for which grid point a time
// belongs to: a time within kTolerance periods of a grid time is on it, so that k * period computed
// in floating point, a ROS stamp converted to seconds, or a time read back from a decimal, lands on
// its own index rather than one below.
#include <cmath>
#include <cstdint>

namespace usv_fusion {

class TimeGrid {
 public:
  static constexpr double kTolerance = 1e-9;  // [periods]

  /// rate_hz > 0 (the callers check their own range).
  explicit TimeGrid(double rate_hz) : period_(1.0 / rate_hz) {}

  double period() const { return period_; }
  /// The time of grid point k.
  double time(std::int64_t k) const { return static_cast<double>(k) * period_; }
  /// The first grid point at or after t. |t / period| must fit an int64.
  std::int64_t at_or_after(double t) const { return static_cast<std::int64_t>(std::ceil(t / period_ - kTolerance)); }
  /// The grid interval [time(k), time(k + 1)) that holds t.
  std::int64_t interval(double t) const { return static_cast<std::int64_t>(std::floor(t / period_ + kTolerance)); }

 private:
  double period_;
};

}  // namespace usv_fusion

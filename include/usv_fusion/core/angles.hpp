#pragma once
// Angle conventions (docs/design.md, Headings), in one place.
//   State heading (yaw): ENU, radians, counter-clockwise from East, in (-pi, pi].
//   Compass / NMEA heading: degrees, clockwise from true North, in [0, 360).
#include <cmath>

namespace usv_fusion {

template <typename T> constexpr T kPi = T(3.14159265358979323846264338327950288);

template <typename T> constexpr T deg2rad(T d) { return d * (kPi<T> / T(180)); }
template <typename T> constexpr T rad2deg(T r) { return r * (T(180) / kPi<T>); }

/// Wrap an angle in radians to (-pi, pi].
template <typename T> inline T wrap_pi(T a) {
  if (a > -kPi<T> && a <= kPi<T>) return a;  // fast path, also keeps exact values
  a = std::remainder(a, T(2) * kPi<T>);      // [-pi, pi]
  if (a <= -kPi<T>) a += T(2) * kPi<T>;
  return a;
}

/// Wrap an angle in degrees to [0, 360).
template <typename T> inline T wrap_360(T d) {
  // |d| < 360: fmod would return d itself (it is exact), so skip it (the output's every heading)
  T w = (d > T(-360) && d < T(360)) ? d : std::fmod(d, T(360));
  if (w < T(0)) w += T(360);
  if (w >= T(360)) w -= T(360);  // fmod of a tiny negative can round to 360
  return w;
}

/// Compass heading (deg, clockwise from North) -> ENU yaw (rad, CCW from East): yaw = pi/2 - heading.
template <typename T> inline T heading_deg_to_yaw(T heading_deg) {
  return wrap_pi(kPi<T> / T(2) - deg2rad(heading_deg));
}

/// ENU yaw (rad) -> compass heading (deg, clockwise from North) in [0, 360).
template <typename T> inline T yaw_to_heading_deg(T yaw) {
  return wrap_360(T(90) - rad2deg(yaw));
}

/// Magnetic to true heading: true = magnetic + deviation + variation, East positive
/// (degrees). The one function that does this (docs/design.md, Headings).
template <typename T> inline T magnetic_to_true_deg(T magnetic_deg, T deviation_deg, T variation_deg) {
  return wrap_360(magnetic_deg + deviation_deg + variation_deg);
}

/// cos and sin of an angle, by Taylor series when it is small (|a| <= 0.5 rad: to the a^16 / a^15
/// terms, whose remainder is below 1e-19), else std::cos/sin. The sigma pairs' heading offsets and
/// an IMU batch's turn are usually a few degrees, where this is several times cheaper.
template <typename Scalar> inline void small_angle_cos_sin(Scalar a, Scalar& c, Scalar& s) {
  if (!(std::abs(a) <= Scalar(0.5))) {
    c = std::cos(a);
    s = std::sin(a);
    return;
  }
  const Scalar a2 = a * a;
  s = a + a * a2 * (Scalar(-1.0 / 6) + a2 * (Scalar(1.0 / 120) + a2 * (Scalar(-1.0 / 5040) + a2 * (Scalar(1.0 / 362880) +
      a2 * (Scalar(-1.0 / 39916800) + a2 * (Scalar(1.0 / 6227020800.0) + a2 * Scalar(-1.0 / 1307674368000.0)))))));
  c = Scalar(1) + a2 * (Scalar(-0.5) + a2 * (Scalar(1.0 / 24) + a2 * (Scalar(-1.0 / 720) + a2 * (Scalar(1.0 / 40320) +
      a2 * (Scalar(-1.0 / 3628800) + a2 * (Scalar(1.0 / 479001600) + a2 * (Scalar(-1.0 / 87178291200.0) +
      a2 * Scalar(1.0 / 20922789888000.0))))))));
}

}  // namespace usv_fusion

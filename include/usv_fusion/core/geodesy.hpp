#pragma once
// WGS-84 geodesy: geodetic <-> ECEF and a local East-North-Up tangent plane about a datum
// (the paper's navigation frame, Fig. 3; docs/design.md, Frames). Double precision, no
// allocation. Checked against GeographicLib::LocalCartesian in test/core/test_geodesy.cpp.
#include <Eigen/Core>
#include <cmath>

#include "usv_fusion/core/angles.hpp"

namespace usv_fusion {

/// WGS-84 ellipsoid constants.
namespace wgs84 {
inline constexpr double kA = 6378137.0;                    // semi-major axis [m]
inline constexpr double kF = 1.0 / 298.257223563;          // flattening
inline constexpr double kB = kA * (1.0 - kF);              // semi-minor axis [m]
inline constexpr double kE2 = kF * (2.0 - kF);             // first eccentricity squared
inline constexpr double kEp2 = kE2 / (1.0 - kE2);          // second eccentricity squared
}  // namespace wgs84

/// Geodetic coordinates: latitude and longitude in degrees, height above the ellipsoid in m.
struct Geodetic {
  double lat_deg = 0.0;
  double lon_deg = 0.0;
  double h_m = 0.0;
};

/// A horizontal position in degrees.
struct LatLon {
  double lat_deg = 0.0;
  double lon_deg = 0.0;
};

/// The two radii of curvature for sin(phi): prime vertical N = a / W and meridian
/// M = N (1 - e^2) / W^2, W^2 = 1 - e^2 sin^2(phi).
struct CurvatureRadii {
  double prime_vertical = 0.0, meridian = 0.0;
};
inline CurvatureRadii wgs84_radii(double sin_lat) {
  const double w2 = 1.0 - wgs84::kE2 * sin_lat * sin_lat;
  const double n = wgs84::kA / std::sqrt(w2);
  return {n, n * (1.0 - wgs84::kE2) / w2};
}

/// Prime-vertical radius of curvature N(phi) for sin(phi).
inline double wgs84_prime_vertical_radius(double sin_lat) { return wgs84_radii(sin_lat).prime_vertical; }

/// Sines and cosines of a latitude (sl, cl) and a longitude (so, co).
struct LatLonTrig {
  double sl = 0.0, cl = 1.0, so = 0.0, co = 1.0;
};

/// Geodetic -> ECEF from the sines and cosines, with N(lat) given (the one place of the formula).
inline Eigen::Vector3d geodetic_to_ecef(const LatLonTrig& t, double n, double h_m) {
  return {(n + h_m) * t.cl * t.co, (n + h_m) * t.cl * t.so, (n * (1.0 - wgs84::kE2) + h_m) * t.sl};
}

/// Geodetic (deg, deg, m) -> Earth-centred Earth-fixed (m).
inline Eigen::Vector3d geodetic_to_ecef(double lat_deg, double lon_deg, double h_m) {
  const double lat = deg2rad(lat_deg), lon = deg2rad(lon_deg);
  const LatLonTrig t{std::sin(lat), std::cos(lat), std::sin(lon), std::cos(lon)};
  return geodetic_to_ecef(t, wgs84_prime_vertical_radius(t.sl), h_m);
}

/// ECEF (m) -> geodetic. Bowring's parametric-latitude start, then fixed-point refinement of
/// the latitude; converges to far below a micrometre for points near the surface, and is
/// stable at the poles (the height uses the projection formula, not p / cos(lat)).
inline Geodetic ecef_to_geodetic(const Eigen::Vector3d& x) {
  using namespace wgs84;
  const double p = std::hypot(x.x(), x.y());
  Geodetic g;
  g.lon_deg = rad2deg(std::atan2(x.y(), x.x()));
  // Bowring (1976) initial value.
  const double beta = std::atan2(kA * x.z(), kB * p);
  const double sb = std::sin(beta), cb = std::cos(beta);
  double lat = std::atan2(x.z() + kEp2 * kB * sb * sb * sb, p - kE2 * kA * cb * cb * cb);
  for (int i = 0; i < 4; ++i) {
    const double sl = std::sin(lat);
    const double n = wgs84_prime_vertical_radius(sl);
    const double next = std::atan2(x.z() + kE2 * n * sl, p);
    if (std::abs(next - lat) < 1e-15) { lat = next; break; }
    lat = next;
  }
  const double sl = std::sin(lat), cl = std::cos(lat);
  const double n = wgs84_prime_vertical_radius(sl);
  g.lat_deg = rad2deg(lat);
  g.h_m = p * cl + x.z() * sl - wgs84::kA * wgs84::kA / n;  // = p cos + z sin - a^2/N
  return g;
}

/// Local East-North-Up tangent plane about a datum (lat0, lon0, h0).
///   forward/reverse: exact 3-D ENU <-> geodetic (the same map as GeographicLib's LocalCartesian).
///   to_en/from_en:   the filter's 2-D plane: a point on the datum-height surface (h = h0) maps to
///                    its (east, north) with "up" dropped; from_en is the exact inverse of to_en.
class LocalTangentPlane {
 public:
  LocalTangentPlane() : LocalTangentPlane(0.0, 0.0, 0.0) {}
  LocalTangentPlane(double lat0_deg, double lon0_deg, double h0_m = 0.0)
      : lat0_(lat0_deg), lon0_(lon0_deg), h0_(h0_m), origin_(geodetic_to_ecef(lat0_deg, lon0_deg, h0_m)) {
    const double sl = std::sin(deg2rad(lat0_deg)), cl = std::cos(deg2rad(lat0_deg));
    const double so = std::sin(deg2rad(lon0_deg)), co = std::cos(deg2rad(lon0_deg));
    // Rows: East, North, Up unit vectors in ECEF.
    r_ << -so, co, 0.0,
          -sl * co, -sl * so, cl,
          cl * co, cl * so, sl;
    const CurvatureRadii r0 = wgs84_radii(sl);
    near_pole_ = !(cl >= 0.01);
    lat_per_north_ = 1.0 / (r0.meridian + h0_m);
    lon_per_east_ = near_pole_ ? 0.0 : 1.0 / ((r0.prime_vertical + h0_m) * cl);
  }

  double lat0_deg() const { return lat0_; }
  double lon0_deg() const { return lon0_; }
  double h0_m() const { return h0_; }

  /// Geodetic -> ENU (m) about the datum.
  Eigen::Vector3d forward(double lat_deg, double lon_deg, double h_m) const {
    return r_ * (geodetic_to_ecef(lat_deg, lon_deg, h_m) - origin_);
  }
  Eigen::Vector3d forward(const Geodetic& g) const { return forward(g.lat_deg, g.lon_deg, g.h_m); }

  /// ENU (m) -> geodetic.
  Geodetic reverse(const Eigen::Vector3d& enu) const {
    return ecef_to_geodetic(origin_ + r_.transpose() * enu);
  }

  /// The filter's plane: (east, north) of the point (lat, lon, h0).
  Eigen::Vector2d to_en(double lat_deg, double lon_deg) const {
    return forward(lat_deg, lon_deg, h0_).head<2>();
  }
  Eigen::Vector2d to_en(const LatLon& p) const { return to_en(p.lat_deg, p.lon_deg); }

  /// Exact inverse of to_en: the point at height h0 whose (east, north) is `en`; to_en of it is
  /// `en` to ~1e-9 m, the rounding of the ECEF coordinates. Newton's method on (lat, lon), whose
  /// Jacobian is exact: d(ECEF)/d(lat) = (M + h0) times the local north, d(ECEF)/d(lon) =
  /// (N + h0) cos(lat) times the local east (M, N: the radii of curvature). From the plane's
  /// first-order map it takes one or two steps within 20 km, each one sin/cos of lat and of lon,
  /// where from_en_along_up's search takes several atan2 (BENCHMARKS.md has the cost). Within about
  /// 60 km of a pole, where lon is ill-conditioned, and should a step not converge: that search.
  LatLon from_en(const Eigen::Vector2d& en) const {
    if (near_pole_) return from_en_along_up(en);
    double lat = deg2rad(lat0_) + en.y() * lat_per_north_, lon = deg2rad(lon0_) + en.x() * lon_per_east_;
    for (int i = 0; i < 6; ++i) {
      const LatLonTrig t{std::sin(lat), std::cos(lat), std::sin(lon), std::cos(lon)};
      const CurvatureRadii r = wgs84_radii(t.sl);
      const Eigen::Vector3d d = geodetic_to_ecef(t, r.prime_vertical, h0_) - origin_;
      const double re = en.x() - r_.row(0).dot(d), rn = en.y() - r_.row(1).dot(d);
      const Eigen::Vector3d d_lat = (r.meridian + h0_) * Eigen::Vector3d(-t.sl * t.co, -t.sl * t.so, t.cl);
      const Eigen::Vector3d d_lon = (r.prime_vertical + h0_) * t.cl * Eigen::Vector3d(-t.so, t.co, 0.0);
      const double a = r_.row(0).dot(d_lat), b = r_.row(0).dot(d_lon);  // d(east, north)/d(lat, lon)
      const double c = r_.row(1).dot(d_lat), e = r_.row(1).dot(d_lon);
      const double det = a * e - b * c;
      const double step_lat = (e * re - b * rn) / det, step_lon = (a * rn - c * re) / det;
      if (!std::isfinite(step_lat) || !std::isfinite(step_lon)) break;
      lat += step_lat;
      lon += step_lon;
      // Quadratic convergence: after a step below 1e-9 rad (6 mm) the error is ~1e-18 rad.
      if (std::abs(step_lat) + std::abs(step_lon) < 1e-9) {
        double lon_deg = rad2deg(lon);
        if (lon_deg > 180.0) lon_deg -= 360.0;
        if (lon_deg <= -180.0) lon_deg += 360.0;
        return {rad2deg(lat), lon_deg};
      }
    }
    return from_en_along_up(en);
  }

  /// from_en by a search along the local up line (east, north, u) for the u at which the geodetic
  /// height is h0 (the tangent plane rises above the ellipsoid, ~31 m at 20 km); dh/du = cos(angle
  /// between the two normals) ~ 1, so one or two Newton steps reach a horizontal error < 1e-8 m.
  /// Defined at the poles too; from_en uses it there (test_geodesy compares the two).
  LatLon from_en_along_up(const Eigen::Vector2d& en) const {
    const Eigen::Vector3d base = origin_ + r_.transpose() * Eigen::Vector3d(en.x(), en.y(), 0.0);
    const Eigen::Vector3d up = r_.row(2).transpose();
    // Start from the sphere's sag below the plane, -(e^2 + n^2) / 2R, so one or two steps suffice.
    double u = -en.squaredNorm() / (2.0 * (wgs84_prime_vertical_radius(std::sin(deg2rad(lat0_))) + h0_));
    Geodetic g = ecef_to_geodetic(base + u * up);
    for (int i = 0; i < 6; ++i) {
      const double dh = g.h_m - h0_;
      if (std::abs(dh) < 1e-6) break;  // horizontal effect ~ dh * 0.003 at 20 km: < 1e-8 m
      // Slope dh/du = up0 . n(lat, lon), the cosine between datum up and local normal.
      const double lat = deg2rad(g.lat_deg), lon = deg2rad(g.lon_deg);
      const Eigen::Vector3d n(std::cos(lat) * std::cos(lon), std::cos(lat) * std::sin(lon), std::sin(lat));
      u -= dh / up.dot(n);
      g = ecef_to_geodetic(base + u * up);
    }
    return {g.lat_deg, g.lon_deg};
  }

 private:
  double lat0_, lon0_, h0_;
  Eigen::Vector3d origin_;
  Eigen::Matrix3d r_;  // ECEF -> ENU rotation
  // from_en's start: the plane's first-order map at the datum, 1 / (M0 + h0) and 1 / ((N0 + h0) cos lat0).
  double lat_per_north_ = 0.0, lon_per_east_ = 0.0;
  bool near_pole_ = false;  // cos(lat0) < 0.01: from_en searches along up
};

}  // namespace usv_fusion

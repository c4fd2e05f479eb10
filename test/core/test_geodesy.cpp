// Geodesy against GeographicLib's LocalCartesian (test-only dependency), plus round trips.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "usv_fusion/core/geodesy.hpp"

#ifdef USV_FUSION_HAVE_GEOGRAPHICLIB
#include <GeographicLib/Geocentric.hpp>
#include <GeographicLib/LocalCartesian.hpp>
#endif

using usv_fusion::LocalTangentPlane;

namespace {

struct Datum { double lat, lon, h; const char* name; };

const std::vector<Datum>& datums() {
  static const std::vector<Datum> d = {
      {50.80, -1.30, 0.0, "Solent"},
      {50.8132, -1.2789, 47.3, "Solent (ellipsoidal height)"},
      {0.0, 0.0, 0.0, "equator, Greenwich"},
      {-33.86, 151.21, 20.0, "Sydney"},
      {78.22, 15.65, 10.0, "Svalbard (high latitude)"},
      {-77.85, 166.67, 5.0, "McMurdo (high southern latitude)"},
      {64.15, -21.95, 0.0, "Reykjavik"},
      {37.8, -122.4, -30.0, "San Francisco, negative height"},
      {10.0, 179.99, 0.0, "near the antimeridian"},
  };
  return d;
}

// Points in all directions out to 20 km: 16 bearings x 7 ranges, heights -50..+100 m.
struct Offset { double east, north, up; };
std::vector<Offset> offsets() {
  std::vector<Offset> o;
  const double ranges[] = {0.0, 1.0, 150.0, 1000.0, 5000.0, 12000.0, 20000.0};
  for (int b = 0; b < 16; ++b) {
    const double az = b * (2.0 * M_PI / 16.0) + 0.1;
    for (double r : ranges) o.push_back({r * std::sin(az), r * std::cos(az), -50.0 + 10.0 * b});
  }
  return o;
}

}  // namespace

TEST(Geodesy, EcefRoundTrip) {
  for (double lat = -90.0; lat <= 90.0; lat += 7.5)
    for (double lon = -180.0; lon < 180.0; lon += 33.0)
      for (double h : {-100.0, 0.0, 50.0, 9000.0}) {
        const Eigen::Vector3d x = usv_fusion::geodetic_to_ecef(lat, lon, h);
        const auto g = usv_fusion::ecef_to_geodetic(x);
        const Eigen::Vector3d y = usv_fusion::geodetic_to_ecef(g.lat_deg, g.lon_deg, g.h_m);
        EXPECT_LT((x - y).norm(), 1e-6) << lat << " " << lon << " " << h;
        EXPECT_NEAR(g.h_m, h, 1e-6);
        EXPECT_NEAR(g.lat_deg, lat, 1e-11);
      }
}

#ifdef USV_FUSION_HAVE_GEOGRAPHICLIB
TEST(Geodesy, EcefMatchesGeographicLib) {
  const auto& ref = GeographicLib::Geocentric::WGS84();
  for (double lat = -89.0; lat <= 89.0; lat += 11.0)
    for (double lon = -179.0; lon < 180.0; lon += 47.0) {
      double x, y, z;
      ref.Forward(lat, lon, 25.0, x, y, z);
      const Eigen::Vector3d e = usv_fusion::geodetic_to_ecef(lat, lon, 25.0);
      EXPECT_LT((e - Eigen::Vector3d(x, y, z)).norm(), 1e-6);
    }
}

TEST(Geodesy, ForwardReverseMatchLocalCartesianWithin20km) {
  int checked = 0;
  for (const auto& d : datums()) {
    GeographicLib::LocalCartesian lc(d.lat, d.lon, d.h);
    const LocalTangentPlane ltp(d.lat, d.lon, d.h);
    for (const auto& o : offsets()) {
      // A geodetic point made by GeographicLib, then mapped by both.
      double lat, lon, h;
      lc.Reverse(o.east, o.north, o.up, lat, lon, h);
      const Eigen::Vector3d enu = ltp.forward(lat, lon, h);
      EXPECT_LT((enu - Eigen::Vector3d(o.east, o.north, o.up)).norm(), 1e-3) << d.name;
      const auto g = ltp.reverse(Eigen::Vector3d(o.east, o.north, o.up));
      // Compare the reverse result in metres (through GeographicLib's forward).
      double x, y, z;
      lc.Forward(g.lat_deg, g.lon_deg, g.h_m, x, y, z);
      EXPECT_LT((Eigen::Vector3d(x, y, z) - Eigen::Vector3d(o.east, o.north, o.up)).norm(), 1e-3) << d.name;
      EXPECT_NEAR(g.h_m, h, 1e-3) << d.name;
      ++checked;
    }
  }
  EXPECT_EQ(checked, static_cast<int>(datums().size() * offsets().size()));
}

TEST(Geodesy, ToEnMatchesLocalCartesianAtDatumHeight) {
  for (const auto& d : datums()) {
    GeographicLib::LocalCartesian lc(d.lat, d.lon, d.h);
    const LocalTangentPlane ltp(d.lat, d.lon, d.h);
    for (const auto& o : offsets()) {
      // Point on the datum-height surface roughly o.east, o.north from the datum.
      double lat, lon, h;
      lc.Reverse(o.east, o.north, 0.0, lat, lon, h);
      double x, y, z;
      lc.Forward(lat, lon, d.h, x, y, z);  // same lat/lon, at h0
      const Eigen::Vector2d en = ltp.to_en(lat, lon);
      EXPECT_NEAR(en.x(), x, 1e-3) << d.name;
      EXPECT_NEAR(en.y(), y, 1e-3) << d.name;
      // from_en is the exact inverse of to_en: back to the same lat/lon.
      const auto back = ltp.from_en(en);
      double x2, y2, z2;
      lc.Forward(back.lat_deg, back.lon_deg, d.h, x2, y2, z2);
      EXPECT_LT(std::hypot(x2 - x, y2 - y), 1e-3) << d.name;
      EXPECT_LT(std::abs(z2 - z), 1e-3) << d.name;  // on the datum-height surface
    }
  }
}
#else
TEST(Geodesy, ForwardReverseMatchLocalCartesianWithin20km) {
  GTEST_SKIP() << "GeographicLib not found at configure time: reference comparison skipped";
}
#endif

TEST(Geodesy, FromEnIsExactInverseOfToEn) {
  for (const auto& d : datums()) {
    const LocalTangentPlane ltp(d.lat, d.lon, d.h);
    for (const auto& o : offsets()) {
      const Eigen::Vector2d en(o.east, o.north);
      const auto p = ltp.from_en(en);
      const Eigen::Vector2d en2 = ltp.to_en(p.lat_deg, p.lon_deg);
      EXPECT_LT((en2 - en).norm(), 1e-6) << d.name << " " << o.east << " " << o.north;
    }
  }
}

TEST(Geodesy, FromEnNewtonAgreesWithTheSearchAlongUpToTheRoundingOfEcef) {
  // from_en (Newton on lat, lon) and from_en_along_up (the search along the up line) are two ways
  // to the same point: they agree, and invert to_en, to the ECEF coordinates' rounding (~1e-9 m).
  double worst = 0.0;
  for (const auto& d : datums()) {
    const LocalTangentPlane ltp(d.lat, d.lon, d.h);
    for (const auto& o : offsets()) {
      const Eigen::Vector2d en(o.east, o.north);
      const auto a = ltp.from_en(en), b = ltp.from_en_along_up(en);
      EXPECT_LT((ltp.to_en(a) - en).norm(), 1e-8) << d.name << " " << o.east << " " << o.north;
      const double apart = (ltp.to_en(a) - ltp.to_en(b)).norm();
      EXPECT_LT(apart, 1e-8) << d.name << " " << o.east << " " << o.north;
      EXPECT_GT(a.lon_deg, -180.0) << d.name;
      EXPECT_LE(a.lon_deg, 180.0) << d.name;
      worst = std::max(worst, apart);
    }
  }
  EXPECT_GT(worst, 0.0) << "the two methods should not be the same code";
}

TEST(Geodesy, FromEnNearThePolesAndAcrossTheAntimeridian) {
  for (const double lat0 : {89.5, 89.995, 90.0, -90.0}) {  // cos(lat0) < 0.01: the search along up
    const LocalTangentPlane ltp(lat0, 30.0, 0.0);
    for (const auto& o : offsets()) {
      const Eigen::Vector2d en(o.east, o.north);
      const auto p = ltp.from_en(en);
      EXPECT_LT((ltp.to_en(p) - en).norm(), 1e-6) << lat0 << " " << o.east << " " << o.north;
    }
  }
  const LocalTangentPlane ltp(10.0, 179.99, 0.0);
  const auto east = ltp.from_en(Eigen::Vector2d(5000.0, 0.0));  // 0.0457 deg east: past 180
  EXPECT_NEAR(east.lon_deg, -179.9643, 1e-3);
  EXPECT_LT((ltp.to_en(east) - Eigen::Vector2d(5000.0, 0.0)).norm(), 1e-8);
}

TEST(Geodesy, ReverseAtZeroUpIsNotFromEn) {
  // The tangent plane rises above the ellipsoid: reverse(e, n, 0) at 20 km is ~31 m above h0,
  // so it is not the inverse of to_en; from_en lands on the h0 surface, ~31 m below the plane.
  const LocalTangentPlane ltp(50.8, -1.3, 0.0);
  const auto g = ltp.reverse(Eigen::Vector3d(20000.0, 0.0, 0.0));
  EXPECT_GT(g.h_m, 25.0);
  EXPECT_LT(g.h_m, 40.0);
  const auto p = ltp.from_en(Eigen::Vector2d(20000.0, 0.0));
  EXPECT_NEAR(ltp.forward(p.lat_deg, p.lon_deg, 0.0).z(), -g.h_m, 0.5);  // plane is above the point
  EXPECT_LT((ltp.to_en(p.lat_deg, p.lon_deg) - Eigen::Vector2d(20000.0, 0.0)).norm(), 1e-6);
}

TEST(Geodesy, DatumMapsToOriginAndAxesPointEastNorth) {
  const LocalTangentPlane ltp(50.8, -1.3, 10.0);
  EXPECT_LT(ltp.forward(50.8, -1.3, 10.0).norm(), 1e-9);
  const Eigen::Vector2d north = ltp.to_en(50.81, -1.3);  // 0.01 deg N ~ 1112 m
  EXPECT_NEAR(north.x(), 0.0, 1e-6);
  EXPECT_NEAR(north.y(), 1112.0, 2.0);
  const Eigen::Vector2d east = ltp.to_en(50.8, -1.29);   // 0.01 deg E ~ 704 m at 50.8 N
  EXPECT_NEAR(east.x(), 704.0, 2.0);
  EXPECT_GT(east.x(), 0.0);
}

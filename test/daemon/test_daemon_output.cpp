// The output formats the daemon streams (include/usv_fusion/output/): fused NMEA ($INGGA,
// $INRMC, $INHDT, $INVTG) and the JSON line, tested on their own: checksums recomputed
// independently, field values, round trips through the library's own parser, the JSON fields
// against fuse_log's CSV writer, the UTC calendar against gmtime, and no allocation.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <new>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "usv_fusion/nmea/decoder.hpp"
#include "usv_fusion/nmea/messages.hpp"
#include "usv_fusion/nmea/sentence_writer.hpp"
#include "usv_fusion/output/csv.hpp"
#include "usv_fusion/output/json_line.hpp"
#include "usv_fusion/output/nav_nmea.hpp"

#include "support/alloc_counter.hpp"

using namespace usv_fusion;
using namespace usv_fusion::output;

namespace {

// Independent checksum check: the XOR between '$' and '*' against the two hex digits.
bool checksum_ok(std::string_view s) {
  const auto star = s.rfind('*');
  if (s.empty() || s[0] != '$' || star == std::string_view::npos || star + 3 != s.size()) return false;
  unsigned c = 0;
  for (std::size_t i = 1; i < star; ++i) c ^= static_cast<unsigned char>(s[i]);
  return std::stoul(std::string(s.substr(star + 1)), nullptr, 16) == c;
}

std::vector<std::string> split_crlf(std::string_view block) {
  std::vector<std::string> out;
  while (!block.empty()) {
    const auto e = block.find("\r\n");
    if (e == std::string_view::npos) {
      out.emplace_back(block);
      break;
    }
    out.emplace_back(block.substr(0, e));
    block.remove_prefix(e + 2);
  }
  return out;
}

NavState aided_state() {
  NavState s;
  s.t = 1234.5;
  s.flags = kNavInitialised | kNavGpsAided | kNavCompassAided | kNavImuOk;
  s.lat_deg = 50.7912345678;
  s.lon_deg = -1.2654321987;
  s.east_m = 123.456;
  s.north_m = -78.9;
  s.ve_mps = 3.0;
  s.vn_mps = -4.0;  // 5 m/s towards 143.13 deg
  s.heading_deg = 147.25;
  s.yaw_rad = heading_deg_to_yaw(s.heading_deg);
  s.std_east_m = 0.61;
  s.std_north_m = 0.72;
  s.std_ve_mps = 0.043;
  s.std_vn_mps = 0.041;
  s.std_heading_deg = 0.16;
  return s;
}

const UtcTime kUtc{10 * 3600 + 23 * 60 + 45.67, 3, 6, 2024};

nmea::DecodeResult decode(const std::string& line) {
  nmea::SampleDecoder d;
  return d.decode(line, 1.0);
}

/// The text of a JSON member's value ("key":value), as written.
std::string json_raw(const std::string& obj, const std::string& key) {
  const std::string k = "\"" + key + "\":";
  const auto p = obj.find(k);
  if (p == std::string::npos) return "<missing>";
  const auto b = p + k.size();
  const auto e = obj.find_first_of(",}", b);
  return obj.substr(b, e - b);
}

}  // namespace

TEST(UtcCalendar, KnownDates) {
  auto u = utc_from_unix(0.0);
  EXPECT_EQ(u.year, 1970);
  EXPECT_EQ(u.month, 1);
  EXPECT_EQ(u.day, 1);
  u = utc_from_unix(951782400.0 + 3723.5);  // 2000-02-29 01:02:03.5
  EXPECT_EQ(u.year, 2000);
  EXPECT_EQ(u.month, 2);
  EXPECT_EQ(u.day, 29);
  EXPECT_DOUBLE_EQ(u.seconds_of_day, 3723.5);
  u = utc_from_unix(4102444799.0);  // 2099-12-31 23:59:59
  EXPECT_EQ(u.year, 2099);
  EXPECT_EQ(u.month, 12);
  EXPECT_EQ(u.day, 31);
  EXPECT_DOUBLE_EQ(u.seconds_of_day, 86399.0);
}

TEST(UtcCalendar, AgreesWithGmtimeOverTwoCenturies) {
  std::mt19937_64 rng(11);
  std::uniform_int_distribution<long long> dist(0, 7258118400LL);  // 1970 .. 2200
  for (int i = 0; i < 20000; ++i) {
    const std::time_t t = static_cast<std::time_t>(dist(rng));
    std::tm tm{};
    ASSERT_NE(gmtime_r(&t, &tm), nullptr);
    const UtcTime u = utc_from_unix(static_cast<double>(t));
    ASSERT_EQ(u.year, tm.tm_year + 1900) << t;
    ASSERT_EQ(u.month, tm.tm_mon + 1) << t;
    ASSERT_EQ(u.day, tm.tm_mday) << t;
    ASSERT_DOUBLE_EQ(u.seconds_of_day, tm.tm_hour * 3600.0 + tm.tm_min * 60.0 + tm.tm_sec) << t;
  }
}

TEST(SentenceWriterAdditions, HdtAndVtgRoundTrip) {
  nmea::SentenceWriter w;
  nmea::HdtData h;
  h.heading_true_deg = 271.4;
  const std::string hdt(nmea::write_hdt(w, h));
  EXPECT_EQ(hdt.substr(0, hdt.rfind('*')), "$HEHDT,271.4,T");
  EXPECT_TRUE(checksum_ok(hdt)) << hdt;

  nmea::VtgData v;
  v.cog_true_deg = 84.3;
  v.sog_mps = 6.0;
  v.mode = 'D';
  const std::string vtg(nmea::write_vtg(w, v));
  EXPECT_EQ(vtg.substr(0, vtg.rfind('*')), "$GPVTG,84.30,T,,M,11.663,N,21.600,K,D");
  EXPECT_TRUE(checksum_ok(vtg)) << vtg;
  nmea::Sentence s;
  ASSERT_EQ(nmea::parse_sentence(vtg, s, false), nmea::Error::none);
  nmea::VtgMessage m;
  ASSERT_EQ(nmea::parse_vtg(s, m), nmea::Error::none);
  EXPECT_NEAR(*m.sog_mps, 6.0, 0.5e-3 / nmea::kKnotsPerMps);
  EXPECT_NEAR(*m.cog_true_deg, 84.3, 1e-9);
  EXPECT_FALSE(m.cog_mag_deg.has_value());
  EXPECT_EQ(m.mode, 'D');
}

TEST(NavNmea, AidedStateRoundTripsThroughTheDecoder) {
  const NavState s = aided_state();
  NavNmeaComposer c;
  const auto lines = split_crlf(c.compose(s, kUtc));
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines[0].substr(0, 7), "$INGGA,");
  EXPECT_EQ(lines[1].substr(0, 7), "$INRMC,");
  EXPECT_EQ(lines[2].substr(0, 7), "$INHDT,");
  EXPECT_EQ(lines[3].substr(0, 7), "$INVTG,");
  for (const auto& l : lines) EXPECT_TRUE(checksum_ok(l)) << l;

  const double half_last_minute_digit_deg = 0.5e-5 / 60.0;
  {
    const auto r = decode(lines[0]);
    ASSERT_EQ(r.error, nmea::Error::none) << lines[0];
    ASSERT_EQ(r.count, 1);
    const auto& f = std::get<GpsFix>(r.samples[0]);
    EXPECT_TRUE(f.has_position());
    EXPECT_NEAR(f.lat_deg, s.lat_deg, half_last_minute_digit_deg + 1e-12);
    EXPECT_NEAR(f.lon_deg, s.lon_deg, half_last_minute_digit_deg + 1e-12);
    EXPECT_EQ(f.quality, FixQuality::gps);
    EXPECT_NEAR(*f.utc_s, kUtc.seconds_of_day, 0.005 + 1e-9);
    EXPECT_FALSE(f.num_sats.has_value());  // not known to the fusion: empty, not a made-up number
    EXPECT_FALSE(f.hdop.has_value());
    EXPECT_FALSE(f.alt_m.has_value());
  }
  {
    const auto r = decode(lines[1]);
    ASSERT_EQ(r.error, nmea::Error::none) << lines[1];
    ASSERT_EQ(r.count, 2);
    const auto& f = std::get<GpsFix>(r.samples[0]);
    const auto& v = std::get<GpsVelocity>(r.samples[1]);
    EXPECT_NEAR(f.lat_deg, s.lat_deg, half_last_minute_digit_deg + 1e-12);
    EXPECT_NEAR(f.lon_deg, s.lon_deg, half_last_minute_digit_deg + 1e-12);
    EXPECT_EQ(f.quality, FixQuality::gps);
    EXPECT_FALSE(f.mag_variation_deg.has_value());
    EXPECT_NEAR(v.speed_mps, 5.0, 0.5e-3 / nmea::kKnotsPerMps + 1e-12);
    EXPECT_NEAR(*v.course_true_deg, rad2deg(std::atan2(3.0, -4.0)), 0.005 + 1e-9);
  }
  EXPECT_NE(lines[1].find(",030624,,,A*"), std::string::npos) << lines[1];
  {
    const auto r = decode(lines[2]);
    ASSERT_EQ(r.count, 1) << lines[2];
    const auto& h = std::get<CompassHeading>(r.samples[0]);
    EXPECT_TRUE(h.is_true);
    EXPECT_NEAR(h.heading_deg, s.heading_deg, 0.05 + 1e-9);
  }
  {
    const auto r = decode(lines[3]);
    ASSERT_EQ(r.count, 1) << lines[3];
    const auto& v = std::get<GpsVelocity>(r.samples[0]);
    EXPECT_NEAR(v.speed_mps, 5.0, 0.5e-3 / nmea::kKnotsPerMps + 1e-12);
    EXPECT_NEAR(*v.course_true_deg, 143.13, 0.005 + 1e-9);
    EXPECT_EQ(v.quality, FixQuality::gps);
  }
}

TEST(NavNmea, DeadReckoningIsEstimatedAndUninitialisedIsNoFix) {
  NavState dr = aided_state();
  dr.flags = kNavInitialised | kNavDeadReckoning | kNavImuOk;
  NavNmeaComposer c;
  auto lines = split_crlf(c.compose(dr, kUtc));
  ASSERT_EQ(lines.size(), 4u);
  {
    const auto r = decode(lines[0]);
    ASSERT_EQ(r.count, 1);
    EXPECT_EQ(std::get<GpsFix>(r.samples[0]).quality, FixQuality::estimated);
  }
  EXPECT_NE(lines[1].find(",,,E*"), std::string::npos) << lines[1];
  EXPECT_NE(lines[3].find(",K,E*"), std::string::npos) << lines[3];

  NavState none;  // not initialised: no position, no heading, no velocity, status V / mode N
  none.t = 5.0;
  lines = split_crlf(c.compose(none, kUtc));
  ASSERT_EQ(lines.size(), 4u);
  for (const auto& l : lines) EXPECT_TRUE(checksum_ok(l)) << l;
  for (const auto& l : lines) {
    const auto r = decode(l);
    EXPECT_EQ(r.error, nmea::Error::none) << l;
    for (int i = 0; i < r.count; ++i) {
      if (auto* f = std::get_if<GpsFix>(&r.samples[static_cast<std::size_t>(i)])) {
        EXPECT_FALSE(f->has_position()) << l;
      }
      EXPECT_FALSE(std::holds_alternative<CompassHeading>(r.samples[static_cast<std::size_t>(i)])) << l;
      EXPECT_FALSE(std::holds_alternative<GpsVelocity>(r.samples[static_cast<std::size_t>(i)])) << l;
    }
  }
  EXPECT_EQ(lines[0].substr(0, lines[0].rfind('*')), "$INGGA,102345.67,,,,,0,,,,,,,,");
  EXPECT_EQ(lines[2].substr(0, lines[2].rfind('*')), "$INHDT,,T");
}

TEST(NavNmea, AnglesWrapAfterRoundingAndHemispheres) {
  NavState s = aided_state();
  s.heading_deg = 359.97;
  s.lat_deg = -33.8568;
  s.lon_deg = 151.2153;
  s.ve_mps = -1e-4;  // course 359.9989 -> 0.00, not 360.00
  s.vn_mps = 5.0;
  NavNmeaComposer c;
  const auto lines = split_crlf(c.compose(s, kUtc));
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_NE(lines[0].find(",3351.40800,S,15112.91800,E,"), std::string::npos) << lines[0];
  EXPECT_EQ(lines[2].substr(0, lines[2].rfind('*')), "$INHDT,0.0,T");
  EXPECT_NE(lines[3].find("$INVTG,0.00,T"), std::string::npos) << lines[3];
}

TEST(NavNmea, NonFiniteValueGivesNoSentencesRatherThanWrongOnes) {
  NavState s = aided_state();
  s.lat_deg = std::numeric_limits<double>::quiet_NaN();
  NavNmeaComposer c;
  EXPECT_TRUE(c.compose(s, kUtc).empty());
  s = aided_state();
  s.ve_mps = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(c.compose(s, kUtc).empty());
}

TEST(NavJson, FieldsMatchTheCsvWriterAndParse) {
  const NavState s = aided_state();
  NavJsonWriter jw;
  const std::string obj(jw.write(s));
  const auto j = nlohmann::json::parse(obj);  // throws (fails the test) on invalid JSON
  EXPECT_DOUBLE_EQ(j["t"].get<double>(), 1234.5);
  EXPECT_NEAR(j["lat"].get<double>(), s.lat_deg, 0.5e-9);
  EXPECT_NEAR(j["lon"].get<double>(), s.lon_deg, 0.5e-9);
  EXPECT_NEAR(j["heading_deg"].get<double>(), s.heading_deg, 0.5e-3);
  EXPECT_EQ(j["flags"].get<unsigned>(), s.flags);
  EXPECT_TRUE(j["initialised"].get<bool>());
  EXPECT_TRUE(j["gps_aided"].get<bool>());
  EXPECT_TRUE(j["compass_aided"].get<bool>());
  EXPECT_TRUE(j["imu_ok"].get<bool>());
  EXPECT_FALSE(j["dead_reckoning"].get<bool>());
  EXPECT_FALSE(j["fault"].get<bool>());
  EXPECT_FALSE(j["stale"].get<bool>());

  // The same text as fuse_log's CSV, column by column.
  std::ostringstream csv;
  NavCsvWriter cw(csv);
  cw.write(s);
  std::istringstream rows(csv.str());
  std::string header, row;
  std::getline(rows, header);
  std::getline(rows, row);
  std::vector<std::string> names, values;
  for (std::istringstream h(header); std::getline(h, names.emplace_back(), ',');) {}
  for (std::istringstream r(row); std::getline(r, values.emplace_back(), ',');) {}
  names.pop_back();
  values.pop_back();
  ASSERT_EQ(names.size(), values.size());
  ASSERT_EQ(names.size(), 14u);
  for (std::size_t i = 0; i < names.size(); ++i) EXPECT_EQ(json_raw(obj, names[i]), values[i]) << names[i];
}

TEST(NavJson, UninitialisedStateHasNullNavigationFields) {
  NavState s;
  s.t = 7.25;
  NavJsonWriter jw;
  const auto j = nlohmann::json::parse(std::string(jw.write(s)));
  EXPECT_DOUBLE_EQ(j["t"].get<double>(), 7.25);
  for (const char* k : {"lat", "lon", "east", "north", "ve", "vn", "heading_deg", "std_east", "std_north",
                        "std_heading_deg", "std_ve", "std_vn"})
    EXPECT_TRUE(j[k].is_null()) << k;
  EXPECT_EQ(j["flags"].get<unsigned>(), 0u);
  EXPECT_FALSE(j["initialised"].get<bool>());
}

TEST(NavJson, StaleStateKeepsTheCsvValuesAndSaysSo) {
  NavState s = aided_state();
  s.flags |= kNavStale;
  NavJsonWriter jw;
  const auto j = nlohmann::json::parse(std::string(jw.write(s)));
  EXPECT_TRUE(j["stale"].get<bool>());
  EXPECT_NEAR(j["lat"].get<double>(), s.lat_deg, 0.5e-9);  // the last state's values, as in fuse_log's CSV
  NavNmeaComposer c;
  const auto lines = split_crlf(c.compose(s, kUtc));
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines[0].substr(0, lines[0].rfind('*')), "$INGGA,102345.67,,,,,0,,,,,,,,") << "a plotter must not show it as a fix";
}

TEST(NavJson, NonFiniteValueIsNull) {
  NavState s = aided_state();
  s.std_ve_mps = std::numeric_limits<double>::quiet_NaN();
  NavJsonWriter jw;
  const auto j = nlohmann::json::parse(std::string(jw.write(s)));
  EXPECT_TRUE(j["std_ve"].is_null());
  EXPECT_FALSE(j["std_vn"].is_null());
}

TEST(OutputFormats, NoAllocationPerState) {
  NavNmeaComposer c;
  NavJsonWriter jw;
  NavState s = aided_state();
  std::size_t bytes = 0;
  const long before = g_allocs.load();
  for (int i = 0; i < 10000; ++i) {
    s.t += 0.1;
    s.heading_deg = std::fmod(s.heading_deg + 0.37, 360.0);
    bytes += c.compose(s, utc_from_unix(1.7e9 + s.t)).size();
    bytes += jw.write(s).size();
  }
  EXPECT_EQ(g_allocs.load() - before, 0);
  EXPECT_GT(bytes, 10000u * 400u);
}

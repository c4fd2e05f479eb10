// SentenceWriter: checksums, number formats, and round trips through the project's parsers.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "usv_fusion/nmea/decoder.hpp"
#include "usv_fusion/nmea/messages.hpp"
#include "usv_fusion/nmea/sentence.hpp"
#include "usv_fusion/nmea/sentence_writer.hpp"

using namespace usv_fusion::nmea;

namespace {

// Independent checksum check: recompute the XOR between '$' and '*' and compare with the hex.
bool checksum_ok(std::string_view s) {
  const auto star = s.rfind('*');
  if (s.empty() || s[0] != '$' || star == std::string_view::npos || star + 3 != s.size()) return false;
  unsigned c = 0;
  for (std::size_t i = 1; i < star; ++i) c ^= static_cast<unsigned char>(s[i]);
  return std::stoul(std::string(s.substr(star + 1)), nullptr, 16) == c;
}

template <class M>
M parse_as(std::string_view line) {
  Sentence s;
  EXPECT_EQ(parse_sentence(line, s, false), Error::none) << line;
  Message m;
  EXPECT_EQ(parse_message(s, m), Error::none) << line;
  EXPECT_TRUE(std::holds_alternative<M>(m)) << line;
  return std::holds_alternative<M>(m) ? std::get<M>(m) : M{};
}

}  // namespace

TEST(SentenceWriter, FixedPointFormats) {
  SentenceWriter w;
  auto body = [](std::string_view s) { return std::string(s.substr(0, s.rfind('*'))); };
  EXPECT_EQ(body(w.begin("XXTST").fixed(1.25, 1).finish()), "$XXTST,1.3");            // half away from zero
  EXPECT_EQ(body(w.begin("XXTST").fixed(-0.0004, 3).finish()), "$XXTST,0.000");       // no "-0.000"
  EXPECT_EQ(body(w.begin("XXTST").fixed(-1.5, 2).finish()), "$XXTST,-1.50");
  EXPECT_EQ(body(w.begin("XXTST").fixed(9.81, 3, 2, true).finish()), "$XXTST,+09.810");
  EXPECT_EQ(body(w.begin("XXTST").fixed(-9.81, 3, 2, true).finish()), "$XXTST,-09.810");
  EXPECT_EQ(body(w.begin("XXTST").fixed(0.9996, 3).finish()), "$XXTST,1.000");          // carry
  EXPECT_EQ(body(w.begin("XXTST").fixed(359.96, 1).finish()), "$XXTST,360.0");
  EXPECT_EQ(body(w.begin("XXTST").integer(7, 2).integer(-3).finish()), "$XXTST,07,-3");
  EXPECT_EQ(body(w.begin("XXTST").utc_time(36000.0 + 59.999).finish()), "$XXTST,100100.00");
  EXPECT_EQ(body(w.begin("XXTST").utc_time(86399.996).finish()), "$XXTST,000000.00");   // wraps at 24 h
  EXPECT_EQ(body(w.begin("XXTST").date(3, 6, 2024).finish()), "$XXTST,030624");
  // Degrees-minutes: the minutes never print as 60.
  EXPECT_EQ(body(w.begin("XXTST").latitude(50.9999999999, 5).finish()), "$XXTST,5100.00000,N");
  EXPECT_EQ(body(w.begin("XXTST").longitude(-1.5, 5).finish()), "$XXTST,00130.00000,W");
  EXPECT_EQ(body(w.begin("XXTST").latitude(-0.5, 4).finish()), "$XXTST,0030.0000,S");
}

TEST(SentenceWriter, ChecksumMatchesIndependentComputation) {
  SentenceWriter w;
  const std::string_view s = w.begin("GPGGA").utc_time(1.0).finish();
  EXPECT_TRUE(checksum_ok(s)) << s;
  // Known sentence (NMEA reference example body) gets its published checksum.
  std::string_view k = w.begin("GPGLL").text("4916.45").character('N').text("12311.12").character('W')
                           .text("225444").character('A').finish();
  EXPECT_EQ(k, "$GPGLL,4916.45,N,12311.12,W,225444,A*31");
  std::string_view crlf = w.begin("GPGLL").text("4916.45").character('N').text("12311.12").character('W')
                              .text("225444").character('A').finish(true);
  EXPECT_EQ(crlf, "$GPGLL,4916.45,N,12311.12,W,225444,A*31\r\n");
}

TEST(SentenceWriter, BadValuesAreErrorsNotNumbers) {
  SentenceWriter w;
  EXPECT_TRUE(w.begin("XXTST").fixed(std::numeric_limits<double>::quiet_NaN(), 2).finish().empty());
  EXPECT_EQ(w.error(), WriteError::non_finite);
  EXPECT_TRUE(w.begin("XXTST").fixed(1e300, 2).finish().empty());
  EXPECT_EQ(w.error(), WriteError::out_of_range);
  EXPECT_TRUE(w.begin("XXTST").latitude(91.0).finish().empty());
  EXPECT_EQ(w.error(), WriteError::out_of_range);
  EXPECT_TRUE(w.begin("XXTST").longitude(std::numeric_limits<double>::infinity()).finish().empty());
  EXPECT_EQ(w.error(), WriteError::non_finite);
  EXPECT_TRUE(w.begin("XXTST").date(0, 1, 2024).finish().empty());
  w.begin("XXTST");
  for (int i = 0; i < 100; ++i) w.fixed(123.456, 3);
  EXPECT_TRUE(w.finish().empty());
  EXPECT_EQ(w.error(), WriteError::overflow);
  // The writer recovers on the next begin().
  EXPECT_FALSE(w.begin("XXTST").fixed(1.0, 1).finish().empty());
  EXPECT_TRUE(w.ok());
}

TEST(SentenceWriter, GgaRoundTripsThroughParser) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> lat(-89.9, 89.9), lon(-179.9, 179.9), utc(0.0, 86399.0);
  SentenceWriter w;
  for (int i = 0; i < 2000; ++i) {
    GgaData d;
    d.utc_s = std::round(utc(rng) * 100.0) / 100.0;
    d.lat_deg = lat(rng);
    d.lon_deg = lon(rng);
    d.num_sats = 4 + i % 9;
    d.hdop = 0.8 + 0.1 * (i % 7);
    d.alt_msl_m = -20.0 + 0.37 * (i % 100);
    d.geoid_sep_m = 47.0;
    const std::string_view s = write_gga(w, d);
    ASSERT_TRUE(checksum_ok(s)) << s;
    const auto m = parse_as<GgaMessage>(s);
    ASSERT_TRUE(m.lat_deg && m.lon_deg && m.hdop && m.alt_m && m.num_sats && m.fix_quality && m.utc_s) << s;
    EXPECT_NEAR(*m.lat_deg, d.lat_deg, 0.5e-5 / 60.0 + 1e-12) << s;   // half a unit of 1e-5 minute
    EXPECT_NEAR(*m.lon_deg, d.lon_deg, 0.5e-5 / 60.0 + 1e-12) << s;
    EXPECT_NEAR(*m.utc_s, d.utc_s, 1e-6) << s;
    EXPECT_NEAR(*m.hdop, d.hdop, 0.05 + 1e-9);
    EXPECT_NEAR(*m.alt_m, d.alt_msl_m, 0.05 + 1e-9);
    EXPECT_EQ(*m.num_sats, d.num_sats);
    EXPECT_EQ(*m.fix_quality, 1);
  }
}

TEST(SentenceWriter, NoFixGgaAndVoidRmcHaveNoPosition) {
  SentenceWriter w;
  GgaData g;
  g.has_fix = false;
  g.hdop = 0.0;
  g.num_sats = 0;
  const std::string s = std::string(write_gga(w, g));
  EXPECT_TRUE(checksum_ok(s)) << s;
  const auto m = parse_as<GgaMessage>(s);
  EXPECT_FALSE(m.lat_deg.has_value());
  EXPECT_FALSE(m.hdop.has_value());
  EXPECT_EQ(m.fix_quality.value_or(-1), 0);
  SampleDecoder dec;
  auto r = dec.decode(s, 1.0);
  ASSERT_TRUE(r.ok());
  ASSERT_GE(r.count, 1);
  EXPECT_FALSE(std::get<usv_fusion::GpsFix>(r.samples[0]).has_position());

  RmcData rd;
  rd.valid = false;
  const std::string rs = std::string(write_rmc(w, rd));
  EXPECT_TRUE(checksum_ok(rs)) << rs;
  const auto rm = parse_as<RmcMessage>(rs);
  EXPECT_EQ(rm.status, 'V');
  EXPECT_FALSE(rm.lat_deg.has_value());
  EXPECT_FALSE(rm.sog_mps.has_value());
}

TEST(SentenceWriter, RmcRoundTripsThroughParser) {
  SentenceWriter w;
  for (int i = 0; i < 720; ++i) {
    RmcData d;
    d.utc_s = 36000.0 + i;
    d.lat_deg = 50.8 + 1e-4 * i;
    d.lon_deg = -1.3 + 1e-4 * i;
    d.sog_mps = 0.01 * i;
    d.cog_true_deg = 0.5 * i;  // 0 .. 359.5
    d.day = 3; d.month = 6; d.year = 2024;
    d.mag_var_deg = (i % 2) ? -1.0 : 2.5;
    const std::string_view s = write_rmc(w, d);
    ASSERT_TRUE(checksum_ok(s)) << s;
    const auto m = parse_as<RmcMessage>(s);
    EXPECT_EQ(m.status, 'A');
    EXPECT_EQ(m.mode, 'A');
    ASSERT_TRUE(m.sog_mps && m.cog_deg && m.mag_var_deg && m.date_ddmmyy && m.lat_deg) << s;
    EXPECT_NEAR(*m.sog_mps, d.sog_mps, 0.5e-3 / kKnotsPerMps + 1e-9) << s;
    EXPECT_NEAR(*m.cog_deg, d.cog_true_deg, 0.005 + 1e-9) << s;
    EXPECT_NEAR(*m.mag_var_deg, d.mag_var_deg, 1e-9) << s;  // sign from E/W
    EXPECT_EQ(*m.date_ddmmyy, 30624);
    EXPECT_NEAR(*m.lat_deg, d.lat_deg, 0.5e-5 / 60.0 + 1e-12);
  }
}

TEST(SentenceWriter, HdgRoundTripsWithSignsAndTrueHeading) {
  SentenceWriter w;
  for (int i = 0; i < 3600; ++i) {
    HdgData d;
    d.heading_mag_deg = 0.1 * i;
    d.deviation_deg = (i % 3 == 0) ? -0.7 : 0.4;
    d.variation_deg = -1.0;
    const std::string_view s = write_hdg(w, d);
    ASSERT_TRUE(checksum_ok(s)) << s;
    const auto m = parse_as<HdgMessage>(s);
    ASSERT_TRUE(m.heading_mag_deg && m.deviation_deg && m.variation_deg) << s;
    EXPECT_NEAR(*m.heading_mag_deg, d.heading_mag_deg, 0.05 + 1e-9);
    EXPECT_NEAR(*m.deviation_deg, d.deviation_deg, 1e-9);
    EXPECT_NEAR(*m.variation_deg, -1.0, 1e-9);
    // The decoder gives the true heading = magnetic + deviation + variation.
    SampleDecoder dec;
    auto r = dec.decode(s, 0.0);
    ASSERT_TRUE(r.ok());
    const auto& h = std::get<usv_fusion::CompassHeading>(r.samples[0]);
    EXPECT_TRUE(h.is_true);
    const double expect = usv_fusion::wrap_360(d.heading_mag_deg + d.deviation_deg - 1.0);
    EXPECT_NEAR(std::remainder(h.heading_deg - expect, 360.0), 0.0, 0.05 + 1e-9) << s;
  }
}

TEST(SentenceWriter, VnymrRoundTripsAndConvertsToFlu) {
  SentenceWriter w;
  VnymrData d;
  d.yaw_deg = -163.7114;
  d.pitch_deg = 0.1234;
  d.roll_deg = -2.5;
  d.mag_gauss[0] = -0.18664; d.mag_gauss[1] = 0.0567; d.mag_gauss[2] = 0.4452;
  d.accel_mps2[0] = 0.25; d.accel_mps2[1] = -0.31416; d.accel_mps2[2] = -9.8101;
  d.gyro_rps[0] = 1e-4; d.gyro_rps[1] = -2.5e-5; d.gyro_rps[2] = -0.0523599;
  const std::string_view s = write_vnymr(w, d);
  EXPECT_TRUE(checksum_ok(s)) << s;
  EXPECT_EQ(s.substr(0, s.rfind('*')),
            "$VNYMR,-163.711,+000.123,-002.500,-0.1866,+0.0567,+0.4452,+00.250,-00.314,-09.810,"
            "+0.000100,-0.000025,-0.052360");
  const auto m = parse_as<VnymrMessage>(s);
  EXPECT_NEAR(m.yaw_deg, d.yaw_deg, 5e-4);
  EXPECT_NEAR(m.accel_mps2.z(), d.accel_mps2[2], 5e-4);
  EXPECT_NEAR(m.gyro_rps.z(), d.gyro_rps[2], 5e-7);
  EXPECT_NEAR(m.mag_gauss.x(), d.mag_gauss[0], 5e-5);
  SampleDecoder dec;
  auto r = dec.decode(s, 2.0);
  ASSERT_TRUE(r.ok());
  const auto& imu = std::get<usv_fusion::ImuSample>(r.samples[0]);
  EXPECT_NEAR(imu.accel_mps2.y(), 0.314, 1e-9);      // a_left = -a_right
  EXPECT_NEAR(imu.accel_mps2.z(), 9.810, 1e-9);      // specific force up in FLU at rest
  EXPECT_NEAR(imu.gyro_rps.z(), 0.052360, 1e-9);     // yaw rate up = -gyro_z_down
}

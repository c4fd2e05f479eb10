// SampleDecoder: sentences -> typed samples (samples.hpp), SI units, FLU frame, counters.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include <usv_fusion/nmea/decoder.hpp>

#include "support/input_test_util.hpp"

using namespace usv_fusion;
using namespace usv_fusion::nmea;
using usv_fusion::test::with_cs;

namespace {
template <class T> const T& get(const DecodeResult& r, int i = 0) {
  return std::get<T>(r.samples[static_cast<std::size_t>(i)]);
}
}  // namespace

TEST(Decoder, GgaFixTrimble8DecimalsNegativeGeoid) {
  SampleDecoder d;
  auto r = d.decode("$GPGGA,132820.60,4134.49821229,N,09345.03351845,W,2,09,1.0,278.020,M,-31.442,M,7.6,0133*7E\r\n", 12.5);
  ASSERT_EQ(r.error, Error::none);
  ASSERT_EQ(r.count, 1);
  const auto& f = get<GpsFix>(r);
  EXPECT_DOUBLE_EQ(f.t, 12.5);
  EXPECT_TRUE(f.position_valid);
  EXPECT_NEAR(f.lat_deg, 41.0 + 34.49821229 / 60.0, 1e-12);
  EXPECT_NEAR(f.lon_deg, -(93.0 + 45.03351845 / 60.0), 1e-12);
  EXPECT_EQ(f.quality, FixQuality::dgps);
  EXPECT_EQ(f.num_sats, 9);
  EXPECT_DOUBLE_EQ(*f.hdop, 1.0);
  EXPECT_DOUBLE_EQ(*f.alt_m, 278.020);
  EXPECT_DOUBLE_EQ(*f.utc_s, 13 * 3600 + 28 * 60 + 20.60);
}

TEST(Decoder, GgaNegativeAltitudeSouthEast) {
  SampleDecoder d;
  auto r = d.decode(with_cs("GPGGA,222449,3349.0337,S,01843.9282,E,1,07,02.31,-000115.4,M,0033.3,M,,"), 0.0);
  ASSERT_EQ(r.error, Error::none);
  const auto& f = get<GpsFix>(r);
  EXPECT_TRUE(f.position_valid);
  EXPECT_NEAR(f.lat_deg, -(33 + 49.0337 / 60), 1e-12);
  EXPECT_NEAR(f.lon_deg, 18 + 43.9282 / 60, 1e-12);
  EXPECT_DOUBLE_EQ(*f.alt_m, -115.4);
}

TEST(Decoder, GgaAllEmptyNoFixIsNeverZeroZero) {
  SampleDecoder d;
  auto r = d.decode("$GPGGA,,,,,,0,,,,M,,M,,*66", 1.0);
  ASSERT_EQ(r.error, Error::none);
  ASSERT_EQ(r.count, 1);
  const auto& f = get<GpsFix>(r);
  EXPECT_FALSE(f.position_valid);
  EXPECT_FALSE(f.has_position());
  EXPECT_TRUE(std::isnan(f.lat_deg));
  EXPECT_TRUE(std::isnan(f.lon_deg));
  EXPECT_EQ(f.quality, FixQuality::invalid);
  EXPECT_FALSE(f.num_sats);
  EXPECT_FALSE(f.hdop);
  EXPECT_FALSE(f.alt_m);
  EXPECT_FALSE(f.utc_s);
}

TEST(Decoder, Gga13FieldsSaab) {
  SampleDecoder d;
  auto r = d.decode("$GPGGA,130711,5012.790800,N,00806.879600,W,2,,,,,,,*6A", 0.0);
  ASSERT_EQ(r.error, Error::none);
  const auto& f = get<GpsFix>(r);
  EXPECT_TRUE(f.position_valid);
  EXPECT_NEAR(f.lat_deg, 50 + 12.7908 / 60, 1e-12);
  EXPECT_NEAR(f.lon_deg, -(8 + 6.8796 / 60), 1e-12);
  EXPECT_FALSE(f.num_sats);
  EXPECT_FALSE(f.alt_m);
}

TEST(Decoder, GgaEmptyFixQualityIsNotAFix) {
  SampleDecoder d;
  // Firefly-II sends this GGA with a wrong checksum (*54); re-checksummed here.
  EXPECT_EQ(d.decode("$GPGGA,005947.00,3715.6616,N,12157.6709,W,,11,0.8,86.0,M,-30.1,M,,*54", 0.0).error,
            Error::checksum);
  auto r = d.decode(with_cs("GPGGA,005947.00,3715.6616,N,12157.6709,W,,11,0.8,86.0,M,-30.1,M,,"), 0.0);
  ASSERT_EQ(r.error, Error::none);
  const auto& f = get<GpsFix>(r);
  EXPECT_FALSE(f.quality);
  EXPECT_FALSE(f.position_valid);
  EXPECT_EQ(f.num_sats, 11);
}

TEST(Decoder, GgaSimulationIsNotAMeasuredFix) {
  SampleDecoder d;
  auto r = d.decode("$GPGGA,214350,4023.8600,N,00339.1630,W,8,09,2.0,695.7,M,51.6,M,,*5A", 0.0);
  ASSERT_EQ(r.error, Error::none);
  EXPECT_EQ(get<GpsFix>(r).quality, FixQuality::simulation);
  EXPECT_FALSE(get<GpsFix>(r).position_valid);
}

TEST(Decoder, RmcGivesFixAndVelocity) {
  SampleDecoder d;
  auto r = d.decode("$GPRMC,132820.60,A,4134.49821229,N,09345.03351845,W,3.252,92.308,180320,11.5985,E,D*1A", 2.0);
  ASSERT_EQ(r.error, Error::none);
  ASSERT_EQ(r.count, 2);
  const auto& f = get<GpsFix>(r, 0);
  EXPECT_TRUE(f.position_valid);
  EXPECT_NEAR(f.lat_deg, 41.0 + 34.49821229 / 60.0, 1e-12);
  const auto& v = get<GpsVelocity>(r, 1);
  EXPECT_NEAR(v.speed_mps, 3.252 * 1852.0 / 3600.0, 1e-12);
  EXPECT_DOUBLE_EQ(*v.course_true_deg, 92.308);
  EXPECT_DOUBLE_EQ(v.t, 2.0);
}

TEST(Decoder, RmcWarningYieldsInvalidFixOnly) {
  SampleDecoder d;
  auto r = d.decode("$GPRMC,205150.00,V,,,,,,,,,,,V*4a", 0.0);
  ASSERT_EQ(r.error, Error::none);
  ASSERT_EQ(r.count, 1);
  EXPECT_FALSE(get<GpsFix>(r).position_valid);
  EXPECT_TRUE(std::isnan(get<GpsFix>(r).lat_deg));
}

TEST(Decoder, RmcModeNotValidAndNavStatusV) {
  SampleDecoder d;
  auto r = d.decode(with_cs("GNRMC,181141.00,A,5230.88855,N,01327.85591,E,0.031,,190615,,,N"), 0.0);
  ASSERT_EQ(r.error, Error::none);
  ASSERT_EQ(r.count, 2);  // the velocity carries mode N as its quality; the engine rejects it
  EXPECT_FALSE(get<GpsFix>(r).position_valid);
  EXPECT_EQ(get<GpsVelocity>(r, 1).quality, FixQuality::invalid);
  r = d.decode(with_cs("GNRMC,181141.00,A,5230.88855,N,01327.85591,E,0.031,,190615,,,A,V"), 0.0);
  ASSERT_EQ(r.error, Error::none);
  EXPECT_FALSE(get<GpsFix>(r).position_valid);
  r = d.decode(with_cs("GNRMC,181141.00,A,5230.88855,N,01327.85591,E,0.031,,190615,,,A,S"), 0.0);
  ASSERT_EQ(r.error, Error::none);
  ASSERT_EQ(r.count, 2);
  EXPECT_TRUE(get<GpsFix>(r).position_valid);
  EXPECT_FALSE(get<GpsVelocity>(r, 1).course_true_deg);  // empty course stays absent
}

TEST(Decoder, VtgNewOldAndEmpty) {
  SampleDecoder d;
  auto r = d.decode("$GPVTG,113.02,T,,M,0.142,N,0.263,K,A*3C", 0.0);
  ASSERT_EQ(r.error, Error::none);
  ASSERT_EQ(r.count, 1);
  EXPECT_NEAR(get<GpsVelocity>(r).speed_mps, 0.142 * 1852.0 / 3600.0, 1e-12);
  EXPECT_DOUBLE_EQ(*get<GpsVelocity>(r).course_true_deg, 113.02);
  r = d.decode(with_cs("GPVTG,054.7,034.4,005.5,010.2"), 0.0);  // NMEA 1.5, no unit letters
  ASSERT_EQ(r.error, Error::none);
  ASSERT_EQ(r.count, 1);
  EXPECT_NEAR(get<GpsVelocity>(r).speed_mps, 5.5 * 1852.0 / 3600.0, 1e-12);
  EXPECT_DOUBLE_EQ(*get<GpsVelocity>(r).course_true_deg, 54.7);
  r = d.decode("$GPVTG,,T,,M,,N,,K,N*2C", 0.0);
  EXPECT_EQ(r.error, Error::none);
  EXPECT_EQ(r.count, 0);
  r = d.decode(with_cs("GPVTG,,T,,M,,N,3.6,K,A"), 0.0);  // only km/h
  ASSERT_EQ(r.count, 1);
  EXPECT_NEAR(get<GpsVelocity>(r).speed_mps, 1.0, 1e-12);
  EXPECT_FALSE(get<GpsVelocity>(r).course_true_deg);
}

TEST(Decoder, GllAndGst) {
  SampleDecoder d;
  auto r = d.decode("$GNGLL,5230.88855,N,01327.85591,E,181141.00,A,A*70", 3.0);
  ASSERT_EQ(r.error, Error::none);
  ASSERT_EQ(r.count, 1);
  EXPECT_TRUE(get<GpsFix>(r).position_valid);
  EXPECT_NEAR(get<GpsFix>(r).lat_deg, 52 + 30.88855 / 60, 1e-12);
  r = d.decode("$GNGST,181141.00,46,,,,4.7,1.9,5.3*4A", 3.0);
  ASSERT_EQ(r.error, Error::none);
  ASSERT_EQ(r.count, 1);
  EXPECT_DOUBLE_EQ(get<GpsNoise>(r).std_lat_m, 4.7);
  EXPECT_DOUBLE_EQ(get<GpsNoise>(r).std_lon_m, 1.9);
  EXPECT_DOUBLE_EQ(*get<GpsNoise>(r).std_alt_m, 5.3);
}

TEST(Decoder, GsaValidatedButNoSample) {
  SampleDecoder d;
  auto r = d.decode("$GNGSA,A,3,21,13,27,18,20,26,07,16,22,15,19,,1.59,0.93,1.29*16", 0.0);
  EXPECT_EQ(r.error, Error::none);
  EXPECT_EQ(r.count, 0);
  EXPECT_EQ(d.counters().accepted_of(SentenceType::gsa), 1u);
  EXPECT_EQ(d.counters().no_sample, 1u);
}

TEST(Decoder, HdtZeroIsNorthNotAbsent) {
  SampleDecoder d;
  auto r = d.decode(with_cs("HEHDT,0.0,T"), 0.0);
  ASSERT_EQ(r.error, Error::none);
  ASSERT_EQ(r.count, 1);
  EXPECT_EQ(get<CompassHeading>(r).heading_deg, 0.0);
  EXPECT_TRUE(get<CompassHeading>(r).is_true);
  r = d.decode("$GPHDT,,T*1B", 0.0);
  EXPECT_EQ(r.error, Error::none);
  EXPECT_EQ(r.count, 0);
}

TEST(Decoder, HdmIsMagnetic) {
  SampleDecoder d;
  auto r = d.decode("$APHDM,218.634,M*39", 0.0);
  ASSERT_EQ(r.error, Error::none);
  ASSERT_EQ(r.count, 1);
  EXPECT_DOUBLE_EQ(get<CompassHeading>(r).heading_deg, 218.634);
  EXPECT_FALSE(get<CompassHeading>(r).is_true);
}

TEST(Decoder, HdgTrueWithVariationMagneticWithout) {
  SampleDecoder d;
  // true = magnetic + deviation(E+) + variation(E+): 100 + (-2) + 5 = 103
  auto r = d.decode(with_cs("HCHDG,100.0,2.0,W,5.0,E"), 0.0);
  ASSERT_EQ(r.error, Error::none);
  ASSERT_EQ(r.count, 1);
  const auto& h = get<CompassHeading>(r);
  EXPECT_TRUE(h.is_true);
  EXPECT_NEAR(h.heading_deg, 103.0, 1e-12);
  EXPECT_DOUBLE_EQ(*h.deviation_deg, -2.0);
  EXPECT_DOUBLE_EQ(*h.variation_deg, 5.0);
  // wraps: 358 + 1 + 3 = 2
  r = d.decode(with_cs("HCHDG,358.0,1.0,E,3.0,E"), 0.0);
  EXPECT_NEAR(get<CompassHeading>(r).heading_deg, 2.0, 1e-12);
  // no variation: magnetic (deviation applied), not true
  r = d.decode(with_cs("HCHDG,100.0,2.0,E,,"), 0.0);
  ASSERT_EQ(r.count, 1);
  EXPECT_FALSE(get<CompassHeading>(r).is_true);
  EXPECT_NEAR(get<CompassHeading>(r).heading_deg, 102.0, 1e-12);
  EXPECT_FALSE(get<CompassHeading>(r).variation_deg);
  // a deviation without its E/W letter is ambiguous
  r = d.decode(with_cs("HCHDG,100.0,2.0,,,"), 0.0);
  EXPECT_EQ(r.error, Error::bad_field);
}

TEST(Decoder, VnymrToFlu) {
  SampleDecoder d;
  auto r = d.decode(with_cs("VNYMR,+006.380,+000.023,-001.953,+1.0640,-0.2531,+3.0614,+00.005,+00.344,-09.758,-0.001222,-0.000450,-0.001218"), 5.0);
  ASSERT_EQ(r.error, Error::none);
  ASSERT_EQ(r.count, 1);
  const auto& s = get<ImuSample>(r);
  EXPECT_DOUBLE_EQ(s.t, 5.0);
  ASSERT_TRUE(s.orientation);
  EXPECT_EQ(s.origin, Origin::vnymr);
  EXPECT_DOUBLE_EQ(s.accel_mps2.x(), 0.005);
  EXPECT_DOUBLE_EQ(s.accel_mps2.y(), -0.344);
  EXPECT_DOUBLE_EQ(s.accel_mps2.z(), 9.758);  // FRD down -> FLU up: gravity reaction is +z
  EXPECT_DOUBLE_EQ(s.gyro_rps.x(), -0.001222);
  EXPECT_DOUBLE_EQ(s.gyro_rps.y(), 0.000450);
  EXPECT_DOUBLE_EQ(s.gyro_rps.z(), 0.001218);
  ASSERT_TRUE(s.mag_gauss);
  EXPECT_DOUBLE_EQ(s.mag_gauss->x(), 1.064);
  EXPECT_DOUBLE_EQ(s.mag_gauss->y(), 0.2531);
  EXPECT_DOUBLE_EQ(s.mag_gauss->z(), -3.0614);
}

TEST(Decoder, VnimuToFluAndRequiredFields) {
  SampleDecoder d;
  auto r = d.decode(with_cs("VNIMU,+0.1000,-0.2000,+0.3000,+01.000,-02.000,-09.806,+0.010000,-0.020000,+0.030000,+25.3,+101.325"), 1.0);
  ASSERT_EQ(r.error, Error::none);
  const auto& s = get<ImuSample>(r);
  EXPECT_DOUBLE_EQ(s.accel_mps2.y(), 2.0);
  EXPECT_DOUBLE_EQ(s.accel_mps2.z(), 9.806);
  EXPECT_DOUBLE_EQ(s.gyro_rps.z(), -0.03);
  EXPECT_FALSE(s.orientation);
  EXPECT_EQ(s.origin, Origin::vnimu);
  r = d.decode(with_cs("VNYMR,+006.380,+000.023,-001.953,+1.0640,-0.2531,+3.0614,+00.005,,-09.758,-0.001222,-0.000450,-0.001218"), 0.0);
  EXPECT_EQ(r.error, Error::missing_field);
  r = d.decode(with_cs("VNYMR,+006.380,+000.023,-001.953,+1.0640,-0.2531"), 0.0);
  EXPECT_EQ(r.error, Error::missing_field);
  r = d.decode(with_cs("VNYMR,+006.380,+000.023,-001.953,+1.0640,-0.2531,+3.0614,+00.005,1x,-09.758,-0.001222,-0.000450,-0.001218"), 0.0);
  EXPECT_EQ(r.error, Error::bad_field);
}

TEST(Decoder, UnsupportedButValidIsCounted) {
  SampleDecoder d;
  EXPECT_EQ(d.decode("$GPZDA,175503.00,11,12,2006,00,00*64", 0).error, Error::unsupported);
  EXPECT_EQ(d.decode("$PGRME,15.0,M,22.5,M,27.0,M*1A", 0).error, Error::unsupported);
  EXPECT_EQ(d.decode("!AIVDM,1,1,,B,13aGhtw0R<OJf=6LgQ?Ad1FF05`L,0*24", 0).error, Error::unsupported);
  EXPECT_EQ(d.counters().rejected_of(Error::unsupported), 3u);
  EXPECT_EQ(d.counters().total(), 3u);
}

TEST(Decoder, BadFieldNeverYieldsAValue) {
  // Required fields that are malformed or out of range reject the sentence, by name.
  SampleDecoder d;
  const struct {
    const char* body;
    Error error;
  } bad[] = {
      {"GPGGA,132820.60,41x4.4982,N,09345.0335,W,2,09,1.0,278.0,M,-31.4,M,,", Error::bad_coordinate},  // lat
      {"GPGGA,132820.60,4134.4982,X,09345.0335,W,2,09,1.0,278.0,M,-31.4,M,,", Error::bad_coordinate},  // hemisphere
      {"GPGGA,132820.60,4134.4982,N,09345.0335,W,9,09,1.0,278.0,M,-31.4,M,,", Error::bad_field},       // quality 9
      {"GPGGA,132820.60,4134.4982,N,09345.0335,W,2,09,1.0,27e8,M,-31.4,M,,", Error::bad_field},        // exponent
      {"GPGGA,132820.60,4134.4982,N,09345.0335,W,2,09,1.0,nan,M,-31.4,M,,", Error::bad_field},         // nan
      {"GPGGA,250000,4134.4982,N,09345.0335,W,2,09,1.0,278.0,M,-31.4,M,,", Error::bad_field},          // hour 25
      {"GPGGA,132820.60,4160.0000,N,09345.0335,W,2,09,1.0,278.0,M,-31.4,M,,", Error::bad_coordinate},  // 60 minutes
      {"GPRMC,132820.60,X,4134.4982,N,09345.0335,W,3.2,92.3,180320,,,D", Error::bad_field},            // status
      {"GPRMC,132820.60,A,4134.4982,N,09345.0335,W,-3.2,92.3,180320,,,D", Error::bad_field},           // negative speed
      {"GPHDT,400.0,T", Error::bad_field},                                                             // > 360
      {"GPHDT,12.0,M", Error::bad_field},                                                              // wrong unit
  };
  std::uint64_t n_field = 0, n_coord = 0;
  for (const auto& b : bad) {
    auto r = d.decode(with_cs(b.body), 0.0);
    EXPECT_EQ(r.error, b.error) << b.body;
    EXPECT_EQ(r.count, 0) << b.body;
    (b.error == Error::bad_field ? n_field : n_coord) += 1;
  }
  EXPECT_EQ(d.counters().rejected_of(Error::bad_field), n_field);
  EXPECT_EQ(d.counters().rejected_of(Error::bad_coordinate), n_coord);
  // lon absent (with its letter kept): valid sentence, but no position
  auto r = d.decode(with_cs("GPGGA,132820.60,4134.4982,N,,W,2,09,1.0,278.0,M,-31.4,M,,"), 0.0);
  ASSERT_EQ(r.error, Error::none);
  EXPECT_FALSE(get<GpsFix>(r).position_valid);
}

TEST(Decoder, CountersAccountForEverySentence) {
  SampleDecoder d;
  d.decode("$GPHDT,,T*1B", 0);
  d.decode("$HEHDT,4.0,T*2B", 0);
  d.decode("$HEHDT,4.0,T*2C", 0);
  d.decode("$HEHDT,4.0,T", 0);
  d.decode("garbage", 0);
  const auto& c = d.counters();
  EXPECT_EQ(c.accepted_of(SentenceType::hdt), 2u);
  EXPECT_EQ(c.rejected_of(Error::checksum), 1u);
  EXPECT_EQ(c.rejected_of(Error::no_checksum), 1u);
  EXPECT_EQ(c.rejected_of(Error::framing), 1u);
  EXPECT_EQ(c.samples, 1u);
  EXPECT_EQ(c.no_sample, 1u);
  EXPECT_EQ(c.total(), 5u);
}

TEST(Decoder, LenientAcceptsMissingChecksumOnly) {
  SampleDecoder d(DecodeOptions{true});
  auto r = d.decode("$GPGGA,222449,3349.0337,S,01843.9282,E,1,07,02.31,000115.4,M,0033.3,M,,", 0);
  ASSERT_EQ(r.error, Error::none);
  EXPECT_TRUE(get<GpsFix>(r).position_valid);
  EXPECT_DOUBLE_EQ(*get<GpsFix>(r).alt_m, 115.4);
  EXPECT_EQ(d.decode("$HEHDT,4.0,T*2C", 0).error, Error::checksum);  // a wrong one is still wrong
}

TEST(Decoder, MutatedSentencesNeverCrashOrLeakValues) {
  // Random byte edits with the checksum recomputed, so the field parsers see the damage.
  const std::string bodies[] = {
      "GPGGA,132820.60,4134.49821229,N,09345.03351845,W,2,09,1.0,278.020,M,-31.442,M,7.6,0133",
      "GPRMC,132820.60,A,4134.49821229,N,09345.03351845,W,3.252,92.308,180320,11.5985,E,D",
      "GPVTG,113.02,T,,M,0.142,N,0.263,K,A", "GNGLL,5230.88855,N,01327.85591,E,181141.00,A,A",
      "GNGSA,A,3,21,13,27,18,20,26,07,16,22,15,19,,1.59,0.93,1.29", "GNGST,181141.00,46,,,,4.7,1.9,5.3",
      "HCHDG,100.0,2.0,W,5.0,E", "HEHDT,4.0,T", "APHDM,218.634,M",
      "VNYMR,+006.380,+000.023,-001.953,+1.0640,-0.2531,+3.0614,+00.005,+00.344,-09.758,-0.001222,-0.000450,-0.001218",
      "VNIMU,+0.1000,-0.2000,+0.3000,+01.000,-02.000,-09.806,+0.010000,-0.020000,+0.030000,+25.3,+101.325"};
  const char alphabet[] = "0123456789.,-+*$!NSEWATVMK \x01\x7f";
  std::uint32_t x = 99;
  auto rnd = [&x] { return (x = x * 1664525u + 1013904223u) >> 8; };
  SampleDecoder d;
  for (int iter = 0; iter < 200000; ++iter) {
    std::string b = bodies[rnd() % std::size(bodies)];
    const int edits = 1 + static_cast<int>(rnd() % 3);
    for (int e = 0; e < edits; ++e) {
      const std::size_t pos = rnd() % b.size();
      const char c = alphabet[rnd() % (sizeof alphabet - 1)];
      switch (rnd() % 3) {
        case 0: b[pos] = c; break;
        case 1: b.insert(b.begin() + static_cast<std::ptrdiff_t>(pos), c); break;
        default: b.erase(pos, 1 + rnd() % 4); break;
      }
      if (b.empty()) b = "X";
    }
    const DecodeResult r = d.decode(with_cs(b), 0.0);
    if (r.error != Error::none) {
      ASSERT_EQ(r.count, 0) << b;
      continue;
    }
    for (int i = 0; i < r.count; ++i) {
      const auto& smp = r.samples[static_cast<std::size_t>(i)];
      if (auto* f = std::get_if<GpsFix>(&smp); f && f->position_valid) {
        ASSERT_TRUE(std::abs(f->lat_deg) <= 90.0 && std::abs(f->lon_deg) <= 180.0) << b;
      }
      if (auto* h = std::get_if<CompassHeading>(&smp)) {
        ASSERT_TRUE(h->heading_deg >= 0.0 && h->heading_deg < 360.0) << b;
      }
      if (auto* v = std::get_if<GpsVelocity>(&smp)) {
        ASSERT_TRUE(std::isfinite(v->speed_mps) && v->speed_mps >= 0.0) << b;
      }
      if (auto* m = std::get_if<ImuSample>(&smp)) {
        ASSERT_TRUE(m->accel_mps2.allFinite() && m->gyro_rps.allFinite()) << b;
      }
    }
  }
  EXPECT_EQ(d.counters().total(), 200000u);
  EXPECT_GT(d.counters().accepted_total(), 1000u);
  EXPECT_GT(d.counters().rejected_of(Error::bad_field), 1000u);
}

// --- sentences real receivers send ---

TEST(Decoder, GsaWithAReceiversExtraValueAfterVdopIsAcceptedAndCounted) {
  SampleDecoder d;
  // A BeiDou receiver's GPGSA and BDGSA: a 4th value after VDOP that is not a system ID.
  auto r = d.decode("$GPGSA,A,3,25,32,,,,,,,,,,,5.1,1.3,4.9,3.3*3D", 0.0);
  EXPECT_EQ(r.error, Error::none);
  r = d.decode(with_cs("BDGSA,A,3,01,03,04,06,08,,,,,,,,5.1,1.3,4.9,3.3"), 0.0);
  EXPECT_EQ(r.error, Error::none);
  EXPECT_EQ(d.counters().accepted_of(SentenceType::gsa), 2u);
  EXPECT_EQ(d.counters().gsa_unknown_trailing, 2u);
  EXPECT_EQ(d.counters().informative_dropped, 0u);
  Sentence s;
  Message m;
  ASSERT_EQ(parse_sentence("$GPGSA,A,3,25,32,,,,,,,,,,,5.1,1.3,4.9,3.3*3D", s), Error::none);
  ASSERT_EQ(parse_message(s, m), Error::none);
  const auto& g = std::get<GsaMessage>(m);
  EXPECT_FALSE(g.system_id);
  EXPECT_EQ(g.unknown_trailing, 1);
  EXPECT_EQ(g.num_prns, 2);
  EXPECT_DOUBLE_EQ(*g.pdop, 5.1);
  EXPECT_DOUBLE_EQ(*g.vdop, 4.9);
}

TEST(Decoder, GsaNmea411SystemIdIsDecodedOtherValuesCounted) {
  Sentence s;
  Message m;
  // ST Teseo (NMEA 4.11): ...,2.5,1.7,1.8,4 is BeiDou
  ASSERT_EQ(parse_sentence("$$GNGSA,A,3,44,34,25,11,19,23,38,,,,,,2.5,1.7,1.8,4*3E", s), Error::none);
  ASSERT_EQ(parse_message(s, m), Error::none);
  EXPECT_EQ(std::get<GsaMessage>(m).system_id, 4);
  EXPECT_EQ(std::get<GsaMessage>(m).unknown_trailing, 0);
  const struct {
    const char* tail;
    std::optional<int> id;
    int unknown;
  } cases[] = {{"1", 1, 0}, {"6", 6, 0}, {"", std::nullopt, 0}, {"0", std::nullopt, 1}, {"7", std::nullopt, 1},
               {"1.0", std::nullopt, 1}, {"X", std::nullopt, 1}, {"-1", std::nullopt, 1}, {"3,9.9", 3, 1},
               {"3.3,2", std::nullopt, 2}, {"2,,", 2, 0}};
  for (const auto& c : cases) {
    const std::string text = with_cs(std::string("GNGSA,A,3,01,02,03,04,,,,,,,,,2.5,1.7,1.8,") + c.tail);
    ASSERT_EQ(parse_sentence(text, s), Error::none) << text;
    ASSERT_EQ(parse_message(s, m), Error::none) << text;
    EXPECT_EQ(std::get<GsaMessage>(m).system_id, c.id) << text;
    EXPECT_EQ(std::get<GsaMessage>(m).unknown_trailing, c.unknown) << text;
  }
  // a required field after all: a malformed DOP still rejects the sentence
  const std::string bad_dop = with_cs("GNGSA,A,3,01,02,,,,,,,,,,,2.5,x,1.8,1");
  ASSERT_EQ(parse_sentence(bad_dop, s), Error::none);
  EXPECT_EQ(parse_message(s, m), Error::bad_field);
}

TEST(Decoder, MalformedInformativeFieldIsDroppedAndCountedNotTheSentence) {
  SampleDecoder d;
  // variation "0" with "N" for its E/W: the variation is dropped, the sentence kept
  auto r = d.decode("$GPRMC,212607.891,V,,,,,,,181207,0,N*5C", 7.0);
  ASSERT_EQ(r.error, Error::none);
  ASSERT_EQ(r.count, 1);
  EXPECT_EQ(r.informative_dropped, 1);
  const auto& f = get<GpsFix>(r);
  EXPECT_FALSE(f.position_valid);
  EXPECT_FALSE(f.mag_variation_deg);
  EXPECT_DOUBLE_EQ(*f.utc_s, 21 * 3600 + 26 * 60 + 7.891);
  EXPECT_EQ(d.counters().informative_dropped, 1u);
  EXPECT_EQ(d.counters().accepted_of(SentenceType::rmc), 1u);

  const struct {
    const char* body;
    int dropped;
  } kept[] = {
      {"GPRMC,093802,A,5213.1439,N,02100.6511,E,000.0,226.0,160305,004.2,X,D", 1},    // variation letter
      {"GPRMC,093802,A,5213.1439,N,02100.6511,E,000.0,226.0,160305,400.0,E,D", 1},    // variation > 180
      {"GPRMC,093802,A,5213.1439,N,02100.6511,E,000.0,226.0,160305,004.2,E,X", 1},    // mode letter
      {"GPRMC,093802,A,5213.1439,N,02100.6511,E,000.0,226.0,160305,004.2,E,DD", 1},   // mode length
      {"GPRMC,093802,A,5213.1439,N,02100.6511,E,000.0,226.0,160305,004.2,E,D,Q", 1},  // nav status
      {"GPRMC,093802,A,5213.1439,N,02100.6511,E,000.0,226.0,321305,004.2,E,D", 1},    // day 32
      {"GPRMC,093802,A,5213.1439,N,02100.6511,E,000.0,226.0,16035,004.2,E,D", 1},     // date digits
      {"GPRMC,093802,A,5213.1439,N,02100.6511,E,000.0,226.0,160305,004.2,E,D,S,7", 1},  // past nav status
      {"GPRMC,093802,A,5213.1439,N,02100.6511,E,000.0,226.0,xx,x,x,x,x", 4},          // date, variation, mode, status
      {"GNGLL,5230.88855,N,01327.85591,E,181141.00,A,Z", 1},                           // GLL mode
      {"GPVTG,113.02,T,777,M,0.142,N,0.263,K,A", 1},                                   // magnetic course
      {"GPVTG,113.02,T,13.0,Q,0.142,N,0.263,K,A", 1},                                  // its unit letter
      {"GPVTG,113.02,T,,M,0.142,N,0.263,K,?", 1},                                      // VTG mode
      {"GPGGA,132820.60,4134.49821229,N,09345.03351845,W,2,09,1.0,278.020,M,-331.4,M,7.6,0133", 1},  // geoid
      {"GPGGA,132820.60,4134.49821229,N,09345.03351845,W,2,09,1.0,278.020,M,-31.442,M,-7.6,0133", 1},  // age
      {"GPGGA,132820.60,4134.49821229,N,09345.03351845,W,2,09,1.0,278.020,M,-31.442,M,7.6,4096", 1},  // station
      {"GNGSA,Q,3,21,13,27,18,20,26,07,16,22,15,19,,1.59,0.93,1.29", 1},              // selection
      {"GNGSA,A,3,21,1x,27,18,20,26,07,16,22,15,19,,1.59,0.93,1.29", 1},              // a PRN
  };
  for (const auto& k : kept) {
    SampleDecoder dk;
    r = dk.decode(with_cs(k.body), 0.0);
    EXPECT_EQ(r.error, Error::none) << k.body;
    EXPECT_EQ(r.informative_dropped, k.dropped) << k.body;
    EXPECT_EQ(dk.counters().informative_dropped, static_cast<std::uint64_t>(k.dropped)) << k.body;
    if (r.count > 0) {
      if (auto* fix = std::get_if<GpsFix>(&r.samples[0]); fix && std::string(k.body).find("GPRMC") == 0) {
        EXPECT_TRUE(fix->position_valid) << k.body;  // status A: still a valid fix
      }
    }
  }
  // Informative, so the values are gone: no variation, no mode (hence no quality) from a bad one.
  r = d.decode(with_cs("GPRMC,093802,A,5213.1439,N,02100.6511,E,000.0,226.0,160305,004.2,E,X"), 0.0);
  ASSERT_EQ(r.count, 2);
  EXPECT_DOUBLE_EQ(*get<GpsFix>(r).mag_variation_deg, 4.2);
  EXPECT_FALSE(get<GpsFix>(r).quality);
  // A required field that is malformed still rejects the sentence.
  const char* rejected[] = {
      "GPRMC,09380x,A,5213.1439,N,02100.6511,E,000.0,226.0,160305,004.2,E,D",   // utc
      "GPRMC,093802,A,5213.1439,N,02100.6511,E,0x0.0,226.0,160305,004.2,E,D",   // speed
      "GPRMC,093802,A,5213.1439,N,02100.6511,E,000.0,361.0,160305,004.2,E,D",   // course
      "GPVTG,113.02,X,,M,0.142,N,0.263,K,A",                                    // T letter
      "GNGLL,5230.88855,N,01327.85591,E,181141.00,Q,A",                         // GLL status
      "GNGSA,A,4,21,13,27,18,20,26,07,16,22,15,19,,1.59,0.93,1.29",            // fix type
  };
  for (const char* b : rejected) EXPECT_EQ(d.decode(with_cs(b), 0.0).error, Error::bad_field) << b;
}

TEST(Decoder, CoordinateSentBeforeAFixIsANamedRejectionNeverZeroZero) {
  SampleDecoder d;
  const char* bodies[] = {
      "GPGGA,000012.00,8960.0000,N,00000.0000,E,0,00,99.9,,M,,M,,",       // minutes = 60
      "GPRMC,000012.00,V,8960.0000,N,17960.0000,E,,,010180,,,N",
      "GPGLL,8960.0000,N,00000.0000,E,000012.00,V,N",
      "GPGGA,000012.00,9100.0000,N,00000.0000,E,1,04,1.0,10.0,M,,M,,",     // > 90 degrees
      "GPGGA,000012.00,4500.0000,N,18100.0000,E,1,04,1.0,10.0,M,,M,,",     // > 180 degrees
  };
  for (const char* b : bodies) {
    const auto r = d.decode(with_cs(b), 0.0);
    EXPECT_EQ(r.error, Error::bad_coordinate) << b;
    EXPECT_EQ(r.count, 0) << b;
  }
  EXPECT_EQ(d.counters().rejected_of(Error::bad_coordinate), std::size(bodies));
  EXPECT_STREQ(to_string(Error::bad_coordinate), "bad_coordinate");
  // the edge that is a position: 90 degrees exactly, 59.9999 minutes
  auto r = d.decode(with_cs("GPGGA,000012.00,9000.0000,S,17959.9999,W,1,04,1.0,10.0,M,,M,,"), 0.0);
  ASSERT_EQ(r.error, Error::none);
  EXPECT_DOUBLE_EQ(get<GpsFix>(r).lat_deg, -90.0);
  EXPECT_NEAR(get<GpsFix>(r).lon_deg, -(179.0 + 59.9999 / 60.0), 1e-12);
}

// --- fixes the receiver only estimated; RMC field-count forms ---

TEST(Decoder, FaaModeSetsQualityAndOnlyMeasuredModesAreValid) {
  const struct {
    char mode;
    std::optional<FixQuality> q;
    bool valid;
  } modes[] = {{'A', FixQuality::gps, true},        {'D', FixQuality::dgps, true},
               {'P', FixQuality::pps, true},        {'R', FixQuality::rtk_fixed, true},
               {'F', FixQuality::rtk_float, true},  {'E', FixQuality::estimated, false},
               {'M', FixQuality::manual, false},    {'S', FixQuality::simulation, false},
               {'N', FixQuality::invalid, false}};
  SampleDecoder d;
  for (const auto& m : modes) {
    const std::string mode(1, m.mode);
    auto r = d.decode(with_cs("GPRMC,093802,A,5213.1439,N,02100.6511,E,001.0,226.0,160305,004.2,E," + mode), 0.0);
    ASSERT_EQ(r.error, Error::none) << mode;
    EXPECT_EQ(get<GpsFix>(r).quality, m.q) << mode;
    EXPECT_EQ(get<GpsFix>(r).position_valid, m.valid) << "RMC " << mode;
    ASSERT_EQ(r.count, 2) << "RMC velocity with its quality, for the engine to judge: " << mode;
    EXPECT_EQ(get<GpsVelocity>(r, 1).quality, m.q) << mode;

    r = d.decode(with_cs("GNGLL,5230.88855,N,01327.85591,E,181141.00,A," + mode), 0.0);
    ASSERT_EQ(r.error, Error::none) << mode;
    EXPECT_EQ(get<GpsFix>(r).quality, m.q) << mode;
    EXPECT_EQ(get<GpsFix>(r).position_valid, m.valid) << "GLL " << mode;

    r = d.decode(with_cs("GPVTG,113.02,T,,M,0.142,N,0.263,K," + mode), 0.0);
    ASSERT_EQ(r.error, Error::none) << mode;
    ASSERT_EQ(r.count, 1) << "VTG " << mode;
    EXPECT_EQ(get<GpsVelocity>(r).quality, m.q) << mode;
  }
  // no mode sent (NMEA before 2.3): quality absent, the status alone decides
  auto r = d.decode(with_cs("GPRMC,093802,A,5213.1439,N,02100.6511,E,001.0,226.0,160305,004.2,E"), 0.0);
  ASSERT_EQ(r.count, 2);
  EXPECT_FALSE(get<GpsFix>(r).quality);
  EXPECT_FALSE(get<GpsVelocity>(r, 1).quality);
  EXPECT_TRUE(get<GpsFix>(r).position_valid);
  r = d.decode(with_cs("GPRMC,093802,V,5213.1439,N,02100.6511,E,001.0,226.0,160305,004.2,E"), 0.0);
  EXPECT_FALSE(get<GpsFix>(r).position_valid);
  EXPECT_EQ(r.count, 1);
}

TEST(Decoder, GgaQualityEveryValue) {
  SampleDecoder d;
  for (int q = 0; q <= 8; ++q) {
    auto r = d.decode(with_cs("GPGGA,214350,4023.8600,N,00339.1630,W," + std::to_string(q) + ",09,2.0,695.7,M,51.6,M,,"), 0.0);
    ASSERT_EQ(r.error, Error::none) << q;
    const auto& f = get<GpsFix>(r);
    EXPECT_EQ(f.quality, static_cast<FixQuality>(q)) << q;
    EXPECT_EQ(f.position_valid, q >= 1 && q <= 5) << q;  // 6 estimated, 7 manual, 8 simulation: not measured
  }
}

TEST(Decoder, RmcFieldCountDecidesModeVersusVariation) {
  // The last field is 'E' or 'W' in each form; the field count alone says what it is.
  const std::string head = "GPRMC,093802,A,5213.1439,N,02100.6511,E,001.0,226.0,160305";
  struct Case {
    std::string tail;
    std::optional<double> var;
    char mode, nav;
    int dropped;
    bool valid;
  };
  const Case cases[] = {
      {",E", std::nullopt, 0, 0, 1, true},                // 10 fields: variation value "E" is not a number
      {",W", std::nullopt, 0, 0, 1, true},
      {",3.5", std::nullopt, 0, 0, 1, true},              // 10 fields: a variation without its E/W
      {",0.0", 0.0, 0, 0, 0, true},                       //   ... unless it is zero
      {",,E", std::nullopt, 0, 0, 0, true},               // 11 fields: the variation's E/W (value empty)
      {",,W", std::nullopt, 0, 0, 0, true},
      {",3.5,E", 3.5, 0, 0, 0, true},
      {",3.5,W", -3.5, 0, 0, 0, true},
      {",,A", std::nullopt, 0, 0, 1, true},               // 11 fields: a mode letter is a bad E/W (Saab R4)
      {",,,E", std::nullopt, 'E', 0, 0, false},           // 12 fields: mode E, dead reckoning
      {",,,W", std::nullopt, 0, 0, 1, true},              //   mode W does not exist: dropped
      {",3.5,W,E", -3.5, 'E', 0, 0, false},
      {",3.5,E,A", 3.5, 'A', 0, 0, true},
      {",,,A,E", std::nullopt, 'A', 0, 1, true},          // 13 fields: nav status E does not exist
      {",,,A,W", std::nullopt, 'A', 0, 1, true},
      {",3.5,W,E,S", -3.5, 'E', 'S', 0, false},
      {",3.5,W,A,V", -3.5, 'A', 'V', 0, false},           // nav status V: void
  };
  for (const auto& c : cases) {
    const std::string body = head + c.tail;
    Sentence s;
    Message m;
    const std::string text = with_cs(body);
    ASSERT_EQ(parse_sentence(text, s), Error::none) << body;
    ASSERT_EQ(parse_message(s, m), Error::none) << body;
    const auto& rmc = std::get<RmcMessage>(m);
    EXPECT_EQ(rmc.mag_var_deg, c.var) << body;
    EXPECT_EQ(rmc.mode, c.mode) << body;
    EXPECT_EQ(rmc.nav_status, c.nav) << body;
    EXPECT_EQ(rmc.informative_dropped, c.dropped) << body;
    SampleDecoder d;
    const auto r = d.decode(text, 0.0);
    EXPECT_EQ(get<GpsFix>(r).position_valid, c.valid) << body;
  }
}

// --- field ranges at the parser ---

TEST(Decoder, FieldRangesRejectAbsurdValuesByName) {
  SampleDecoder d;
  // altitude 1 followed by 125 zeros, with a valid checksum: bad_field, never a value
  const std::string huge = with_cs("GPGGA,,,,,,1,,," + ("1" + std::string(125, '0')) + ",M,,M,,");
  ASSERT_LE(huge.size(), kMaxSentenceLength);
  auto r = d.decode(huge, 0.0);
  EXPECT_EQ(r.error, Error::bad_field);
  EXPECT_EQ(r.count, 0);
  const std::string gga = "GPGGA,132820.60,4134.4982,N,09345.0335,W,2,";
  const struct {
    std::string body;
    Error error;
  } cases[] = {
      {gga + "09,1.0,-1000.1,M,-31.4,M,,", Error::bad_field},       // altitude below -1000 m
      {gga + "09,1.0,50000.1,M,-31.4,M,,", Error::bad_field},       // above 50 km
      {gga + "09,1.0,-999.9,M,-31.4,M,,", Error::none},
      {gga + "09,1.0,49999.0,M,-31.4,M,,", Error::none},
      {gga + "09,100.1,10.0,M,-31.4,M,,", Error::bad_field},        // HDOP
      {gga + "09,99.99,10.0,M,-31.4,M,,", Error::none},             //   the receivers' "unknown"
      {gga + "100,1.0,10.0,M,-31.4,M,,", Error::bad_field},         // satellites
      {gga + "99,1.0,10.0,M,-31.4,M,,", Error::none},
      {"GPRMC,093802,A,5213.1439,N,02100.6511,E,99999,226.0,160305,,,A", Error::bad_field},  // 99 999 kn
      {"GPRMC,093802,A,5213.1439,N,02100.6511,E,2000.1,226.0,160305,,,A", Error::bad_field},
      {"GPRMC,093802,A,5213.1439,N,02100.6511,E,2000.0,226.0,160305,,,A", Error::none},    // Mach 3
      {"GPRMC,093802,A,5213.1439,N,02100.6511,E,1.0,360.1,160305,,,A", Error::bad_field},   // course
      {"GPRMC,093802,A,5213.1439,N,02100.6511,E,1.0,360.0,160305,,,A", Error::none},
      {"GPVTG,113.02,T,,M,99999,N,,K,A", Error::bad_field},                                 // 99 999 kn
      {"GPVTG,113.02,T,,M,,N,200000,K,A", Error::bad_field},                                // 200 000 km/h
      {"GPVTG,113.02,T,,M,1.0,N,200000,K,A", Error::bad_field},                             //   beside knots
      {"GPVTG,113.02,T,,M,,N,3704.0,K,A", Error::none},
      {"GPVTG,054.7,034.4,99999,010.2", Error::bad_field},                                  // old form
      {"GNGSA,A,3,21,13,,,,,,,,,,,100.1,0.93,1.29", Error::bad_field},                      // PDOP
      {"GNGSA,A,3,21,13,,,,,,,,,,,1.59,100.1,1.29", Error::bad_field},                      // HDOP
      {"GNGSA,A,3,21,13,,,,,,,,,,,1.59,0.93,100.1", Error::bad_field},                      // VDOP
      {"GNGSA,A,3,21,13,,,,,,,,,,,99.99,99.99,99.99", Error::none},
  };
  for (const auto& c : cases) EXPECT_EQ(d.decode(with_cs(c.body), 0.0).error, c.error) << c.body;
  // geoid separation is informative: out of range it is dropped, the fix kept
  r = d.decode(with_cs(gga + "09,1.0,10.0,M,-200.1,M,,"), 0.0);
  ASSERT_EQ(r.error, Error::none);
  EXPECT_EQ(r.informative_dropped, 1);
  Sentence s;
  Message m;
  const std::string t = with_cs(gga + "09,1.0,10.0,M,-199.9,M,,");
  ASSERT_EQ(parse_sentence(t, s), Error::none);
  ASSERT_EQ(parse_message(s, m), Error::none);
  EXPECT_DOUBLE_EQ(*std::get<GgaMessage>(m).geoid_sep_m, -199.9);
}

// --- one dispatch serves parse_message and the decoder ---

TEST(Decoder, OneDispatchDecoderEqualsParseMessageThenToSamples) {
  const std::string lines[] = {
      "$GPGGA,132820.60,4134.49821229,N,09345.03351845,W,2,09,1.0,278.020,M,-31.442,M,7.6,0133*7E",
      "$GPRMC,132820.60,A,4134.49821229,N,09345.03351845,W,3.252,92.308,180320,11.5985,E,D*1A",
      "$GPVTG,113.02,T,,M,0.142,N,0.263,K,A*3C", "$GNGLL,5230.88855,N,01327.85591,E,181141.00,A,A*70",
      "$GNGSA,A,3,21,13,27,18,20,26,07,16,22,15,19,,1.59,0.93,1.29*16", "$GNGST,181141.00,46,,,,4.7,1.9,5.3*4A",
      "$HEHDT,4.0,T*2B", "$APHDM,218.634,M*39", with_cs("HCHDG,100.0,2.0,W,5.0,E"),
      with_cs("VNYMR,+006.380,+000.023,-001.953,+1.0640,-0.2531,+3.0614,+00.005,+00.344,-09.758,-0.001222,-0.000450,-0.001218"),
      with_cs("VNIMU,+0.1000,-0.2000,+0.3000,+01.000,-02.000,-09.806,+0.010000,-0.020000,+0.030000,+25.3,+101.325"),
      "$GPGSV,3,2,12,18,50,135,50,19,15,291,46,21,59,069,51,22,30,169,49*75"};
  std::size_t seen[kNumSentenceTypes + 1] = {};
  for (const auto& l : lines) {
    Sentence s;
    ASSERT_EQ(parse_sentence(l, s), Error::none) << l;
    const SentenceType type = sentence_type(s);
    int calls = 0;
    const Error e = parse_typed(type, s, [&](const auto& msg) {
      ++calls;
      Message m;
      ASSERT_EQ(parse_message(s, m), Error::none);
      EXPECT_TRUE(std::holds_alternative<std::decay_t<decltype(msg)>>(m)) << l;
      DecodeResult expect;
      to_samples(msg, 3.0, expect);
      SampleDecoder d;
      const DecodeResult got = d.decode(l, 3.0);
      ASSERT_EQ(got.count, expect.count) << l;
      for (int i = 0; i < got.count; ++i)
        EXPECT_EQ(got.samples[static_cast<std::size_t>(i)].index(), expect.samples[static_cast<std::size_t>(i)].index()) << l;
    });
    ++seen[static_cast<std::size_t>(type)];
    EXPECT_EQ(calls, e == Error::none ? 1 : 0) << l;
    if (type == SentenceType::other) {
      EXPECT_EQ(e, Error::unsupported);
    }
  }
  for (std::size_t i = 0; i <= kNumSentenceTypes; ++i) EXPECT_EQ(seen[i], 1u) << i;  // every type once
}

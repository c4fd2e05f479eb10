// SampleDecoder: sentences -> typed samples (samples.hpp), SI units, FLU frame, counters.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include <usv_fusion/nmea/decoder.hpp>

using namespace usv_fusion;
using namespace usv_fusion::nmea;

namespace {
// "$" + body + "*hh" with the correct checksum.
std::string with_cs(const std::string& body, char start = '$') {
  const unsigned c = checksum(body);
  return std::string(1, start) + body + "*" + hex_digit_upper(c >> 4) + hex_digit_upper(c);
}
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
  EXPECT_EQ(r.count, 1);
  EXPECT_FALSE(get<GpsFix>(r).position_valid);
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
  SampleDecoder d;
  const char* bad[] = {
      "GPGGA,132820.60,41x4.4982,N,09345.0335,W,2,09,1.0,278.0,M,-31.4,M,,",  // lat
      "GPGGA,132820.60,4134.4982,X,09345.0335,W,2,09,1.0,278.0,M,-31.4,M,,",  // hemisphere
      "GPGGA,132820.60,4134.4982,N,09345.0335,W,9,09,1.0,278.0,M,-31.4,M,,",  // quality 9
      "GPGGA,132820.60,4134.4982,N,09345.0335,W,2,09,1.0,27e8,M,-31.4,M,,",   // exponent
      "GPGGA,132820.60,4134.4982,N,09345.0335,W,2,09,1.0,nan,M,-31.4,M,,",    // nan
      "GPGGA,250000,4134.4982,N,09345.0335,W,2,09,1.0,278.0,M,-31.4,M,,",     // hour 25
      "GPGGA,132820.60,4160.0000,N,09345.0335,W,2,09,1.0,278.0,M,-31.4,M,,",  // 60 minutes
      "GPGGA,132820.60,4134.4982,N,,W,2,09,1.0,278.0,M,-31.4,M,,",            // hemi without value ok? no: lon missing is fine
      "GPRMC,132820.60,X,4134.4982,N,09345.0335,W,3.2,92.3,180320,,,D",        // status
      "GPRMC,132820.60,A,4134.4982,N,09345.0335,W,-3.2,92.3,180320,,,D",       // negative speed
      "GPHDT,400.0,T",                                                         // > 360
      "GPHDT,12.0,M",                                                          // wrong unit
  };
  int n = 0;
  for (const char* b : bad) {
    auto r = d.decode(with_cs(b), 0.0);
    if (std::string(b).find(",N,,W,") != std::string::npos) {
      // lon absent (with its letter kept): valid sentence, but no position
      ASSERT_EQ(r.error, Error::none) << b;
      EXPECT_FALSE(get<GpsFix>(r).position_valid);
      continue;
    }
    EXPECT_EQ(r.error, Error::bad_field) << b;
    EXPECT_EQ(r.count, 0) << b;
    ++n;
  }
  EXPECT_EQ(d.counters().rejected_of(Error::bad_field), static_cast<std::uint64_t>(n));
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

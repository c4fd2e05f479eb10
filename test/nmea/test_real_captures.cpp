// Every real receiver capture in ../shared/data/nmea/ (gpsd regression logs): no crash, every
// line accounted for, and values verified by hand for at least one line of each file.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include <usv_fusion/replay/log.hpp>
#include <usv_fusion/nmea/decoder.hpp>
#include <usv_fusion/nmea/framer.hpp>

#include "support/input_test_util.hpp"
#include "support/require_input.hpp"

using namespace usv_fusion;
using namespace usv_fusion::nmea;
namespace fs = std::filesystem;

namespace {
const fs::path kDir = fs::path(USV_FUSION_SOURCE_DIR) / ".." / "shared" / "data" / "nmea";

// Skips, or fails under USV_FUSION_REQUIRE_ALL=1 (CI), when the captures are absent.
#define SKIP_WITHOUT_CAPTURES()                                                            \
  USV_FUSION_REQUIRE_INPUT(fs::is_directory(kDir), "real NMEA captures not found at "      \
                                                       << kDir.string()                    \
                                                       << " (expected ../shared/data/nmea beside the project root)")

struct Decoded {
  std::map<std::size_t, DecodeResult> by_line;  // line number -> result (lines the reader took)
  std::map<std::size_t, LogError> log_errors;   // line number -> why the reader refused it
  DecodeCounters counters;
  LogCounters log;
  std::size_t lines_returned = 0;
};

Decoded decode_file(const std::string& name, bool lenient = false) {
  std::ifstream in(kDir / name, std::ios::binary);
  EXPECT_TRUE(in.good()) << name;
  LogReader reader(in);
  SampleDecoder dec(DecodeOptions{lenient});
  Decoded d;
  LogLine l;
  while (reader.next(l)) {
    ++d.lines_returned;
    if (!l.ok()) {
      d.log_errors[l.line_no] = l.error;
      continue;
    }
    d.by_line[l.line_no] = dec.decode(l.sentence, static_cast<double>(l.line_no));
  }
  EXPECT_FALSE(reader.read_error()) << name << ": " << reader.read_error().message();
  d.counters = dec.counters();
  d.log = reader.counters();
  return d;
}

std::string read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

const DecodeResult& at(const Decoded& d, std::size_t line) {
  static const DecodeResult none{Error::count_, 0, {}};
  auto it = d.by_line.find(line);
  EXPECT_NE(it, d.by_line.end()) << "line " << line;
  return it == d.by_line.end() ? none : it->second;
}
template <class T> const T& sample(const DecodeResult& r, int i = 0) {
  return std::get<T>(r.samples[static_cast<std::size_t>(i)]);
}
double dm(double deg, double min) { return deg + min / 60.0; }
constexpr double kKn = 1852.0 / 3600.0;
}  // namespace

TEST(RealCaptures, EveryLineOfEveryFileIsAccountedFor) {
  SKIP_WITHOUT_CAPTURES();
  int files = 0;
  for (const auto& e : fs::directory_iterator(kDir)) {
    if (e.path().extension() != ".log") continue;
    ++files;
    const std::string name = e.path().filename().string();
    for (bool lenient : {false, true}) {
      const Decoded d = decode_file(name, lenient);
      // per line: reader lines = comments + blank + returned; each returned line is either
      // refused by the reader (counted, with a reason) or decoded once
      EXPECT_EQ(d.log.lines, d.log.comments + d.log.blank + d.lines_returned) << name;
      EXPECT_EQ(d.log.malformed, d.log_errors.size()) << name;
      EXPECT_EQ(d.counters.total() + d.log_errors.size(), d.lines_returned) << name;
      EXPECT_EQ(d.counters.total(), d.by_line.size()) << name;
      EXPECT_EQ(d.counters.rejected_of(Error::bad_coordinate), 0u) << name;  // no receiver here sends one
      if (name != "tcp-torture.log") {
        EXPECT_TRUE(d.log_errors.empty()) << name;
      }
      if (lenient || name != "hp58534a.log") {  // that receiver sends no checksums at all
        EXPECT_GT(d.counters.accepted_total(), 0u) << name << (lenient ? " lenient" : "");
      }
      for (const auto& [line, r] : d.by_line) {
        if (r.error != Error::none) {
          EXPECT_EQ(r.count, 0) << name << ":" << line;
        }
        for (int i = 0; i < r.count; ++i) {
          // a fix with position_valid always has finite coordinates; without it, never 0/0
          if (auto* f = std::get_if<GpsFix>(&r.samples[static_cast<std::size_t>(i)])) {
            if (f->position_valid) {
              EXPECT_TRUE(std::isfinite(f->lat_deg) && std::isfinite(f->lon_deg)) << name << ":" << line;
            } else {
              EXPECT_FALSE(f->lat_deg == 0.0 && f->lon_deg == 0.0) << name << ":" << line;
            }
          }
        }
      }
    }
    // byte stream: the framer in awkward chunks, then the decoder; every sentence counted
    const std::string bytes = read_bytes(e.path());
    LineFramer framer;
    SampleDecoder dec;
    for (std::size_t i = 0; i < bytes.size(); i += 13)
      framer.feed(std::string_view(bytes).substr(i, 13), [&](std::string_view s) { dec.decode(s, 0.0); });
    framer.finish_each([&](std::string_view s) { dec.decode(s, 0.0); });
    EXPECT_EQ(framer.counters().sentences, dec.counters().total()) << name;
    EXPECT_EQ(framer.counters().bytes, bytes.size()) << name;
    if (name != "hp58534a.log") {
      EXPECT_GT(dec.counters().accepted_total(), 0u) << name;
    }
  }
  EXPECT_EQ(files, 16);
}

TEST(RealCaptures, Ch4711GnTalker) {
  SKIP_WITHOUT_CAPTURES();
  const auto d = decode_file("ch-4711.log");
  // $GNGGA,135651.997,5543.0328,N,03724.7198,E,1,06,01.8,165.6,M,14.6,M,,*73
  const auto& r = at(d, 13);
  ASSERT_EQ(r.error, Error::none);
  const auto& f = sample<GpsFix>(r);
  EXPECT_TRUE(f.position_valid);
  EXPECT_NEAR(f.lat_deg, 55.717213333, 1e-8);
  EXPECT_NEAR(f.lon_deg, 37.411996667, 1e-8);
  EXPECT_EQ(f.num_sats, 6);
  EXPECT_DOUBLE_EQ(*f.hdop, 1.8);
  EXPECT_DOUBLE_EQ(*f.alt_m, 165.6);
  EXPECT_NEAR(*f.utc_s, 50211.997, 1e-9);
  EXPECT_EQ(at(d, 15).error, Error::unsupported);  // $PORZD proprietary
}

TEST(RealCaptures, FireflyBadChecksums) {
  SKIP_WITHOUT_CAPTURES();
  const auto d = decode_file("firefly-II.log");
  EXPECT_EQ(at(d, 6).error, Error::checksum);  // its GGAs carry wrong checksums
  EXPECT_EQ(d.counters.rejected_of(Error::checksum), 23u);
  // $GPRMC,005947.00,A,3715.6616,N,12157.6709,W,0.0,0.0,080710,,*2F
  const auto& r = at(d, 7);
  ASSERT_EQ(r.error, Error::none);
  ASSERT_EQ(r.count, 2);
  EXPECT_NEAR(sample<GpsFix>(r).lat_deg, 37.261026667, 1e-8);
  EXPECT_NEAR(sample<GpsFix>(r).lon_deg, -121.961181667, 1e-8);
  EXPECT_EQ(sample<GpsVelocity>(r, 1).speed_mps, 0.0);
}

TEST(RealCaptures, GarminGekoDemoModeAndEmptyChecksum) {
  SKIP_WITHOUT_CAPTURES();
  const auto d = decode_file("garmin-geko201.log");
  // $GPRMC,214350,V,4023.8600,N,00339.1630,W,10.8,0.0,140605,2.5,W,S*21 : warning, simulated
  const auto& r = at(d, 12);
  ASSERT_EQ(r.error, Error::none);
  ASSERT_EQ(r.count, 1);  // no velocity from a 'V' RMC
  EXPECT_FALSE(sample<GpsFix>(r).position_valid);
  EXPECT_NEAR(sample<GpsFix>(r).lat_deg, 40.397666667, 1e-8);
  EXPECT_EQ(at(d, 224).error, Error::empty_checksum);  // $GPBOD,,T,,M,,*
}

TEST(RealCaptures, Garmin17nVtgAndVariation) {
  SKIP_WITHOUT_CAPTURES();
  const auto d = decode_file("garmin17n.log");
  // $GPVTG,226,T,222,M,000.0,N,0000.0,K,D*12
  const auto& v = at(d, 16);
  ASSERT_EQ(v.error, Error::none);
  EXPECT_EQ(sample<GpsVelocity>(v).speed_mps, 0.0);
  EXPECT_DOUBLE_EQ(*sample<GpsVelocity>(v).course_true_deg, 226.0);
  // $GPRMC,093802,A,5213.1439,N,02100.6511,E,000.0,226.0,160305,004.2,E,D*15
  const auto& r = at(d, 10);
  ASSERT_EQ(r.count, 2);
  EXPECT_NEAR(sample<GpsFix>(r).lat_deg, 52.219065, 1e-9);
  EXPECT_NEAR(sample<GpsFix>(r).lon_deg, 21.010851667, 1e-8);
  EXPECT_EQ(at(d, 14).error, Error::unsupported);  // $PGRME
}

TEST(RealCaptures, Garmin48SouthernAndOneDigitChecksum) {
  SKIP_WITHOUT_CAPTURES();
  const auto d = decode_file("garmin48.log");
  // $GPRMC,225308,A,4527.458,S,16709.165,E,000.0,094.5,060601,024.1,E*6D
  const auto& r = at(d, 15);
  ASSERT_EQ(r.error, Error::none);
  EXPECT_NEAR(sample<GpsFix>(r).lat_deg, -45.457633333, 1e-8);
  EXPECT_NEAR(sample<GpsFix>(r).lon_deg, 167.15275, 1e-9);
  EXPECT_DOUBLE_EQ(*sample<GpsVelocity>(r, 1).course_true_deg, 94.5);
  EXPECT_EQ(at(d, 84).error, Error::short_checksum);  // ...,149,00*7
}

TEST(RealCaptures, Gr8013wGst) {
  SKIP_WITHOUT_CAPTURES();
  const auto d = decode_file("gr8013-w.log");
  // $GNGST,181141.00,46,,,,4.7,1.9,5.3*4A
  const auto& r = at(d, 21);
  ASSERT_EQ(r.error, Error::none);
  EXPECT_DOUBLE_EQ(sample<GpsNoise>(r).std_lat_m, 4.7);
  EXPECT_DOUBLE_EQ(sample<GpsNoise>(r).std_lon_m, 1.9);
  EXPECT_DOUBLE_EQ(*sample<GpsNoise>(r).std_alt_m, 5.3);
  // $GNRMC,181141.00,A,5230.88855,N,01327.85591,E,0.031,,190615,,,A*61 : course empty
  const auto& m = at(d, 8);
  ASSERT_EQ(m.count, 2);
  EXPECT_NEAR(sample<GpsVelocity>(m, 1).speed_mps, 0.031 * kKn, 1e-12);
  EXPECT_FALSE(sample<GpsVelocity>(m, 1).course_true_deg);
}

TEST(RealCaptures, HemisphereHeadingAndNoFix) {
  SKIP_WITHOUT_CAPTURES();
  const auto d = decode_file("hemi.log");
  EXPECT_EQ(at(d, 3).error, Error::none);  // $GPHDT,,T*1B : valid, nothing usable
  EXPECT_EQ(at(d, 3).count, 0);
  const auto& g = at(d, 4);  // $GPGGA,,,,,,0,,,,M,,M,,*66
  ASSERT_EQ(g.count, 1);
  EXPECT_FALSE(sample<GpsFix>(g).position_valid);
  const auto& h = at(d, 742);  // $GPHDT,274.07,T*03
  ASSERT_EQ(h.count, 1);
  EXPECT_DOUBLE_EQ(sample<CompassHeading>(h).heading_deg, 274.07);
  EXPECT_TRUE(sample<CompassHeading>(h).is_true);
}

TEST(RealCaptures, Hp58534aNoChecksums) {
  SKIP_WITHOUT_CAPTURES();
  const auto strict = decode_file("hp58534a.log");
  EXPECT_EQ(strict.counters.rejected_of(Error::no_checksum), 13u);
  EXPECT_EQ(strict.counters.accepted_total(), 0u);
  const auto d = decode_file("hp58534a.log", true);
  // $GPGGA,222449,3349.0337,S,01843.9282,E,1,07,02.31,000115.4,M,0033.3,M,,
  const auto& r = at(d, 9);
  ASSERT_EQ(r.error, Error::none);
  EXPECT_NEAR(sample<GpsFix>(r).lat_deg, -33.817228333, 1e-8);
  EXPECT_NEAR(sample<GpsFix>(r).lon_deg, 18.732136667, 1e-8);
  EXPECT_DOUBLE_EQ(*sample<GpsFix>(r).hdop, 2.31);
  EXPECT_DOUBLE_EQ(*sample<GpsFix>(r).alt_m, 115.4);
}

TEST(RealCaptures, MagellanLowercaseChecksums) {
  SKIP_WITHOUT_CAPTURES();
  const auto d = decode_file("magellan-ec10.log");
  EXPECT_EQ(d.counters.rejected_of(Error::checksum), 0u);
  EXPECT_EQ(at(d, 16).error, Error::none);  // $GPRMC,205150.00,V,,,,,,,,,,,V*4a
  // $GPRMC,205206.00,A,4405.556,N,12118.398,W,000.0,000.0,090605,0.0,E*49
  const auto& r = at(d, 32);
  ASSERT_EQ(r.count, 2);
  EXPECT_NEAR(sample<GpsFix>(r).lat_deg, 44.092600, 1e-9);
  EXPECT_NEAR(sample<GpsFix>(r).lon_deg, -121.306633333, 1e-8);
}

TEST(RealCaptures, TrimbleLongLines8Decimals) {
  SKIP_WITHOUT_CAPTURES();
  const auto d = decode_file("nmea-fuzzy-cases.log");
  EXPECT_EQ(d.counters.rejected_total(), 0u);  // all lines over 82 characters accepted
  const auto& r = at(d, 9);
  ASSERT_EQ(r.error, Error::none);
  EXPECT_NEAR(sample<GpsFix>(r).lat_deg, dm(41, 34.49821229), 1e-12);
  EXPECT_NEAR(sample<GpsFix>(r).lat_deg, 41.574970205, 1e-8);
  EXPECT_NEAR(sample<GpsFix>(r).lon_deg, -93.750558641, 1e-8);
  EXPECT_DOUBLE_EQ(*sample<GpsFix>(r).alt_m, 278.020);
}

TEST(RealCaptures, PypilotMagneticHeading) {
  SKIP_WITHOUT_CAPTURES();
  const auto d = decode_file("pypilot.log");
  const auto& r = at(d, 7);  // $APHDM,218.634,M*39
  ASSERT_EQ(r.count, 1);
  EXPECT_DOUBLE_EQ(sample<CompassHeading>(r).heading_deg, 218.634);
  EXPECT_FALSE(sample<CompassHeading>(r).is_true);
  EXPECT_EQ(d.counters.accepted_of(SentenceType::hdm), 7u);
}

TEST(RealCaptures, SaabAisMix13FieldGgaUnitlessVtg) {
  SKIP_WITHOUT_CAPTURES();
  const auto d = decode_file("saab-r4.log");
  EXPECT_EQ(d.counters.rejected_of(Error::bad_field), 0u);
  EXPECT_EQ(at(d, 6).error, Error::unsupported);  // !AIVDM
  const auto& g = at(d, 11);  // $GPGGA,130711,5012.790800,N,00806.879600,W,2,,,,,,,*6A
  ASSERT_EQ(g.error, Error::none);
  EXPECT_NEAR(sample<GpsFix>(g).lat_deg, 50.21318, 1e-9);
  EXPECT_NEAR(sample<GpsFix>(g).lon_deg, -8.11466, 1e-9);
  const auto& v = at(d, 12);  // $GPVTG,3.0,T,,,0.50,N,,,D*16
  ASSERT_EQ(v.count, 1);
  EXPECT_NEAR(sample<GpsVelocity>(v).speed_mps, 0.5 * kKn, 1e-12);
  const auto& h = at(d, 15);  // $HEHDT,4.0,T*2B
  ASSERT_EQ(h.count, 1);
  EXPECT_DOUBLE_EQ(sample<CompassHeading>(h).heading_deg, 4.0);
  // $GPRMC,130711.00,A,5012.790800,N,00806.879600,W,0.5,3.0,010611,,A*6A : 11 fields, so the
  // last is the variation's E/W; 'A' is not one: dropped and counted, the fix kept
  const auto& r = at(d, 13);
  ASSERT_EQ(r.error, Error::none);
  ASSERT_EQ(r.count, 2);
  EXPECT_TRUE(sample<GpsFix>(r).position_valid);
  EXPECT_FALSE(sample<GpsFix>(r).quality);
  EXPECT_FALSE(sample<GpsFix>(r).mag_variation_deg);
  EXPECT_EQ(r.informative_dropped, 1);
  EXPECT_EQ(d.counters.informative_dropped, 12u);  // its 12 RMCs
  EXPECT_DOUBLE_EQ(*sample<GpsVelocity>(r, 1).course_true_deg, 3.0);
}

TEST(RealCaptures, TeseoDoubledDollar) {
  SKIP_WITHOUT_CAPTURES();
  const auto d = decode_file("st-teseo-liv4f.log");
  EXPECT_EQ(d.counters.rejected_of(Error::checksum), 1u);  // the one bad $GPGSV
  EXPECT_EQ(d.counters.rejected_of(Error::framing), 0u);
  // $$GNGGA,135806.000,4723.00484,N,00045.88150,E,1,13,1.7,063.64,M,48.3,M,,*78
  const auto& r = at(d, 27);
  ASSERT_EQ(r.error, Error::none);
  EXPECT_NEAR(sample<GpsFix>(r).lat_deg, 47.383414, 1e-9);
  EXPECT_NEAR(sample<GpsFix>(r).lon_deg, 0.764691667, 1e-8);
  EXPECT_DOUBLE_EQ(*sample<GpsFix>(r).alt_m, 63.64);
  // $$GNGST,135806.000,6.1,4.0,4.0,61.0,4.6,4.4,4.8*4E
  EXPECT_DOUBLE_EQ(sample<GpsNoise>(at(d, 29)).std_lat_m, 4.6);
}

TEST(RealCaptures, TcpTortureStartsMidSentence) {
  SKIP_WITHOUT_CAPTURES();
  const auto d = decode_file("tcp-torture.log");
  // ,1.7,-30.40,M,-13.9,M,,*7D : the tail of a sentence, neither NMEA nor a log line
  ASSERT_EQ(d.log_errors.count(11), 1u);
  EXPECT_EQ(d.log_errors.at(11), LogError::not_nmea);
  EXPECT_EQ(d.log_errors.size(), 1u);
  EXPECT_EQ(at(d, 12).error, Error::bad_field);  // '|' delay cookies (they XOR to zero)
  // $GPRMC,193221.00,A,2037.7279,N,08704.0848,W,00.1,201.8,231207,01,W,A*2D
  const auto& r = at(d, 17);
  ASSERT_EQ(r.count, 2);
  EXPECT_NEAR(sample<GpsFix>(r).lat_deg, 20.628798333, 1e-8);
  EXPECT_NEAR(sample<GpsFix>(r).lon_deg, -87.06808, 1e-9);
  EXPECT_NEAR(sample<GpsVelocity>(r, 1).speed_mps, 0.1 * kKn, 1e-12);
}

TEST(RealCaptures, TritonCutOffGgaKeepsNothingFromIt) {
  SKIP_WITHOUT_CAPTURES();
  const auto d = decode_file("triton400.log");
  EXPECT_EQ(at(d, 19).error, Error::cut_off);  // $GPGGA,030130$GPGLL,...
  // $GPGLL,2638.1726,N,08011.3892,W,030129.000,A,A*47
  const auto& r = at(d, 11);
  ASSERT_EQ(r.count, 1);
  EXPECT_NEAR(sample<GpsFix>(r).lat_deg, 26.636210, 1e-9);
  EXPECT_NEAR(sample<GpsFix>(r).lon_deg, -80.189820, 1e-9);
  EXPECT_NEAR(*sample<GpsFix>(r).utc_s, 3 * 3600 + 1 * 60 + 29.0, 1e-9);
  // the byte-stream framer keeps the GLL that cut the GGA off
  LineFramer f;
  SampleDecoder dec;
  f.feed(read_bytes(kDir / "triton400.log"), [&](std::string_view s) { dec.decode(s, 0.0); });
  EXPECT_EQ(f.counters().cut_off, 1u);
  EXPECT_EQ(dec.counters().accepted_of(SentenceType::gll), 5u);    // all five GLLs
  EXPECT_EQ(d.counters.accepted_of(SentenceType::gll), 4u);        // line by line: one lost
}

TEST(RealCaptures, UbloxLea4s) {
  SKIP_WITHOUT_CAPTURES();
  const auto d = decode_file("ublox-lea-4s.log");
  // $GPRMC,175504.00,A,3825.60966,N,02708.53787,E,0.142,113.02,111206,,,A*6F
  const auto& r = at(d, 11);
  ASSERT_EQ(r.count, 2);
  EXPECT_NEAR(sample<GpsFix>(r).lat_deg, 38.426827667, 1e-8);
  EXPECT_NEAR(sample<GpsFix>(r).lon_deg, 27.142297833, 1e-8);
  EXPECT_NEAR(sample<GpsVelocity>(r, 1).speed_mps, 0.142 * kKn, 1e-12);
  EXPECT_DOUBLE_EQ(*sample<GpsVelocity>(r, 1).course_true_deg, 113.02);
}

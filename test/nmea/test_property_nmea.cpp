// Property tests of the NMEA layer, on random cases from a seeded generator (property.hpp):
//   - every sentence sentence_writer.hpp composes parses back (parse_sentence + parse_message and
//     SampleDecoder) to the values written, within the rounding of the digits written;
//   - any byte split of a valid stream frames the same sentences, the ones written, in order,
//     whatever the line endings and whatever noise lies between sentences.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <variant>
#include <vector>

#include "support/property.hpp"
#include "usv_fusion/nmea/decoder.hpp"
#include "usv_fusion/nmea/framer.hpp"
#include "usv_fusion/nmea/messages.hpp"
#include "usv_fusion/nmea/sentence.hpp"
#include "usv_fusion/nmea/sentence_writer.hpp"

using namespace usv_fusion;
using namespace usv_fusion::nmea;
using usv_fusion::testing::chance;
using usv_fusion::testing::for_all;
using usv_fusion::testing::uniform;
using usv_fusion::testing::uniform_int;

namespace {

constexpr int kCases = 3000;

template <class M> bool parse_as(std::string_view line, M& out) {
  Sentence s;
  if (parse_sentence(line, s, false) != Error::none) return false;
  Message m;
  if (parse_message(s, m) != Error::none || !std::holds_alternative<M>(m)) return false;
  out = std::get<M>(m);
  return true;
}

/// Rounding tolerance of a value written with `decimals` digits (and a margin for the binary parse).
double tol(int decimals, double magnitude = 1.0) { return 0.5 * std::pow(10.0, -decimals) * (1 + 1e-9) + 1e-12 * magnitude; }

double angle_diff_deg(double a, double b) { return std::abs(std::remainder(a - b, 360.0)); }

std::string talker(std::mt19937_64& rng) {
  static const char* kTalkers[] = {"GP", "GN", "GL", "GA", "BD"};
  return kTalkers[uniform_int(rng, 0, 4)];
}

double utc_written(double utc_s) { return std::fmod(std::round(utc_s * 100.0), 8640000.0) / 100.0; }

GgaData random_gga(std::mt19937_64& rng, std::string& talker_storage) {
  talker_storage = talker(rng);
  GgaData d;
  d.talker = talker_storage;
  d.utc_s = uniform(rng, 0.0, 86400.0);
  d.has_fix = chance(rng, 0.8);
  d.lat_deg = chance(rng, 0.05) ? (chance(rng, 0.5) ? 90.0 : -90.0) : uniform(rng, -90.0, 90.0);
  d.lon_deg = chance(rng, 0.05) ? (chance(rng, 0.5) ? 180.0 : -180.0) : uniform(rng, -180.0, 180.0);
  d.quality = uniform_int(rng, 1, 8);
  d.num_sats = uniform_int(rng, 0, 99);
  d.hdop = chance(rng, 0.1) ? 0.0 : uniform(rng, 0.05, 99.9);
  d.alt_msl_m = uniform(rng, -999.0, 49999.0);
  d.geoid_sep_m = uniform(rng, -199.0, 199.0);
  d.minute_decimals = uniform_int(rng, 0, 8);
  return d;
}

}  // namespace

TEST(PropertyNmea, GgaRoundTrip) {
  for_all(kCases, [](std::mt19937_64& rng) {
    std::string tk;
    const GgaData d = random_gga(rng, tk);
    SentenceWriter w;
    const std::string_view line = write_gga(w, d);
    ASSERT_FALSE(line.empty()) << static_cast<int>(w.error());
    GgaMessage m;
    ASSERT_TRUE(parse_as(line, m)) << line;
    ASSERT_TRUE(m.utc_s);
    EXPECT_NEAR(*m.utc_s, utc_written(d.utc_s), 1e-9) << line;
    EXPECT_EQ(m.fix_quality, d.has_fix ? d.quality : 0) << line;
    EXPECT_EQ(m.num_sats, d.num_sats) << line;
    if (d.hdop > 0.0) {
      ASSERT_TRUE(m.hdop) << line;
      EXPECT_NEAR(*m.hdop, d.hdop, tol(1)) << line;
    } else {
      EXPECT_FALSE(m.hdop) << line;
    }
    if (d.has_fix) {
      ASSERT_TRUE(m.lat_deg && m.lon_deg) << line;
      EXPECT_NEAR(*m.lat_deg, d.lat_deg, tol(d.minute_decimals) / 60.0) << line;
      EXPECT_NEAR(*m.lon_deg, d.lon_deg, tol(d.minute_decimals) / 60.0) << line;
      ASSERT_TRUE(m.alt_m && m.geoid_sep_m) << line;
      EXPECT_NEAR(*m.alt_m, d.alt_msl_m, tol(1, d.alt_msl_m)) << line;
      EXPECT_NEAR(*m.geoid_sep_m, d.geoid_sep_m, tol(1)) << line;
    } else {
      EXPECT_FALSE(m.lat_deg || m.lon_deg || m.alt_m) << line;
    }
    EXPECT_EQ(m.informative_dropped, 0) << line;
    // The decoder gives the fix the message describes.
    SampleDecoder dec;
    const DecodeResult r = dec.decode(line, 1.0);
    ASSERT_EQ(r.error, Error::none) << line;
    ASSERT_EQ(r.count, 1);
    const auto& f = std::get<GpsFix>(r.samples[0]);
    EXPECT_EQ(f.position_valid, d.has_fix && d.quality <= 5) << line;
    if (f.position_valid) {
      EXPECT_EQ(f.lat_deg, *m.lat_deg);
    }
  });
}

TEST(PropertyNmea, RmcRoundTrip) {
  for_all(kCases, [](std::mt19937_64& rng) {
    const std::string tk = talker(rng);
    RmcData d;
    d.talker = tk;
    d.utc_s = uniform(rng, 0.0, 86400.0);
    d.valid = chance(rng, 0.8);
    d.lat_deg = uniform(rng, -90.0, 90.0);
    d.lon_deg = uniform(rng, -180.0, 180.0);
    d.sog_mps = chance(rng, 0.1) ? 0.0 : uniform(rng, 0.0, 1000.0);
    d.cog_true_deg = uniform(rng, 0.0, 360.0);
    d.day = uniform_int(rng, 1, 31);
    d.month = uniform_int(rng, 1, 12);
    d.year = uniform_int(rng, 1980, 2099);
    d.mag_var_deg = uniform(rng, -180.0, 180.0);
    d.mode = "ADEFMPRS"[uniform_int(rng, 0, 7)];
    d.minute_decimals = uniform_int(rng, 0, 8);
    SentenceWriter w;
    const std::string_view line = write_rmc(w, d);
    ASSERT_FALSE(line.empty()) << static_cast<int>(w.error());
    RmcMessage m;
    ASSERT_TRUE(parse_as(line, m)) << line;
    EXPECT_NEAR(m.utc_s.value_or(-1), utc_written(d.utc_s), 1e-9) << line;
    EXPECT_EQ(m.status, d.valid ? 'A' : 'V') << line;
    EXPECT_EQ(m.mode, d.valid ? d.mode : 'N') << line;
    EXPECT_EQ(m.date_ddmmyy, d.day * 10000 + d.month * 100 + d.year % 100) << line;
    ASSERT_TRUE(m.mag_var_deg) << line;
    EXPECT_NEAR(*m.mag_var_deg, d.mag_var_deg, tol(1)) << line;
    if (d.valid) {
      ASSERT_TRUE(m.lat_deg && m.lon_deg && m.sog_mps && m.cog_deg) << line;
      EXPECT_NEAR(*m.lat_deg, d.lat_deg, tol(d.minute_decimals) / 60.0) << line;
      EXPECT_NEAR(*m.lon_deg, d.lon_deg, tol(d.minute_decimals) / 60.0) << line;
      EXPECT_NEAR(*m.sog_mps, d.sog_mps, tol(3, d.sog_mps) * kKnotToMps) << line;
      EXPECT_LE(angle_diff_deg(*m.cog_deg, d.cog_true_deg), tol(2)) << line;
    } else {
      EXPECT_FALSE(m.lat_deg || m.lon_deg || m.sog_mps || m.cog_deg) << line;
    }
    EXPECT_EQ(m.informative_dropped, 0) << line;
    SampleDecoder dec;
    const DecodeResult r = dec.decode(line, 1.0);
    ASSERT_EQ(r.error, Error::none) << line;
    // A valid RMC gives its fix and its velocity whatever the FAA mode (the velocity carries the
    // mode as its quality; the engine counts a non-measurement, velocity_not_measured).
    EXPECT_EQ(r.count, d.valid ? 2 : 1) << line;
  });
}

TEST(PropertyNmea, HdgRoundTrip) {
  for_all(kCases, [](std::mt19937_64& rng) {
    HdgData d;
    d.heading_mag_deg = uniform(rng, 0.0, 360.0);
    d.deviation_deg = uniform(rng, -180.0, 180.0);
    d.variation_deg = uniform(rng, -180.0, 180.0);
    SentenceWriter w;
    const std::string_view line = write_hdg(w, d);
    ASSERT_FALSE(line.empty());
    HdgMessage m;
    ASSERT_TRUE(parse_as(line, m)) << line;
    ASSERT_TRUE(m.heading_mag_deg && m.deviation_deg && m.variation_deg) << line;
    EXPECT_LE(angle_diff_deg(*m.heading_mag_deg, d.heading_mag_deg), tol(1)) << line;
    EXPECT_NEAR(*m.deviation_deg, d.deviation_deg, tol(1)) << line;
    EXPECT_NEAR(*m.variation_deg, d.variation_deg, tol(1)) << line;
    SampleDecoder dec;
    const DecodeResult r = dec.decode(line, 1.0);
    ASSERT_EQ(r.error, Error::none) << line;
    ASSERT_EQ(r.count, 1);
    const auto& h = std::get<CompassHeading>(r.samples[0]);
    EXPECT_TRUE(h.is_true);
    EXPECT_LE(angle_diff_deg(h.heading_deg, d.heading_mag_deg + d.deviation_deg + d.variation_deg), 3 * tol(1)) << line;
  });
}

TEST(PropertyNmea, VnymrRoundTrip) {
  for_all(kCases, [](std::mt19937_64& rng) {
    VnymrData d;
    d.yaw_deg = uniform(rng, -180.0, 180.0);
    d.pitch_deg = uniform(rng, -90.0, 90.0);
    d.roll_deg = uniform(rng, -180.0, 180.0);
    for (int i = 0; i < 3; ++i) {
      d.mag_gauss[i] = uniform(rng, -8.0, 8.0);
      d.accel_mps2[i] = uniform(rng, -150.0, 150.0);
      d.gyro_rps[i] = uniform(rng, -30.0, 30.0);
    }
    SentenceWriter w;
    const std::string_view line = write_vnymr(w, d);
    ASSERT_FALSE(line.empty());
    VnymrMessage m;
    ASSERT_TRUE(parse_as(line, m)) << line;
    EXPECT_NEAR(m.yaw_deg, d.yaw_deg, tol(3)) << line;
    EXPECT_NEAR(m.pitch_deg, d.pitch_deg, tol(3)) << line;
    EXPECT_NEAR(m.roll_deg, d.roll_deg, tol(3)) << line;
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(m.mag_gauss[i], d.mag_gauss[i], tol(4)) << line;
      EXPECT_NEAR(m.accel_mps2[i], d.accel_mps2[i], tol(3)) << line;
      EXPECT_NEAR(m.gyro_rps[i], d.gyro_rps[i], tol(6)) << line;
    }
    SampleDecoder dec;
    const DecodeResult r = dec.decode(line, 1.0);
    ASSERT_EQ(r.error, Error::none) << line;
    ASSERT_EQ(r.count, 1);
  });
}

// --- framing ---------------------------------------------------------------------------------

namespace {

/// A random valid stream: the sentences written, and the bytes with random line endings and
/// (when noisy) runs of bytes outside any sentence between them.
struct RandomStream {
  std::vector<std::string> sentences;
  std::string bytes;
};

RandomStream random_stream(std::mt19937_64& rng, bool noisy) {
  RandomStream s;
  static const char* kEol[] = {"\r\n", "\n", "\r", "\r\r\n", "\n\n"};
  const int n = uniform_int(rng, 1, 60);
  SentenceWriter w;
  for (int i = 0; i < n; ++i) {
    std::string_view line;
    std::string tk;
    switch (uniform_int(rng, 0, 3)) {
      case 0: line = write_gga(w, random_gga(rng, tk)); break;
      case 1: {
        RmcData d;
        d.utc_s = uniform(rng, 0.0, 86400.0);
        d.lat_deg = uniform(rng, -90.0, 90.0);
        d.lon_deg = uniform(rng, -180.0, 180.0);
        line = write_rmc(w, d);
        break;
      }
      case 2: {
        HdgData d;
        d.heading_mag_deg = uniform(rng, 0.0, 360.0);
        line = write_hdg(w, d);
        break;
      }
      default: {
        VnymrData d;
        d.yaw_deg = uniform(rng, -180.0, 180.0);
        line = write_vnymr(w, d);
        break;
      }
    }
    EXPECT_FALSE(line.empty());
    s.sentences.emplace_back(line);
    if (noisy && chance(rng, 0.3)) {  // stray text or binary: neither a start character nor a line end
      const int k = uniform_int(rng, 1, 20);
      for (int j = 0; j < k; ++j) {
        char c;
        do c = static_cast<char>(uniform_int(rng, 0, 255));
        while (c == '$' || c == '!' || c == '\r' || c == '\n');
        s.bytes += c;
      }
      s.bytes += kEol[uniform_int(rng, 0, 4)];
    }
    s.bytes += line;
    s.bytes += kEol[uniform_int(rng, 0, 4)];
  }
  return s;
}

std::vector<std::string> frame_in_pieces(const std::string& bytes, const std::vector<std::size_t>& cuts,
                                         FramerCounters* counters = nullptr) {
  std::vector<std::string> out;
  LineFramer f;
  std::size_t b = 0;
  for (std::size_t c : cuts) {
    f.feed(std::string_view(bytes).substr(b, c - b), [&](std::string_view s) { out.emplace_back(s); });
    b = c;
  }
  f.feed(std::string_view(bytes).substr(b), [&](std::string_view s) { out.emplace_back(s); });
  f.finish_each([&](std::string_view s) { out.emplace_back(s); });
  if (counters) *counters = f.counters();
  return out;
}

std::vector<std::size_t> random_cuts(std::mt19937_64& rng, std::size_t size) {
  std::vector<std::size_t> cuts;
  switch (uniform_int(rng, 0, 2)) {
    case 0:  // every byte alone
      for (std::size_t i = 1; i < size; ++i) cuts.push_back(i);
      break;
    case 1:  // a few cuts anywhere
      for (int i = uniform_int(rng, 1, 8); i > 0; --i)
        cuts.push_back(static_cast<std::size_t>(uniform_int(rng, 0, static_cast<int>(size))));
      break;
    default:  // chunks of random length, as a serial driver delivers them
      for (std::size_t i = 0;;) {
        i += static_cast<std::size_t>(uniform_int(rng, 1, 300));
        if (i >= size) break;
        cuts.push_back(i);
      }
  }
  std::sort(cuts.begin(), cuts.end());
  return cuts;
}

}  // namespace

TEST(PropertyFramer, AnySplitFramesTheSentencesWritten) {
  for_all(1000, [](std::mt19937_64& rng) {
    const RandomStream s = random_stream(rng, false);
    FramerCounters c;
    const auto got = frame_in_pieces(s.bytes, random_cuts(rng, s.bytes.size()), &c);
    EXPECT_EQ(got, s.sentences);
    EXPECT_EQ(c.errors(), 0u);
    EXPECT_EQ(c.sentences, s.sentences.size());
    EXPECT_EQ(c.bytes, s.bytes.size());
  });
}

TEST(PropertyFramer, AnySplitOfANoisyStreamFramesTheSameAsOnePush) {
  for_all(1000, [](std::mt19937_64& rng) {
    const RandomStream s = random_stream(rng, true);
    FramerCounters whole_c, parts_c;
    const auto whole = frame_in_pieces(s.bytes, {}, &whole_c);
    const auto parts = frame_in_pieces(s.bytes, random_cuts(rng, s.bytes.size()), &parts_c);
    EXPECT_EQ(parts, whole);
    EXPECT_EQ(parts_c.framing, whole_c.framing);
    EXPECT_EQ(parts_c.non_printable, whole_c.non_printable);
    EXPECT_EQ(parts_c.errors(), whole_c.errors());
    // Noise never touches a sentence: every sentence written is framed, in order.
    EXPECT_EQ(whole, s.sentences);
  });
}

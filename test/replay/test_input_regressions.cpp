// Regression inputs of real receivers and bad input (test/data/input/, described in its README.md): every
// line's outcome, through LogReader + SampleDecoder as fuse_log reads a file, and the same
// bytes through LineFramer as a serial reader would, with every line accounted for.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <string>

#include <usv_fusion/replay/log.hpp>
#include <usv_fusion/nmea/decoder.hpp>
#include <usv_fusion/nmea/framer.hpp>

#include "support/input_test_util.hpp"

using namespace usv_fusion;
using namespace usv_fusion::nmea;
namespace fs = std::filesystem;

namespace {
const fs::path kDir = fs::path(USV_FUSION_TEST_DATA_DIR) / "input";

struct Expect {
  LogError log = LogError::none;
  Error error = Error::none;
  std::function<void(const DecodeResult&)> check;  // optional, on a decoded line
};

struct FileRun {
  DecodeCounters counters;
  LogCounters log;
};

FileRun check_file(const std::string& name, const std::map<std::size_t, Expect>& expect) {
  const fs::path path = kDir / name;
  std::ifstream in(path, std::ios::binary);
  EXPECT_TRUE(in.good()) << path;
  LogReader reader(in);
  SampleDecoder dec;
  LogLine l;
  std::size_t seen = 0;
  while (reader.next(l)) {
    const auto it = expect.find(l.line_no);
    if (it == expect.end()) {
      ADD_FAILURE() << name << ":" << l.line_no << " has no expected outcome";
      continue;
    }
    ++seen;
    const Expect& e = it->second;
    EXPECT_EQ(l.error, e.log) << name << ":" << l.line_no;
    if (!l.ok()) continue;
    const DecodeResult r = dec.decode(l.sentence, l.t.value_or(0.0));
    EXPECT_EQ(r.error, e.error) << name << ":" << l.line_no << " " << l.sentence;
    if (r.error != Error::none) {
      EXPECT_EQ(r.count, 0) << name << ":" << l.line_no;
    }
    if (e.check) {
      SCOPED_TRACE(name + ":" + std::to_string(l.line_no));
      e.check(r);
    }
  }
  EXPECT_EQ(seen, expect.size()) << name;
  EXPECT_FALSE(reader.read_error()) << name;
  FileRun f{dec.counters(), reader.counters()};
  EXPECT_EQ(f.log.lines, f.log.comments + f.log.blank + seen) << name;
  EXPECT_EQ(f.counters.total() + f.log.malformed, seen) << name;
  return f;
}

template <class T> const T& sample(const DecodeResult& r, int i = 0) {
  return std::get<T>(r.samples[static_cast<std::size_t>(i)]);
}

std::string read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
}  // namespace

TEST(InputRegressions, Issue7RealReceiversSentences) {
  const FileRun f = check_file(
      "issue7_receivers.log",
      {
          {3, {LogError::none, Error::none, [](const DecodeResult& r) { EXPECT_EQ(r.count, 0); }}},  // GPGSA + 4th DOP
          {4, {LogError::none, Error::none, {}}},                                                    // BDGSA beside it
          {5, {LogError::none, Error::none, {}}},                                                    // 4.11 system ID 4
          {6, {LogError::none, Error::none,
               [](const DecodeResult& r) {  // variation "0,N": dropped, the void RMC kept
                 ASSERT_EQ(r.count, 1);
                 EXPECT_EQ(r.informative_dropped, 1);
                 EXPECT_FALSE(sample<GpsFix>(r).position_valid);
                 EXPECT_FALSE(sample<GpsFix>(r).mag_variation_deg);
               }}},
          {7, {LogError::none, Error::none,
               [](const DecodeResult& r) {  // mode 'X': dropped; the valid fix kept, quality absent
                 ASSERT_EQ(r.count, 2);
                 EXPECT_TRUE(sample<GpsFix>(r).position_valid);
                 EXPECT_FALSE(sample<GpsFix>(r).quality);
                 EXPECT_DOUBLE_EQ(*sample<GpsFix>(r).mag_variation_deg, 4.2);
               }}},
          {8, {LogError::none, Error::bad_coordinate, {}}},  // 8960.0000,N before a fix
          {9, {LogError::none, Error::bad_coordinate, {}}},
          {10, {LogError::none, Error::checksum, {}}},
          {11, {LogError::not_nmea, Error::none, {}}},  // a stray text line
          {12, {LogError::not_nmea, Error::none, {}}},  // a fragment starting with a digit (was bad_time)
      });
  EXPECT_EQ(f.counters.gsa_unknown_trailing, 2u);
  EXPECT_EQ(f.counters.informative_dropped, 2u);
  EXPECT_EQ(f.counters.accepted_of(SentenceType::gsa), 3u);
  EXPECT_EQ(f.counters.rejected_of(Error::bad_coordinate), 2u);
  EXPECT_EQ(f.log.malformed, 2u);
}

TEST(InputRegressions, Issue8EstimatedFixesAndRmcFieldCounts) {
  auto estimated = [](const DecodeResult& r) {
    ASSERT_GE(r.count, 1);
    const auto& f = sample<GpsFix>(r);
    EXPECT_EQ(f.quality, FixQuality::estimated);
    EXPECT_FALSE(f.position_valid);
    // the velocity is passed on with its quality: the engine rejects and counts it
    ASSERT_EQ(r.count, 2);
    EXPECT_EQ(sample<GpsVelocity>(r, 1).quality, FixQuality::estimated);
  };
  auto valid_no_mode = [](int dropped) {
    return [dropped](const DecodeResult& r) {
      ASSERT_EQ(r.count, 2);
      EXPECT_TRUE(sample<GpsFix>(r).position_valid);
      EXPECT_FALSE(sample<GpsFix>(r).quality);
      EXPECT_EQ(r.informative_dropped, dropped);
    };
  };
  check_file("issue8_estimated_fixes.log",
             {
                 {2, {LogError::none, Error::none, estimated}},  // RMC mode E
                 {3, {LogError::none, Error::none,
                      [](const DecodeResult& r) {  // GLL mode E
                        ASSERT_EQ(r.count, 1);
                        EXPECT_EQ(sample<GpsFix>(r).quality, FixQuality::estimated);
                        EXPECT_FALSE(sample<GpsFix>(r).position_valid);
                      }}},
                 {4, {LogError::none, Error::none,
                      [](const DecodeResult& r) {  // VTG mode E: passed on with its quality
                        ASSERT_EQ(r.count, 1);
                        EXPECT_EQ(sample<GpsVelocity>(r).quality, FixQuality::estimated);
                      }}},
                 {5, {LogError::none, Error::none,
                      [](const DecodeResult& r) {  // GGA quality 6
                        EXPECT_EQ(sample<GpsFix>(r).quality, FixQuality::estimated);
                        EXPECT_FALSE(sample<GpsFix>(r).position_valid);
                      }}},
                 {6, {LogError::none, Error::none, valid_no_mode(1)}},   // 10 fields ",E": a variation, not a number
                 {7, {LogError::none, Error::none, valid_no_mode(1)}},   // 10 fields ",W"
                 {8, {LogError::none, Error::none, valid_no_mode(0)}},   // 11 fields ",,E": the variation's letter
                 {9, {LogError::none, Error::none, valid_no_mode(0)}},   // 11 fields ",,W"
                 {10, {LogError::none, Error::none, estimated}},         // 12 fields ",,,E": mode E
                 {11, {LogError::none, Error::none, valid_no_mode(1)}},  // 12 fields ",,,W": no such mode
                 {12, {LogError::none, Error::none,
                       [](const DecodeResult& r) {  // 13 fields ",,,A,E": nav status E does not exist
                         ASSERT_EQ(r.count, 2);
                         EXPECT_EQ(sample<GpsFix>(r).quality, FixQuality::gps);
                         EXPECT_EQ(r.informative_dropped, 1);
                       }}},
                 {13, {LogError::none, Error::none,
                       [](const DecodeResult& r) {
                         ASSERT_EQ(r.count, 2);
                         EXPECT_EQ(r.informative_dropped, 1);
                       }}},
                 {14, {LogError::none, Error::none,
                       [](const DecodeResult& r) { EXPECT_DOUBLE_EQ(*sample<GpsFix>(r).utc_s, 12 * 3600 + 34 * 60 + 56.5); }}},
                 {15, {LogError::none, Error::bad_field, {}}},  // utc "1234.5" (was 12:34:00.5)
             });
}

TEST(InputRegressions, Issue10RangesAndNonFiniteTimes) {
  const FileRun f = check_file(
      "issue10_ranges_and_times.log",
      {
          {2, {LogError::none, Error::bad_field, {}}},  // altitude 1e125
          {3, {LogError::none, Error::bad_field, {}}},  // 99 999 kn
          {4, {LogError::none, Error::bad_field, {}}},  // 200 000 km/h
          {5, {LogError::none, Error::none,
               [](const DecodeResult& r) {  // 1940 kn: an aircraft receiver's output is accepted
                 ASSERT_EQ(r.count, 1);
                 EXPECT_NEAR(sample<GpsVelocity>(r).speed_mps, 1940.0 * 1852.0 / 3600.0, 1e-9);
               }}},
          {6, {LogError::none, Error::bad_field, {}}},  // HDOP 100.5
          {7, {LogError::bad_time, Error::none, {}}},   // nan (was framing)
          {8, {LogError::bad_time, Error::none, {}}},   // inf (was framing)
          {9, {LogError::bad_time, Error::none, {}}},   // -inf
          {10, {LogError::bad_time, Error::none, {}}},  // 1e400
          {11, {LogError::none, Error::none, {}}},
      });
  EXPECT_EQ(f.log.malformed, 4u);
  EXPECT_EQ(f.counters.rejected_of(Error::bad_field), 4u);
}

TEST(InputRegressions, EveryFileAsAByteStream) {
  // The raw lines of each file through the framer in 7-byte chunks, drained only by finish()
  // at the end of each chunk group: every sentence the reader saw is decoded once.
  for (const char* name : {"issue7_receivers.log", "issue8_estimated_fixes.log", "cr_only_2000.log"}) {
    const std::string bytes = read_bytes(kDir / name);
    LineFramer framer;
    SampleDecoder dec;
    std::size_t sentences = 0;
    for (std::size_t i = 0; i < bytes.size(); i += 7) {
      framer.push(std::string_view(bytes).substr(i, 7));
      std::string_view s;
      while (framer.next(s)) {
        dec.decode(s, 0.0);
        ++sentences;
      }
    }
    framer.finish_each([&](std::string_view s) {
      dec.decode(s, 0.0);
      ++sentences;
    });
    EXPECT_EQ(framer.counters().sentences, sentences) << name;
    EXPECT_EQ(dec.counters().total(), sentences) << name;
    std::size_t starts = 0;
    for (std::size_t i = 0; i < bytes.size(); ++i)
      if (bytes[i] == '$' && (i == 0 || bytes[i - 1] == '\n' || bytes[i - 1] == '\r' || bytes[i - 1] == ' ')) ++starts;
    EXPECT_EQ(sentences, starts) << name;
  }
}

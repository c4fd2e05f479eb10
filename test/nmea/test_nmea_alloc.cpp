// No heap allocation per sentence: framing, validation, parsing, decoding, log reading.
// This program replaces the global operator new/delete to count allocations.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <sstream>
#include <string>
#include <vector>

#include <usv_fusion/replay/log.hpp>
#include <usv_fusion/nmea/decoder.hpp>
#include <usv_fusion/nmea/framer.hpp>

#include "support/alloc_counter.hpp"

using namespace usv_fusion;
using namespace usv_fusion::nmea;

namespace {
// Good and bad sentences of every class, as one CRLF stream.
std::string mixed_stream() {
  const char* lines[] = {
      "$GPGGA,132820.60,4134.49821229,N,09345.03351845,W,2,09,1.0,278.020,M,-31.442,M,7.6,0133*7E",
      "$GPRMC,132820.60,A,4134.49821229,N,09345.03351845,W,3.252,92.308,180320,11.5985,E,D*1A",
      "$GPVTG,113.02,T,,M,0.142,N,0.263,K,A*3C",
      "$GNGLL,5230.88855,N,01327.85591,E,181141.00,A,A*70",
      "$GNGSA,A,3,21,13,27,18,20,26,07,16,22,15,19,,1.59,0.93,1.29*16",
      "$GNGST,181141.00,46,,,,4.7,1.9,5.3*4A",
      "$HEHDT,4.0,T*2B",
      "$APHDM,218.634,M*39",
      "$GPGGA,,,,,,0,,,,M,,M,,*66",
      "$GPHDT,,T*1B",
      "$$GNGGA,135806.000,4723.00484,N,00045.88150,E,1,13,1.7,063.64,M,48.3,M,,*78",
      "$GPGSV,3,2,12,18,50,135,50,19,15,291,46,21,59,069,51,22,30,169,49*75",
      "!AIVDM,1,1,,B,13aGhtw0R<OJf=6LgQ?Ad1FF05`L,0*24",
      "$PGRME,15.0,M,22.5,M,27.0,M*1A",
      "$HEHDT,4.0,T*2C",
      "$HEHDT,4.0,T",
      "$GPBOD,,T,,M,,*",
      "$GPGGA,030130$GPGLL,2638.1728,N,08011.3893,W,030131.000,A,A*41",
      ",1.7,-30.40,M,-13.9,M,,*7D",
      "$GPGGA,|19322|1.00,|2037.|72792,N,08704.08478,W,1,04,1.7,-30.40,M,-13.9,M,,*7D",
      // the rarer paths: extra GSA value, dropped informative field, bad coordinate, mode E
      "$GPGSA,A,3,25,32,,,,,,,,,,,5.1,1.3,4.9,3.3*3D",
      "$GPRMC,212607.891,V,,,,,,,181207,0,N*5C",
      "$GPGGA,000012.00,8960.0000,N,00000.0000,E,0,00,99.9,,M,,M,,*60",
      "$GPRMC,093802,A,5213.1439,N,02100.6511,E,001.0,226.0,160305,004.2,E,E*15",
  };
  std::string s;
  for (const char* l : lines) (s += l) += "\r\n";
  // a VectorNav sentence with a correct checksum
  const std::string body = "VNYMR,+006.380,+000.023,-001.953,+1.0640,-0.2531,+3.0614,+00.005,+00.344,-09.758,-0.001222,-0.000450,-0.001218";
  const unsigned c = checksum(body);
  s += "$" + body + "*" + hex_digit_upper(c >> 4) + hex_digit_upper(c) + "\r\n";
  s += "$" + std::string(300, 'A') + "\r\n";  // too long
  return s;
}
}  // namespace

TEST(NoAllocation, FramerAndDecoder) {
  const std::string bytes = mixed_stream();
  LineFramer framer;
  SampleDecoder dec;
  long samples = 0;
  auto run = [&] {
    for (std::size_t i = 0; i < bytes.size(); i += 37)
      framer.feed(std::string_view(bytes).substr(i, 37), [&](std::string_view s) {
        const DecodeResult r = dec.decode(s, 1.0);
        samples += r.count;
      });
  };
  run();  // warm-up (nothing should allocate here either, but the test asserts the loop)
  const long before = g_allocs.load();
  for (int k = 0; k < 100; ++k) run();
  const long allocs = g_allocs.load() - before;
  EXPECT_EQ(allocs, 0) << "heap allocations while framing and decoding";
  EXPECT_GT(samples, 0);
  EXPECT_GT(dec.counters().rejected_total(), 0u);
  EXPECT_GT(dec.counters().accepted_of(SentenceType::vnymr), 0u);
  EXPECT_GT(dec.counters().gsa_unknown_trailing, 0u);
  EXPECT_GT(dec.counters().informative_dropped, 0u);
  EXPECT_GT(dec.counters().rejected_of(Error::bad_coordinate), 0u);
}

TEST(NoAllocation, FinishAndCrOnlyLogLines) {
  const std::string bytes = mixed_stream();
  LineFramer framer;
  SampleDecoder dec;
  std::string cr;
  for (int i = 0; i < 2000; ++i) cr += std::to_string(i) + ".5 gps $HEHDT,4.0,T*2B\r";
  std::istringstream in(cr);
  LogReader reader(in);
  LogLine line;
  ASSERT_TRUE(reader.next(line));
  const long before = g_allocs.load();
  framer.push(bytes);  // never drained with next(): finish() returns all of it
  std::size_t n = 0;
  framer.finish_each([&](std::string_view s) {
    dec.decode(s, 0.0);
    ++n;
  });
  std::size_t lines = 1;
  while (reader.next(line)) lines += line.ok() ? 1 : 0;
  EXPECT_EQ(g_allocs.load() - before, 0);
  EXPECT_GT(n, 20u);
  EXPECT_EQ(lines, 2000u);
}

TEST(NoAllocation, ParseMessage) {
  Sentence s;
  Message m;
  const long before = g_allocs.load();
  for (int k = 0; k < 1000; ++k) {
    ASSERT_EQ(parse_sentence("$GPRMC,132820.60,A,4134.49821229,N,09345.03351845,W,3.252,92.308,180320,11.5985,E,D*1A", s), Error::none);
    ASSERT_EQ(parse_message(s, m), Error::none);
  }
  EXPECT_EQ(g_allocs.load() - before, 0);
}

TEST(NoAllocation, LogReaderPerLine) {
  std::string text;
  for (int i = 0; i < 2000; ++i) text += std::to_string(i) + ".250000 gps $HEHDT,4.0,T*2B\n# comment\n";
  text += std::string(5000, 'x') + "\n";  // a too-long line does not grow anything
  std::istringstream in(text);
  LogReader reader(in);
  LogLine line;
  SampleDecoder dec;
  ASSERT_TRUE(reader.next(line));
  const long before = g_allocs.load();
  std::size_t n = 1;
  while (reader.next(line)) {
    ++n;
    if (line.ok()) dec.decode(line.sentence, *line.t);
  }
  EXPECT_EQ(g_allocs.load() - before, 0);
  EXPECT_EQ(n, 2001u);
  EXPECT_EQ(reader.counters().malformed, 1u);
  EXPECT_EQ(dec.counters().accepted_of(SentenceType::hdt), 1999u);
}

TEST(NoAllocation, CounterWorks) {
  const long before = g_allocs.load();
  auto* v = new std::vector<int>(100);
  delete v;
  EXPECT_GE(g_allocs.load() - before, 2);  // proves the replacement is active
}

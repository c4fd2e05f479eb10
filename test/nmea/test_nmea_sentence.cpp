// Sentence validation: checksum classes, talkers, proprietary, length bound, field helpers.
#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <set>
#include <string>
#include <vector>

#include <usv_fusion/nmea/fields.hpp>
#include <usv_fusion/nmea/messages.hpp>
#include <usv_fusion/nmea/sentence.hpp>

#include "support/input_test_util.hpp"

using namespace usv_fusion::nmea;

namespace {
std::string with_cs(const std::string& body, char start = '$') {
  const unsigned c = checksum(body);
  return std::string(1, start) + body + "*" + hex_digit_upper(c >> 4) + hex_digit_upper(c);
}
Error check(std::string_view s, bool lenient = false) {
  Sentence out;
  return parse_sentence(s, out, lenient);
}
}  // namespace

TEST(Sentence, ChecksumClassesAreDistinct) {
  EXPECT_EQ(check("$HEHDT,4.0,T*2B"), Error::none);
  EXPECT_EQ(check("$GPRMC,205150.00,V,,,,,,,,,,,V*4a"), Error::none);  // lower-case hex
  EXPECT_EQ(check("$GPRMC,205150.00,V,,,,,,,,,,,V*4A"), Error::none);
  EXPECT_EQ(check("$HEHDT,4.0,T*2C"), Error::checksum);
  EXPECT_EQ(check("$HEHDT,4.0,T"), Error::no_checksum);
  EXPECT_EQ(check("$HEHDT,4.0,T", true), Error::none);
  EXPECT_EQ(check("$GPBOD,,T,,M,,*"), Error::empty_checksum);
  EXPECT_EQ(check("$GPBOD,,T,,M,,*", true), Error::empty_checksum);  // lenient only forgives a missing one
  EXPECT_EQ(check("$HEHDT,4.0,T*2"), Error::short_checksum);
  EXPECT_EQ(check("$HEHDT,4.0,T*2B0"), Error::long_checksum);
  EXPECT_EQ(check("$HEHDT,4.0,T*2G"), Error::bad_checksum_format);
  EXPECT_EQ(check("$HEHDT,4.0,T*-1"), Error::bad_checksum_format);
  EXPECT_EQ(check("$HEHDT,4.0,T*2B\r\n"), Error::none);
  EXPECT_EQ(check("$HEHDT,4.0,T*2B\n"), Error::none);
}

TEST(Sentence, FramingAndBytes) {
  EXPECT_EQ(check(""), Error::framing);
  EXPECT_EQ(check("$"), Error::framing);
  EXPECT_EQ(check("\r\n"), Error::framing);
  EXPECT_EQ(check(",1.7,-30.40,M,-13.9,M,,*7D"), Error::framing);
  EXPECT_EQ(check("$$HEHDT,4.0,T*2B"), Error::none);
  EXPECT_EQ(check("$$$HEHDT,4.0,T*2B"), Error::none);
  EXPECT_EQ(check("$GPGGA,030130$GPGLL,2638.1728,N,08011.3893,W,030131.000,A,A*41"), Error::cut_off);
  EXPECT_EQ(check("$HEHDT,4.0\x01,T*2B"), Error::non_printable);
  EXPECT_EQ(check("$HEHDT,4.0,T*2\x7f"), Error::non_printable);
}

TEST(Sentence, LengthLimitBothSides) {
  const std::string body_at = "GPXXX," + std::string(kMaxSentenceLength - 10, 'A');
  const std::string at = with_cs(body_at);
  ASSERT_EQ(at.size(), kMaxSentenceLength);
  EXPECT_EQ(check(at), Error::none);
  EXPECT_EQ(check(at + "\r\n"), Error::none);  // the line ending does not count
  EXPECT_EQ(check(with_cs(body_at + "A")), Error::too_long);
  // real receivers exceed NMEA's 82: the Trimble RTK GGA line is 91 characters
  const std::string trimble =
      "$GNRMC,132827.20,A,4134.49941239,N,09345.03495785,W,0.338,345.549,180320,11.5985,E,D*2B";
  EXPECT_GT(std::string("$GPGGA,132823.30,4134.49925615,N,09345.03415818,W,2,09,1.0,278.845,M,-31.442,M,10.2,0133*40").size(), 82u);
  EXPECT_EQ(check("$GPGGA,132823.30,4134.49925615,N,09345.03415818,W,2,09,1.0,278.845,M,-31.442,M,10.2,0133*40"), Error::none);
  (void)trimble;
}

TEST(Sentence, TalkersAndTypes) {
  for (const char* talker : {"GP", "GN", "GL", "GA", "GB", "BD", "IN", "II", "HC", "HE", "SD", "AP"}) {
    Sentence s;
    const std::string text = with_cs(std::string(talker) + "HDT,12.5,T");
    ASSERT_EQ(parse_sentence(text, s), Error::none) << talker;
    EXPECT_EQ(s.talker, talker);
    EXPECT_EQ(s.type, "HDT");
    EXPECT_FALSE(s.proprietary);
    EXPECT_EQ(s.data, "12.5,T");
    EXPECT_EQ(sentence_type(s), SentenceType::hdt);
  }
  Sentence s;
  ASSERT_EQ(parse_sentence("$PGRME,15.0,M,22.5,M,27.0,M*1A", s), Error::none);
  EXPECT_TRUE(s.proprietary);
  EXPECT_EQ(s.talker, "P");
  EXPECT_EQ(s.type, "GRME");
  EXPECT_EQ(sentence_type(s), SentenceType::other);
  ASSERT_EQ(parse_sentence("$$PSTMVER,GNSSLIB_9749c549631df_ARM*09", s), Error::none);
  EXPECT_TRUE(s.proprietary);
  EXPECT_EQ(s.type, "STMVER");
  ASSERT_EQ(parse_sentence("!AIVDO,1,1,,B,13`kvwO005wJnb0Lfo:@7P8F05`L,0*5B", s), Error::none);
  EXPECT_EQ(s.start, '!');
  EXPECT_EQ(s.talker, "AI");
  EXPECT_EQ(s.type, "VDO");
  const std::string vn = with_cs("VNYMR,1,2"), gp = with_cs("GPYMR,1,2");  // s views these
  ASSERT_EQ(parse_sentence(vn, s), Error::none);
  EXPECT_EQ(sentence_type(s), SentenceType::vnymr);
  ASSERT_EQ(parse_sentence(gp, s), Error::none);
  EXPECT_EQ(sentence_type(s), SentenceType::other);  // YMR only from a VectorNav
  EXPECT_EQ(check(with_cs("GP,1")), Error::bad_address);
  EXPECT_EQ(check(with_cs("GPGG,1")), Error::bad_address);
  EXPECT_EQ(check(with_cs("gpgga,1")), Error::bad_address);
  EXPECT_EQ(check(with_cs("G1GGA,1")), Error::bad_address);
  EXPECT_EQ(check(with_cs("P,1")), Error::bad_address);
}

TEST(Sentence, SplitFieldsBound) {
  Fields f;
  EXPECT_EQ(split_fields("a,,b,", f), Error::none);
  ASSERT_EQ(f.size(), 4u);
  EXPECT_EQ(f[0], "a");
  EXPECT_EQ(f[1], "");
  EXPECT_EQ(f[2], "b");
  EXPECT_EQ(f[3], "");
  EXPECT_EQ(f[99], "");  // past the end: absent
  EXPECT_EQ(split_fields(std::string(kMaxFields - 1, ','), f), Error::none);
  EXPECT_EQ(f.size(), kMaxFields);
  EXPECT_EQ(split_fields(std::string(kMaxFields, ','), f), Error::too_many_fields);
}

TEST(Fields, Decimal) {
  double v = -1;
  EXPECT_TRUE(parse_decimal("123.456", v));
  EXPECT_DOUBLE_EQ(v, 123.456);
  EXPECT_TRUE(parse_decimal("+006.380", v));
  EXPECT_DOUBLE_EQ(v, 6.38);
  EXPECT_TRUE(parse_decimal("-0028", v));
  EXPECT_DOUBLE_EQ(v, -28.0);
  EXPECT_TRUE(parse_decimal(".5", v));
  EXPECT_DOUBLE_EQ(v, 0.5);
  EXPECT_TRUE(parse_decimal("5.", v));
  EXPECT_DOUBLE_EQ(v, 5.0);
  EXPECT_TRUE(parse_decimal("09345.03351845", v));
  EXPECT_EQ(v, 9345.03351845);  // correctly rounded (same double as the literal)
  EXPECT_TRUE(parse_decimal("12345678901234567890.123", v));  // slow path
  EXPECT_EQ(v, 12345678901234567890.123);
  EXPECT_TRUE(parse_decimal("0.1", v));
  EXPECT_EQ(v, 0.1);
  for (const char* bad : {"", "-", "+", ".", "1.2.3", "1e5", "inf", "nan", " 1", "1 ", "0x10", "--1", "1-"})
    EXPECT_FALSE(parse_decimal(bad, v)) << bad;
  // Every shape up to 24 digits, against std::from_chars (correctly rounded): the same double.
  std::mt19937 rng(11);
  for (int i = 0; i < 200000; ++i) {
    const int n = 1 + static_cast<int>(rng() % 24);
    std::string d;
    for (int k = 0; k < n; ++k) d += static_cast<char>('0' + rng() % 10);
    const int dot = static_cast<int>(rng() % static_cast<unsigned>(n + 2)) - 1;  // -1: no dot
    if (dot >= 0) d.insert(static_cast<std::size_t>(dot), 1, '.');
    double ref = 0.0;
    std::from_chars(d.data(), d.data() + d.size(), ref, std::chars_format::fixed);
    ASSERT_TRUE(parse_decimal(d, v)) << d;
    ASSERT_EQ(v, ref) << d;
    ASSERT_TRUE(parse_decimal("-" + d, v)) << d;
    ASSERT_EQ(v, -ref) << d;
  }
}

// The rule parse_decimal implements, written out: [+-] then digits with at most one '.', at least one
// digit; the value correctly rounded (std::from_chars of the unsigned part).
static bool decimal_by_the_rule(const std::string& s, double& out) {
  std::size_t i = 0;
  const bool neg = !s.empty() && s[0] == '-';
  if (!s.empty() && (s[0] == '+' || s[0] == '-')) i = 1;
  int digits = 0, dots = 0;
  for (std::size_t k = i; k < s.size(); ++k) {
    if (s[k] == '.') ++dots;
    else if (s[k] >= '0' && s[k] <= '9') ++digits;
    else return false;
  }
  if (dots > 1 || digits == 0) return false;
  double v = 0.0;
  const auto r = std::from_chars(s.data() + i, s.data() + s.size(), v, std::chars_format::fixed);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size()) return false;
  out = neg ? -v : v;
  return true;
}

// parse_decimal gives the rule's verdict and its double (signed zeros too): every string
// of up to 6 characters over digits, '.', signs and the two bytes beside the digits ('/' and ':'),
// and random ones of 7 to 10.
TEST(Fields, DecimalIsTheRule) {
  const std::string alphabet = "0159.+-/:";
  auto check = [](const std::string& s) {
    double got = 12345.0, want = 12345.0;
    const bool ok = parse_decimal(s, got), ref = decimal_by_the_rule(s, want);
    ASSERT_EQ(ok, ref) << '"' << s << '"';
    if (ok) {  // the same double, and the same sign of a zero
      ASSERT_EQ(got, want) << '"' << s << '"';
      ASSERT_EQ(std::signbit(got), std::signbit(want)) << '"' << s << '"';
    }
  };
  std::size_t n_checked = 0, n_valid = 0;
  for (std::size_t len = 1; len <= 6; ++len) {
    std::vector<std::size_t> idx(len, 0);
    for (;;) {
      std::string s(len, ' ');
      for (std::size_t k = 0; k < len; ++k) s[k] = alphabet[idx[k]];
      check(s);
      double v = 0.0;
      n_valid += decimal_by_the_rule(s, v) ? 1 : 0;
      ++n_checked;
      std::size_t k = 0;
      while (k < len && ++idx[k] == alphabet.size()) idx[k++] = 0;
      if (k == len) break;
    }
  }
  std::mt19937 rng(5);
  const std::string digits_mostly = "01234567890123456789..+-x";
  for (int i = 0; i < 200000; ++i) {
    std::string s(7 + rng() % 4, ' ');
    for (char& c : s) c = digits_mostly[rng() % digits_mostly.size()];
    check(s);
    ++n_checked;
  }
  EXPECT_GT(n_valid, 10000u);  // the valid shapes are well represented, not only rejections
  EXPECT_EQ(n_checked, 9u + 81 + 729 + 6561 + 59049 + 531441 + 200000);
}

TEST(Fields, LatLonUtcEastPositive) {
  std::optional<double> v;
  EXPECT_EQ(opt_lat_lon("4134.49821229", "N", true, v), Error::none);
  EXPECT_NEAR(*v, 41.574970204833, 1e-12);
  EXPECT_EQ(opt_lat_lon("09345.03351845", "W", false, v), Error::none);
  EXPECT_NEAR(*v, -93.750558640833, 1e-12);
  EXPECT_EQ(opt_lat_lon("", "", true, v), Error::none);
  EXPECT_FALSE(v);
  // every defect of a coordinate is bad_coordinate, not bad_field
  EXPECT_EQ(opt_lat_lon("4134.4", "", true, v), Error::bad_coordinate);
  EXPECT_FALSE(v);
  EXPECT_EQ(opt_lat_lon("4134.4", "E", true, v), Error::bad_coordinate);
  EXPECT_EQ(opt_lat_lon("9134.4", "N", true, v), Error::bad_coordinate);
  EXPECT_EQ(opt_lat_lon("18100.0", "E", false, v), Error::bad_coordinate);
  EXPECT_EQ(opt_lat_lon("-4134.4", "N", true, v), Error::bad_coordinate);
  EXPECT_EQ(opt_lat_lon("8960.0000", "N", true, v), Error::bad_coordinate);  // minutes = 60, before a fix
  EXPECT_FALSE(v);
  EXPECT_EQ(opt_lat_lon("17960.0000", "W", false, v), Error::bad_coordinate);
  EXPECT_EQ(opt_lat_lon("4134.4", "NN", true, v), Error::bad_coordinate);
  EXPECT_EQ(opt_lat_lon("", "X", true, v), Error::bad_coordinate);
  EXPECT_EQ(opt_lat_lon("9000.0", "S", true, v), Error::none);
  EXPECT_DOUBLE_EQ(*v, -90.0);
  EXPECT_EQ(opt_utc("235959.99", v), Error::none);
  EXPECT_DOUBLE_EQ(*v, 86399.99);
  EXPECT_EQ(opt_utc("093802", v), Error::none);
  EXPECT_DOUBLE_EQ(*v, 9 * 3600 + 38 * 60 + 2);
  for (const char* bad : {"2400.00", "12345", "126000", "1200-1", "12005.5", "ab0000"})
    EXPECT_EQ(opt_utc(bad, v), Error::bad_field) << bad;
  EXPECT_EQ(opt_east_positive("11.5985", "E", 180, v), Error::none);
  EXPECT_DOUBLE_EQ(*v, 11.5985);
  EXPECT_EQ(opt_east_positive("2.5", "W", 180, v), Error::none);
  EXPECT_DOUBLE_EQ(*v, -2.5);
  EXPECT_EQ(opt_east_positive("", "", 180, v), Error::none);
  EXPECT_FALSE(v);
  EXPECT_EQ(opt_east_positive("2.5", "X", 180, v), Error::bad_field);
  EXPECT_EQ(opt_east_positive("-2.5", "E", 180, v), Error::bad_field);
}

TEST(Messages, ParseMessageKeepsRawValues) {
  Sentence s;
  Message m;
  ASSERT_EQ(parse_sentence("$GPRMC,093802,A,5213.1439,N,02100.6511,E,000.0,226.0,160305,004.2,E,D*15", s), Error::none);
  ASSERT_EQ(parse_message(s, m), Error::none);
  const auto& rmc = std::get<RmcMessage>(m);
  EXPECT_EQ(rmc.status, 'A');
  EXPECT_EQ(rmc.mode, 'D');
  EXPECT_DOUBLE_EQ(*rmc.mag_var_deg, 4.2);
  EXPECT_EQ(*rmc.date_ddmmyy, 160305);
  EXPECT_DOUBLE_EQ(*rmc.cog_deg, 226.0);
  ASSERT_EQ(parse_sentence("$GPVTG,226,T,222,M,000.0,N,0000.0,K,D*12", s), Error::none);
  ASSERT_EQ(parse_message(s, m), Error::none);
  EXPECT_DOUBLE_EQ(*std::get<VtgMessage>(m).cog_mag_deg, 222.0);
  ASSERT_EQ(parse_sentence("$GPGSA,A,3,03,06,15,16,18,19,21,22,,27,29,,1.6,0.9,1.3*34", s), Error::none);
  ASSERT_EQ(parse_message(s, m), Error::none);
  EXPECT_EQ(std::get<GsaMessage>(m).num_prns, 10);
  EXPECT_DOUBLE_EQ(*std::get<GsaMessage>(m).hdop, 0.9);
  ASSERT_EQ(parse_sentence("$GPGSV,3,2,12,18,50,135,50,19,15,291,46,21,59,069,51,22,30,169,49*75", s), Error::none);
  EXPECT_EQ(parse_message(s, m), Error::unsupported);
  EXPECT_TRUE(std::holds_alternative<std::monostate>(m));
}

TEST(Fields, UtcIsExactlyHhmmssWithOptionalFraction) {
  std::optional<double> v;
  // accepted: hhmmss and hhmmss.s+ (any number of fraction digits), a leap second
  EXPECT_EQ(opt_utc("123400", v), Error::none);
  EXPECT_DOUBLE_EQ(*v, 12 * 3600 + 34 * 60);
  EXPECT_EQ(opt_utc("123400.5", v), Error::none);
  EXPECT_DOUBLE_EQ(*v, 12 * 3600 + 34 * 60 + 0.5);
  EXPECT_EQ(opt_utc("135651.997", v), Error::none);
  EXPECT_DOUBLE_EQ(*v, 13 * 3600 + 56 * 60 + 51.997);
  EXPECT_EQ(opt_utc("000000.00000001", v), Error::none);
  EXPECT_EQ(opt_utc("235960.5", v), Error::none);  // leap second
  EXPECT_DOUBLE_EQ(*v, 86400.5);
  // "1234.5" used to be read as 12:34:00.5
  for (const char* bad : {"1234.5", "12345.5", "1234.56", "123456.", "123456..1", "123456.1.2", "123456.-1",
                          "123456.+1", "123456e1", "1234567", "12345", "+23456", "-23456", " 23456", "12 456",
                          "123461", "126000", "240000", "12:34:56", "123456.x", "123456,1"}) {
    EXPECT_EQ(opt_utc(bad, v), Error::bad_field) << bad;
    EXPECT_FALSE(v) << bad;
  }
}

TEST(Errors, EveryTokenHasAName) {
  std::set<std::string> names;
  for (std::size_t i = 0; i < kNumErrors; ++i) {
    const std::string n = to_string(static_cast<Error>(i));
    EXPECT_NE(n, "unknown") << i;
    EXPECT_TRUE(names.insert(n).second) << "duplicate " << n;
  }
  EXPECT_STREQ(to_string(Error::bad_coordinate), "bad_coordinate");
}

TEST(Sentence, PeekAddressReadsTalkerAndTypeOfAFailedSentence) {
  const struct {
    const char* line;
    Error error;
    const char* talker;
    const char* type;
  } cases[] = {
      {"$HEHDT,4.0,T*2C", Error::checksum, "HE", "HDT"},
      {"$HEHDT,4.0,T", Error::no_checksum, "HE", "HDT"},
      {"$$GNGGA,1,2*00", Error::checksum, "GN", "GGA"},
      {"$GPGGA,030130$GPGLL,2638.1728,N,08011.3893,W,030131.000,A,A*41", Error::cut_off, "GP", "GGA"},
      {"$GPBOD,,T,,M,,*", Error::empty_checksum, "GP", "BOD"},
      {"$PGRME,15.0,M*00", Error::checksum, "P", "GRME"},
      {"!AIVDM,1,1,,B,13aG,0*00", Error::checksum, "AI", "VDM"},
      {"$HEHDT*2C", Error::checksum, "HE", "HDT"},
  };
  for (const auto& c : cases) {
    Sentence s;
    EXPECT_EQ(parse_sentence(c.line, s), c.error) << c.line;
    ASSERT_TRUE(peek_address(c.line, s)) << c.line;
    EXPECT_EQ(s.talker, c.talker) << c.line;
    EXPECT_EQ(s.type, c.type) << c.line;
  }
  Sentence s;
  for (const char* unreadable : {"garbage", ",1.7,-30.40,M,*7D", "$", "$GP,1*00", "$gpgga,1*00", "$GPG\x01GA,1*00", ""})
    EXPECT_FALSE(peek_address(unreadable, s)) << unreadable;
}

// split_fields (eight bytes at a time) against a byte-by-byte split, on random texts of commas
// and other bytes (all 256 values) of every length to 120, with too many fields among them.
TEST(Sentence, SplitFieldsEqualsAByteSplit) {
  std::mt19937 rng(7);
  int too_many = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    std::string text(static_cast<std::size_t>(trial % 121), 'x');
    const unsigned comma_every = 1 + static_cast<unsigned>(trial % 9);
    for (char& c : text) c = rng() % comma_every == 0 ? ',' : static_cast<char>(rng() % 256);
    std::vector<std::string_view> expected;
    std::size_t begin = 0;
    for (std::size_t i = 0; i <= text.size(); ++i)
      if (i == text.size() || text[i] == ',') {
        expected.emplace_back(text.data() + begin, i - begin);
        begin = i + 1;
      }
    Fields f;
    const Error e = split_fields(text, f);
    if (expected.size() > kMaxFields) {
      ++too_many;
      EXPECT_EQ(e, Error::too_many_fields) << trial;
      continue;
    }
    ASSERT_EQ(e, Error::none) << trial;
    ASSERT_EQ(f.size(), expected.size()) << trial;
    for (std::size_t i = 0; i < expected.size(); ++i) {
      EXPECT_EQ(f[i].data(), expected[i].data()) << trial << " " << i;
      EXPECT_EQ(f[i].size(), expected[i].size()) << trial << " " << i;
    }
  }
  EXPECT_GT(too_many, 500);
  // An empty view may have a null data() (a sentence without a comma has no data part): one empty
  // field, and no pointer arithmetic on the null (the fuzzer's find, regressions/nmea/split_fields_*).
  Fields e;
  ASSERT_EQ(split_fields(std::string_view{}, e), Error::none);
  EXPECT_EQ(e.size(), 1u);
  EXPECT_TRUE(e[0].empty());
  // The word test itself, for every byte value at every position.
  for (int pos = 0; pos < 8; ++pos)
    for (int v = 0; v < 256; ++v) {
      unsigned char b[8] = {',', 'P', ',', 0x80, 0xAC, '.', 0x2B, 0x2D};
      b[pos] = static_cast<unsigned char>(v);
      std::uint64_t w = 0;
      std::memcpy(&w, b, 8);
      const std::uint64_t m = detail::bytes_equal8(w, ',');
      for (int k = 0; k < 8; ++k) {
        const std::uint64_t flag = (w >> (8 * k)) & 0xFF;  // (the word as the host reads it)
        EXPECT_EQ((m >> (8 * k)) & 0xFF, flag == ',' ? 0x80u : 0u) << pos << " " << v << " " << k;
      }
    }
}

// The checksum loop's 8-byte test (detail::ordinary8) agrees with the byte classes for every byte
// value at every position of a word of ordinary bytes, and for two unusual bytes in one word.
TEST(Sentence, WordTestAgreesWithTheByteClassesEverywhere) {
  for (int pos = 0; pos < 8; ++pos)
    for (int v = 0; v < 256; ++v) {
      unsigned char b[8] = {'G', 'P', ',', '0', '9', '.', 'z', '~'};
      b[pos] = static_cast<unsigned char>(v);
      std::uint64_t w = 0;
      std::memcpy(&w, b, 8);
      EXPECT_EQ(detail::ordinary8(w), detail::kSentenceClass[static_cast<std::size_t>(v)] == 0) << pos << " " << v;
    }
  for (int v = 0; v < 256; ++v)
    for (int u = 0; u < 256; u += 17) {
      unsigned char b[8] = {' ', 'A', ',', '0', '9', '.', 'z', '~'};
      b[1] = static_cast<unsigned char>(v);
      b[6] = static_cast<unsigned char>(u);
      std::uint64_t w = 0;
      std::memcpy(&w, b, 8);
      const bool expected = detail::kSentenceClass[static_cast<std::size_t>(v)] == 0 &&
                            detail::kSentenceClass[static_cast<std::size_t>(u)] == 0;
      EXPECT_EQ(detail::ordinary8(w), expected) << v << " " << u;
    }
}

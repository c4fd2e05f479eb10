// Timestamped sensor log: LogReader / LogWriter.
#include <gtest/gtest.h>

#include <cerrno>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <usv_fusion/replay/log.hpp>

#include "support/input_test_util.hpp"

using namespace usv_fusion;

namespace {
// LogLine views die with the reader: keep owned copies of source and sentence.
struct Line {
  std::size_t line_no;
  std::optional<double> t;
  std::string source, sentence;
  LogError error;
  bool ok() const { return error == LogError::none; }
};
std::vector<Line> read_all(const std::string& text, LogCounters* counters = nullptr,
                           std::vector<std::string>* sentences = nullptr) {
  std::istringstream in(text);
  LogReader r(in);
  std::vector<Line> out;
  LogLine l;
  while (r.next(l)) {
    out.push_back({l.line_no, l.t, std::string(l.source), std::string(l.sentence), l.error});
    if (sentences) sentences->emplace_back(l.sentence);
  }
  if (counters) *counters = r.counters();
  return out;
}
}  // namespace

TEST(LogReader, TimestampedCommentsBlankAndRaw) {
  LogCounters c;
  std::vector<std::string> s;
  auto lines = read_all(
      "# header comment\n"
      "\n"
      "12.500000 gps $GPHDT,4.0,T*2B\r\n"
      "   # indented comment\n"
      "$HEHDT,4.0,T*2B\n"
      "13.25\timu\t$VNYMR,+1,+2*00  \n"
      "!AIVDM,1,1,,B,13aG,0*24\n",
      &c, &s);
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines[0].line_no, 3u);
  ASSERT_TRUE(lines[0].t);
  EXPECT_DOUBLE_EQ(*lines[0].t, 12.5);
  EXPECT_EQ(lines[0].source, "gps");
  EXPECT_EQ(s[0], "$GPHDT,4.0,T*2B");
  EXPECT_TRUE(lines[0].ok());
  EXPECT_EQ(lines[1].line_no, 5u);
  EXPECT_FALSE(lines[1].t);
  EXPECT_TRUE(lines[1].source.empty());
  EXPECT_EQ(s[1], "$HEHDT,4.0,T*2B");
  EXPECT_DOUBLE_EQ(*lines[2].t, 13.25);
  EXPECT_EQ(s[2], "$VNYMR,+1,+2*00");
  EXPECT_FALSE(lines[3].t);
  EXPECT_EQ(s[3], "!AIVDM,1,1,,B,13aG,0*24");
  EXPECT_EQ(c.lines, 7u);
  EXPECT_EQ(c.comments, 2u);
  EXPECT_EQ(c.blank, 1u);
  EXPECT_EQ(c.timestamped, 2u);
  EXPECT_EQ(c.raw, 2u);
  EXPECT_EQ(c.malformed, 0u);
}

TEST(LogReader, MalformedLinesAreReturnedWithAnError) {
  LogCounters c;
  auto lines = read_all("1.2.3 gps $GPHDT,4.0,T*2B\n5.0\n5.0 gps\n5.0 gps   \ninf gps $X\n-1.5 gps $GPHDT,4.0,T*2B\n", &c);
  ASSERT_EQ(lines.size(), 6u);
  EXPECT_EQ(lines[0].error, LogError::bad_time);
  EXPECT_FALSE(lines[0].t);
  EXPECT_EQ(lines[1].error, LogError::no_source);
  EXPECT_EQ(lines[2].error, LogError::no_sentence);
  EXPECT_EQ(lines[3].error, LogError::no_sentence);
  EXPECT_EQ(lines[4].error, LogError::bad_time);  // "inf": a bad time, not a raw line or a framing error
  EXPECT_FALSE(lines[4].t);
  EXPECT_TRUE(lines[5].ok());
  EXPECT_DOUBLE_EQ(*lines[5].t, -1.5);
  EXPECT_EQ(c.malformed, 5u);
  EXPECT_STREQ(to_string(LogError::bad_time), "bad_time");
}

TEST(LogReader, LastLineWithoutNewline) {
  std::vector<std::string> s;
  auto lines = read_all("1.0 gps $A*00\n2.0 gps $B*00", nullptr, &s);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(s[1], "$B*00");
  EXPECT_EQ(lines[1].line_no, 2u);
  EXPECT_TRUE(read_all("").empty());
  EXPECT_TRUE(read_all("\n\n# x").empty());
}

TEST(LogReader, LineLengthBoundBothSides) {
  const std::string ok_line = "1.0 gps $" + std::string(kMaxLogLineLength - 9, 'A');
  ASSERT_EQ(ok_line.size(), kMaxLogLineLength);
  const std::string long_line = ok_line + "B";
  std::vector<std::string> s;
  LogCounters c;
  auto lines = read_all(ok_line + "\r\n" + long_line + "\n" + std::string(100000, 'x') +
                            "\n2.0 gps $GPHDT,4.0,T*2B\n",
                        &c, &s);
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_TRUE(lines[0].ok());
  EXPECT_EQ(s[0].size(), kMaxLogLineLength - 8);
  EXPECT_EQ(lines[1].error, LogError::too_long);
  EXPECT_EQ(lines[1].line_no, 2u);
  EXPECT_EQ(lines[2].error, LogError::too_long);
  EXPECT_EQ(lines[3].line_no, 4u);  // the reader resynchronised on the next line
  EXPECT_EQ(s[3], "$GPHDT,4.0,T*2B");
  EXPECT_EQ(c.malformed, 2u);
}

TEST(LogWriter, RoundTripMicroseconds) {
  std::ostringstream out;
  LogWriter w(out);
  w.comment("test log");
  const double times[] = {0.0, 0.000001, 1.5, 123456.789012, 1700000000.123456, -2.25};
  for (double t : times) w.write(t, "gps", "$GPHDT,4.0,T*2B\r\n");
  EXPECT_EQ(out.str().substr(0, 40), "# test log\n0.000000 gps $GPHDT,4.0,T*2B\n");
  std::vector<std::string> s;
  auto lines = read_all(out.str(), nullptr, &s);
  ASSERT_EQ(lines.size(), std::size(times));
  for (std::size_t i = 0; i < lines.size(); ++i) {
    ASSERT_TRUE(lines[i].t);
    EXPECT_NEAR(*lines[i].t, times[i], 0.5e-6) << i;
    EXPECT_EQ(lines[i].source, "gps");
    EXPECT_EQ(s[i], "$GPHDT,4.0,T*2B");
  }
}

TEST(LogWriter, Deterministic) {
  std::ostringstream a, b;
  LogWriter(a).write(1.0 / 3.0, "imu", "$X*00");
  LogWriter(b).write(1.0 / 3.0, "imu", "$X*00");
  EXPECT_EQ(a.str(), "0.333333 imu $X*00\n");
  EXPECT_EQ(a.str(), b.str());
}

TEST(LogWriter, RejectsUnreadableLines) {
  std::ostringstream out;
  LogWriter w(out);
  EXPECT_THROW(w.write(std::nan(""), "gps", "$X*00"), std::invalid_argument);
  EXPECT_THROW(w.write(1.0, "", "$X*00"), std::invalid_argument);
  EXPECT_THROW(w.write(1.0, "g ps", "$X*00"), std::invalid_argument);
  EXPECT_THROW(w.write(1.0, "gps", "$X\n$Y"), std::invalid_argument);
  EXPECT_TRUE(out.str().empty());
}

TEST(LogReader, NonFiniteTimesAreBadTime) {
  for (const char* t : {"nan", "NaN", "-nan", "+nan", "nan(0x1)", "inf", "INF", "-inf", "+inf", "infinity",
                        "-Infinity", "1e400", "1e5", "-1e-3", "1" "000000000000000000000000000000000000000000000000"
                        "0000000000000000000000000000000000000000000000000000000000000000000000000000000000000000"
                        "0000000000000000000000000000000000000000000000000000000000000000000000000000000000000000"
                        "00000000000000000000000000000000000000000000000000000000000000000000000000000000000000000",
                        "1.2.3", "--1", "+-1", "12.5x"}) {
    LogCounters c;
    const std::string text = std::string(t) + " gps $GPGGA,,,,,,0,,,,M,,M,,*66\n";
    auto lines = read_all(text, &c);
    ASSERT_EQ(lines.size(), 1u) << t;
    EXPECT_EQ(lines[0].error, LogError::bad_time) << t;
    EXPECT_FALSE(lines[0].t) << t;
    EXPECT_EQ(c.malformed, 1u) << t;
  }
  // alone on a line (no source, no sentence) a non-finite number is still a bad time
  for (const char* t : {"nan", "-inf", "1e400"}) EXPECT_EQ(read_all(std::string(t) + "\n")[0].error, LogError::bad_time) << t;
}

TEST(LogReader, StrayTextIsNotNmeaNotBadTimeOrFraming) {
  LogCounters c;
  auto lines = read_all(
      "garbage\n"
      ",1.7,-30.40,M,-13.9,M,,*7D\n"            // a capture that starts mid-sentence
      "1.7,-30.40,M,-13.9,M,,*7D\n"             // ... one that starts with a digit (was bad_time)
      "GPS started 12:00:01\n"
      "-- log start --\n"
      "12:00:01 GPS fix acquired\n"
      "1.5 gps $HEHDT,4.0,T*2B\n",
      &c);
  ASSERT_EQ(lines.size(), 7u);
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_EQ(lines[i].error, LogError::not_nmea) << i;
    EXPECT_FALSE(lines[i].t) << i;
  }
  EXPECT_TRUE(lines[6].ok());
  EXPECT_EQ(c.malformed, 6u);
  EXPECT_EQ(c.timestamped, 1u);
  EXPECT_STREQ(to_string(LogError::not_nmea), "not_nmea");
}

TEST(LogReader, CrLfAndCrLineEndsInAnyMixture) {
  std::vector<std::string> s;
  LogCounters c;
  auto lines = read_all("1.0 gps $A*00\r2.0 gps $B*00\n3.0 gps $C*00\r\n$D*00\r\r\n# c\r5.0 gps $E*00", &c, &s);
  ASSERT_EQ(lines.size(), 5u);
  const char* expect[] = {"$A*00", "$B*00", "$C*00", "$D*00", "$E*00"};
  for (std::size_t i = 0; i < 5; ++i) EXPECT_EQ(s[i], expect[i]) << i;
  EXPECT_EQ(lines[1].line_no, 2u);
  EXPECT_EQ(lines[2].line_no, 3u);  // CR LF is one line end
  EXPECT_EQ(lines[3].line_no, 4u);
  EXPECT_EQ(lines[4].line_no, 7u);  // CR CR LF: a blank line between, then the comment
  EXPECT_EQ(c.blank, 1u);
  EXPECT_EQ(c.comments, 1u);
  // a CR LF split across the stream buffer's refills is still one line end
  std::string big;
  for (int i = 0; i < 3000; ++i) big += std::to_string(i) + ".0 gps $HEHDT,4.0,T*2B\r\n";
  auto many = read_all(big, &c);
  ASSERT_EQ(many.size(), 3000u);
  EXPECT_EQ(many.back().line_no, 3000u);
  EXPECT_EQ(c.blank, 0u);
}

namespace {
/// A stream buffer that hands out one byte per underflow, as a slow serial line would.
class TrickleBuf : public std::streambuf {
 public:
  explicit TrickleBuf(std::string s) : s_(std::move(s)) {}

 protected:
  int_type underflow() override {
    if (i_ >= s_.size()) return traits_type::eof();
    c_ = s_[i_++];
    setg(&c_, &c_, &c_ + 1);
    return traits_type::to_int_type(c_);
  }

 private:
  std::string s_;
  std::size_t i_ = 0;
  char c_ = 0;
};
}  // namespace

TEST(LogReader, CrLfSplitAtTheReadersBlockBoundaryAndByteByByte) {
  // The reader takes the stream in 4096-byte blocks: put a CR at byte 4095 and its LF at 4096.
  const std::string line2 = "2.0 gps $B*00";
  std::string text = "1.0 gps $" + std::string(500, 'A') + "\r\n";
  while (4095 - line2.size() - text.size() > 200) text += "#" + std::string(98, 'c') + "\n";  // comments
  text += "#" + std::string(4095 - line2.size() - text.size() - 2, 'c') + "\n";
  text += line2 + "\r\n3.0 gps $C*00\r\n";
  ASSERT_EQ(text[4095], '\r');
  ASSERT_EQ(text[4096], '\n');
  for (bool trickle : {false, true}) {
    TrickleBuf tb(text);
    std::istringstream ss(text);
    std::istream tin(&tb);
    std::istream& in = trickle ? tin : static_cast<std::istream&>(ss);
    LogReader r(in);
    LogLine l;
    std::vector<std::string> got;
    std::vector<std::size_t> nos;
    while (r.next(l)) {
      EXPECT_TRUE(l.ok()) << l.line_no;
      got.emplace_back(l.sentence);
      nos.push_back(l.line_no);
    }
    ASSERT_EQ(got.size(), 3u) << trickle;
    EXPECT_EQ(got[1], "$B*00") << trickle;
    EXPECT_EQ(got[2], "$C*00") << trickle;
    EXPECT_EQ(r.counters().blank, 0u) << trickle;  // the split CR LF is one line end
    EXPECT_EQ(nos[2], nos[1] + 1) << trickle;
  }
}

TEST(LogReader, CrOnlyFileOf2000Lines) {
  // An old Mac-style logger ends lines with CR only: the reader used to see one too_long line.
  const std::string path = std::string(USV_FUSION_TEST_DATA_DIR) + "/input/cr_only_2000.log";
  std::ifstream in(path, std::ios::binary);
  ASSERT_TRUE(in.good()) << path;
  LogReader r(in);
  LogLine l;
  std::size_t n = 0;
  double last_t = -1.0;
  while (r.next(l)) {
    ASSERT_TRUE(l.ok()) << l.line_no << " " << to_string(l.error);
    ASSERT_TRUE(l.t);
    EXPECT_GT(*l.t, last_t);
    last_t = *l.t;
    EXPECT_EQ(l.sentence.front(), '$');
    EXPECT_EQ(l.sentence.find('\r'), std::string_view::npos);
    ++n;
  }
  EXPECT_EQ(n, 1999u);
  EXPECT_EQ(r.counters().lines, 2000u);
  EXPECT_EQ(r.counters().comments, 1u);
  EXPECT_EQ(r.counters().timestamped, 1999u);
  EXPECT_EQ(r.counters().malformed, 0u);
  EXPECT_FALSE(r.read_error());
}

TEST(LogReader, ReadErrorStopsWithAReason) {
  std::ifstream dir(USV_FUSION_TEST_DATA_DIR, std::ios::binary);  // a directory opens, but cannot be read
  ASSERT_TRUE(dir.is_open());
  LogReader r(dir);
  LogLine l;
  EXPECT_FALSE(r.next(l));
  EXPECT_TRUE(r.read_error());
  EXPECT_EQ(r.read_error().value(), EISDIR) << r.read_error().message();
  EXPECT_TRUE(dir.bad());
  // a clean end of input is not an error
  std::istringstream empty("");
  LogReader e(empty);
  EXPECT_FALSE(e.next(l));
  EXPECT_FALSE(e.read_error());
  EXPECT_TRUE(empty.eof());
}

TEST(LogReader, EveryLogErrorHasAName) {
  const LogError all[] = {LogError::none, LogError::too_long, LogError::bad_time, LogError::no_source,
                          LogError::no_sentence, LogError::not_nmea};
  std::vector<std::string> names;
  for (LogError e : all) {
    const std::string n = to_string(e);
    EXPECT_NE(n, "unknown");
    for (const auto& m : names) EXPECT_NE(n, m);
    names.push_back(n);
  }
}

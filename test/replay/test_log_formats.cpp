// Logs as people have them: time stamps, format detection, source routing, the UTC clock of a
// raw capture and FormatLogReader's timing of its lines.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include <usv_fusion/nmea/sentence_writer.hpp>
#include <usv_fusion/replay/format_reader.hpp>

using namespace usv_fusion;

namespace {
struct Line {
  std::size_t line_no;
  std::optional<double> t;
  std::string source, sentence;
  LogError error;
};
struct Read {
  std::vector<Line> lines;
  LogReport report;
};
Read read_all(const std::string& text, LogReadOptions o) {
  std::istringstream in(text);
  FormatLogReader r(in, o);
  Read out;
  LogLine l;
  while (r.next(l)) out.lines.push_back({l.line_no, l.t, std::string(l.source), std::string(l.sentence), l.error});
  out.report = r.report();
  return out;
}
LogReadOptions with(LogFormat f, double rate = 0.0, double baud = 0.0) {
  LogReadOptions o;
  o.format = f;
  o.nmea.sentence_rate_hz = rate;
  o.nmea.baud = baud;
  return o;
}
/// "$<body>*hh".
std::string sentence(const std::string& body) {
  unsigned char c = 0;
  for (char ch : body) c ^= static_cast<unsigned char>(ch);
  char hex[4];
  std::snprintf(hex, sizeof hex, "%02X", c);
  return "$" + body + "*" + hex;
}
std::string gga(const std::string& utc) { return sentence("GPGGA," + utc + ",5251.0094,N,00518.8172,E,1,12,0.60,-4,M,46.8,M,,"); }
std::string rmc(const std::string& utc, const std::string& date) {
  return sentence("GPRMC," + utc + ",A,5251.0093,N,00518.8170,E,5.6,230.5," + date + ",1.4,E,A");
}
const std::string kHdg = sentence("SDHDG,229.8,,,1.3,E");
void expect_lines_add_up(const LogCounters& c) {
  EXPECT_EQ(c.comments + c.blank + c.timestamped + c.raw + c.malformed, c.lines);
}
}  // namespace

TEST(TimeStamp, Iso8601IsUnixTime) {
  EXPECT_DOUBLE_EQ(*parse_iso8601("2026-08-03T05:05:27.983Z"), 1785733527.983);
  EXPECT_DOUBLE_EQ(*parse_iso8601("1970-01-01T00:00:00Z"), 0.0);
  EXPECT_DOUBLE_EQ(*parse_iso8601("2000-02-29T23:59:59"), 951868799.0);  // no zone: UTC
  EXPECT_DOUBLE_EQ(*parse_iso8601("2000-03-01T01:59:59+02:00"), 951868799.0);
  EXPECT_DOUBLE_EQ(*parse_iso8601("2000-02-29T22:29:59-0130"), 951868799.0);
  for (const char* bad : {"2026-13-03T05:05:27Z", "2025-02-29T00:00:00Z", "2026-08-03 05:05:27", "2026-08-03T05:05:27.Z",
                          "2026-08-03T24:00:00Z", "2026-08-03T05:05:27Zx", "2026-08-03T05:05", "1969-12-31T23:59:59Z",
                          "2026-08-03T05:05:27+1", "nan", ""})
    EXPECT_FALSE(parse_iso8601(bad)) << bad;
}

TEST(TimeStamp, UnixTimeIsPlainDecimalSeconds) {
  EXPECT_DOUBLE_EQ(*parse_unix_time("1785733527.983"), 1785733527.983);
  EXPECT_DOUBLE_EQ(*parse_time_stamp("12"), 12.0);
  for (const char* bad : {"-1", "1e9", "inf", "nan", "1.2.3", "", "+"}) EXPECT_FALSE(parse_unix_time(bad)) << bad;
}

TEST(LogFormat, DetectedFromALine) {
  EXPECT_EQ(detect_log_format("$GPGGA,1*00"), LogFormat::nmea);
  EXPECT_EQ(detect_log_format("!AIVDM,1"), LogFormat::nmea);
  EXPECT_EQ(detect_log_format("2026-08-03T05:05:27.983Z $HEHDT,281.5,T*21"), LogFormat::stamped);
  EXPECT_EQ(detect_log_format("1785733527.983 $HEHDT,281.5,T*21"), LogFormat::stamped);
  EXPECT_EQ(detect_log_format("12.5 compass $HEHDT,281.5,T*21"), LogFormat::usv);
  EXPECT_FALSE(detect_log_format("hello world"));
  EXPECT_FALSE(detect_log_format("12.5"));
  EXPECT_EQ(parse_log_format("auto"), LogFormat::automatic);
  EXPECT_FALSE(parse_log_format("csv"));
}

TEST(SourceRouting, ByTypeThenTalker) {
  EXPECT_EQ(routed_source("$GPGGA,x*00"), "gps");
  EXPECT_EQ(routed_source("$GNRMC,x*00"), "gps");
  EXPECT_EQ(routed_source("$HEHDT,x*00"), "compass");
  EXPECT_EQ(routed_source("$SDHDG,x*00"), "compass");
  EXPECT_EQ(routed_source("$VNYMR,x*00"), "imu");
  EXPECT_EQ(routed_source("$SDDPT,x*00"), "other");
  EXPECT_EQ(routed_source("garbage"), "other");
}

TEST(NmeaClock, SentenceTimesAndDates) {
  const SentenceTime g = sentence_time(gga("094736"));
  EXPECT_DOUBLE_EQ(*g.utc_s, 9 * 3600 + 47 * 60 + 36.0);
  EXPECT_FALSE(g.day);
  const SentenceTime r = sentence_time(rmc("094737.50", "200818"));
  EXPECT_DOUBLE_EQ(*r.utc_s, 9 * 3600 + 47 * 60 + 37.5);
  EXPECT_EQ(*r.day, 1534723200 / 86400);  // 2018-08-20
  const SentenceTime z = sentence_time(sentence("GPZDA,094737,20,08,2018,-01,00"));
  EXPECT_EQ(*z.day, 1534723200 / 86400);
  EXPECT_DOUBLE_EQ(*sentence_time(sentence("GPGLL,5251.0093,N,00518.8170,E,094736,A,A")).utc_s, 35256.0);
  std::string corrupt = gga("094736");
  corrupt[8] = '5';  // checksum no longer matches
  EXPECT_FALSE(sentence_time(corrupt).utc_s);
  EXPECT_FALSE(sentence_time(kHdg).utc_s);
  EXPECT_FALSE(sentence_time(rmc("094737", "310218")).day);  // 31 February
}

TEST(NmeaClock, MidnightAddsADayAndTheDatePlacesItOnUnixTime) {
  UtcClock c;
  EXPECT_DOUBLE_EQ(c.continuous(86399.0), 86399.0);
  EXPECT_DOUBLE_EQ(c.continuous(0.5), 86400.5);
  EXPECT_DOUBLE_EQ(c.continuous(86399.9), 86399.9);  // late, of the day before
  EXPECT_DOUBLE_EQ(c.continuous(1.0), 86401.0);
  c.date(17763, 86401.0);  // 2018-08-21 after midnight: the first day was the 20th
  EXPECT_DOUBLE_EQ(*c.unix_offset(), 17762.0 * 86400.0);
}

TEST(FormatLogReader, UsvIsLogReader) {
  const std::string text = "# c\n1.0 gps " + gga("000001") + "\n\n" + kHdg + "\nnonsense here\n";
  const Read r = read_all(text, with(LogFormat::usv));
  ASSERT_EQ(r.lines.size(), 3u);
  EXPECT_EQ(*r.lines[0].t, 1.0);
  EXPECT_FALSE(r.lines[1].t);
  EXPECT_EQ(r.lines[2].error, LogError::not_nmea);
  EXPECT_EQ(r.report.format, LogFormat::usv);
  EXPECT_EQ(r.report.lines.lines, 5u);
  expect_lines_add_up(r.report.lines);
}

TEST(FormatLogReader, StampedLinesWithAndWithoutASource) {
  const std::string text = "# converted\n2026-08-03T05:05:28.053Z $HEHDT,281.5,T*21\n"
                           "1785733528.1 compass2 $HEHDT,281.5,T*21\n"
                           "2026-08-03T25:05:28Z $HEHDT,281.5,T*21\n"
                           "2026-08-03T05:05:28Z\n" + kHdg + "\n";
  const Read r = read_all(text, with(LogFormat::automatic));
  EXPECT_EQ(r.report.format, LogFormat::stamped);
  ASSERT_EQ(r.lines.size(), 5u);
  EXPECT_DOUBLE_EQ(*r.lines[0].t, 1785733528.053);
  EXPECT_EQ(r.lines[0].source, "compass");
  EXPECT_EQ(r.lines[0].sentence, "$HEHDT,281.5,T*21");
  EXPECT_DOUBLE_EQ(*r.lines[1].t, 1785733528.1);
  EXPECT_EQ(r.lines[1].source, "compass2");
  EXPECT_EQ(r.lines[2].error, LogError::bad_time);
  EXPECT_EQ(r.lines[3].error, LogError::no_sentence);
  EXPECT_FALSE(r.lines[4].t);  // a raw sentence: no time
  EXPECT_EQ(r.report.lines.timestamped, 2u);
  EXPECT_EQ(r.report.lines.raw, 1u);
  EXPECT_EQ(r.report.lines.malformed, 2u);
  expect_lines_add_up(r.report.lines);
}

// Anchors where the UTC advances; the lines between spread by line count; the date puts the
// times on Unix time; the tail extrapolated at the rate observed between the anchors.
TEST(FormatLogReader, NmeaLinesBetweenFixesAreSpreadOverTheInterval) {
  const double day = 1534723200.0;
  const std::string text = "# header\n" + gga("094736") + "\n" + kHdg + "\n" + kHdg + "\n" + rmc("094737", "200818") +
                           "\n" + kHdg + "\n" + gga("094737") + "\n" + kHdg + "\n" + rmc("094738", "200818") + "\n" +
                           kHdg + "\n" + kHdg + "\n";
  for (LogFormat f : {LogFormat::nmea, LogFormat::automatic}) {
    const Read r = read_all(text, with(f));
    EXPECT_EQ(r.report.format, LogFormat::nmea);
    ASSERT_EQ(r.lines.size(), 10u);
    const double t0 = day + 35256.0;
    const double want[10] = {t0, t0 + 1 / 3.0, t0 + 2 / 3.0, t0 + 1, t0 + 1.25, t0 + 1.5, t0 + 1.75, t0 + 2,
                             t0 + 2 + 2 / 7.0, t0 + 2 + 4 / 7.0};  // 7 lines in the 2 s between the anchors
    for (int i = 0; i < 10; ++i) {
      ASSERT_TRUE(r.lines[static_cast<std::size_t>(i)].t) << i;
      EXPECT_NEAR(*r.lines[static_cast<std::size_t>(i)].t, want[i], 1e-6) << i;
    }
    EXPECT_EQ(r.lines[1].source, "compass");
    EXPECT_EQ(r.lines[0].source, "gps");
    const NmeaTimeCounters& c = r.report.nmea_times;
    EXPECT_EQ(c.from_utc, 3u);
    EXPECT_EQ(c.between, 5u);
    EXPECT_EQ(c.extrapolated, 2u);
    EXPECT_EQ(c.untimed, 0u);
    EXPECT_EQ(c.utc_not_advancing, 1u);  // the GGA of 094737 after its RMC
    EXPECT_EQ(r.report.lines.timestamped, 10u);
    EXPECT_EQ(r.report.lines.comments, 1u);
    expect_lines_add_up(r.report.lines);
  }
}

TEST(FormatLogReader, NmeaWithoutUtcNeedsARate) {
  const std::string text = kHdg + "\n" + kHdg + "\nstray\n" + kHdg + "\n";
  const Read none = read_all(text, with(LogFormat::nmea));
  ASSERT_EQ(none.lines.size(), 4u);
  for (const Line& l : none.lines) EXPECT_FALSE(l.t);
  EXPECT_EQ(none.lines[2].error, LogError::not_nmea);  // in its place
  EXPECT_EQ(none.report.nmea_times.untimed, 3u);
  EXPECT_EQ(none.report.lines.raw, 3u);
  expect_lines_add_up(none.report.lines);

  const Read rate = read_all(text, with(LogFormat::nmea, 4.0));
  ASSERT_EQ(rate.lines.size(), 4u);
  EXPECT_DOUBLE_EQ(*rate.lines[0].t, 0.25);
  EXPECT_DOUBLE_EQ(*rate.lines[1].t, 0.5);
  EXPECT_DOUBLE_EQ(*rate.lines[3].t, 0.75);
  EXPECT_EQ(rate.report.nmea_times.extrapolated, 3u);
  expect_lines_add_up(rate.report.lines);

  // 4800 baud: 480 bytes a second, each line its length + CR LF
  const Read baud = read_all(text, with(LogFormat::nmea, 0.0, 4800.0));
  const double line_s = static_cast<double>(kHdg.size() + 2) / 480.0;
  EXPECT_DOUBLE_EQ(*baud.lines[0].t, line_s);
  EXPECT_DOUBLE_EQ(*baud.lines[3].t, 3 * line_s);
}

TEST(FormatLogReader, NmeaLinesBeforeTheFirstFixAreExtrapolatedBackwards) {
  const std::string text = kHdg + "\n" + kHdg + "\n" + gga("000010") + "\n" + kHdg + "\n" + gga("000011") + "\n";
  const Read r = read_all(text, with(LogFormat::nmea));
  ASSERT_EQ(r.lines.size(), 5u);  // no date: seconds of the UTC day
  EXPECT_NEAR(*r.lines[0].t, 9.0, 1e-9);  // two lines a second observed
  EXPECT_NEAR(*r.lines[1].t, 9.5, 1e-9);
  EXPECT_NEAR(*r.lines[2].t, 10.0, 1e-9);
  EXPECT_NEAR(*r.lines[3].t, 10.5, 1e-9);
  EXPECT_NEAR(*r.lines[4].t, 11.0, 1e-9);
  EXPECT_NEAR(r.report.nmea_times.observed_rate, 2.0, 1e-9);
}

// More lines than the timer holds without a UTC: decided (no time without a rate), none lost.
TEST(FormatLogReader, NmeaLongRunsWithoutUtcAreCountedNotLost) {
  std::string text;
  const std::size_t n = NmeaTimer::kMaxPending * 2 + 7;
  for (std::size_t i = 0; i < n; ++i) text += kHdg + "\n";
  text += gga("000010") + "\n" + kHdg + "\n";
  const Read r = read_all(text, with(LogFormat::nmea));
  ASSERT_EQ(r.lines.size(), n + 2);
  for (std::size_t i = 0; i < r.lines.size(); ++i) EXPECT_EQ(r.lines[i].line_no, i + 1);
  EXPECT_EQ(r.report.nmea_times.untimed, n + 1);  // and the HDG after the only fix: no rate known
  EXPECT_EQ(r.report.nmea_times.from_utc, 1u);
  expect_lines_add_up(r.report.lines);

  const Read rate = read_all(text, with(LogFormat::nmea, 10.0));
  ASSERT_EQ(rate.lines.size(), n + 2);
  EXPECT_NEAR(*rate.lines[n - 1].t, n / 10.0, 1e-9);
  EXPECT_NEAR(*rate.lines[n + 1].t, (n + 2) / 10.0, 1e-9);  // on the rate alone: the UTC is not used
  EXPECT_EQ(rate.report.nmea_times.extrapolated, n + 2);
}

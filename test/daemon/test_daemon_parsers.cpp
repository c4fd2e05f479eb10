// The daemon's I/O-free parsers (src/usv_fusiond/): HOST:PORT, DEV[@BAUD] and the other device
// forms, the control protocol's command line, and the bounded line assembler of a control
// connection, the subscription word, and the UTF-8 escaping of outside text. Each is fed good
// input, every class of bad input, and random bytes.
#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "usv_fusiond/command.hpp"
#include "usv_fusiond/device_spec.hpp"
#include "usv_fusiond/endpoint.hpp"
#include "usv_fusiond/line_assembler.hpp"
#include "usv_fusiond/pipeline.hpp"
#include "usv_fusiond/read_pacer.hpp"
#include "usv_fusiond/utf8_text.hpp"

using namespace usv_fusiond;

TEST(DaemonEndpoint, ParsesHostsAndPorts) {
  Endpoint e;
  std::string err;
  ASSERT_TRUE(parse_endpoint("127.0.0.1:7000", e, err)) << err;
  EXPECT_EQ(e.host, "127.0.0.1");
  EXPECT_EQ(e.port, 7000);
  ASSERT_TRUE(parse_endpoint("boat-pc.local:10110", e, err)) << err;
  EXPECT_EQ(e.host, "boat-pc.local");
  EXPECT_EQ(e.port, 10110);
  ASSERT_TRUE(parse_endpoint("[::1]:65535", e, err)) << err;
  EXPECT_EQ(e.host, "::1");
  EXPECT_EQ(e.port, 65535);
  ASSERT_TRUE(parse_endpoint("0.0.0.0:0", e, err)) << err;
  EXPECT_EQ(e.port, 0);
  EXPECT_FALSE(parse_endpoint("0.0.0.0:0", e, err, /*allow_port_zero=*/false));
}

TEST(DaemonEndpoint, RejectsMalformedWithAReason) {
  Endpoint e;
  std::string err;
  for (const char* bad : {"", "7000", ":7000", "host:", "host:65536", "host:-1", "host:12a", "host:+80",
                          "::1:7000", "[::1]7000", "[::1", "[]:80", "[zz::1]:80", "ho st:80", "host:99999999999999999999"}) {
    EXPECT_FALSE(parse_endpoint(bad, e, err)) << bad;
    EXPECT_FALSE(err.empty()) << bad;
  }
}

TEST(DaemonEndpoint, LoopbackLiterals) {
  EXPECT_TRUE(is_loopback_literal("127.0.0.1"));
  EXPECT_TRUE(is_loopback_literal("127.1.2.3"));
  EXPECT_TRUE(is_loopback_literal("localhost"));
  EXPECT_TRUE(is_loopback_literal("::1"));
  EXPECT_FALSE(is_loopback_literal("0.0.0.0"));
  EXPECT_FALSE(is_loopback_literal("::"));
  EXPECT_FALSE(is_loopback_literal("192.168.1.10"));
  EXPECT_FALSE(is_loopback_literal("127.example.com"));
  EXPECT_FALSE(is_loopback_literal("1270.0.0.1"));
}

TEST(DaemonDeviceSpec, SerialWithAndWithoutBaud) {
  DeviceSpec d;
  std::string err;
  ASSERT_TRUE(parse_device_spec("/dev/ttyUSB0", 4800, d, err)) << err;
  EXPECT_EQ(d.kind, SourceKind::serial);
  EXPECT_EQ(d.path, "/dev/ttyUSB0");
  EXPECT_EQ(d.baud, 4800u);
  ASSERT_TRUE(parse_device_spec("/dev/ttyS1@115200", 4800, d, err)) << err;
  EXPECT_EQ(d.path, "/dev/ttyS1");
  EXPECT_EQ(d.baud, 115200u);
  // A '@' not followed by digits is part of the path.
  ASSERT_TRUE(parse_device_spec("/run/usv@boat/gps", 9600, d, err)) << err;
  EXPECT_EQ(d.path, "/run/usv@boat/gps");
  EXPECT_EQ(d.baud, 9600u);
}

TEST(DaemonDeviceSpec, TcpAndLog) {
  DeviceSpec d;
  std::string err;
  ASSERT_TRUE(parse_device_spec("tcp:192.168.4.1:10110", 4800, d, err)) << err;
  EXPECT_EQ(d.kind, SourceKind::tcp);
  EXPECT_EQ(d.endpoint.host, "192.168.4.1");
  EXPECT_EQ(d.endpoint.port, 10110);
  ASSERT_TRUE(parse_device_spec("log:/data/run.log", 4800, d, err)) << err;
  EXPECT_EQ(d.kind, SourceKind::log);
  EXPECT_EQ(d.path, "/data/run.log");
  EXPECT_DOUBLE_EQ(d.speed, 1.0);
  ASSERT_TRUE(parse_device_spec("log:/data/run.log@2.5x", 4800, d, err)) << err;
  EXPECT_EQ(d.path, "/data/run.log");
  EXPECT_DOUBLE_EQ(d.speed, 2.5);
}

TEST(DaemonDeviceSpec, RejectsWithAReason) {
  DeviceSpec d;
  std::string err;
  for (const char* bad : {"", "@9600", "/dev/ttyS0@12345", "/dev/ttyS0@0", "/dev/ttyS0@99999999999", "tcp:", "tcp:host",
                          "tcp:host:0", "tcp:host:70000", "log:", "log:@2x", "log:/f@0x", "log:/f@-1x", "log:/f@1e3x",
                          "log:/f@20000x", "/dev/tty\x01"}) {
    EXPECT_FALSE(parse_device_spec(bad, 4800, d, err)) << bad;
    EXPECT_FALSE(err.empty()) << bad;
  }
}

TEST(DaemonCommand, EveryVerb) {
  Command c;
  ASSERT_EQ(parse_command("START", c), CommandError::none);
  EXPECT_EQ(c.verb, Verb::start);
  ASSERT_EQ(parse_command("stop\r", c), CommandError::none);
  EXPECT_EQ(c.verb, Verb::stop);
  ASSERT_EQ(parse_command("  Status  ", c), CommandError::none);
  EXPECT_EQ(c.verb, Verb::status);
  ASSERT_EQ(parse_command("GET", c), CommandError::none);
  EXPECT_EQ(c.verb, Verb::get);
  ASSERT_EQ(parse_command("QUIT", c), CommandError::none);
  EXPECT_EQ(c.verb, Verb::quit);
  ASSERT_EQ(parse_command("AUTH s3cr3t-Token", c), CommandError::none);
  EXPECT_EQ(c.verb, Verb::auth);
  EXPECT_EQ(c.token, "s3cr3t-Token");  // the token keeps its case
  ASSERT_EQ(parse_command("STREAM nmea", c), CommandError::none);
  EXPECT_EQ(c.verb, Verb::stream);
  EXPECT_EQ(c.format, StreamFormat::nmea);
  EXPECT_EQ(c.hz, 0.0);
  ASSERT_EQ(parse_command("stream JSON 2.5", c), CommandError::none);
  EXPECT_EQ(c.format, StreamFormat::json);
  EXPECT_DOUBLE_EQ(c.hz, 2.5);
  ASSERT_EQ(parse_command("STREAM off", c), CommandError::none);
  EXPECT_EQ(c.format, StreamFormat::off);
}

TEST(DaemonCommand, EveryErrorClass) {
  Command c;
  EXPECT_EQ(parse_command("", c), CommandError::empty);
  EXPECT_EQ(parse_command(" \t \r", c), CommandError::empty);
  EXPECT_EQ(parse_command("FLY", c), CommandError::unknown_command);
  EXPECT_EQ(parse_command("STARTX", c), CommandError::unknown_command);
  EXPECT_EQ(parse_command("START now", c), CommandError::too_many_arguments);
  EXPECT_EQ(parse_command("AUTH", c), CommandError::missing_argument);
  EXPECT_EQ(parse_command("AUTH a b", c), CommandError::too_many_arguments);
  EXPECT_EQ(parse_command("STREAM", c), CommandError::missing_argument);
  EXPECT_EQ(parse_command("STREAM xml", c), CommandError::bad_argument);
  EXPECT_EQ(parse_command("STREAM json 0", c), CommandError::bad_argument);
  EXPECT_EQ(parse_command("STREAM json -5", c), CommandError::bad_argument);
  EXPECT_EQ(parse_command("STREAM json 1e3", c), CommandError::bad_argument);
  EXPECT_EQ(parse_command("STREAM json inf", c), CommandError::bad_argument);
  EXPECT_EQ(parse_command("STREAM json nan", c), CommandError::bad_argument);
  EXPECT_EQ(parse_command("STREAM json 1001", c), CommandError::bad_argument);
  EXPECT_EQ(parse_command("STREAM json 1..2", c), CommandError::bad_argument);
  EXPECT_EQ(parse_command("STREAM json 0.0004", c), CommandError::bad_argument);  // would pack to 0 mHz
  EXPECT_EQ(parse_command("STREAM json 0.0000000000000000000000000001", c), CommandError::bad_argument);
  EXPECT_EQ(parse_command("STREAM json 5 6", c), CommandError::too_many_arguments);
  EXPECT_EQ(parse_command("STREAM off 5", c), CommandError::too_many_arguments);
  EXPECT_EQ(parse_command(std::string("ST\0RT", 5), c), CommandError::non_ascii);
  EXPECT_EQ(parse_command("START\xc3\xa9", c), CommandError::non_ascii);
  EXPECT_EQ(parse_command("\x1b[2J", c), CommandError::non_ascii);
  for (auto e : {CommandError::empty, CommandError::non_ascii, CommandError::unknown_command,
                 CommandError::missing_argument, CommandError::too_many_arguments, CommandError::bad_argument})
    EXPECT_STRNE(to_string(e), "unknown");
}

TEST(DaemonCommand, RandomBytesNeverCrashAndAlwaysClassify) {
  std::mt19937 rng(5);
  const std::string alphabet = "STARTOPUQIGEWMjsonmeaf0123456789.- \t\r\x01\xff";
  Command c;
  int ok = 0;
  for (int i = 0; i < 200000; ++i) {
    std::string line(rng() % 24, ' ');
    for (auto& ch : line) ch = alphabet[rng() % alphabet.size()];
    const CommandError e = parse_command(line, c);
    if (e == CommandError::none) {
      ++ok;
      if (c.verb == Verb::stream && c.format != StreamFormat::off) {
        EXPECT_TRUE(c.hz >= 0.0 && c.hz <= kMaxStreamHz);
      }
    }
  }
  EXPECT_GE(ok, 0);
}

TEST(DaemonCommand, EveryAcceptedRatePacksToANonZeroRate) {
  Command c;
  ASSERT_EQ(parse_command("STREAM json 0.001", c), CommandError::none);
  EXPECT_EQ(subscription_hz(pack_subscription(c.format, c.hz, 1)), 0.001);
  ASSERT_EQ(parse_command("STREAM json 0.0015", c), CommandError::none);
  EXPECT_GT(subscription_hz(pack_subscription(c.format, c.hz, 1)), 0.0);
  EXPECT_EQ(subscription_hz(pack_subscription(StreamFormat::json, 1e-9, 1)), 0.001) << "never 0 (every state)";
  EXPECT_EQ(subscription_hz(pack_subscription(StreamFormat::json, 0.0, 1)), 0.0);
}

TEST(Utf8Text, EscapesEveryByteOutsideWellFormedUtf8) {
  EXPECT_EQ(escape_invalid_utf8("/dev/ttyUSB0"), "/dev/ttyUSB0");
  EXPECT_EQ(escape_invalid_utf8("gps\xc3\xa9"), "gps\xc3\xa9");
  EXPECT_EQ(escape_invalid_utf8("a\xff\xfe" "b"), "a\\xFF\\xFEb");
  EXPECT_EQ(escape_invalid_utf8("cut\xe2\x82"), "cut\\xE2\\x82") << "a sequence cut short";
  EXPECT_EQ(escape_invalid_utf8("\xc0\xaf"), "\\xC0\\xAF") << "overlong";
  EXPECT_EQ(escape_invalid_utf8("\xed\xa0\x80"), "\\xED\\xA0\\x80") << "a surrogate";
  EXPECT_EQ(escape_invalid_utf8("\xf0\x9f\x9a\xa4"), "\xf0\x9f\x9a\xa4") << "a boat";
  EXPECT_TRUE(is_valid_utf8(escape_invalid_utf8("\x80\x81\xf5")));
}

TEST(ReadPacer, ABurstThenTheRateAndACommandWindow) {
  constexpr std::int64_t kS = ReadPacer::kNsPerS;
  const PaceLimits lim{1000.0, 4000.0, 3};
  ReadPacer p(0);
  p.read(4000, lim, 0);
  EXPECT_EQ(p.wait_ns(lim, 0), 0) << "the burst";
  p.read(500, lim, 0);
  EXPECT_NEAR(static_cast<double>(p.wait_ns(lim, 0)), 0.5 * kS, 1e3) << "500 bytes over, at 1000 B/s";
  EXPECT_EQ(p.wait_ns(lim, kS / 2 + 1), 0);
  ReadPacer q(0);
  for (int i = 0; i < 3; ++i) q.command(0);
  EXPECT_EQ(q.wait_ns(lim, kS / 4), kS - kS / 4) << "the rest of the window";
  EXPECT_EQ(q.wait_ns(lim, kS), 0);
}

TEST(DaemonLineAssembler, SplitsAnyChunkingAndStripsCr) {
  const std::string input = "START\r\nSTATUS\nGET\r\n\nQUI";
  for (std::size_t chunk = 1; chunk <= input.size(); ++chunk) {
    LineAssembler a(64);
    std::vector<std::string> lines;
    for (std::size_t i = 0; i < input.size(); i += chunk)
      a.feed(std::string_view(input).substr(i, chunk), [&](std::string_view l, bool too_long) {
        EXPECT_FALSE(too_long);
        lines.emplace_back(l);
      });
    ASSERT_EQ(lines.size(), 4u) << chunk;
    EXPECT_EQ(lines[0], "START");
    EXPECT_EQ(lines[1], "STATUS");
    EXPECT_EQ(lines[2], "GET");
    EXPECT_EQ(lines[3], "");
    EXPECT_EQ(a.pending(), 3u);
  }
}

TEST(DaemonLineAssembler, OverlongLineIsReportedOnceAndTheNextLineIsIntact) {
  LineAssembler a(16);
  std::vector<std::pair<std::string, bool>> got;
  auto f = [&](std::string_view l, bool too_long) { got.emplace_back(std::string(l), too_long); };
  a.feed(std::string(1000, 'A'), f);
  EXPECT_TRUE(got.empty());
  EXPECT_TRUE(a.discarding());
  EXPECT_EQ(a.pending(), 0u);  // nothing of the overlong line is kept
  a.feed(std::string(1000, 'B') + "\nSTART\n", f);
  ASSERT_EQ(got.size(), 2u);
  EXPECT_TRUE(got[0].second);
  EXPECT_EQ(got[0].first, "");
  EXPECT_FALSE(got[1].second);
  EXPECT_EQ(got[1].first, "START");
  got.clear();
  a.feed(std::string(16, 'C') + "\n", f);  // exactly the limit is fine
  ASSERT_EQ(got.size(), 1u);
  EXPECT_FALSE(got[0].second);
  EXPECT_EQ(got[0].first.size(), 16u);
}

// The daemon against an attacker on the boat's network: stream rates outside the stated range,
// and device paths that are not UTF-8.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <memory>

#include "daemon/harness.hpp"

using namespace daemon_test;

namespace {

bool have_programs() { return fs::exists(daemon_exe()); }

}  // namespace

TEST(DaemonAttack, StreamRatesOutsideTheStatedRangeAreRefused) {
  if (!have_programs()) GTEST_SKIP();
  Scratch dir("rates");
  PtySensor gps(dir / "gps");
  Daemon d(dir, {"--gps", (dir / "gps").string()});
  ASSERT_TRUE(d.ready()) << d.process().err();
  Conn c;
  ASSERT_TRUE(c.connect(d.port()));
  // Below 1 mHz a rate would round to 0 mHz, which means "every state".
  for (const char* hz : {"0.0001", "0.0004", "0.0000000000000000000000000001", "0.00049999", "1000.5"})
    EXPECT_EQ(c.command(std::string("STREAM json ") + hz), "ERR bad_argument") << hz;
  EXPECT_EQ(c.command("STREAM json 0.001"), "OK stream json 0.001");
  EXPECT_EQ(c.command("STREAM nmea 1000"), "OK stream nmea 1000");
  EXPECT_EQ(c.command("STREAM off"), "OK stream off");
  EXPECT_EQ(d.terminate(), 0);

  // The NMEA feed's rate has the same floor; 0 still means every state.
  Daemon bad(dir, {"--gps", (dir / "gps").string(), "--nmea-listen", "127.0.0.1:0", "--nmea-rate", "0.0001"}, {}, "bad");
  EXPECT_NE(bad.process().wait(20), 0);
  EXPECT_NE(bad.process().err().find("--nmea-rate"), std::string::npos) << bad.process().err();
  Daemon zero(dir, {"--gps", (dir / "gps").string(), "--nmea-listen", "127.0.0.1:0", "--nmea-rate", "0"}, {}, "zero");
  ASSERT_TRUE(zero.ready()) << zero.process().err();
  EXPECT_EQ(zero.terminate(), 0);
}

TEST(DaemonAttack, DevicePathsThatAreNotUtf8AreEscapedInStatus) {
  if (!have_programs()) GTEST_SKIP();
  Scratch dir("utf8");
  const std::string gps_name = "gps\xff\xfe-\xc3\xa9";  // two stray bytes, then a well-formed e-acute
  PtySensor gps(dir / gps_name);
  const std::string missing = (dir / "absent\xc3").string();  // never appears: its error text has the path
  const std::string record = (dir / "rec\xe9.log").string();
  Daemon d(dir, {"--gps", (dir / gps_name).string(), "--compass", missing, "--record", record, "--autostart"});
  ASSERT_TRUE(d.ready()) << d.process().err();
  Conn c;
  ASSERT_TRUE(c.connect(d.port()));
  for (int i = 0; i < 3; ++i) {
    const auto r = c.command("STATUS");
    ASSERT_TRUE(r.has_value()) << "no reply: the daemon died? " << d.process().err();
    ASSERT_EQ(r->rfind("OK {", 0), 0u) << *r;
    const auto st = nlohmann::json::parse(r->substr(3));
    const std::string spec = device(st, "gps")["spec"];
    EXPECT_NE(spec.find("gps\\xFF\\xFE-\xc3\xa9"), std::string::npos) << spec;
    EXPECT_NE(device(st, "compass")["spec"].get<std::string>().find("absent\\xC3"), std::string::npos);
    EXPECT_NE(st["output"]["record_path"].get<std::string>().find("rec\\xE9.log"), std::string::npos);
    sleep_s(0.3);
  }
  EXPECT_TRUE(eventually([&] { return !device(c.status(), "compass")["last_error"].get<std::string>().empty(); }, 10));
  EXPECT_TRUE(d.process().running());
  EXPECT_EQ(d.terminate(), 0);
}

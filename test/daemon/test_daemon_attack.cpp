// The daemon against an attacker on the boat's network: stream rates outside the stated range,
// device paths that are not UTF-8, sockets that hold slots without authenticating, NMEA feed
// connections that crowd out the control port, and AUTH brute force.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <memory>

#include "daemon/harness.hpp"

using namespace daemon_test;

namespace {

constexpr const char* kToken = "attack-token-7f3a91c2e4";

/// Writes the token file (mode 600) and returns its path.
std::string token_file(const Scratch& dir) {
  std::ofstream(dir / "token") << kToken << "\n";
  ::chmod((dir / "token").c_str(), 0600);
  return (dir / "token").string();
}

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

TEST(DaemonAttack, SocketsThatNeverAuthenticateCannotHoldTheSlots) {
  if (!have_programs()) GTEST_SKIP();
  Scratch dir("unauth");
  PtySensor gps(dir / "gps");
  Daemon d(dir, {"--gps", (dir / "gps").string(), "--token-file", token_file(dir), "--max-clients", "4",
                 "--auth-timeout", "1.5"});
  ASSERT_TRUE(d.ready()) << d.process().err();
  // Sixteen sockets that each send a blank line now and then, and never AUTH.
  std::vector<Conn> squat(16);
  for (auto& c : squat) {
    ASSERT_TRUE(c.connect(d.port()));
    ASSERT_TRUE(c.send(""));
  }
  sleep_s(0.3);
  Conn pc;  // the control PC
  ASSERT_TRUE(pc.connect(d.port()));
  EXPECT_EQ(pc.command(std::string("AUTH ") + kToken), "OK authenticated");
  // Blank lines do not keep a socket that has not authenticated: it has auth_timeout.
  const double t0 = mono_s();
  while (mono_s() < t0 + 2.5) {
    for (auto& c : squat) c.send("");
    sleep_s(0.3);
  }
  for (std::size_t i = 0; i < squat.size(); ++i) EXPECT_TRUE(squat[i].wait_closed(5.0)) << "socket " << i;
  const auto st = pc.status();
  EXPECT_EQ(st["clients"]["connected"].get<int>(), 1) << st["clients"].dump();
  EXPECT_GE(u64(st["clients"], "auth_timeouts"), 1u);
  EXPECT_GE(u64(st["clients"], "unauthenticated_evicted"), 1u);
  // Nor can a socket send line after line without AUTH.
  Conn chatter;
  ASSERT_TRUE(chatter.connect(d.port()));
  std::string many;
  for (int i = 0; i < 40; ++i) many += "\n";
  ASSERT_TRUE(chatter.send_raw(many));
  EXPECT_EQ(chatter.line(5.0), "ERR auth_limit");
  EXPECT_TRUE(chatter.wait_closed(5.0));
  EXPECT_EQ(pc.command("STREAM off"), "OK stream off") << "the authenticated client kept its slot throughout";
  EXPECT_EQ(d.terminate(), 0);
}

TEST(DaemonAttack, NmeaFeedClientsHaveTheirOwnLimit) {
  if (!have_programs()) GTEST_SKIP();
  Scratch dir("feedlimit");
  PtySensor gps(dir / "gps");
  Daemon d(dir, {"--gps", (dir / "gps").string(), "--max-clients", "2", "--nmea-listen", "127.0.0.1:0",
                 "--max-feed-clients", "3"});
  ASSERT_TRUE(d.ready()) << d.process().err();
  ASSERT_GT(d.feed_port(), 0);
  std::vector<Conn> feeds(16);
  for (auto& c : feeds) ASSERT_TRUE(c.connect(d.feed_port()));
  sleep_s(0.5);
  Conn pc;
  ASSERT_TRUE(pc.connect(d.port()));
  const auto r = pc.command("STATUS");
  ASSERT_TRUE(r.has_value());
  ASSERT_EQ(r->rfind("OK {", 0), 0u) << "the feed took the control port's slots: " << *r;
  EXPECT_TRUE(eventually([&] {
    const auto st = pc.status();
    return u64(st["feed"], "accepted") + u64(st["feed"], "rejected_busy") == 16;
  }, 10));
  const auto st = pc.status();
  EXPECT_EQ(st["feed"]["connected"].get<int>(), 3) << st.dump();
  EXPECT_EQ(u64(st["feed"], "rejected_busy"), 13u);
  EXPECT_EQ(st["clients"]["connected"].get<int>(), 1);
  int closed = 0;
  for (auto& c : feeds) closed += c.wait_closed(0.3) ? 1 : 0;
  EXPECT_EQ(closed, 13);
  Conn second;
  ASSERT_TRUE(second.connect(d.port()));
  EXPECT_EQ(second.command("GET").value_or("").rfind("OK {", 0), 0u) << "the second control slot is free too";
  EXPECT_EQ(d.terminate(), 0);
}

TEST(DaemonAttack, FailedAuthsAreRateLimitedPerAddressAndOverall) {
  if (!have_programs()) GTEST_SKIP();
  Scratch dir("brute");
  PtySensor gps(dir / "gps");
  Daemon d(dir, {"--gps", (dir / "gps").string(), "--token-file", token_file(dir)});
  ASSERT_TRUE(d.ready()) << d.process().err();
  // Two seconds of guesses over fresh connections from one address.
  int tried = 0, refused = 0;
  const double t0 = mono_s();
  while (mono_s() < t0 + 2.0) {
    Conn c;
    ASSERT_TRUE(c.connect(d.port()));
    const auto r = c.command("AUTH guess-" + std::to_string(tried++));
    ASSERT_TRUE(r.has_value());
    if (*r == "ERR auth_rate") ++refused;
    else EXPECT_EQ(*r, "ERR auth");
  }
  EXPECT_GT(tried, 20) << "the loop is too slow to test anything";
  // Another address is not held back by the first one's failures.
  Conn pc;
  ASSERT_TRUE(pc.connect_from("127.0.0.2", d.port()));
  EXPECT_EQ(pc.command(std::string("AUTH ") + kToken), "OK authenticated");
  auto st = pc.status();
  // A burst of 5, then one every 10 s: the 2 s allow at most 6 guesses that are looked at.
  EXPECT_LE(u64(st["clients"], "auth_failures"), 6u) << tried << " tried";
  EXPECT_EQ(u64(st["clients"], "auth_rate_limited"), static_cast<std::uint64_t>(refused));
  EXPECT_GE(refused, tried - 6);
  // Many addresses, one guess each: the overall limit (a burst of 30, then 1/s) holds them.
  int many_refused = 0;
  for (int i = 0; i < 60; ++i) {
    Conn c;
    const std::string from = "127.0.1." + std::to_string(i + 1);
    ASSERT_TRUE(c.connect_from(from.c_str(), d.port()));
    if (c.command("AUTH guess-from-" + from) == "ERR auth_rate") ++many_refused;
  }
  EXPECT_GE(many_refused, 20);
  st = pc.status();
  EXPECT_LE(u64(st["clients"], "auth_failures"), 6u + 30u + 5u) << "looked at beyond the overall limit";
  EXPECT_EQ(d.terminate(), 0);
}

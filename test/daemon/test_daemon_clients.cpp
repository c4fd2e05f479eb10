// The control server against difficult clients: one that connects and never reads (dropped and
// counted; the others keep every line), 50 clients at once (and one too many), malformed and
// unauthenticated commands (exactly one reply each, in order), overlong lines, failed AUTHs, and
// idle clients. The daemon plays a simulated log at real time so that there is a live stream.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <cmath>
#include <memory>

#include "daemon/harness.hpp"
#include "daemon/sentences.hpp"
#include "usv_fusion/nmea/decoder.hpp"

using namespace daemon_test;

namespace {

/// A daemon playing 3 minutes of scenario 1 from a log at real time, acquiring at once.
std::unique_ptr<Daemon> live_daemon(const Scratch& dir, const std::vector<std::string>& extra) {
  if (!fs::exists(dir / "in.log")) write_log((dir / "in.log").string(), scenario_records(180.0));
  const std::string src = "log:" + (dir / "in.log").string();
  std::vector<std::string> args = {"--gps", src, "--compass", src, "--imu", src, "--autostart"};
  for (auto& e : extra) args.push_back(e);
  return std::make_unique<Daemon>(dir, args);
}

/// Waits until the engine has initialised (it needs a few consistent fixes: a few seconds).
bool initialised(const Daemon& d) {
  return eventually([&] {
    Conn c;
    return c.connect(d.port()) && c.status().value("fusion", nlohmann::json::object()).value("initialised", false);
  }, 30.0);
}

double json_t(const std::string& line) {
  const auto p = line.find("\"t\":");
  return p == std::string::npos ? NAN : std::stod(line.substr(p + 4));
}

}  // namespace

TEST(DaemonClients, ClientThatNeverReadsIsDroppedAndTheOthersLoseNothing) {
  if (!fs::exists(daemon_exe())) GTEST_SKIP();
  Scratch dir("slow");
  auto d = live_daemon(dir, {"--rate", "50", "--client-buffer", "16384"});
  ASSERT_TRUE(d->ready()) << d->process().err();
  ASSERT_TRUE(initialised(*d));

  Conn good;
  ASSERT_TRUE(good.connect(d->port()));
  ASSERT_EQ(good.command("STREAM json"), "OK stream json");
  Conn slow;
  ASSERT_TRUE(slow.connect(d->port(), /*rcvbuf=*/4096));
  ASSERT_TRUE(slow.send("STREAM nmea"));  // ... and never reads again
  Conn admin;
  ASSERT_TRUE(admin.connect(d->port()));

  std::vector<double> ts;
  bool dropped = false;
  const double end = mono_s() + 40.0;
  double next_status = 0.0;
  while (mono_s() < end && !(dropped && ts.size() > 150)) {
    if (auto l = good.line(0.5); l && !l->empty() && (*l)[0] == '{') ts.push_back(json_t(*l));
    if (mono_s() > next_status) {
      next_status = mono_s() + 0.5;
      dropped = u64(admin.status()["clients"], "dropped_slow") >= 1;
    }
  }
  ASSERT_TRUE(dropped) << "the client that never reads was not dropped";
  const auto st = admin.status();
  EXPECT_EQ(u64(st["clients"], "dropped_slow"), 1u);
  EXPECT_EQ(st["clients"]["connected"].get<int>(), 2) << "the good client and the admin remain";
  EXPECT_TRUE(slow.wait_closed(10.0)) << "the slow client's connection was closed";
  // The good client got every state of the 50 Hz grid, before, during and after the drop.
  ASSERT_GT(ts.size(), 150u);
  std::size_t gaps = 0;
  for (std::size_t i = 1; i < ts.size(); ++i)
    if (std::abs(ts[i] - ts[i - 1] - 0.02) > 1e-6) ++gaps;
  EXPECT_EQ(gaps, 0u) << "the good client missed states";
  EXPECT_EQ(u64(st["output"], "net_overflows"), 0u);
  EXPECT_EQ(d->terminate(), 0);
}

TEST(DaemonClients, FiftyClientsAtOnceAndOneTooMany) {
  if (!fs::exists(daemon_exe())) GTEST_SKIP();
  Scratch dir("fifty");
  auto d = live_daemon(dir, {"--max-clients", "50"});
  ASSERT_TRUE(d->ready()) << d->process().err();
  ASSERT_TRUE(initialised(*d));
  std::vector<Conn> conns(50);
  for (auto& c : conns) {
    ASSERT_TRUE(c.connect(d->port()));
    ASSERT_TRUE(c.send("STREAM json 5"));
  }
  for (auto& c : conns) EXPECT_EQ(c.reply(), "OK stream json 5");
  Conn extra;
  ASSERT_TRUE(extra.connect(d->port()));
  EXPECT_EQ(extra.line(10.0), "ERR busy");
  EXPECT_TRUE(extra.wait_closed(10.0));

  // Every client streams: at least 8 states each in 2.5 s at 5 Hz, on distinct 0.2 s intervals.
  const double until = mono_s() + 2.5;
  std::vector<std::vector<double>> got(conns.size());
  while (mono_s() < until)
    for (std::size_t i = 0; i < conns.size(); ++i)
      while (auto l = conns[i].line(0.001))
        if (!l->empty() && (*l)[0] == '{') got[i].push_back(json_t(*l));
  for (std::size_t i = 0; i < conns.size(); ++i) {
    EXPECT_GE(got[i].size(), 8u) << "client " << i;
    for (std::size_t k = 1; k < got[i].size(); ++k)
      EXPECT_NE(std::floor(got[i][k] * 5 + 1e-6), std::floor(got[i][k - 1] * 5 + 1e-6)) << "client " << i;
  }
  const auto st = conns[0].status();
  EXPECT_EQ(st["clients"]["connected"].get<int>(), 50);
  EXPECT_EQ(u64(st["clients"], "rejected_busy"), 1u);
  for (auto& c : conns) EXPECT_EQ(c.command("QUIT"), "OK bye");
  for (auto& c : conns) EXPECT_TRUE(c.wait_closed(10.0));
  EXPECT_EQ(d->terminate(), 0);
}

TEST(DaemonClients, MalformedAndUnauthenticatedCommandsGetExactlyOneReplyEach) {
  if (!fs::exists(daemon_exe())) GTEST_SKIP();
  Scratch dir("proto");
  std::ofstream(dir / "token") << "proto-token-5d1c0e7a9b\n";
  ::chmod((dir / "token").c_str(), 0600);
  auto d = live_daemon(dir, {"--token-file", (dir / "token").string()});
  ASSERT_TRUE(d->ready()) << d->process().err();
  Conn c;
  ASSERT_TRUE(c.connect(d->port()));
  struct Step {
    std::string send;
    std::string reply;  // expected, or a prefix ending in '*'
  };
  const std::vector<Step> steps = {
      {"START", "ERR auth"},
      {"STATUS", "ERR auth"},
      {"GET", "ERR auth"},
      {"STREAM json", "ERR auth"},
      {"FLY", "ERR auth"},
      {"AUTH", "ERR auth"},
      {"AUTH wrong-token", "ERR auth"},
      {"AUTH proto-token-5d1c0e7a9b", "OK authenticated"},
      {"FLY", "ERR unknown_command"},
      {"START now", "ERR too_many_arguments"},
      {"AUTH", "ERR missing_argument"},
      {"STREAM", "ERR missing_argument"},
      {"STREAM xml", "ERR bad_argument"},
      {"STREAM json -1", "ERR bad_argument"},
      {"STREAM json 1e3", "ERR bad_argument"},
      {"STREAM json 10 20", "ERR too_many_arguments"},
      {std::string(300, 'A'), "ERR too_long"},
      {"\x01\x02 binary\xff", "ERR non_ascii"},
      {"", ""},       // blank lines are not commands: no reply
      {"   \t", ""},
      {"status", "OK {*"},
      {"get", "OK {*"},
      {"STOP", "OK *"},
      {"START", "OK started"},
      {"START", "OK already started"},
      {"STREAM off", "OK stream off"},
  };
  std::string batch;  // all at once: the replies must come back one per command, in order
  std::vector<std::string> expected;
  for (const auto& s : steps) {
    batch += s.send + "\r\n";
    if (!s.reply.empty()) expected.push_back(s.reply);
  }
  ASSERT_TRUE(c.send_raw(batch));
  for (const auto& e : expected) {
    const auto r = c.line(10.0);
    ASSERT_TRUE(r.has_value()) << "no reply, expected " << e;
    if (e.back() == '*') EXPECT_EQ(r->rfind(e.substr(0, e.size() - 1), 0), 0u) << *r << " vs " << e;
    else EXPECT_EQ(*r, e);
  }
  EXPECT_EQ(c.command("QUIT"), "OK bye") << "no extra reply was queued";
  EXPECT_TRUE(c.wait_closed(5.0));

  // A 100 KiB line without a line end is not buffered: one ERR too_long when it ends.
  Conn big;
  ASSERT_TRUE(big.connect(d->port()));
  ASSERT_TRUE(big.send_raw(std::string(std::size_t{100} * 1024, 'x')));
  ASSERT_TRUE(big.send_raw("\n"));
  EXPECT_EQ(big.line(10.0), "ERR too_long");
  EXPECT_EQ(big.command("AUTH proto-token-5d1c0e7a9b"), "OK authenticated");

  // Three failed AUTHs close the connection.
  Conn guess;
  ASSERT_TRUE(guess.connect(d->port()));
  for (int i = 0; i < 3; ++i) EXPECT_EQ(guess.command("AUTH guess" + std::to_string(i)), "ERR auth");
  EXPECT_TRUE(guess.wait_closed(5.0));
  const auto st = big.status();
  EXPECT_EQ(u64(st["clients"], "auth_failures"), 4u);
  EXPECT_EQ(u64(st["clients"], "auth_drops"), 1u);
  EXPECT_EQ(u64(st["clients"], "too_long"), 2u);
  EXPECT_TRUE(st["auth_required"].get<bool>());
  EXPECT_EQ(d->terminate(), 0);
}

TEST(DaemonClients, IdleClientsAreClosedButStreamingOnesAreNot) {
  if (!fs::exists(daemon_exe())) GTEST_SKIP();
  Scratch dir("idle");
  auto d = live_daemon(dir, {"--idle-timeout", "1"});
  ASSERT_TRUE(d->ready()) << d->process().err();
  ASSERT_TRUE(initialised(*d));
  Conn silent, streaming, talker;
  ASSERT_TRUE(silent.connect(d->port()));  // sends nothing, reads nothing
  ASSERT_TRUE(streaming.connect(d->port()));
  ASSERT_EQ(streaming.command("STREAM json 2"), "OK stream json 2");
  ASSERT_TRUE(talker.connect(d->port()));
  const double t0 = mono_s();
  EXPECT_TRUE(silent.wait_closed(10.0));
  EXPECT_GE(mono_s() - t0, 0.5);
  // The streaming client has said nothing for as long, but it is consuming its stream.
  std::size_t lines = 0;
  const double until = mono_s() + 2.5;
  while (mono_s() < until)
    if (auto l = streaming.line(0.2); l && !l->empty() && (*l)[0] == '{') ++lines;
  EXPECT_GE(lines, 3u);
  EXPECT_FALSE(streaming.closed());
  EXPECT_TRUE(talker.wait_closed(10.0)) << "a client that stopped talking is idle too";
  Conn admin;
  ASSERT_TRUE(admin.connect(d->port()));
  EXPECT_EQ(u64(admin.status()["clients"], "timed_out"), 2u);
  EXPECT_EQ(d->terminate(), 0);
}

TEST(DaemonClients, NmeaFeedServesAPlotterThatSendsNothing) {
  if (!fs::exists(daemon_exe())) GTEST_SKIP();
  Scratch dir("feed");
  std::ofstream(dir / "token") << "feed-token-3b9e51c07d\n";
  ::chmod((dir / "token").c_str(), 0600);
  auto d = live_daemon(dir, {"--token-file", (dir / "token").string(), "--nmea-listen", "127.0.0.1:0", "--nmea-rate", "2"});
  ASSERT_TRUE(d->ready()) << d->process().err();
  ASSERT_GT(d->feed_port(), 0);
  Conn plotter;
  ASSERT_TRUE(plotter.connect(d->feed_port()));
  ASSERT_TRUE(plotter.send("START"));  // commands on the feed are ignored: no reply, no effect
  usv_fusion::nmea::SampleDecoder decoder;
  std::map<std::string, int> types;
  int fixes = 0;
  const double until = mono_s() + 20.0;
  while (mono_s() < until && (types.size() < 4 || fixes < 3)) {
    const auto l = plotter.line(1.0);
    if (!l) continue;
    ASSERT_EQ(l->rfind("$IN", 0), 0u) << "only fused NMEA on the feed: " << *l;
    const auto r = decoder.decode(*l, 0.0);
    ASSERT_EQ(r.error, usv_fusion::nmea::Error::none) << *l;  // checksum and fields valid
    ++types[l->substr(3, 3)];
    if (l->substr(3, 3) == "GGA" && r.count == 1 && std::get<usv_fusion::GpsFix>(r.samples[0]).has_position()) ++fixes;
  }
  EXPECT_EQ(types.size(), 4u);
  for (const char* t : {"GGA", "RMC", "HDT", "VTG"}) EXPECT_GE(types[t], 1) << t;
  EXPECT_GE(fixes, 3);
  Conn admin;
  ASSERT_TRUE(admin.connect(d->port()));
  EXPECT_EQ(admin.command("STATUS"), "ERR auth") << "the control port still needs the token";
  EXPECT_EQ(d->terminate(), 0);
}

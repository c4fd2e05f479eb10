// An unauthenticated flood against the control port: two clients that send 200-byte lines as
// fast as they can, reconnecting whenever they are closed, must not hold back the authenticated
// stream. It keeps its 10 Hz, every state on the grid delivered, pinned to one CPU and unpinned.
// And a client that has not authenticated is read at a bounded pace, however fast it sends.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <atomic>
#include <cmath>
#include <memory>
#include <thread>

#include "daemon/harness.hpp"
#include "daemon/sentences.hpp"

using namespace daemon_test;

namespace {

constexpr const char* kToken = "flood-token-0c4e8d21f9a7";
constexpr double kFloodSeconds = 8.0;

/// Sends 200-byte lines until `stop`, reconnecting when closed; never reads.
void flood(int port, const std::atomic<bool>& stop, std::atomic<std::uint64_t>& bytes) {
  const std::string line = std::string(199, 'A') + "\n";
  std::string chunk;
  for (int i = 0; i < 20; ++i) chunk += line;
  while (!stop.load()) {
    Conn c;
    if (!c.connect(port)) continue;
    timeval tv{0, 100000};  // a send that blocks gives up after 100 ms, to look at `stop`
    ::setsockopt(c.fd(), SOL_SOCKET, SO_SNDTIMEO, &tv, sizeof tv);
    while (!stop.load()) {
      const ssize_t n = ::send(c.fd(), chunk.data(), chunk.size(), MSG_NOSIGNAL);
      if (n > 0) bytes += static_cast<std::uint64_t>(n);
      else if (!(n < 0 && (errno == EAGAIN || errno == EINTR))) break;
    }
  }
}

struct StreamStats {
  std::size_t states = 0, grid_gaps = 0;
  double longest_silence_s = 0.0;
};

void run_flood(const std::vector<std::string>& extra, StreamStats& out, std::uint64_t& flood_bytes) {
  Scratch dir("authflood");
  std::ofstream(dir / "token") << kToken << "\n";
  ::chmod((dir / "token").c_str(), 0600);
  write_log((dir / "in.log").string(), scenario_records(120.0));
  const std::string src = "log:" + (dir / "in.log").string();
  std::vector<std::string> args = {"--gps", src, "--compass", src, "--imu", src, "--autostart", "--token-file",
                                   (dir / "token").string()};
  for (const auto& e : extra) args.push_back(e);
  Daemon d(dir, args);
  ASSERT_TRUE(d.ready()) << d.process().err();
  Conn c;
  ASSERT_TRUE(c.connect(d.port()));
  ASSERT_EQ(c.command(std::string("AUTH ") + kToken), "OK authenticated");
  ASSERT_TRUE(eventually([&] { return c.status()["fusion"].value("initialised", false); }, 30));
  ASSERT_EQ(c.command("STREAM json"), "OK stream json");

  std::atomic<bool> stop{false};
  std::atomic<std::uint64_t> bytes{0};
  std::thread a(flood, d.port(), std::cref(stop), std::ref(bytes));
  std::thread b(flood, d.port(), std::cref(stop), std::ref(bytes));
  std::vector<double> ts;
  double last_arrival = mono_s();
  const double until = mono_s() + kFloodSeconds;
  while (mono_s() < until) {
    auto l = c.line(0.2);
    const double now = mono_s();
    if (l && !l->empty() && (*l)[0] == '{') {
      ts.push_back(nlohmann::json::parse(*l)["t"].get<double>());
      out.longest_silence_s = std::max(out.longest_silence_s, now - last_arrival);
      last_arrival = now;
    }
  }
  out.longest_silence_s = std::max(out.longest_silence_s, mono_s() - last_arrival);
  stop.store(true);
  a.join();
  b.join();
  flood_bytes = bytes.load();
  out.states = ts.size();
  for (std::size_t i = 1; i < ts.size(); ++i)
    if (std::abs(ts[i] - ts[i - 1] - 0.1) > 1e-6) ++out.grid_gaps;
  const auto st = c.status();
  std::cout << "flood " << (extra.empty() ? "unpinned" : "pinned") << ": " << out.states << " states in "
            << kFloodSeconds << " s, longest silence " << out.longest_silence_s << " s, " << out.grid_gaps
            << " grid gaps; flood sent " << flood_bytes << " bytes; clients " << st["clients"].dump() << "\n";
  EXPECT_EQ(d.terminate(), 0);
}

}  // namespace

TEST(DaemonAuthFlood, AuthenticatedStreamKeepsItsRateUnderAnUnauthenticatedFlood) {
  if (!fs::exists(daemon_exe())) GTEST_SKIP();
  for (const std::vector<std::string>& extra : {std::vector<std::string>{"--cpu", "0"}, std::vector<std::string>{}}) {
    StreamStats s;
    std::uint64_t sent = 0;
    run_flood(extra, s, sent);
    if (HasFatalFailure()) return;
    EXPECT_GT(sent, 0u);
    EXPECT_GE(s.states, static_cast<std::size_t>(kFloodSeconds * 10 * 0.85)) << (extra.empty() ? "unpinned" : "pinned");
    EXPECT_EQ(s.grid_gaps, 0u) << "states were lost";
    EXPECT_LT(s.longest_silence_s, 1.0);
  }
}

TEST(DaemonAuthFlood, AClientNotYetAuthenticatedIsReadAtABoundedPace) {
  if (!fs::exists(daemon_exe())) GTEST_SKIP();
  Scratch dir("pace");
  std::ofstream(dir / "token") << kToken << "\n";
  ::chmod((dir / "token").c_str(), 0600);
  PtySensor gps(dir / "gps");
  Daemon d(dir, {"--gps", (dir / "gps").string(), "--token-file", (dir / "token").string()});
  ASSERT_TRUE(d.ready()) << d.process().err();
  // One endless line (never a complete command), as fast as the socket takes it, for 3 s.
  Conn c;
  ASSERT_TRUE(c.connect(d.port()));
  const int sndbuf = 16 << 10;
  ::setsockopt(c.fd(), SOL_SOCKET, SO_SNDBUF, &sndbuf, sizeof sndbuf);
  timeval tv{0, 50000};
  ::setsockopt(c.fd(), SOL_SOCKET, SO_SNDTIMEO, &tv, sizeof tv);
  const std::string chunk(16 << 10, 'A');
  std::uint64_t sent = 0;
  constexpr double kSeconds = 3.0;
  const double until = mono_s() + kSeconds;
  while (mono_s() < until) {
    const ssize_t n = ::send(c.fd(), chunk.data(), chunk.size(), MSG_NOSIGNAL);
    if (n > 0) sent += static_cast<std::uint64_t>(n);
    else if (!(n < 0 && (errno == EAGAIN || errno == EINTR))) break;
  }
  // The daemon reads 64 KiB, then 16 KiB a second; the rest waits in the two sockets' buffers.
  std::cout << "an endless line for " << kSeconds << " s: " << sent << " bytes taken\n";
  EXPECT_LT(sent, std::uint64_t{2} << 20) << "the daemon read as fast as the client could send";
  Conn admin;
  ASSERT_TRUE(admin.connect(d.port()));
  ASSERT_EQ(admin.command(std::string("AUTH ") + kToken), "OK authenticated");
  EXPECT_GE(u64(admin.status()["clients"], "reads_paced"), 1u);
  EXPECT_EQ(d.terminate(), 0);
}

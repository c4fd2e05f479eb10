// Fault tests of usv_fusiond's input side and process: a device removed and returned mid-run
// (it reconnects; nothing is lost beyond the gap), a device missing at start, garbage and
// oversized lines, NMEA over TCP with a reconnect, a log source, a clean shutdown on every signal
// that asks a process to end (SIGTERM, SIGINT, SIGHUP, SIGQUIT) with the
// record flushed and complete, real-time scheduling refused (the EPERM fallback), and the
// refusal to listen on a non-loopback address without a token, a terminal that another program
// holds (refused, its data left alone) and a device path that comes back naming another device.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <netinet/in.h>
#include <sys/file.h>
#include <sys/socket.h>
#include <unistd.h>

#include <sys/stat.h>

#include <map>
#include <random>
#include <thread>

#include "daemon/harness.hpp"
#include "daemon/sentences.hpp"
#include "usv_fusion/replay/log.hpp"

using namespace daemon_test;

TEST(DaemonFaults, DeviceReplugReconnectsAndLosesNothingBeyondTheGap) {
  if (!have_programs()) GTEST_SKIP();
  Scratch dir("replug");
  PtySensor gps(dir / "gps");
  Daemon d(dir, {"--gps", (dir / "gps").string(), "--autostart", "--reconnect-max", "0.2"});
  ASSERT_TRUE(d.ready()) << d.process().err();
  ASSERT_TRUE(eventually([&] { return device(status_of(d), "gps")["connected"] == true; }, 10));

  int sent = 0;
  auto burst = [&](int n) {
    for (int i = 0; i < n; ++i, ++sent) {
      gps.line(gga(sent));
      sleep_s(0.005);
    }
    ASSERT_TRUE(gps.drained());
  };
  burst(50);
  gps.unplug();
  ASSERT_TRUE(eventually([&] { return device(status_of(d), "gps")["connected"] == false; }, 10));
  sleep_s(0.3);
  gps.plug();
  burst(50);
  ASSERT_TRUE(eventually([&] { return u64(device(status_of(d), "gps"), "lines") == 100; }, 10));
  auto g = device(status_of(d), "gps");
  EXPECT_EQ(u64(g, "lines"), 100u) << g.dump();
  EXPECT_EQ(u64(g, "forwarded"), 100u);
  EXPECT_EQ(u64(g, "reconnects"), 1u);
  EXPECT_EQ(u64(g, "disconnects"), 1u);
  EXPECT_EQ(g["framing_errors"]["partial_at_disconnect"].get<int>(), 0);
  EXPECT_GE(g["last_gap_s"].get<double>(), 0.3);
  EXPECT_LT(g["last_gap_s"].get<double>(), 5.0);

  // Unplugged in the middle of a sentence: the partial line is counted, the next one is intact.
  gps.write("$GPGGA,100000.00,5048.0000");
  ASSERT_TRUE(gps.drained());
  gps.unplug();
  ASSERT_TRUE(eventually([&] { return device(status_of(d), "gps")["connected"] == false; }, 10));
  gps.plug();
  burst(10);
  ASSERT_TRUE(eventually([&] { return u64(device(status_of(d), "gps"), "lines") == 110; }, 10));
  const auto st = status_of(d);
  g = device(st, "gps");
  EXPECT_EQ(u64(g, "reconnects"), 2u);
  EXPECT_EQ(g["framing_errors"]["partial_at_disconnect"].get<int>(), 1);
  EXPECT_EQ(st["fusion"]["decoder"]["accepted"]["GGA"].get<int>(), 110);
  EXPECT_EQ(st["fusion"]["decoder"]["rejected_total"].get<int>(), 0);
  EXPECT_EQ(d.terminate(), 0) << d.process().err();
}

TEST(DaemonFaults, DeviceMissingAtStartIsOpenedWhenItAppears) {
  if (!have_programs()) GTEST_SKIP();
  Scratch dir("missing");
  Daemon d(dir, {"--imu", (dir / "imu").string(), "--autostart", "--reconnect-max", "0.1"});
  ASSERT_TRUE(d.ready()) << d.process().err();
  ASSERT_TRUE(eventually([&] { return u64(device(status_of(d), "imu"), "open_failures") >= 2; }, 10));
  auto i = device(status_of(d), "imu");
  EXPECT_FALSE(i["connected"].get<bool>());
  EXPECT_NE(i["last_error"].get<std::string>().find("No such file"), std::string::npos) << i.dump();
  PtySensor imu(dir / "imu");
  ASSERT_TRUE(eventually([&] { return device(status_of(d), "imu")["connected"] == true; }, 10));
  imu.line(hdt(1));
  ASSERT_TRUE(eventually([&] { return u64(device(status_of(d), "imu"), "lines") == 1; }, 10));
  i = device(status_of(d), "imu");
  EXPECT_EQ(u64(i, "opens"), 1u);
  EXPECT_EQ(u64(i, "reconnects"), 0u);
  EXPECT_EQ(d.terminate(), 0);
}

TEST(DaemonFaults, GarbageAndOversizedLinesAreCountedAndGoodLinesSurvive) {
  if (!have_programs()) GTEST_SKIP();
  Scratch dir("garbage");
  PtySensor compass(dir / "compass");
  Daemon d(dir, {"--compass", (dir / "compass").string(), "--autostart"});
  ASSERT_TRUE(d.ready()) << d.process().err();
  ASSERT_TRUE(eventually([&] { return device(status_of(d), "compass")["connected"] == true; }, 10));

  int good = 0;
  for (int i = 0; i < 10; ++i, ++good) compass.line(hdt(good));
  for (int i = 0; i < 5; ++i) compass.write("garbage between sentences\r\n");                 // framing
  for (int i = 0; i < 3; ++i) compass.line("$HEHDT," + std::string(300, '1') + ",T*00");   // too_long
  for (int i = 0; i < 2; ++i) compass.line("$HEHDT,12\x01" "5.0,T*00");                    // non_printable
  compass.write("$HEHDT,12");                                                              // cut off by the next '$'
  compass.line(hdt(good++));
  std::string bad = hdt(0);
  bad[bad.size() - 1] = bad[bad.size() - 1] == '0' ? '1' : '0';
  for (int i = 0; i < 4; ++i) compass.line(bad);                                            // checksum
  for (int i = 0; i < 10; ++i, ++good) compass.line(hdt(good));
  ASSERT_TRUE(compass.drained());
  ASSERT_TRUE(eventually([&] { return u64(device(status_of(d), "compass"), "lines") == 25; }, 10));
  auto st = status_of(d);
  auto c = device(st, "compass");
  EXPECT_EQ(u64(c, "lines"), 25u) << c.dump();
  EXPECT_EQ(c["framing_errors"]["framing"].get<int>(), 5);
  EXPECT_EQ(c["framing_errors"]["too_long"].get<int>(), 3);
  EXPECT_EQ(c["framing_errors"]["non_printable"].get<int>(), 2);
  EXPECT_EQ(c["framing_errors"]["cut_off"].get<int>(), 1);
  EXPECT_EQ(st["fusion"]["decoder"]["accepted"]["HDT"].get<int>(), good);
  EXPECT_EQ(st["fusion"]["decoder"]["rejected"]["checksum"].get<int>(), 4);
  EXPECT_EQ(st["fusion"]["decoder"]["accepted_total"].get<int>() + st["fusion"]["decoder"]["rejected_total"].get<int>(), 25);
  EXPECT_EQ(st["fusion"]["engine"]["samples"].get<int>(), good) << "every decoded heading reached the engine";

  // 256 KiB of random bytes (any value), then good lines: all of them are still decoded.
  std::mt19937 rng(9);
  std::string noise(std::size_t{256} * 1024, '\0');
  for (auto& ch : noise) ch = static_cast<char>(rng() & 0xFF);
  compass.write(noise);
  const int before = good;
  for (int i = 0; i < 10; ++i, ++good) compass.line(hdt(good));
  ASSERT_TRUE(compass.drained());
  ASSERT_TRUE(eventually([&] {
    return status_of(d)["fusion"]["decoder"]["accepted"]["HDT"].get<int>() >= before + 10;
  }, 10));
  st = status_of(d);
  EXPECT_EQ(st["fusion"]["decoder"]["accepted"]["HDT"].get<int>(), before + 10);
  c = device(st, "compass");
  EXPECT_GE(u64(c, "bytes"), noise.size()) << "every byte read is counted";
  EXPECT_EQ(st["fusion"]["decoder"]["accepted_total"].get<std::uint64_t>() + st["fusion"]["decoder"]["rejected_total"].get<std::uint64_t>(),
            u64(c, "lines"))
      << "every framed line was decoded or rejected with a reason";
  EXPECT_TRUE(d.process().running());
  EXPECT_EQ(d.terminate(), 0);
}

TEST(DaemonFaults, TcpSourceReconnectsAfterThePeerCloses) {
  if (!have_programs()) GTEST_SKIP();
  Scratch dir("tcp");
  const int ls = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::bind(ls, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  ASSERT_EQ(::listen(ls, 4), 0);
  socklen_t len = sizeof a;
  ::getsockname(ls, reinterpret_cast<sockaddr*>(&a), &len);
  const int port = ntohs(a.sin_port);

  Daemon d(dir, {"--gps", "tcp:127.0.0.1:" + std::to_string(port), "--autostart", "--reconnect-max", "0.2"});
  ASSERT_TRUE(d.ready()) << d.process().err();
  int sent = 0;
  for (int round = 0; round < 2; ++round) {
    pollfd p{ls, POLLIN, 0};
    ASSERT_EQ(::poll(&p, 1, 10000), 1) << "the daemon did not connect";
    const int c = ::accept(ls, nullptr, nullptr);
    ASSERT_GE(c, 0);
    std::string block;
    for (int i = 0; i < 30; ++i, ++sent) block += gga(sent) + "\r\n";
    ASSERT_EQ(::send(c, block.data(), block.size(), MSG_NOSIGNAL), static_cast<ssize_t>(block.size()));
    ASSERT_TRUE(eventually([&] { return u64(device(status_of(d), "gps"), "lines") == static_cast<std::uint64_t>(sent); }, 10));
    ::close(c);
  }
  const auto g = device(status_of(d), "gps");
  EXPECT_EQ(u64(g, "lines"), 60u);
  EXPECT_EQ(u64(g, "reconnects"), 1u);
  EXPECT_EQ(g["kind"], "tcp");
  ::close(ls);
  EXPECT_EQ(d.terminate(), 0);
}

TEST(DaemonFaults, LogSourcePlaysEveryLineOfItsSensorFromStart) {
  if (!have_programs()) GTEST_SKIP();
  Scratch dir("logsrc");
  const auto recs = scenario_records(20.0);
  write_log((dir / "in.log").string(), recs);
  std::map<std::string, std::uint64_t> per_role;
  for (const auto& r : recs) ++per_role[r.source];
  const std::string src = "log:" + (dir / "in.log").string() + "@20x";
  Daemon d(dir, {"--gps", src, "--compass", src, "--imu", src});
  ASSERT_TRUE(d.ready()) << d.process().err();
  Conn c;
  ASSERT_TRUE(c.connect(d.port()));
  sleep_s(0.5);
  EXPECT_EQ(u64(device(c.status(), "imu"), "lines"), 0u) << "a log plays from START";
  EXPECT_EQ(c.command("START"), "OK started");
  ASSERT_TRUE(eventually([&] {
    const auto st = c.status();
    return device(st, "gps")["finished"] == true && device(st, "compass")["finished"] == true &&
           device(st, "imu")["finished"] == true;
  }, 20));
  // The fusion task decodes what the readers forwarded and may trail them (it did by 553 lines in
  // an -O0 coverage build on a loaded machine): wait for it, then every line must be there.
  const bool drained = eventually([&] {
    return c.status()["fusion"]["decoder"]["accepted_total"].get<std::size_t>() >= recs.size();
  }, 20);
  const auto st = c.status();
  for (const char* role : {"gps", "compass", "imu"}) {
    EXPECT_EQ(u64(device(st, role), "lines"), per_role[role]) << role;
    EXPECT_EQ(u64(device(st, role), "forwarded"), per_role[role]) << role;
  }
  EXPECT_TRUE(drained) << "the fusion task did not decode every forwarded line in 20 s";
  EXPECT_TRUE(st["fusion"]["initialised"].get<bool>());
  EXPECT_EQ(st["fusion"]["decoder"]["accepted_total"].get<std::size_t>(), recs.size());
  EXPECT_EQ(d.terminate(), 0);
}

TEST(DaemonFaults, EveryShutdownSignalFlushesACompleteRecord) {
  if (!have_programs()) GTEST_SKIP();
  for (int sig : {SIGTERM, SIGINT, SIGHUP, SIGQUIT}) {
    Scratch dir("sig" + std::to_string(sig));
    write_log((dir / "in.log").string(), scenario_records(120.0));
    const std::string src = "log:" + (dir / "in.log").string() + "@40x";
    Daemon d(dir, {"--gps", src, "--compass", src, "--imu", src, "--autostart", "--record", (dir / "rec.log").string()});
    ASSERT_TRUE(d.ready()) << d.process().err();
    ASSERT_TRUE(eventually([&] { return u64(device(status_of(d), "imu"), "lines") > 1000; }, 20));
    d.process().signal(sig);  // mid-stream
    ASSERT_EQ(d.process().wait(20), 0) << "signal " << sig << ": " << d.process().err();
    const std::string rec = slurp(dir / "rec.log");
    ASSERT_FALSE(rec.empty());
    EXPECT_EQ(rec.back(), '\n') << "the record ends with a complete line";
    std::istringstream in(rec);
    usv_fusion::LogReader reader(in);
    usv_fusion::LogLine line;
    std::uint64_t n = 0;
    while (reader.next(line)) {
      ASSERT_TRUE(line.ok() && line.t) << "line " << line.line_no;
      ++n;
    }
    EXPECT_NE(rec.find("# end of record: " + std::to_string(n) + " sentences"), std::string::npos);
    const std::string err = d.process().err();
    EXPECT_NE(err.find("recorded " + std::to_string(n) + " sentences"), std::string::npos) << err;
    EXPECT_NE(err.find("0 record overflows, 0 write errors"), std::string::npos) << err;
    EXPECT_GT(n, 1000u);
  }
}

TEST(DaemonFaults, RealtimeRefusedFallsBackToNormalSchedulingWithAWarning) {
  if (!have_programs()) GTEST_SKIP();
  if (!fs::exists("/usr/bin/setpriv") || !fs::exists("/usr/bin/prlimit")) GTEST_SKIP() << "needs setpriv and prlimit (util-linux)";
  Scratch dir("nort");
  write_log((dir / "in.log").string(), scenario_records(10.0));
  const std::string src = "log:" + (dir / "in.log").string() + "@5x";
  // Without CAP_SYS_NICE and CAP_IPC_LOCK, and with RLIMIT_RTPRIO = RLIMIT_MEMLOCK = 0, the kernel
  // refuses SCHED_FIFO and mlockall (EPERM / ENOMEM), root or not. (Only root can drop the
  // capabilities; anyone else has none to drop.)
  std::vector<std::string> prefix = {"/usr/bin/prlimit", "--rtprio=0", "--memlock=0"};
  if (::geteuid() == 0)
    for (const char* a : {"/usr/bin/setpriv", "--bounding-set=-sys_nice,-ipc_lock", "--inh-caps=-sys_nice,-ipc_lock"})
      prefix.emplace_back(a);
  Daemon d(dir, {"--gps", src, "--compass", src, "--imu", src, "--autostart"}, prefix);
  ASSERT_TRUE(d.ready()) << d.process().err();
  ASSERT_TRUE(eventually([&] { return u64(device(status_of(d), "imu"), "lines") > 50; }, 20)) << "it still works";
  const auto st = status_of(d);
  for (const auto& t : st["tasks"]) EXPECT_EQ(t["policy"], "SCHED_OTHER") << t.dump();
  const std::string err = d.process().err();
  EXPECT_NE(err.find("warning: SCHED_FIFO refused"), std::string::npos) << err;
#if defined(__SANITIZE_ADDRESS__)
  // AddressSanitizer intercepts mlockall and returns 0 without locking anything, so under
  // scripts/sanitize.sh the daemon cannot see the refusal; the release suite checks it.
#else
  EXPECT_FALSE(st["memory_locked"].get<bool>());
  EXPECT_NE(err.find("warning: memory not locked"), std::string::npos) << err;
#endif
  EXPECT_EQ(d.terminate(), 0);
}

TEST(DaemonFaults, RealtimeGrantedWhenPermitted) {
  if (!have_programs()) GTEST_SKIP();
  // Can this process get SCHED_FIFO at all? (A container may refuse it even to root.)
  bool permitted = false;
  std::thread probe([&] {
    sched_param p{};
    p.sched_priority = 1;
    permitted = pthread_setschedparam(pthread_self(), SCHED_FIFO, &p) == 0;
  });
  probe.join();
  if (!permitted) GTEST_SKIP() << "SCHED_FIFO is not permitted here";
  Scratch dir("rt");
  PtySensor gps(dir / "gps");
  Daemon d(dir, {"--gps", (dir / "gps").string(), "--rt-priority", "20"});
  ASSERT_TRUE(d.ready()) << d.process().err();
  const auto st = status_of(d);
  ASSERT_EQ(st["tasks"].size(), 5u);
  const char* names[] = {"command", "acquisition", "fusion", "output", "status"};
  for (int i = 0; i < 5; ++i) {
    const auto& t = st["tasks"][static_cast<std::size_t>(i)];
    EXPECT_EQ(t["name"], names[i]);
    EXPECT_EQ(t["pl"].get<int>(), 4 - i);
    EXPECT_EQ(t["policy"], "SCHED_FIFO");
    EXPECT_EQ(t["sched_priority"].get<int>(), 20 + 4 - i) << "PL n runs at base + n";
  }
  EXPECT_EQ(d.process().err().find("warning: SCHED_FIFO"), std::string::npos);
  EXPECT_EQ(d.terminate(), 0);
}

TEST(DaemonFaults, NonLoopbackListenNeedsATokenOrInsecure) {
  if (!have_programs()) GTEST_SKIP();
  Scratch dir("listen");
  PtySensor gps(dir / "gps");
  {
    Daemon d(dir, {"--gps", (dir / "gps").string(), "--listen", "0.0.0.0:0"}, {}, "refused");
    EXPECT_EQ(d.process().wait(20), 2);
    EXPECT_NE(d.process().err().find("refusing to listen on 0.0.0.0:0"), std::string::npos) << d.process().err();
  }
  {
    Daemon d(dir, {"--gps", (dir / "gps").string(), "--listen", "0.0.0.0:0", "--insecure"}, {}, "insecure");
    ASSERT_TRUE(d.ready()) << d.process().err();
    EXPECT_NE(d.process().err().find("without a token (--insecure)"), std::string::npos);
    EXPECT_EQ(d.terminate(), 0);
  }
  {
    std::ofstream(dir / "token") << "a-long-enough-token-123\n";
    ::chmod((dir / "token").c_str(), 0600);
    Daemon d(dir, {"--gps", (dir / "gps").string(), "--listen", "0.0.0.0:0", "--token-file", (dir / "token").string()}, {},
             "token");
    ASSERT_TRUE(d.ready()) << d.process().err();
    Conn c;
    ASSERT_TRUE(c.connect(d.port()));
    EXPECT_EQ(c.command("STATUS"), "ERR auth");
    EXPECT_EQ(c.command("AUTH a-long-enough-token-123"), "OK authenticated");
    EXPECT_EQ(d.terminate(), 0);
  }
}

TEST(DaemonFaults, BadArgumentsAreClearErrors) {
  if (!have_programs()) GTEST_SKIP();
  Scratch dir("args");
  struct Case {
    std::vector<std::string> args;
    const char* message;
  };
  const std::vector<Case> cases = {
      {{"--gps", "/dev/ttyS0@12345"}, "unsupported baud rate"},
      {{"--gps", "tcp:nohost"}, "tcp:HOST:PORT"},
      {{"--gps", "log:/nonexistent/file.log"}, "cannot read the log"},
      {{"--listen", "127.0.0.1:0"}, "give at least one of"},
      {{"--gps", "/dev/null", "--listen", "127.0.0.1:99999"}, "--listen"},
      {{"--gps", "/dev/null", "--token-file", "/nonexistent/token"}, "cannot read the token file"},
      {{"--gps", "/dev/null", "--config", "/nonexistent/usv.yaml"}, "config"},
  };
  int k = 0;
  for (const auto& c : cases) {
    Daemon d(dir, c.args, {}, "bad" + std::to_string(k++));
    EXPECT_EQ(d.process().wait(20), 2) << c.message;
    EXPECT_NE(d.process().err().find(c.message), std::string::npos) << d.process().err();
  }
}

TEST(DaemonFaults, StatusScreenOnlyOnATerminal) {
  if (!have_programs()) GTEST_SKIP();
  Scratch dir("screen");
  PtySensor gps(dir / "gps");
  {
    Daemon d(dir, {"--gps", (dir / "gps").string()}, {}, "auto", /*status_off=*/false);  // stdout is a file
    ASSERT_TRUE(d.ready()) << d.process().err();
    sleep_s(1.2);
    EXPECT_EQ(d.terminate(), 0);
    EXPECT_EQ(d.process().out(), "") << "the status screen must stay silent when stdout is not a terminal";
  }
  {
    Daemon d(dir, {"--gps", (dir / "gps").string(), "--status", "on"}, {}, "on", false);
    ASSERT_TRUE(d.ready()) << d.process().err();
    sleep_s(1.2);
    EXPECT_EQ(d.terminate(), 0);
    const std::string out = d.process().out();
    EXPECT_NE(out.find("usv_fusiond"), std::string::npos);
    EXPECT_NE(out.find("STOPPED (send START)"), std::string::npos);
    EXPECT_NE(out.find("acquisition"), std::string::npos) << "the task table";
    EXPECT_NE(out.find("\x1b[?1049l"), std::string::npos) << "the terminal is restored at exit";
  }
}

TEST(DaemonFaults, EmulatorExitsOnSigtermWhenNothingReadsItsPorts) {
  if (!fs::exists(emulator_exe())) GTEST_SKIP();
  Scratch dir("emustop");
  // No daemon: the IMU's pty fills, and a sentence is left partly written.
  Process emu;
  ASSERT_TRUE(emu.start({emulator_exe().string(), "--pty", "--imu", (dir / "imu").string(), "--rate-scale", "20",
                         "--duration", "0", "--stats", (dir / "emu.json").string()},
                        dir / "emu.out", dir / "emu.err"));
  ASSERT_TRUE(eventually([&] { return fs::exists(dir / "imu"); }, 10)) << emu.err();
  sleep_s(3.0);  // at 20x the IMU's rate the pty's buffers fill in well under that
  const double t0 = mono_s();
  emu.signal(SIGTERM);
  EXPECT_NE(emu.wait(10.0), -1) << "still running 10 s after SIGTERM";
  EXPECT_LT(mono_s() - t0, 5.0);
}

TEST(DaemonFaults, ATerminalThatAnotherProgramHoldsIsNotTakenAsASensor) {
  if (!have_programs()) GTEST_SKIP();
  Scratch dir("locked");
  PtySensor gps(dir / "gps");
  // The link now names a terminal that another program has open and locked, as gpsd or a
  // terminal program does.
  const int owner = ::open(gps.link().c_str(), O_RDWR | O_NOCTTY | O_CLOEXEC);
  ASSERT_GE(owner, 0);
  ASSERT_EQ(::flock(owner, LOCK_EX | LOCK_NB), 0);
  int waiting = 0;
  for (int i = 0; i < 5; ++i) {
    gps.line(gga(i));
    waiting += static_cast<int>(gga(i).size() + 2);
  }
  ASSERT_TRUE(eventually([&] { return gps.unread() == waiting; }, 5));
  Daemon d(dir, {"--gps", (dir / "gps").string(), "--autostart", "--reconnect-max", "0.2"});
  ASSERT_TRUE(d.ready()) << d.process().err();
  ASSERT_TRUE(eventually([&] { return u64(device(status_of(d), "gps"), "in_use_refusals") >= 2; }, 10));
  auto g = device(status_of(d), "gps");
  EXPECT_FALSE(g["connected"].get<bool>());
  EXPECT_EQ(u64(g, "lines"), 0u);
  EXPECT_EQ(u64(g, "bytes"), 0u);
  EXPECT_GE(u64(g, "open_failures"), u64(g, "in_use_refusals"));
  EXPECT_NE(g["last_error"].get<std::string>().find("in use by another program"), std::string::npos) << g.dump();
  EXPECT_EQ(gps.unread(), waiting) << "its data was left for its owner";
  // Once the owner lets go, the device is the daemon's, and nobody else's while it has it.
  ASSERT_EQ(::flock(owner, LOCK_UN), 0);
  ::close(owner);
  EXPECT_TRUE(eventually([&] { return u64(device(status_of(d), "gps"), "lines") == 5; }, 10));
  const int late = ::open(gps.link().c_str(), O_RDWR | O_NOCTTY | O_CLOEXEC);
  if (late < 0) {
    EXPECT_EQ(errno, EBUSY);  // TIOCEXCL: unprivileged programs cannot open it
  } else {
    EXPECT_NE(::flock(late, LOCK_EX | LOCK_NB), 0);  // root passes TIOCEXCL; the lock still says no
    ::close(late);
  }
  EXPECT_EQ(u64(device(status_of(d), "gps"), "device_changes"), 0u);
  EXPECT_EQ(d.terminate(), 0);
}

TEST(DaemonFaults, AReopenThatFindsAnotherDeviceAtThePathIsCounted) {
  if (!have_programs()) GTEST_SKIP();
  Scratch dir("changed");
  PtySensor gps(dir / "gps");
  PtySensor other(dir / "other");  // alive throughout, so the two terminals differ
  Daemon d(dir, {"--gps", (dir / "gps").string(), "--autostart", "--reconnect-max", "0.2"});
  ASSERT_TRUE(d.ready()) << d.process().err();
  ASSERT_TRUE(eventually([&] { return device(status_of(d), "gps")["connected"] == true; }, 10));
  gps.line(gga(0));
  ASSERT_TRUE(gps.drained());
  // Unplugged; the path then names the other terminal, as a udev link might after a replug.
  gps.unplug();
  ASSERT_TRUE(eventually([&] { return device(status_of(d), "gps")["connected"] == false; }, 10));
  const fs::path target = fs::read_symlink(other.link());
  ASSERT_EQ(::symlink(target.c_str(), (dir / "gps").c_str()), 0);
  ASSERT_TRUE(eventually([&] { return device(status_of(d), "gps")["connected"] == true; }, 10));
  other.line(gga(1));
  ASSERT_TRUE(eventually([&] { return u64(device(status_of(d), "gps"), "lines") == 2; }, 10));
  auto g = device(status_of(d), "gps");
  EXPECT_EQ(u64(g, "device_changes"), 1u) << g.dump();
  EXPECT_EQ(u64(g, "reconnects"), 1u);
  EXPECT_EQ(u64(g, "in_use_refusals"), 0u);
  EXPECT_EQ(d.terminate(), 0);
}

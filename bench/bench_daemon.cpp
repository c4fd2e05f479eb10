// usv_fusiond end to end, on this machine: latency from a sentence's last byte written to a
// pseudo-terminal to the fused JSON line it triggers arriving at a control client, and the
// daemon's CPU use, at the nominal sensor rates (GPS 1 Hz GGA + RMC, compass 10 Hz, IMU 50 Hz).
//
//   build-dev/bench/bench_daemon --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
//
// Each run starts usv_fusiond on three pseudo-terminals, plays 20 s of scenario 1 at those rates
// and streams every fused state to one client. The daemon emits the state of grid time t_k when
// the first sentence stamped after t_k arrives (Replay's rule); the writes are placed 5 ms or more
// away from the grid, so the triggering sentence is known: the first one written after t_k.
// Latency = client receive time - that write's completion time (both CLOCK_MONOTONIC).
// CPU = the daemon's threads' time on CPU (/proc/PID/task/*/schedstat) / wall time.
// Also from the receive stamp: when the daemon records what it received (--record), the latency
// from the triggering sentence's receive time to the client (int_*) separates the daemon from
// the kernel's tty layer. BM_PtyBaseline measures the kernel's part alone: the same writes to a
// pseudo-terminal, read by a SCHED_FIFO thread. Arguments: rate = the daemon's output rate
// (--rate), cpu = the CPU its tasks run on (--cpu; -1: not pinned), record = with --record.
#include <benchmark/benchmark.h>

#include <arpa/inet.h>
#include <dirent.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <pthread.h>
#include <signal.h>  // NOLINT(modernize-deprecated-headers): sigaction and sigset_t are POSIX, not <csignal>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <unordered_map>
#include <vector>

#include "usv_fusion/sim/scenarios.hpp"
#include "usv_fusion/sim/simulator.hpp"

namespace {

namespace fs = std::filesystem;

std::int64_t mono_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

void sleep_until(std::int64_t ns) {
  timespec ts{static_cast<time_t>(ns / 1000000000LL), static_cast<long>(ns % 1000000000LL)};
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

fs::path daemon_path() { return fs::canonical("/proc/self/exe").parent_path().parent_path() / "src" / "daemon" / "usv_fusiond"; }

struct Pty {
  int master = -1, slave = -1;
  std::string link;
  void open(const std::string& path) {
    master = posix_openpt(O_RDWR | O_NOCTTY | O_CLOEXEC);
    grantpt(master);
    unlockpt(master);
    const std::string name = ptsname(master);
    slave = ::open(name.c_str(), O_RDWR | O_NOCTTY | O_CLOEXEC);
    termios t{};
    tcgetattr(slave, &t);
    cfmakeraw(&t);
    tcsetattr(slave, TCSANOW, &t);
    link = path;
    ::unlink(path.c_str());
    [[maybe_unused]] int rc = ::symlink(name.c_str(), path.c_str());
  }
  ~Pty() {
    if (slave >= 0) ::close(slave);
    if (master >= 0) ::close(master);
    if (!link.empty()) ::unlink(link.c_str());
  }
};

std::uint64_t cpu_ns(pid_t pid) {
  std::uint64_t total = 0;
  const std::string dir = "/proc/" + std::to_string(pid) + "/task";
  for (const auto& e : fs::directory_iterator(dir)) {
    std::ifstream in(e.path() / "schedstat");
    std::uint64_t run = 0;
    if (in >> run) total += run;
  }
  return total;
}

bool try_fifo(int prio) {
  sched_param p{};
  p.sched_priority = prio;
  return pthread_setschedparam(pthread_self(), SCHED_FIFO, &p) == 0;
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const double idx = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(idx));
  const auto hi = std::min(v.size() - 1, lo + 1);
  return v[lo] + (idx - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

void BM_DaemonLatencyAndCpu(benchmark::State& state) {
  const int rate = static_cast<int>(state.range(0));
  const int cpu = static_cast<int>(state.range(1));
  const bool record = state.range(2) != 0;
  const double seconds = 20.0, warmup = 3.0;
  const fs::path exe = daemon_path();
  if (!fs::exists(exe)) {
    state.SkipWithError("usv_fusiond not built");
    return;
  }
  // Sentences of scenario 1, per sensor, in order.
  std::vector<std::string> gps, compass, imu;
  {
    usv_fusion::sim::SimConfig cfg;
    cfg.truth_lat_lon = false;
    usv_fusion::sim::Simulator sim(usv_fusion::sim::scenario1(), cfg, 5);
    sim.run([](const usv_fusion::sim::TruthSample&) {}, [&](double t, const char* src, std::string_view s) {
      if (t > seconds + 5) return;
      std::string l = std::string(s) + "\r\n";
      if (!std::strcmp(src, "gps")) gps.push_back(l);
      else if (!std::strcmp(src, "compass")) compass.push_back(l);
      else imu.push_back(l);
    });
  }
  const fs::path dir = fs::temp_directory_path() / ("bench_daemon_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  bool writer_rt = false, reader_rt = false;
  std::vector<double> lat_us, int_us;
  double cpu_pct = NAN;
  std::uint64_t lines = 0, sentences = 0;

  for (auto _ : state) {
    Pty pg, pc, pi;
    pg.open((dir / "gps").string());
    pc.open((dir / "compass").string());
    pi.open((dir / "imu").string());
    const fs::path port_file = dir / "port";
    fs::remove(port_file);
    std::vector<std::string> argv = {exe.string(), "--gps", (dir / "gps").string(), "--compass", (dir / "compass").string(),
                                     "--imu", (dir / "imu").string(), "--listen", "127.0.0.1:0", "--port-file",
                                     port_file.string(), "--status", "off", "--autostart", "--rate", std::to_string(rate)};
    if (record) {
      argv.emplace_back("--record");
      argv.push_back((dir / "rec.log").string());
    }
    if (cpu >= 0) {
      argv.emplace_back("--cpu");
      argv.push_back(std::to_string(cpu));
    }
    std::vector<char*> args;
    args.reserve(argv.size() + 1);
    for (auto& a : argv) args.push_back(a.data());
    args.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 2, (dir / "daemon.err").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    pid_t pid = -1;
    posix_spawn(&pid, args[0], &fa, nullptr, args.data(), environ);
    posix_spawn_file_actions_destroy(&fa);
    for (int i = 0; i < 200 && !fs::exists(port_file); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    int port = 0;
    std::ifstream(port_file) >> port;
    const int sock = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<std::uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (port == 0 || ::connect(sock, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
      state.SkipWithError("cannot reach usv_fusiond");
      ::kill(pid, SIGKILL);
      ::waitpid(pid, nullptr, 0);
      break;
    }
    const int one = 1;
    ::setsockopt(sock, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
    [[maybe_unused]] ssize_t w0 = ::send(sock, "STREAM json\n", 12, 0);

    // Reader: (receive time, grid time) of every stream line.
    std::vector<std::pair<std::int64_t, double>> received;
    std::atomic<bool> done{false};
    std::thread reader([&] {
      reader_rt = try_fifo(20);
      std::string buf;
      char chunk[8192];
      while (!done.load()) {
        pollfd p{sock, POLLIN, 0};
        if (::poll(&p, 1, 100) <= 0) continue;
        const ssize_t n = ::recv(sock, chunk, sizeof chunk, 0);
        const std::int64_t t = mono_ns();
        if (n <= 0) break;
        buf.append(chunk, static_cast<std::size_t>(n));
        for (auto e = buf.find('\n'); e != std::string::npos; e = buf.find('\n')) {
          const std::string l = buf.substr(0, e);
          buf.erase(0, e + 1);
          const auto k = l.find("{\"t\":");
          if (k == 0) received.emplace_back(t, std::stod(l.substr(5)));
        }
      }
    });

    // Writer: nominal rates, phases 5 ms (IMU), 12 ms (compass), 37 ms (GPS) after each 100 ms.
    std::vector<std::int64_t> written;  // completion times of every write, in order
    std::vector<const std::string*> written_text;
    written.reserve(static_cast<std::size_t>(seconds * 70));
    written_text.reserve(static_cast<std::size_t>(seconds * 70));
    std::thread writer([&] {
      writer_rt = try_fifo(21);
      const std::int64_t t0 = (mono_ns() / 1000000000LL + 1) * 1000000000LL;  // a whole second
      std::size_t gi = 0, ci = 0, ii = 0;
      for (int ms = 0; ms < static_cast<int>(seconds * 1000); ++ms) {
        const int m100 = ms % 100;
        const bool do_imu = ms % 20 == 5, do_compass = m100 == 12, do_gps = ms % 1000 == 37;
        if (!do_imu && !do_compass && !do_gps) continue;
        sleep_until(t0 + ms * 1000000LL);
        auto put = [&](const Pty& p, const std::string& s) {
          [[maybe_unused]] ssize_t n = ::write(p.master, s.data(), s.size());
          written.push_back(mono_ns());
          written_text.push_back(&s);
        };
        if (do_imu && ii < imu.size()) put(pi, imu[ii++]);
        if (do_compass && ci < compass.size()) put(pc, compass[ci++]);
        if (do_gps && gi + 1 < gps.size()) {
          put(pg, gps[gi++]);
          put(pg, gps[gi++]);
        }
      }
    });
    const std::int64_t cpu0_t = mono_ns() + static_cast<std::int64_t>(warmup * 1e9);
    std::this_thread::sleep_for(std::chrono::duration<double>(warmup));
    const std::uint64_t cpu0 = cpu_ns(pid);
    writer.join();
    const std::uint64_t cpu1 = cpu_ns(pid);
    const std::int64_t cpu1_t = mono_ns();
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    done.store(true);
    ::shutdown(sock, SHUT_RDWR);
    reader.join();
    ::close(sock);
    ::kill(pid, SIGTERM);
    ::waitpid(pid, nullptr, 0);

    cpu_pct = 100.0 * static_cast<double>(cpu1 - cpu0) / static_cast<double>(cpu1_t - cpu0_t);
    sentences = written.size();
    // The receive stamps, from the record (each IMU sentence is unique in the scenario).
    std::unordered_map<std::string, double> stamp;
    {
      std::ifstream in(dir / "rec.log");
      for (std::string l; std::getline(in, l);) {
        if (l.empty() || l[0] == '#') continue;
        const auto sp1 = l.find(' '), sp2 = l.find(' ', sp1 + 1);  // "<t> <source> <sentence>"
        stamp[l.substr(sp2 + 1) + "\r\n"] = std::stod(l.substr(0, sp1));
      }
    }
    lat_us.clear();
    int_us.clear();
    const std::int64_t skip_until = written.empty() ? 0 : written.front() + static_cast<std::int64_t>(warmup * 1e9);
    for (const auto& [rt, tk] : received) {
      const auto tk_ns = static_cast<std::int64_t>(std::llround(tk * 1e9));
      const auto it = std::upper_bound(written.begin(), written.end(), tk_ns);
      if (it == written.end() || *it < skip_until) continue;
      lat_us.push_back(static_cast<double>(rt - *it) * 1e-3);
      const auto st = stamp.find(*written_text[static_cast<std::size_t>(it - written.begin())]);
      if (st != stamp.end()) int_us.push_back(static_cast<double>(rt) * 1e-3 - st->second * 1e6);
    }
    lines = received.size();
    state.SetIterationTime(percentile(lat_us, 0.5) * 1e-6);
  }
  fs::remove_all(dir);
  state.counters["p50_us"] = percentile(lat_us, 0.5);
  state.counters["p90_us"] = percentile(lat_us, 0.9);
  state.counters["p99_us"] = percentile(lat_us, 0.99);
  state.counters["max_us"] = lat_us.empty() ? NAN : *std::max_element(lat_us.begin(), lat_us.end());
  state.counters["int_p50_us"] = percentile(int_us, 0.5);
  state.counters["int_p99_us"] = percentile(int_us, 0.99);
  state.counters["cpu_pct"] = cpu_pct;
  state.counters["samples"] = static_cast<double>(lat_us.size());
  state.counters["lines"] = static_cast<double>(lines);
  state.counters["sentences"] = static_cast<double>(sentences);
  state.counters["client_rt"] = reader_rt && writer_rt ? 1 : 0;
}

BENCHMARK(BM_DaemonLatencyAndCpu)
    ->ArgNames({"rate", "cpu", "record"})
    ->Args({10, -1, 0})
    ->Args({10, -1, 1})
    ->Args({50, -1, 1})
    ->Args({10, 1, 0})
    ->Args({10, 1, 1})
    ->Args({50, 1, 1})
    ->Iterations(1)
    ->UseManualTime()
    ->Unit(benchmark::kMicrosecond);

/// The kernel's share: a VNYMR every 20 ms written to a pseudo-terminal, read by a SCHED_FIFO thread.
void BM_PtyBaseline(benchmark::State& state) {
  std::vector<double> lat_us;
  for (auto _ : state) {
    const fs::path link = fs::temp_directory_path() / ("bench_pty_" + std::to_string(::getpid()));
    Pty p;
    p.open(link.string());
    const int fl = fcntl(p.slave, F_GETFL);
    fcntl(p.slave, F_SETFL, fl | O_NONBLOCK);
    std::vector<std::int64_t> w, r;
    w.reserve(2000);
    r.reserve(2000);
    std::atomic<bool> done{false};
    std::thread reader([&] {
      try_fifo(20);
      char b[4096];
      while (!done.load()) {
        pollfd pf{p.slave, POLLIN, 0};
        if (::poll(&pf, 1, 100) <= 0) continue;
        if (::read(p.slave, b, sizeof b) > 0) r.push_back(mono_ns());
      }
    });
    const std::string line =
        "$VNYMR,-161.362,+000.176,-000.054,-0.1851,+0.0564,+0.4392,-00.009,-00.002,-09.742,+0.000731,-0.000010,+0.003211*68\r\n";
    std::thread writer([&] {
      try_fifo(21);
      const std::int64_t t0 = mono_ns() + 10000000LL;
      for (int i = 0; i < 1000; ++i) {
        sleep_until(t0 + i * 20000000LL);
        [[maybe_unused]] ssize_t n = ::write(p.master, line.data(), line.size());
        w.push_back(mono_ns());
      }
    });
    writer.join();
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    done.store(true);
    reader.join();
    lat_us.clear();
    std::size_t j = 0;
    for (const auto x : w) {
      while (j < r.size() && r[j] < x) ++j;
      if (j < r.size()) lat_us.push_back(static_cast<double>(r[j] - x) * 1e-3);
    }
    state.SetIterationTime(percentile(lat_us, 0.5) * 1e-6);
  }
  state.counters["p50_us"] = percentile(lat_us, 0.5);
  state.counters["p99_us"] = percentile(lat_us, 0.99);
  state.counters["max_us"] = lat_us.empty() ? NAN : *std::max_element(lat_us.begin(), lat_us.end());
  state.counters["samples"] = static_cast<double>(lat_us.size());
}
BENCHMARK(BM_PtyBaseline)->Iterations(1)->UseManualTime()->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();

// sensor_emulator: plays a simulated scenario (sim::Simulator) or a timestamped log onto serial
// devices or pseudo-terminals in real time, each sensor on its own port at its own rate, as the
// GPS, compass and IMU would send them to the boat's computer.
//
//   sensor_emulator --pty --gps DIR/gps --compass DIR/compass --imu DIR/imu [--scenario 1|2 --seed N]
//   sensor_emulator --gps /dev/ttyUSB0@4800 --compass /dev/ttyUSB1@4800 --imu /dev/ttyUSB2@115200 --log run.log
//
// --pty creates a pseudo-terminal per sensor and makes each PATH a symlink to it (the daemon opens
// PATH). --replug-every S unplugs one sensor every S seconds, round robin (or --replug ROLE):
// it waits until the daemon has read everything written, closes the pty, removes the link, and
// after --replug-gap seconds links PATH to a new pty. Sentences due while a sensor is unplugged
// are not sent and are counted. --stats FILE receives the counts as JSON (every second and at
// the end): what was written, per sensor, so that a receiver's counters can be checked.
#include <CLI/CLI.hpp>

#include <fcntl.h>
#include <poll.h>
#include <signal.h>  // NOLINT(modernize-deprecated-headers): sigaction and sigset_t are POSIX, not <csignal>
#include <sys/ioctl.h>
#include <termios.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "usv_fusion/program/guarded_main.hpp"
#include "usv_fusion/replay/log.hpp"
#include "usv_fusion/sim/scenarios.hpp"
#include "usv_fusion/sim/simulator.hpp"

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop.store(true); }

std::int64_t mono_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

void sleep_until(std::int64_t ns) {
  timespec ts{static_cast<time_t>(ns / 1000000000LL), static_cast<long>(ns % 1000000000LL)};
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
    if (g_stop.load()) return;
  }
}

speed_t baud_constant(unsigned baud) {
  switch (baud) {
    case 4800: return B4800;
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 115200: return B115200;
    case 230400: return B230400;
    case 460800: return B460800;
    case 921600: return B921600;
    default: return 0;
  }
}

bool make_raw(int fd, unsigned baud) {
  termios t{};
  if (tcgetattr(fd, &t) != 0) return false;
  cfmakeraw(&t);
  t.c_cflag |= CLOCAL | CREAD;
  t.c_cflag &= ~(CSTOPB | PARENB | CRTSCTS);
  if (baud) {
    const speed_t s = baud_constant(baud);
    if (s) {
      cfsetispeed(&t, s);
      cfsetospeed(&t, s);
    }
  }
  return tcsetattr(fd, TCSANOW, &t) == 0;
}

/// One sensor's output port.
struct Port {
  std::string role;   // gps, compass, imu
  std::string path;   // device, or the symlink to the pty
  unsigned baud = 0;
  bool pty = false;
  int fd = -1;        // written to (pty master or the serial device)
  int slave = -1;     // pty: the emulator keeps the slave open (raw), so data waits for the reader
  std::string slave_name;
  // counts
  std::uint64_t sentences = 0, bytes = 0, dropped_full = 0, skipped_unplugged = 0, replugs = 0;
  // replug state
  enum class State { plugged, draining, unplugged } state = State::plugged;
  std::int64_t state_until_ns = 0;
  std::int64_t empty_since_ns = 0;

  bool open_port(std::string& err) {
    if (pty) {
      fd = posix_openpt(O_RDWR | O_NOCTTY | O_CLOEXEC);
      if (fd < 0 || grantpt(fd) != 0 || unlockpt(fd) != 0) return err = std::string("posix_openpt: ") + std::strerror(errno), false;
      const char* name = ptsname(fd);
      if (!name) return err = "ptsname failed", false;
      slave_name = name;
      slave = ::open(name, O_RDWR | O_NOCTTY | O_CLOEXEC);
      if (slave < 0 || !make_raw(slave, 0)) return err = "cannot open " + slave_name, false;
      // Point PATH at it atomically (a reader never sees a missing or half-made link).
      const std::string tmp = path + ".tmp-link";
      ::unlink(tmp.c_str());
      if (::symlink(slave_name.c_str(), tmp.c_str()) != 0 || ::rename(tmp.c_str(), path.c_str()) != 0)
        return err = "cannot link " + path + " -> " + slave_name + ": " + std::strerror(errno), false;
    } else {
      fd = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_CLOEXEC);
      if (fd < 0) return err = "cannot open " + path + ": " + std::strerror(errno), false;
      if (!make_raw(fd, baud)) return err = path + " is not a serial device", false;
    }
    const int fl = fcntl(fd, F_GETFL);
    fcntl(fd, F_SETFL, fl | O_NONBLOCK);
    return true;
  }

  void close_port() {
    if (fd >= 0) ::close(fd);
    if (slave >= 0) ::close(slave);
    fd = slave = -1;
  }

  /// Bytes written but not yet read by the daemon (pty only). FIONREAD alone misses bytes still
  /// in the pty's flip buffer; a poll() of the slave first makes the kernel move them in.
  int unread() const {
    if (slave < 0) return 0;
    pollfd p{slave, POLLIN, 0};
    ::poll(&p, 1, 0);
    int n = 0;
    if (ioctl(slave, FIONREAD, &n) != 0) return 0;
    return n;
  }

  /// Writes one sentence whole, or drops it (counted) if the port stays full for 200 ms; one
  /// already begun gets 2 s to finish (its reader may be gone for good), and none outlasts a stop.
  void write_sentence(const std::string& s) {
    std::size_t off = 0;
    const std::int64_t start = mono_ns();
    constexpr std::int64_t kGiveUpNs = 200000000LL, kGiveUpBegunNs = 2000000000LL;
    while (off < s.size()) {
      const ssize_t n = ::write(fd, s.data() + off, s.size() - off);
      if (n > 0) {
        off += static_cast<std::size_t>(n);
        continue;
      }
      if (n < 0 && errno != EAGAIN && errno != EINTR) break;
      const std::int64_t waited = mono_ns() - start;
      if (g_stop.load() || waited > (off == 0 ? kGiveUpNs : kGiveUpBegunNs)) break;
      pollfd p{fd, POLLOUT, 0};
      ::poll(&p, 1, 10);
    }
    if (off == s.size()) {
      ++sentences;
      bytes += s.size();
    } else {
      ++dropped_full;
    }
  }
};

struct Emulator {
  std::vector<Port> ports;
  double replug_every_s = 0.0, replug_gap_s = 1.0;
  std::string replug_role = "all";
  std::int64_t next_replug_ns = 0;
  std::size_t replug_next_port = 0;
  std::string stats_path;
  std::int64_t next_stats_ns = 0;
  std::int64_t started_ns = 0;
  std::uint64_t records = 0, unknown_source = 0;

  Port* port_for(std::string_view role) {
    for (auto& p : ports)
      if (p.role == role) return &p;
    return nullptr;
  }

  void write_stats(bool final) {
    if (stats_path.empty()) return;
    const std::string tmp = stats_path + ".tmp";
    {
      std::ofstream o(tmp);
      o << "{\"final\":" << (final ? "true" : "false") << ",\"elapsed_s\":" << static_cast<double>(mono_ns() - started_ns) * 1e-9
        << ",\"records\":" << records << ",\"unknown_source\":" << unknown_source << ",\"ports\":{";
      for (std::size_t i = 0; i < ports.size(); ++i) {
        const Port& p = ports[i];
        o << (i ? "," : "") << "\"" << p.role << "\":{\"path\":\"" << p.path << "\",\"sentences\":" << p.sentences
          << ",\"bytes\":" << p.bytes << ",\"dropped_full\":" << p.dropped_full << ",\"skipped_unplugged\":"
          << p.skipped_unplugged << ",\"replugs\":" << p.replugs << ",\"plugged\":"
          << (p.state == Port::State::plugged ? "true" : "false") << "}";
      }
      o << "}}\n";
    }
    std::rename(tmp.c_str(), stats_path.c_str());
  }

  /// Advances the replug state machines (called before every write and while idle).
  void service(std::int64_t now) {
    if (replug_every_s > 0 && now >= next_replug_ns) {
      next_replug_ns += static_cast<std::int64_t>(replug_every_s * 1e9);
      Port* p = nullptr;
      if (replug_role == "all") {
        p = &ports[replug_next_port++ % ports.size()];
      } else {
        p = port_for(replug_role);
      }
      if (p && p->pty && p->state == Port::State::plugged) {
        p->state = Port::State::draining;
        p->state_until_ns = now + 1000000000LL;  // wait at most 1 s for the reader to catch up
        p->empty_since_ns = 0;
      }
    }
    for (auto& p : ports) {
      if (p.state == Port::State::draining) {
        // Empty for 50 ms: FIONREAD does not yet count bytes still in the pty's flip buffer.
        if (p.unread() != 0) p.empty_since_ns = 0;
        else if (p.empty_since_ns == 0) p.empty_since_ns = now;
      }
      if (p.state == Port::State::draining &&
          ((p.empty_since_ns != 0 && now - p.empty_since_ns >= 50000000LL) || now >= p.state_until_ns)) {
        p.close_port();
        ::unlink(p.path.c_str());
        p.state = Port::State::unplugged;
        p.state_until_ns = now + static_cast<std::int64_t>(replug_gap_s * 1e9);
      } else if (p.state == Port::State::unplugged && now >= p.state_until_ns) {
        std::string err;
        if (p.open_port(err)) {
          p.state = Port::State::plugged;
          ++p.replugs;
        } else {
          std::cerr << "sensor_emulator: replug " << p.role << ": " << err << "\n";
          p.state_until_ns = now + 1000000000LL;
        }
      }
    }
    if (!stats_path.empty() && now >= next_stats_ns) {
      next_stats_ns = now + 1000000000LL;
      write_stats(false);
    }
  }

  /// Waits until the due time while servicing replugs, then writes (or skips) the sentence.
  void emit(std::int64_t due_ns, std::string_view role, std::string_view sentence) {
    ++records;
    for (;;) {
      const std::int64_t now = mono_ns();
      service(now);
      if (now >= due_ns || g_stop.load()) break;
      const std::int64_t step = std::min<std::int64_t>(due_ns, now + 50000000LL);
      sleep_until(step);
    }
    Port* p = port_for(role);
    if (!p) {
      ++unknown_source;
      return;
    }
    if (p->state != Port::State::plugged) {
      ++p->skipped_unplugged;
      return;
    }
    std::string line(sentence);
    line += "\r\n";
    p->write_sentence(line);
  }
};

}  // namespace

static int program_main(int argc, char** argv) {
  using namespace usv_fusion;
  CLI::App app{"Play a simulated scenario or a timestamped log onto serial ports or pseudo-terminals in real time"};
  std::string gps, compass, imu, log_path, stats;
  int scenario = 1;
  std::uint64_t seed = 1;
  double duration = 0.0, speed = 1.0, rate_scale = 1.0, start_delay = 0.0;
  bool pty = false, loop = false;
  Emulator em;
  app.add_option("--gps", gps, "GPS port: PATH[@BAUD]");
  app.add_option("--compass", compass, "compass port: PATH[@BAUD]");
  app.add_option("--imu", imu, "IMU port: PATH[@BAUD]");
  app.add_flag("--pty", pty, "create pseudo-terminals and make each PATH a symlink to one");
  app.add_option("--scenario", scenario, "the paper's scenario 1 or 2 (default 1)")->check(CLI::Range(1, 2));
  app.add_option("--seed", seed, "simulation seed");
  app.add_option("--rate-scale", rate_scale, "multiply every sensor rate (1/1/10/50 Hz) by this")->check(CLI::Range(0.1, 100.0));
  app.add_option("--log", log_path, "play this timestamped log instead of a simulation");
  app.add_option("--speed", speed, "play a log this many times faster than real time")->check(CLI::Range(0.01, 10000.0));
  app.add_option("--duration", duration, "stop after this many seconds (0: the whole scenario or log)");
  app.add_flag("--loop", loop, "start again (next seed, or the log again) at the end, until --duration");
  app.add_option("--start-delay", start_delay, "wait this long after the ports exist before sending");
  app.add_option("--replug-every", em.replug_every_s, "unplug and replug a sensor every S seconds (pty only)");
  app.add_option("--replug-gap", em.replug_gap_s, "how long a sensor stays unplugged [s]");
  app.add_option("--replug", em.replug_role, "which sensor to replug: gps, compass, imu or all (round robin)")
      ->check(CLI::IsMember({"gps", "compass", "imu", "all"}));
  app.add_option("--stats", stats, "write the counts (JSON) here, every second and at the end");
  CLI11_PARSE(app, argc, argv);

  const std::string specs[3] = {gps, compass, imu};
  const char* roles[3] = {sim::kSourceGps, sim::kSourceCompass, sim::kSourceImu};
  for (int i = 0; i < 3; ++i) {
    if (specs[i].empty()) continue;
    Port p;
    p.role = roles[i];
    p.pty = pty;
    p.path = specs[i];
    const auto at = p.path.rfind('@');
    if (at != std::string::npos && at + 1 < p.path.size() &&
        p.path.find_first_not_of("0123456789", at + 1) == std::string::npos) {
      p.baud = static_cast<unsigned>(std::stoul(p.path.substr(at + 1)));
      p.path = p.path.substr(0, at);
    }
    em.ports.push_back(p);
  }
  if (em.ports.empty()) {
    std::cerr << "sensor_emulator: give at least one of --gps, --compass, --imu\n";
    return 2;
  }
  if (em.replug_every_s > 0 && !pty) {
    std::cerr << "sensor_emulator: --replug-every needs --pty\n";
    return 2;
  }
  for (auto& p : em.ports) {
    std::string err;
    if (!p.open_port(err)) {
      std::cerr << "sensor_emulator: " << p.role << ": " << err << "\n";
      return 2;
    }
  }
  em.stats_path = stats;
  ::signal(SIGINT, on_signal);
  ::signal(SIGTERM, on_signal);
  ::signal(SIGPIPE, SIG_IGN);
  for (const auto& p : em.ports)
    std::cerr << "sensor_emulator: " << p.role << " on " << p.path << (p.pty ? " -> " + p.slave_name : "") << "\n";

  em.started_ns = mono_ns() + static_cast<std::int64_t>(start_delay * 1e9);
  em.next_replug_ns = em.started_ns + static_cast<std::int64_t>(em.replug_every_s * 1e9);
  sleep_until(em.started_ns);
  const std::int64_t end_ns = duration > 0 ? em.started_ns + static_cast<std::int64_t>(duration * 1e9) : INT64_MAX;
  std::int64_t base_ns = em.started_ns;  // wall time of the current run's t = 0

  for (std::uint64_t run = 0; !g_stop.load(); ++run) {
    std::int64_t run_end_ns = base_ns;
    if (!log_path.empty()) {
      std::ifstream in(log_path, std::ios::binary);
      if (!in) {
        std::cerr << "sensor_emulator: cannot read " << log_path << "\n";
        return 2;
      }
      LogReader reader(in);
      LogLine line;
      bool have_t0 = false;
      double t0 = 0.0;
      while (!g_stop.load() && reader.next(line)) {
        if (!line.ok() || !line.t) continue;
        if (!have_t0) {
          t0 = *line.t;
          have_t0 = true;
        }
        const std::int64_t due = base_ns + static_cast<std::int64_t>((*line.t - t0) / speed * 1e9);
        if (due >= end_ns) break;
        em.emit(due, line.source, line.sentence);
        run_end_ns = std::max(run_end_ns, due);
      }
    } else {
      sim::SimConfig cfg;
      cfg.truth_lat_lon = false;
      cfg.gps.rate_hz *= rate_scale;
      cfg.compass.rate_hz *= rate_scale;
      cfg.imu.rate_hz *= rate_scale;
      const sim::Scenario sc = scenario == 2 ? sim::scenario2() : sim::scenario1();
      sim::Simulator sim(sc, cfg, seed + run);
      struct Stop {};
      try {
        sim.run([](const sim::TruthSample&) {},
                [&](double t, const char* src, std::string_view s) {
                  if (g_stop.load()) throw Stop{};
                  const std::int64_t due = base_ns + static_cast<std::int64_t>(t * 1e9);
                  if (due >= end_ns) throw Stop{};
                  em.emit(due, src, s);
                  run_end_ns = std::max(run_end_ns, due);
                });
      } catch (const Stop&) {
      }
    }
    if (!loop || mono_ns() >= end_ns) break;
    base_ns = run_end_ns + 1000000000LL;  // one quiet second between runs
  }
  // Let the reader take what is still buffered, then close.
  const std::int64_t drain_until = mono_ns() + 2000000000LL;
  std::int64_t empty_since = 0;  // the queues must stay empty for 50 ms (see Emulator::service)
  while (mono_ns() < drain_until) {
    bool pending = false;
    for (auto& p : em.ports) pending = pending || (p.state == Port::State::plugged && p.unread() > 0);
    if (pending) empty_since = 0;
    else if (empty_since == 0) empty_since = mono_ns();
    else if (mono_ns() - empty_since >= 50000000LL) break;
    timespec pause{0, 5000000};
    nanosleep(&pause, nullptr);
  }
  em.write_stats(true);
  for (auto& p : em.ports) {
    std::cerr << "sensor_emulator: " << p.role << ": " << p.sentences << " sentences, " << p.bytes << " bytes written, "
              << p.dropped_full << " dropped (port full), " << p.skipped_unplugged << " not sent while unplugged, "
              << p.replugs << " replugs\n";
    p.close_port();
    if (p.pty) ::unlink(p.path.c_str());
  }
  return 0;
}

int main(int argc, char** argv) { return usv_fusion::program::guarded_main("sensor_emulator", argc, argv, program_main); }

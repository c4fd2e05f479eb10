// usv_fusiond: the on-board system (the paper's Sections III.A and III.B, with the fusion on
// board). It reads the GPS, the compass and the IMU over serial ports (or pseudo-terminals, NMEA
// over TCP, a timestamped log), fuses them with the library's FusionEngine, and serves control
// clients over TCP. Five prioritised tasks (docs/design.md): command response PL4, data acquisition
// PL3, data management PL2, output control PL1, status display PL0.
//
//   usv_fusiond --gps DEV[@BAUD] --compass DEV[@BAUD] --imu DEV[@BAUD] --listen HOST:PORT
//               [--token-file FILE] [--record LOG] [--config YAML] [options]
#include <CLI/CLI.hpp>

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>

#include <pthread.h>
#include <signal.h>  // NOLINT(modernize-deprecated-headers): sigaction and sigset_t are POSIX, not <csignal>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <ctime>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "usv_fusion/engine/config/yaml.hpp"
#include "usv_fusion/output/summary.hpp"
#include "usv_fusion/program/guarded_main.hpp"
#include "usv_fusiond/acquisition.hpp"
#include "usv_fusiond/clock.hpp"
#include "usv_fusiond/control_server.hpp"
#include "usv_fusiond/device_spec.hpp"
#include "usv_fusiond/endpoint.hpp"
#include "usv_fusiond/parse_util.hpp"
#include "usv_fusiond/pipeline.hpp"
#include "usv_fusiond/realtime.hpp"
#include "usv_fusiond/record_task.hpp"
#include "usv_fusiond/status.hpp"
#include "usv_fusiond/tasks.hpp"
#include "usv_fusiond/utf8_text.hpp"

#ifndef USV_FUSION_VERSION
#define USV_FUSION_VERSION "unknown"
#endif

namespace asio = boost::asio;
using asio::ip::tcp;
using namespace usv_fusiond;

namespace {

constexpr const char* kProgram = "usv_fusiond";

// NMEA 0183's rate for the GPS and the compass; a VectorNav VN-100's factory rate for the IMU.
constexpr unsigned kDefaultBaud[kNumRoles] = {4800, 4800, 115200};
constexpr double kMaxFeedHz = 200.0;

constexpr int kShutdownSignals[] = {SIGINT, SIGTERM, SIGHUP, SIGQUIT};

const char* signal_name(int sig) {
  switch (sig) {
    case SIGINT: return "SIGINT";
    case SIGTERM: return "SIGTERM";
    case SIGHUP: return "SIGHUP";
    case SIGQUIT: return "SIGQUIT";
    default: return "signal";
  }
}

struct Options {
  std::string device[kNumRoles];
  std::string listen, token_file, record, config, status = "auto", port_file, nmea_listen;
  bool insecure = false, autostart = false, no_realtime = false, no_mlock = false, lenient = false;
  double rate_hz = 10.0, idle_timeout_s = 300.0, write_timeout_s = 10.0, reconnect_max_s = 1.0, nmea_rate_hz = 0.0;
  std::size_t max_clients = 16, client_buffer = 65536, max_feed_clients = 8, max_unauthenticated = 4;
  double auth_timeout_s = 10.0;
  std::uint64_t record_max_bytes = 0;  // 0: one file, no rotation
  int rt_base = 10;
  int cpu = -1;
};

std::string utc_now_iso() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

/// The token: the file's first line, without surrounding blanks.
std::optional<std::string> read_token(const std::string& path, std::string& error) {
  std::ifstream in(path);
  if (!in) {
    error = "cannot read the token file '" + path + "'";
    return std::nullopt;
  }
  std::string line;
  std::getline(in, line);
  const std::string_view t = trim(line);
  if (t.empty()) {
    error = "the token file '" + path + "' is empty";
    return std::nullopt;
  }
  for (char c : t)
    if (static_cast<unsigned char>(c) <= 0x20 || static_cast<unsigned char>(c) > 0x7E) {
      error = "the token must be printable ASCII without blanks";
      return std::nullopt;
    }
  struct stat st{};
  if (::stat(path.c_str(), &st) == 0 && (st.st_mode & 077))
    std::cerr << kProgram << ": warning: the token file '" << path << "' is readable by others (chmod 600 it)\n";
  if (t.size() < 16) std::cerr << kProgram << ": warning: the token is short (" << t.size() << " characters); use 16 or more\n";
  return std::string(t);
}

/// Resolves, binds and listens on HOST:PORT; `text` gets the bound address, `loopback` whether
/// every address the host resolves to is a loopback one.
bool open_listener(asio::io_context& io, const char* option, const std::string& hostport, tcp::acceptor& acceptor,
                   std::string& text, unsigned& port, bool& loopback, std::string& error) {
  Endpoint ep;
  std::string err;
  if (!parse_endpoint(hostport, ep, err)) {
    error = std::string(option) + " '" + hostport + "': " + err;
    return false;
  }
  boost::system::error_code ec;
  tcp::resolver resolver(io);
  const auto results = resolver.resolve(ep.host, std::to_string(ep.port), tcp::resolver::passive, ec);
  if (ec || results.empty()) {
    error = std::string(option) + ": cannot resolve '" + ep.host + "': " + ec.message();
    return false;
  }
  loopback = true;
  for (const auto& r : results) loopback = loopback && r.endpoint().address().is_loopback();
  const tcp::endpoint first = results.begin()->endpoint();
  acceptor.open(first.protocol(), ec);
  if (!ec) acceptor.set_option(asio::socket_base::reuse_address(true), ec);
  if (!ec) acceptor.bind(first, ec);
  if (!ec) acceptor.listen(asio::socket_base::max_listen_connections, ec);
  if (ec) {
    error = std::string("cannot listen on ") + hostport + ": " + ec.message();
    return false;
  }
  const tcp::endpoint bound = acceptor.local_endpoint(ec);
  std::ostringstream s;
  if (bound.address().is_v6()) s << "[" << bound.address().to_string() << "]:" << bound.port();
  else s << bound.address().to_string() << ":" << bound.port();
  text = s.str();
  port = bound.port();
  return true;
}

void print_summary(const Pipeline& p, const DaemonInfo& info) {
  const StatusData s = gather_status(p, info);
  for (const auto& d : s.devices) {
    std::cerr << kProgram << ": " << d.role << " (" << d.spec << "): " << d.lines << " lines, " << d.bytes << " bytes; "
              << d.forwarded << " queued, " << d.discarded_stopped << " discarded while stopped, " << d.overflow
              << " queue overflows; framing " << d.framing << ", too long " << d.too_long << ", non-printable "
              << d.non_printable << ", cut off " << d.cut_off << ", partial at disconnect " << d.partial_at_disconnect
              << "; reconnects " << d.reconnects << " (gaps " << d.gap_total_s << " s)\n";
  }
  const FusionSnapshot& f = s.fusion;
  std::cerr << kProgram << ": fusion: " << f.lines << " lines, " << f.replay.samples << " samples, " << f.replay.outputs
            << " states (" << f.state_overflows << " state overflows)\n";
  std::ostringstream os;
  usv_fusion::write_decoder_counters(os, f.decoder);
  usv_fusion::write_engine_counters(os, f.engine);
  std::istringstream lines(os.str());
  for (std::string l; std::getline(lines, l);) std::cerr << kProgram << ": " << l << "\n";
  std::cerr << kProgram << ": clients: accepted " << s.accepted << ", busy " << s.rejected_busy << ", slow dropped "
            << s.dropped_slow << ", idle closed " << s.timed_out << ", auth failures " << s.auth_failures
            << "; stream lines " << s.stream_lines << " (" << s.out_net_overflows << " not delivered: queue full)\n";
  if (!info.record_path.empty())
    std::cerr << kProgram << ": recorded " << s.records << " sentences to " << info.record_path << " ("
              << f.record_overflows << " record overflows, " << s.record_errors << " write errors, " << s.records_lost
              << " lost, " << f.record_junk_dropped << " rejected lines past the allowance not recorded"
              << (s.record_failed ? "; WRITE FAILED: " + s.record_error : "") << ")\n";
}

}  // namespace

static int program_main(int argc, char** argv) {
  Options o;
  CLI::App app{"usv_fusiond: the on-board navigation fusion daemon (serial sensors, prioritised tasks, TCP control)"};
  app.add_option("--gps", o.device[kGps], "GPS: DEV[@BAUD] (default 4800), tcp:HOST:PORT, or log:FILE[@Nx]");
  app.add_option("--compass", o.device[kCompass], "compass: DEV[@BAUD] (default 4800), tcp:HOST:PORT, or log:FILE[@Nx]");
  app.add_option("--imu", o.device[kImu], "IMU: DEV[@BAUD] (default 115200), tcp:HOST:PORT, or log:FILE[@Nx]");
  app.add_option("--listen", o.listen, "control server address HOST:PORT (port 0: any free port)")->required();
  app.add_option("--token-file", o.token_file, "file whose first line is the clients' AUTH token");
  app.add_option("--record", o.record, "record every sentence received to this timestamped log (replayable by fuse_log)");
  app.add_option("--record-max-bytes", o.record_max_bytes,
                 "rotate the record past this size: LOG renamed LOG.1 (LOG.1 to LOG.2 ...), 9 kept; 0: never")
      ->check(CLI::Range(std::uint64_t{0}, std::uint64_t{1} << 50));
  app.add_option("--config", o.config, "engine configuration (YAML); the defaults without it");
  app.add_flag("--insecure", o.insecure, "allow a non-loopback listen address without a token");
  app.add_option("--nmea-listen", o.nmea_listen,
                 "also serve the fused NMEA, read-only and without commands, on HOST:PORT (for chart plotters)");
  app.add_option("--nmea-rate", o.nmea_rate_hz, "rate of that feed [Hz], 0.001..200 (default 0: every state)")
      ->check(CLI::Validator(
          [](const std::string& v) -> std::string {
            double hz = 0.0;
            if (!v.empty() && v.find_first_not_of("0.") == std::string::npos && v.find('0') != std::string::npos) return {};
            if (!parse_positive_decimal(v, hz) || hz < kMinStreamHz || hz > kMaxFeedHz)
              return "the rate must be 0 (every state) or a decimal from 0.001 to 200";
            return {};
          },
          "HZ"));
  app.add_option("--rate", o.rate_hz, "fused output rate [Hz] (the grid fuse_log --rate uses)")->check(CLI::Range(0.1, 200.0));
  app.add_option("--max-clients", o.max_clients, "most control clients at once (1..64)")->check(CLI::Range(1, 64));
  auto* max_feed_option = app.add_option("--max-feed-clients", o.max_feed_clients,
                 "most NMEA feed clients at once, apart from --max-clients (0..48; the two add up to 64 at most)")
      ->check(CLI::Range(0, 48));
  app.add_option("--max-unauthenticated", o.max_unauthenticated,
                 "most control clients not yet authenticated at once; a new one replaces the oldest (1..64)")
      ->check(CLI::Range(1, 64));
  app.add_option("--auth-timeout", o.auth_timeout_s, "close a client that has not authenticated this long after connecting [s]")
      ->check(CLI::Range(0.1, 600.0));
  app.add_option("--idle-timeout", o.idle_timeout_s, "close a client that sends and streams nothing for this long [s]")
      ->check(CLI::Range(0.1, 86400.0));
  app.add_option("--write-timeout", o.write_timeout_s, "drop a client whose write makes no progress for this long [s]")
      ->check(CLI::Range(0.1, 3600.0));
  app.add_option("--client-buffer", o.client_buffer, "bytes queued per client before it is dropped as slow")
      ->check(CLI::Range(16384, 64 << 20));
  app.add_option("--reconnect-max", o.reconnect_max_s, "longest wait between reopen attempts of a lost device [s]")
      ->check(CLI::Range(0.05, 60.0));
  app.add_flag("--autostart", o.autostart, "start acquiring at once instead of waiting for START");
  app.add_flag("--no-realtime", o.no_realtime, "do not ask for SCHED_FIFO");
  app.add_option("--rt-priority", o.rt_base, "SCHED_FIFO priority of the lowest task; task PL n gets this + n")
      ->check(CLI::Range(1, 94));
  app.add_flag("--no-mlock", o.no_mlock, "do not lock memory (mlockall)");
  app.add_option("--cpu", o.cpu, "run every task on this CPU (e.g. one isolated with isolcpus=)")->check(CLI::Range(0, 1023));
  app.add_option("--status", o.status, "status screen: auto (when stdout is a terminal), on, off")
      ->check(CLI::IsMember({"auto", "on", "off"}));
  app.add_option("--port-file", o.port_file, "write the control server's port to this file once listening");
  app.add_flag("--lenient", o.lenient, "accept sentences without a checksum");
  app.set_version_flag("--version", USV_FUSION_VERSION);
  CLI11_PARSE(app, argc, argv);

  // Devices.
  std::vector<DeviceConfig> devices;
  DaemonInfo info;
  info.version = USV_FUSION_VERSION;
  for (int r = 0; r < kNumRoles; ++r) {
    if (o.device[r].empty()) continue;
    DeviceConfig d;
    d.role = static_cast<Role>(r);
    std::string err;
    if (!parse_device_spec(o.device[r], kDefaultBaud[r], d.spec, err)) {
      std::cerr << kProgram << ": --" << role_name(r) << " '" << o.device[r] << "': " << err << "\n";
      return 2;
    }
    if (d.spec.kind == SourceKind::log && !std::ifstream(d.spec.path)) {
      std::cerr << kProgram << ": --" << role_name(r) << ": cannot read the log '" << d.spec.path << "'\n";
      return 2;
    }
    info.configured[static_cast<std::size_t>(r)] = true;
    // Paths are bytes; what STATUS and the screen show must be UTF-8.
    info.device_text[static_cast<std::size_t>(r)] = escape_invalid_utf8(o.device[r]);
    info.device_kind[static_cast<std::size_t>(r)] = d.spec.kind;
    devices.push_back(d);
  }
  if (devices.empty()) {
    std::cerr << kProgram << ": give at least one of --gps, --compass, --imu\n";
    return 2;
  }

  // Engine configuration.
  usv_fusion::EngineConfig config;
  if (auto c = usv_fusion::load_config_or_report(o.config, kProgram, std::cerr)) config = *c;
  else return 2;
  if (const std::string err = usv_fusion::validate(config); !err.empty()) {
    std::cerr << kProgram << ": configuration: " << err << "\n";
    return 2;
  }

  // Token and listen address: a non-loopback address needs a token (or --insecure).
  ServerOptions sopt;
  if (!o.token_file.empty()) {
    std::string err;
    auto t = read_token(o.token_file, err);
    if (!t) {
      std::cerr << kProgram << ": " << err << "\n";
      return 2;
    }
    sopt.token = *t;
  }
  asio::io_context command_io;
  tcp::acceptor acceptor(command_io), feed_acceptor(command_io);
  unsigned bound_port = 0, feed_port = 0;
  bool loopback = true;
  {
    std::string err;
    if (!open_listener(command_io, "--listen", o.listen, acceptor, info.listen, bound_port, loopback, err)) {
      std::cerr << kProgram << ": " << err << "\n";
      return 2;
    }
    if (!loopback && sopt.token.empty() && !o.insecure) {
      std::cerr << kProgram << ": refusing to listen on " << o.listen
                << ", which is not a loopback address, without --token-file (add --insecure to allow it)\n";
      return 2;
    }
    if (!loopback && sopt.token.empty())
      std::cerr << kProgram << ": warning: listening on " << o.listen << " without a token (--insecure)\n";
    if (!o.nmea_listen.empty()) {
      bool feed_loopback = true;
      if (!open_listener(command_io, "--nmea-listen", o.nmea_listen, feed_acceptor, info.nmea_listen, feed_port,
                         feed_loopback, err)) {
        std::cerr << kProgram << ": " << err << "\n";
        return 2;
      }
      if (!feed_loopback)
        std::cerr << kProgram << ": note: the NMEA feed on " << info.nmea_listen
                  << " is read-only and unauthenticated: anyone who can reach it sees the boat's position\n";
    }
  }
  sopt.max_clients = o.max_clients;
  sopt.idle_timeout_s = o.idle_timeout_s;
  sopt.write_timeout_s = o.write_timeout_s;
  sopt.client_buffer = o.client_buffer;
  sopt.feed_hz = o.nmea_rate_hz;
  sopt.max_feed_clients = o.max_feed_clients;
  sopt.max_unauthenticated = o.max_unauthenticated;
  sopt.auth_timeout_s = o.auth_timeout_s;
  // The two limits share the 64 slots: the feed's default yields to a larger --max-clients.
  if (o.max_clients + o.max_feed_clients > kMaxClients && max_feed_option->count() == 0)
    sopt.max_feed_clients = kMaxClients - o.max_clients;
  else if (o.max_clients + o.max_feed_clients > kMaxClients && !o.nmea_listen.empty()) {
    std::cerr << kProgram << ": --max-clients " << o.max_clients << " and --max-feed-clients " << o.max_feed_clients
              << " add up to more than " << kMaxClients << "\n";
    return 2;
  }
  info.auth_required = !sopt.token.empty();
  info.output_rate_hz = o.rate_hz;

  auto pipe = std::make_unique<Pipeline>();
  OutputTask output(*pipe);
  RecordTask record(*pipe);
  if (!o.record.empty()) {
    std::string header = "usv_fusiond " + info.version + " record log, started " + utc_now_iso() +
                         "\n<t> <source> <sentence>; t is the receive time, CLOCK_MONOTONIC seconds";
    for (int r = 0; r < kNumRoles; ++r)
      if (info.configured[static_cast<std::size_t>(r)])
        header += std::string("\n") + role_name(r) + ": " + info.device_text[static_cast<std::size_t>(r)];
    std::string err;
    if (!record.open(o.record, header, o.record_max_bytes, err)) {
      std::cerr << kProgram << ": " << err << "\n";
      return 2;
    }
    info.record_path = escape_invalid_utf8(o.record);
  }

  // Signals go to the main thread only (sigwait below); the tasks never see them. Every signal
  // that asks a process to end (a service manager's, a terminal's hangup) ends the record
  // cleanly; a write to a closed pipe (a FIFO record whose reader left) is a write error.
  ::signal(SIGPIPE, SIG_IGN);
  sigset_t sigs;
  sigemptyset(&sigs);
  for (const int sig : kShutdownSignals) sigaddset(&sigs, sig);
  pthread_sigmask(SIG_BLOCK, &sigs, nullptr);

  if (!o.no_mlock) {
    const int e = lock_memory();
    info.memory_locked = e == 0;
    if (e) {
      info.memory_note = std::string("mlockall: ") + std::strerror(e);
      std::cerr << kProgram << ": warning: memory not locked (" << info.memory_note
                << "); pages may be swapped out. Grant CAP_IPC_LOCK or raise RLIMIT_MEMLOCK (LimitMEMLOCK=infinity).\n";
    }
  } else {
    info.memory_note = "--no-mlock";
  }
  info.start_ns = mono_ns();
  if (o.autostart) {
    pipe->acquiring.store(true);
    pipe->starts.fetch_add(1);
  }

  ReconnectPolicy policy;
  policy.max_s = o.reconnect_max_s;
  Acquisition acquisition(*pipe, devices, policy);
  usv_fusion::nmea::DecodeOptions dopt;
  dopt.lenient_checksum = o.lenient;
  FusionTask fusion(*pipe, config, o.rate_hz, !o.record.empty(), dopt);
  const bool draw = o.status == "on" || (o.status == "auto" && ::isatty(STDOUT_FILENO));
  StatusTask status(*pipe, info, draw);
  const Pipeline& cpipe = *pipe;
  ControlServer server(command_io, std::move(acceptor), *pipe, sopt,
                       [&cpipe, &info] { return status_json(gather_status(cpipe, info)); },
                       [&cpipe] { return state_json(cpipe.fusion.load(), stamp_seconds(mono_ns())); });
  if (!o.nmea_listen.empty()) server.add_nmea_feed(std::move(feed_acceptor));
  server.start();

  TaskThread threads[kNumTasks];
  threads[kTaskCommand].start("usv-command", [&] { command_io.run(); });
  threads[kTaskAcquisition].start("usv-acquire", [&] { acquisition.run(); });
  threads[kTaskFusion].start("usv-fusion", [&] { fusion.run(); });
  threads[kTaskOutput].start("usv-output", [&] { output.run(); });
  threads[kTaskStatus].start("usv-status", [&] { status.run(); });
  // The record's thread keeps normal scheduling and is not pinned with --cpu: a slow disk must
  // hold back nothing but the record.
  TaskThread record_thread;
  if (!o.record.empty()) record_thread.start("usv-record", [&] { record.run(); });

  if (o.cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(o.cpu, &set);
    for (auto& t : threads) {
      if (const int rc = pthread_setaffinity_np(t.handle(), sizeof set, &set); rc != 0) {
        std::cerr << kProgram << ": warning: cannot run on CPU " << o.cpu << " (" << std::strerror(rc) << ")\n";
        break;
      }
    }
  }
  std::string refused;
  int refusal = 0;
  for (int i = 0; i < kNumTasks; ++i) {
    TaskStats& ts = pipe->tasks[i];
    if (o.no_realtime) continue;
    const int prio = o.rt_base + ts.priority_level();
    const SchedOutcome r = make_fifo(threads[i].handle(), prio);
    ts.set_policy(r.realtime, r.priority);
    if (!r.realtime) {
      refused += refused.empty() ? "" : ", ";
      refused += ts.name();
      refusal = r.error;
    }
  }
  if (!refused.empty())
    std::cerr << kProgram << ": warning: SCHED_FIFO refused for the " << refused << " task(s) (" << std::strerror(refusal)
              << "); they run with normal scheduling. Grant CAP_SYS_NICE or raise RLIMIT_RTPRIO (LimitRTPRIO= in the systemd unit).\n";

  if (!o.port_file.empty()) {  // written once every task runs: a reader of it may connect at once
    const std::string tmp = o.port_file + ".tmp";
    std::ofstream f(tmp);
    f << bound_port << "\n";
    if (feed_port) f << feed_port << "\n";
    f.close();
    std::rename(tmp.c_str(), o.port_file.c_str());
  }
  std::cerr << kProgram << ": listening on " << info.listen << (info.auth_required ? " (token required)" : "")
            << (info.nmea_listen.empty() ? "" : "; NMEA feed on " + info.nmea_listen)
            << (pipe->acquiring.load() ? "; acquiring" : "; acquisition stopped until START")
            << (info.record_path.empty() ? "" : "; recording to " + info.record_path) << "\n";

  int sig = 0;
  sigwait(&sigs, &sig);
  std::cerr << kProgram << ": " << signal_name(sig) << ": shutting down\n";

  // Upstream first, so that everything received is fused, recorded and flushed.
  pipe->acquiring.store(false);
  acquisition.stop();
  threads[kTaskAcquisition].join();
  fusion.stop();
  threads[kTaskFusion].join();
  output.stop();
  threads[kTaskOutput].join();
  record.stop();
  record_thread.join();
  server.stop();
  threads[kTaskCommand].join();
  status.stop();
  threads[kTaskStatus].join();
  print_summary(*pipe, info);
  const bool record_incomplete = pipe->output.record_failed.load() || pipe->output.record_lost.get() > 0;
  return record_incomplete ? 1 : 0;
}

int main(int argc, char** argv) { return usv_fusion::program::guarded_main("usv_fusiond", argc, argv, program_main); }

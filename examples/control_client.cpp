// control_client: the control PC's side of usv_fusiond's line protocol (the paper's Wi-Fi socket
// client). It connects, authenticates, runs the commands it is given in order, and prints or
// records everything the daemon sends: replies (OK/ERR) and stream lines ($ NMEA, { JSON).
//
//   control_client --connect boat:7000 --token-file token START "STREAM json 1" "sleep 60" STOP
//   control_client --connect 127.0.0.1:7000 "STREAM nmea" --follow        # NMEA to stdout, until Ctrl-C
//
// Items: any protocol command (AUTH, START, STOP, STATUS, GET, STREAM nmea|json|off [HZ], QUIT),
// each sent and its reply awaited; "sleep S" keeps receiving for S seconds. --follow keeps
// receiving after the last item until the daemon closes. With --timestamps every line written is
// prefixed with the CLOCK_MONOTONIC time it was received (and sent commands appear as "> CMD").
// Exit status: 0 when every command got OK, 1 when one got ERR (or no reply), 2 on a connection error.
#include <CLI/CLI.hpp>

#include <netdb.h>
#include <poll.h>
#include <signal.h>  // NOLINT(modernize-deprecated-headers): sigaction and sigset_t are POSIX, not <csignal>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>
#include <usv_fusion/program/guarded_main.hpp>

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop.store(true); }

double mono_s() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

int connect_to(const std::string& hostport, std::string& err) {
  std::string host, port;
  if (!hostport.empty() && hostport[0] == '[') {
    const auto close = hostport.find(']');
    if (close == std::string::npos || close + 1 >= hostport.size() || hostport[close + 1] != ':')
      return err = "expected [IPv6]:PORT", -1;
    host = hostport.substr(1, close - 1);
    port = hostport.substr(close + 2);
  } else {
    const auto colon = hostport.rfind(':');
    if (colon == std::string::npos) return err = "expected HOST:PORT", -1;
    host = hostport.substr(0, colon);
    port = hostport.substr(colon + 1);
  }
  addrinfo hints{};
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* res = nullptr;
  if (const int rc = getaddrinfo(host.c_str(), port.c_str(), &hints, &res); rc != 0) return err = gai_strerror(rc), -1;
  int fd = -1;
  for (addrinfo* a = res; a; a = a->ai_next) {
    fd = ::socket(a->ai_family, a->ai_socktype | SOCK_CLOEXEC, a->ai_protocol);
    if (fd < 0) continue;
    if (::connect(fd, a->ai_addr, a->ai_addrlen) == 0) break;
    err = std::strerror(errno);
    ::close(fd);
    fd = -1;
  }
  freeaddrinfo(res);
  return fd;
}

class Client {
 public:
  Client(int fd, std::ostream& out, bool timestamps) : fd_(fd), out_(out), timestamps_(timestamps) {}

  bool send_line(const std::string& line) {
    if (timestamps_) {
      char t[32];
      std::snprintf(t, sizeof t, "%.6f", mono_s());
      out_ << t << " > " << line << "\n";
    }
    const std::string l = line + "\n";
    std::size_t off = 0;
    while (off < l.size()) {
      const ssize_t n = ::send(fd_, l.data() + off, l.size() - off, MSG_NOSIGNAL);
      if (n <= 0) return false;
      off += static_cast<std::size_t>(n);
    }
    return true;
  }

  /// Receives until `deadline` (mono seconds) or, when want_reply, until a reply line arrives;
  /// stores that reply in `reply`. false when the connection closed.
  bool receive(double deadline, bool want_reply, std::string* reply) {
    for (;;) {
      // Lines already buffered first.
      for (auto e = buf_.find('\n'); e != std::string::npos; e = buf_.find('\n')) {
        std::string line = buf_.substr(0, e);
        buf_.erase(0, e + 1);
        if (!line.empty() && line.back() == '\r') line.pop_back();
        emit(line);
        if (want_reply && (line.rfind("OK", 0) == 0 || line.rfind("ERR", 0) == 0)) {
          if (reply) *reply = line;
          return true;
        }
      }
      const double now = mono_s();
      if (g_stop.load() || (deadline > 0 && now >= deadline)) return true;
      const int timeout_ms = deadline > 0 ? static_cast<int>((deadline - now) * 1000.0) + 1 : 200;
      pollfd p{fd_, POLLIN, 0};
      const int rc = ::poll(&p, 1, timeout_ms);
      if (rc < 0 && errno != EINTR) return false;
      if (rc <= 0) continue;
      char chunk[8192];
      const ssize_t n = ::recv(fd_, chunk, sizeof chunk, 0);
      if (n <= 0) {
        closed_ = true;
        return false;
      }
      recv_t_ = mono_s();
      buf_.append(chunk, static_cast<std::size_t>(n));
    }
  }

  bool closed() const { return closed_; }

 private:
  void emit(const std::string& line) {
    if (timestamps_) {
      char t[32];
      std::snprintf(t, sizeof t, "%.6f ", recv_t_);
      out_ << t;
    }
    out_ << line << "\n";
    out_.flush();
  }

  int fd_;
  std::ostream& out_;
  bool timestamps_;
  std::string buf_;
  double recv_t_ = 0.0;
  bool closed_ = false;
};

}  // namespace

static int program_main(int argc, char** argv) {
  CLI::App app{"Control client for usv_fusiond: authenticate, send commands, print or record the stream"};
  std::string connect, token, token_file, output;
  std::vector<std::string> items;
  bool timestamps = false, follow = false;
  double reply_timeout = 10.0;
  app.add_option("--connect", connect, "usv_fusiond's control address HOST:PORT")->required();
  app.add_option("--token", token, "AUTH token");
  app.add_option("--token-file", token_file, "file whose first line is the AUTH token");
  app.add_option("--output", output, "write what is received to this file instead of standard output");
  app.add_flag("--timestamps", timestamps, "prefix each line with its CLOCK_MONOTONIC receive time; log sent commands");
  app.add_flag("--follow", follow, "after the last command, keep receiving until the daemon closes (or Ctrl-C)");
  app.add_option("--reply-timeout", reply_timeout, "seconds to wait for each reply");
  app.add_option("items", items, "commands, and \"sleep S\" to keep receiving for S seconds");
  CLI11_PARSE(app, argc, argv);

  if (!token_file.empty()) {
    std::ifstream in(token_file);
    if (!in) {
      std::cerr << "control_client: cannot read " << token_file << "\n";
      return 2;
    }
    std::getline(in, token);
    while (!token.empty() && (token.back() == '\r' || token.back() == ' ' || token.back() == '\t')) token.pop_back();
    while (!token.empty() && (token.front() == ' ' || token.front() == '\t')) token.erase(0, 1);
  }
  std::ofstream file;
  if (!output.empty()) {
    file.open(output);
    if (!file) {
      std::cerr << "control_client: cannot write " << output << "\n";
      return 2;
    }
  }
  std::ostream& out = output.empty() ? std::cout : file;
  ::signal(SIGINT, on_signal);
  ::signal(SIGTERM, on_signal);
  ::signal(SIGPIPE, SIG_IGN);

  std::string err;
  const int fd = connect_to(connect, err);
  if (fd < 0) {
    std::cerr << "control_client: cannot connect to " << connect << ": " << err << "\n";
    return 2;
  }
  Client c(fd, out, timestamps);
  int status = 0;
  auto command = [&](const std::string& line) {
    if (!c.send_line(line)) {
      std::cerr << "control_client: connection lost sending '" << line << "'\n";
      return false;
    }
    std::string reply;
    if (!c.receive(mono_s() + reply_timeout, true, &reply) && reply.empty()) {
      std::cerr << "control_client: connection closed waiting for the reply to '" << line << "'\n";
      status = 1;
      return false;
    }
    if (reply.empty()) {
      std::cerr << "control_client: no reply to '" << line << "' within " << reply_timeout << " s\n";
      status = 1;
    } else if (reply.rfind("ERR", 0) == 0) {
      std::cerr << "control_client: " << line << ": " << reply << "\n";
      status = 1;
    }
    return true;
  };
  bool ok = true;
  if (!token.empty()) ok = command("AUTH " + token);
  for (std::size_t i = 0; ok && i < items.size() && !g_stop.load(); ++i) {
    const std::string& it = items[i];
    if (it.rfind("sleep ", 0) == 0) {
      const double s = std::atof(it.c_str() + 6);
      ok = c.receive(mono_s() + s, false, nullptr) || !c.closed();
    } else {
      ok = command(it);
    }
  }
  if (ok && follow) c.receive(0.0, false, nullptr);
  ::close(fd);
  out.flush();
  const bool quit = !items.empty() && (items.back() == "QUIT" || items.back() == "quit");
  if (c.closed() && !quit && !follow) {
    std::cerr << "control_client: the daemon closed the connection\n";
    return status ? status : 2;
  }
  return status;
}

int main(int argc, char** argv) { return usv_fusion::program::guarded_main("control_client", argc, argv, program_main); }

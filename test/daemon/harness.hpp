#pragma once
// Test harness for the daemon's suites: child processes, pseudo-terminal sensors, control
// connections, and the daemon itself with its port file and STATUS.
// Timeouts are generous ("does it happen"), never timing asserts.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <csignal>
#include <spawn.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

extern char** environ;  // NOLINT(readability-redundant-declaration): <unistd.h> has it only under _GNU_SOURCE

namespace daemon_test {

namespace fs = std::filesystem;

inline double mono_s() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

inline void sleep_s(double s) { std::this_thread::sleep_for(std::chrono::duration<double>(s)); }

/// Polls cond every 20 ms until it holds or timeout_s passes.
inline bool eventually(const std::function<bool()>& cond, double timeout_s) {
  const double end = mono_s() + timeout_s;
  while (mono_s() < end) {
    if (cond()) return true;
    sleep_s(0.02);
  }
  return cond();
}

inline fs::path binary(const std::string& rel) { return fs::path(USV_FUSION_BINARY_DIR) / rel; }
inline fs::path daemon_exe() { return binary("src/daemon/usv_fusiond"); }
inline fs::path emulator_exe() { return binary("examples/sensor_emulator"); }
inline fs::path client_exe() { return binary("examples/control_client"); }
inline fs::path fuse_log_exe() { return binary("examples/fuse_log"); }

inline std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

/// A scratch directory removed at the end of the test.
class Scratch {
 public:
  explicit Scratch(const std::string& name) {
    dir_ = fs::temp_directory_path() / ("usvd_" + name + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  ~Scratch() {
    if (!::testing::Test::HasFailure()) fs::remove_all(dir_);
  }
  fs::path operator/(const std::string& f) const { return dir_ / f; }
  const fs::path& dir() const { return dir_; }

 private:
  fs::path dir_;
};

/// A child process with its stdout and stderr in files; killed if still running at the end.
class Process {
 public:
  Process() = default;
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;
  ~Process() {
    if (pid_ > 0 && !exited_) {
      ::kill(pid_, SIGKILL);
      int st = 0;
      ::waitpid(pid_, &st, 0);
    }
  }

  /// argv[0] is the program; `prefix` (e.g. setpriv ...) runs before it.
  bool start(std::vector<std::string> argv, const fs::path& out, const fs::path& err) {
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&fa, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
    std::vector<char*> args;
    args.reserve(argv.size() + 1);
    for (auto& a : argv) args.push_back(a.data());
    args.push_back(nullptr);
    const int rc = posix_spawn(&pid_, args[0], &fa, nullptr, args.data(), environ);
    posix_spawn_file_actions_destroy(&fa);
    err_path_ = err;
    out_path_ = out;
    return rc == 0;
  }

  pid_t pid() const { return pid_; }
  bool running() {
    if (exited_ || pid_ <= 0) return false;
    int st = 0;
    const pid_t r = ::waitpid(pid_, &st, WNOHANG);
    if (r == pid_) {
      exited_ = true;
      status_ = st;
      return false;
    }
    return true;
  }
  void signal(int sig) {  // NOLINT(readability-make-member-function-const): it acts on the process
    if (pid_ > 0 && !exited_) ::kill(pid_, sig);
  }
  /// Waits up to timeout_s; the exit code, or -1 (still running / killed by a signal).
  int wait(double timeout_s) {
    if (!eventually([this] { return !running(); }, timeout_s)) return -1;
    return WIFEXITED(status_) ? WEXITSTATUS(status_) : -1;
  }
  std::string err() const { return slurp(err_path_); }
  std::string out() const { return slurp(out_path_); }

 private:
  pid_t pid_ = -1;
  bool exited_ = false;
  int status_ = 0;
  fs::path err_path_, out_path_;
};

/// A sensor on a pseudo-terminal, reached through a stable symlink that follows replugs.
class PtySensor {
 public:
  explicit PtySensor(fs::path link) : link_(std::move(link)) { plug(); }
  ~PtySensor() {
    close_fds();
    ::unlink(link_.c_str());
  }

  void plug() {
    master_ = posix_openpt(O_RDWR | O_NOCTTY | O_CLOEXEC);
    EXPECT_GE(master_, 0);
    grantpt(master_);
    unlockpt(master_);
    const std::string name = ptsname(master_);
    slave_ = ::open(name.c_str(), O_RDWR | O_NOCTTY | O_CLOEXEC);  // held so bytes wait for the reader
    EXPECT_GE(slave_, 0);
    termios t{};
    tcgetattr(slave_, &t);
    cfmakeraw(&t);
    tcsetattr(slave_, TCSANOW, &t);
    const fs::path tmp = link_.string() + ".tmp";
    ::unlink(tmp.c_str());
    EXPECT_EQ(::symlink(name.c_str(), tmp.c_str()), 0);
    EXPECT_EQ(::rename(tmp.c_str(), link_.c_str()), 0);
  }

  /// Unplugs after the reader has taken everything written (up to 5 s), removing the link.
  void unplug() {
    drained();
    close_fds();
    ::unlink(link_.c_str());
  }

  /// Bytes not yet read. FIONREAD alone misses bytes still in the pty's flip buffer; a poll()
  /// of the slave first makes the kernel move them in.
  int unread() const {
    if (slave_ < 0) return 0;
    pollfd p{slave_, POLLIN, 0};
    ::poll(&p, 1, 0);
    int n = 0;
    ioctl(slave_, FIONREAD, &n);
    return n;
  }

  /// Waits (up to 5 s) until the reader has consumed what was written. The input queue must stay
  /// empty for 50 ms: bytes still in the pty's flip buffer are not counted by FIONREAD yet.
  bool drained(double timeout_s = 5.0) {  // NOLINT(readability-make-member-function-const): reads the pty
    const double end = mono_s() + timeout_s;
    double empty_since = -1.0;
    while (mono_s() < end) {
      if (unread() == 0) {
        if (empty_since < 0) empty_since = mono_s();
        if (mono_s() - empty_since >= 0.05) return true;
      } else {
        empty_since = -1.0;
      }
      sleep_s(0.005);
    }
    return false;
  }

  /// Writes all bytes (blocking).
  void write(std::string_view bytes) {  // NOLINT(readability-make-member-function-const): writes the pty
    std::size_t off = 0;
    while (off < bytes.size()) {
      const ssize_t n = ::write(master_, bytes.data() + off, bytes.size() - off);
      if (n > 0) {
        off += static_cast<std::size_t>(n);
      } else if (n < 0 && errno != EINTR && errno != EAGAIN) {
        ADD_FAILURE() << "pty write: " << std::strerror(errno);
        return;
      }
    }
  }
  void line(std::string_view sentence) {
    std::string l(sentence);
    l += "\r\n";
    write(l);
  }
  const fs::path& link() const { return link_; }

 private:
  void close_fds() {
    if (slave_ >= 0) ::close(slave_);
    if (master_ >= 0) ::close(master_);
    slave_ = master_ = -1;
  }
  fs::path link_;
  int master_ = -1, slave_ = -1;
};

/// A control connection (blocking socket with timeouts).
class Conn {
 public:
  Conn() = default;
  Conn(const Conn&) = delete;
  Conn& operator=(const Conn&) = delete;
  Conn(Conn&& o) noexcept : fd_(o.fd_), buf_(std::move(o.buf_)) { o.fd_ = -1; }
  ~Conn() { close(); }

  bool connect(int port, int rcvbuf = 0) {
    fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (rcvbuf > 0) ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &rcvbuf, sizeof rcvbuf);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<std::uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    return ::connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
  }
  /// Connects from another loopback address (Linux routes all of 127/8 to lo).
  bool connect_from(const char* source, int port) {
    fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    sockaddr_in src{};
    src.sin_family = AF_INET;
    ::inet_pton(AF_INET, source, &src.sin_addr);
    if (::bind(fd_, reinterpret_cast<sockaddr*>(&src), sizeof src) != 0) return false;
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<std::uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    return ::connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
  }
  void close() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }
  int fd() const { return fd_; }

  bool send_raw(std::string_view s) {  // NOLINT(readability-make-member-function-const): writes the socket
    std::size_t off = 0;
    while (off < s.size()) {
      const ssize_t n = ::send(fd_, s.data() + off, s.size() - off, MSG_NOSIGNAL);
      if (n <= 0) return false;
      off += static_cast<std::size_t>(n);
    }
    return true;
  }
  bool send(const std::string& line) { return send_raw(line + "\n"); }

  /// Next line within timeout_s (without the line end); nullopt on timeout or close.
  std::optional<std::string> line(double timeout_s = 10.0) {
    const double end = mono_s() + timeout_s;
    for (;;) {
      const auto e = buf_.find('\n');
      if (e != std::string::npos) {
        std::string l = buf_.substr(0, e);
        buf_.erase(0, e + 1);
        if (!l.empty() && l.back() == '\r') l.pop_back();
        return l;
      }
      if (closed_) return std::nullopt;
      const double left = end - mono_s();
      if (left <= 0) return std::nullopt;
      if (!fill(left)) return std::nullopt;
    }
  }

  /// The next reply line (OK/ERR), skipping stream lines.
  std::optional<std::string> reply(double timeout_s = 10.0) {
    const double end = mono_s() + timeout_s;
    for (;;) {
      auto l = line(end - mono_s());
      if (!l) return std::nullopt;
      if (l->rfind("OK", 0) == 0 || l->rfind("ERR", 0) == 0) return l;
    }
  }

  std::optional<std::string> command(const std::string& c, double timeout_s = 10.0) {
    if (!send(c)) return std::nullopt;
    return reply(timeout_s);
  }

  /// STATUS as JSON (empty object on failure).
  nlohmann::json status() {
    auto r = command("STATUS");
    if (!r || r->rfind("OK ", 0) != 0) return nlohmann::json::object();
    return nlohmann::json::parse(r->substr(3));
  }

  /// True once the peer has closed (reads and discards until then, up to timeout_s).
  bool wait_closed(double timeout_s) {
    const double end = mono_s() + timeout_s;
    while (!closed_ && mono_s() < end) {
      fill(end - mono_s());
      buf_.clear();
    }
    return closed_;
  }
  bool closed() const { return closed_; }

 private:
  bool fill(double timeout_s) {
    pollfd p{fd_, POLLIN, 0};
    const int rc = ::poll(&p, 1, std::max(1, static_cast<int>(timeout_s * 1000)));
    if (rc <= 0) return false;
    char chunk[65536];
    const ssize_t n = ::recv(fd_, chunk, sizeof chunk, 0);
    if (n <= 0) {
      closed_ = true;
      return false;
    }
    buf_.append(chunk, static_cast<std::size_t>(n));
    return true;
  }
  int fd_ = -1;
  std::string buf_;
  bool closed_ = false;
};

/// usv_fusiond as a child process, listening on a free loopback port.
class Daemon {
 public:
  Daemon(const Scratch& dir, std::vector<std::string> args, std::vector<std::string> prefix = {}, const std::string& name = "daemon",
         bool status_off = true)
      : port_file_(dir / (name + ".port")) {
    std::vector<std::string> argv = std::move(prefix);
    argv.push_back(daemon_exe().string());
    if (std::find(args.begin(), args.end(), "--listen") == args.end()) {
      argv.emplace_back("--listen");
      argv.emplace_back("127.0.0.1:0");
    }
    argv.emplace_back("--port-file");
    argv.push_back(port_file_.string());
    if (status_off) {
      argv.emplace_back("--status");
      argv.emplace_back("off");
    }
    for (auto& a : args) argv.push_back(a);
    ok_ = proc_.start(argv, dir / (name + ".out"), dir / (name + ".err"));
  }

  /// Waits for the port file; false (with the daemon's stderr in the failure) if it never comes.
  bool ready(double timeout_s = 20.0) {
    if (!ok_) return false;
    const bool up = eventually([this] { return fs::exists(port_file_) || !proc_.running(); }, timeout_s);
    if (!up || !fs::exists(port_file_)) return false;
    std::ifstream in(port_file_);
    in >> port_ >> feed_port_;
    return port_ > 0;
  }
  int port() const { return port_; }
  int feed_port() const { return feed_port_; }  // --nmea-listen's, when given
  Process& process() { return proc_; }

  /// SIGTERM and the exit code.
  int terminate(double timeout_s = 20.0) {
    proc_.signal(SIGTERM);
    return proc_.wait(timeout_s);
  }

 private:
  fs::path port_file_;
  Process proc_;
  bool ok_ = false;
  int port_ = 0, feed_port_ = 0;
};

/// Whether the daemon was built (the suites skip without it).
inline bool have_programs() { return fs::exists(daemon_exe()); }

/// STATUS through a fresh connection (for daemons started without a token).
inline nlohmann::json status_of(const Daemon& d) {
  Conn c;
  if (!c.connect(d.port())) return nlohmann::json::object();
  return c.status();
}

/// A device's entry in STATUS by role.
inline nlohmann::json device(const nlohmann::json& status, const std::string& role) {
  if (!status.contains("devices")) return nlohmann::json::object();
  for (const auto& d : status["devices"])
    if (d["role"] == role) return d;
  return nlohmann::json::object();
}

inline std::uint64_t u64(const nlohmann::json& j, const char* key) {
  return j.contains(key) && j[key].is_number() ? j[key].get<std::uint64_t>() : 0;
}

}  // namespace daemon_test

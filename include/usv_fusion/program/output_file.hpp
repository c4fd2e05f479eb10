#pragma once
// Checked file output for the programs (POSIX). Every write, flush, sync, close and rename is
// checked, and a failure is an program::Error naming the path and the reason ("cannot write
// 'out.csv': No space left on device").
//
// OutputFile(path): a regular file (or a path that does not exist yet) is written as
// PATH.tmp.<pid> in the same directory, fsync'ed and renamed over PATH by commit(). So PATH holds
// either what it held before or the whole new output, never a half file. The temporary is removed
// on any failure, when the OutputFile is destroyed without commit(), and, after
// prepare_signals_for_output(), on SIGINT, SIGTERM and SIGHUP. A symbolic link is followed (its
// target is replaced, the link stays); an existing file keeps its permission bits, and one the
// user may not write is refused (EACCES) rather than replaced. Anything else that is not a
// directory (a FIFO, /dev/null), and any path under /dev/ (/dev/stdout, /dev/fd/N, whatever they
// lead to), is written in place, appending, and never created.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <ostream>
#include <stdexcept>
#include <streambuf>
#include <string>
#include <vector>

namespace usv_fusion::program {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// "cannot write 'path': reason" (reason from errno).
inline std::string write_error(const std::string& path, int err) {
  return "cannot write '" + path + "': " + std::strerror(err);
}
inline std::string read_error(const std::string& path, int err) {
  return "cannot read '" + path + "': " + std::strerror(err);
}

/// True when a and b are the same regular file (same device and inode), also through symbolic
/// links and hard links. False when either does not exist or is not a regular file.
inline bool same_regular_file(const std::string& a, const std::string& b) {
  struct stat sa {}, sb {};
  if (::stat(a.c_str(), &sa) != 0 || ::stat(b.c_str(), &sb) != 0) return false;
  return S_ISREG(sa.st_mode) && sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
}

/// The errno of opening `path` for reading as a log (0 when it is readable): a directory is EISDIR.
inline int input_error(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) return errno;
  struct stat st {};
  const int err = ::fstat(fd, &st) != 0 ? errno : S_ISDIR(st.st_mode) ? EISDIR : 0;
  ::close(fd);
  return err;
}

namespace detail {

/// Temporaries that a signal must remove: fixed slots, so the handler only reads memory and
/// calls unlink(2) (async-signal-safe).
struct TempSlots {
  static constexpr int kSlots = 8;
  char path[kSlots][PATH_MAX + 1];
  volatile std::sig_atomic_t used[kSlots];
};
inline TempSlots g_temp_slots{};

inline int claim_temp_slot(const std::string& path) {
  if (path.size() > PATH_MAX) return -1;
  for (int i = 0; i < TempSlots::kSlots; ++i) {
    if (g_temp_slots.used[i]) continue;
    std::memcpy(g_temp_slots.path[i], path.c_str(), path.size() + 1);
    g_temp_slots.used[i] = 1;
    return i;
  }
  return -1;  // more than kSlots open at once: still removed on failure, not on a signal
}
inline void release_temp_slot(int i) {
  if (i >= 0) g_temp_slots.used[i] = 0;
}

extern "C" inline void remove_temps_and_reraise(int sig) {
  for (int i = 0; i < TempSlots::kSlots; ++i)
    if (g_temp_slots.used[i]) ::unlink(g_temp_slots.path[i]);
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

}  // namespace detail

/// For programs that write files: a file-size limit makes write(2) fail with EFBIG (reported)
/// instead of killing the process with SIGXFSZ, and SIGINT / SIGTERM / SIGHUP remove the
/// temporaries of open OutputFiles before the program dies of the signal. Signals the caller
/// ignores stay ignored.
inline void prepare_signals_for_output() {
  std::signal(SIGXFSZ, SIG_IGN);
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
    struct sigaction old {};
    if (::sigaction(sig, nullptr, &old) == 0 && old.sa_handler == SIG_IGN) continue;
    struct sigaction sa {};
    sa.sa_handler = detail::remove_temps_and_reraise;
    sigemptyset(&sa.sa_mask);
    ::sigaction(sig, &sa, nullptr);
  }
}

/// Write-only std::streambuf over a file descriptor with its own buffer. The first failing
/// write(2) keeps its errno (error()); after it nothing more is written and the stream is bad.
class FdStreambuf : public std::streambuf {
 public:
  explicit FdStreambuf(int fd = -1, std::size_t buffer = 1 << 16) : fd_(fd), buf_(buffer) {
    setp(buf_.data(), buf_.data() + buf_.size());
  }
  void set_fd(int fd) { fd_ = fd; }
  int error() const { return err_; }
  /// Writes what is buffered; false (error() set) when the descriptor refuses it.
  bool drain() {
    const bool ok = write_all(pbase(), static_cast<std::size_t>(pptr() - pbase()));
    setp(buf_.data(), buf_.data() + buf_.size());
    return ok;
  }

 protected:
  int_type overflow(int_type c) override {
    if (!drain()) return traits_type::eof();
    if (traits_type::eq_int_type(c, traits_type::eof())) return traits_type::not_eof(c);
    *pptr() = traits_type::to_char_type(c);
    pbump(1);
    return c;
  }
  int sync() override { return drain() ? 0 : -1; }
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    if (n <= epptr() - pptr()) {
      std::memcpy(pptr(), s, static_cast<std::size_t>(n));
      pbump(static_cast<int>(n));
      return n;
    }
    if (!drain()) return 0;
    if (n <= epptr() - pptr()) {
      std::memcpy(pptr(), s, static_cast<std::size_t>(n));
      pbump(static_cast<int>(n));
      return n;
    }
    return write_all(s, static_cast<std::size_t>(n)) ? n : 0;
  }

 private:
  bool write_all(const char* p, std::size_t n) {
    while (n > 0 && err_ == 0) {
      const ssize_t w = ::write(fd_, p, n);
      if (w < 0) {
        if (errno != EINTR) err_ = errno;
        continue;
      }
      p += w;
      n -= static_cast<std::size_t>(w);
    }
    return err_ == 0;
  }

  int fd_;
  int err_ = 0;
  std::vector<char> buf_;
};

class OutputFile {
 public:
  /// Opens `path` for writing (see the file comment). Throws program::Error.
  explicit OutputFile(std::string path) : path_(std::move(path)), os_(&buf_) {
    struct stat st {};
    target_ = path_;
    bool exists = ::stat(path_.c_str(), &st) == 0;
    if (exists && S_ISDIR(st.st_mode)) throw Error(write_error(path_, EISDIR));
    const bool device_path = path_.rfind("/dev/", 0) == 0;  // /dev/stdout, /dev/fd/3: what the shell opened
    if ((exists && !S_ISREG(st.st_mode)) || device_path) {  // FIFO, character device, socket: in place
      fd_ = ::open(path_.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
      if (fd_ < 0) throw Error(write_error(path_, errno));
      in_place_ = true;
      buf_.set_fd(fd_);
      return;
    }
    if (exists) {  // follow symbolic links to the file they name; respect a write-protected file
      char real[PATH_MAX + 1];
      if (::realpath(path_.c_str(), real)) target_ = real;
      if (::access(target_.c_str(), W_OK) != 0) throw Error(write_error(path_, errno));
    }
    tmp_ = target_ + ".tmp." + std::to_string(::getpid());
    for (int attempt = 0; attempt < 2 && fd_ < 0; ++attempt) {
      fd_ = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
      if (fd_ < 0 && errno == EEXIST && attempt == 0) ::unlink(tmp_.c_str());  // left by a crashed run of this pid
      else if (fd_ < 0) throw Error(write_error(path_, errno));
    }
    slot_ = detail::claim_temp_slot(tmp_);
    if (exists && ::fchmod(fd_, st.st_mode & 07777) != 0) {
      const int err = errno;
      abort();
      throw Error(write_error(path_, err));
    }
    buf_.set_fd(fd_);
  }
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;
  ~OutputFile() { abort(); }

  std::ostream& stream() { return os_; }
  const std::string& path() const { return path_; }
  /// The errno of the first failed write so far (0: none). Cheap: check it as often as you like.
  int error() const { return buf_.error(); }

  /// Flushes, syncs, closes and renames the temporary over the path. Throws program::Error (the
  /// temporary is then removed and the path keeps its old contents).
  void commit() {
    if (fd_ < 0) throw Error(write_error(path_, EBADF));
    int err = 0;
    os_.flush();
    if (!buf_.drain() || buf_.error()) err = buf_.error() ? buf_.error() : EIO;
    if (!err && !in_place_ && ::fsync(fd_) != 0) err = errno;
    const int fd = fd_;
    fd_ = -1;
    if (::close(fd) != 0 && !err && errno != EINTR) err = errno;
    if (!err && !in_place_ && ::rename(tmp_.c_str(), target_.c_str()) != 0) err = errno;
    if (err) {
      remove_temp();
      throw Error(write_error(path_, err));
    }
    detail::release_temp_slot(slot_);
    slot_ = -1;
    tmp_.clear();
    if (!in_place_) sync_directory();
  }

  /// Gives up: closes and removes the temporary (the path keeps its old contents).
  void abort() noexcept {
    if (fd_ >= 0) {
      ::close(fd_);
      fd_ = -1;
    }
    remove_temp();
  }

 private:
  void remove_temp() noexcept {
    if (!tmp_.empty()) ::unlink(tmp_.c_str());
    tmp_.clear();
    detail::release_temp_slot(slot_);
    slot_ = -1;
  }
  /// The rename is durable once the directory is synced (best effort: some file systems refuse).
  void sync_directory() const noexcept {
    const std::size_t slash = target_.find_last_of('/');
    const std::string dir = slash == std::string::npos ? "." : slash == 0 ? "/" : target_.substr(0, slash);
    const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dfd >= 0) {
      ::fsync(dfd);
      ::close(dfd);
    }
  }

  std::string path_, target_, tmp_;
  int fd_ = -1;
  int slot_ = -1;
  bool in_place_ = false;
  FdStreambuf buf_;
  std::ostream os_;
};

}  // namespace usv_fusion::program

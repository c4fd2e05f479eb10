#pragma once
// The record log's file. Lines are formatted (by the library's LogWriter) into a bounded buffer
// and written with write(2) on a descriptor that never blocks the writer (O_NONBLOCK: a FIFO
// whose reader stops gives EAGAIN, not a stall). A sentence counts as recorded once write() has
// taken its line end. A failed write (disk full, EIO, a pipe whose reader left) is kept as the
// current error and retried at the next flush, the unwritten lines waiting in the buffer; a line
// that does not fit is lost and counted, and a comment in the file says how many were lost there.
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <ostream>
#include <streambuf>
#include <string>
#include <string_view>

#include "usv_fusion/replay/log.hpp"

namespace usv_fusiond {

class RecordFile {
 public:
  static constexpr std::size_t kBufferBytes = std::size_t{1} << 20;  // ~3 min of the three sensors
  static constexpr std::size_t kFlushBytes = std::size_t{64} << 10;  // write at once beyond this

  RecordFile() : buf_(text_, kBufferBytes), out_(&buf_), writer_(out_) {
    text_.reserve(kBufferBytes);
    kinds_.reserve(kBufferBytes / kShortestLine);
  }
  RecordFile(const RecordFile&) = delete;
  RecordFile& operator=(const RecordFile&) = delete;
  ~RecordFile() {
    if (fd_ >= 0) ::close(fd_);
  }

  /// Creates (or truncates) the file; false with errno's text in `error`.
  bool open(const std::string& path, std::string& error) {
    fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, kFileMode);
    if (fd_ < 0) {
      error = std::strerror(errno);
      return false;
    }
    const int flags = ::fcntl(fd_, F_GETFL);
    if (flags >= 0) ::fcntl(fd_, F_SETFL, flags | O_NONBLOCK);
    return true;
  }
  bool is_open() const { return fd_ >= 0; }

  /// A "# text" line (the header, the end); not a sentence.
  void comment(std::string_view text) { append([&] { writer_.comment(text); }, false); }

  /// One sentence; false when it was lost (the buffer is full, or LogWriter refused it).
  bool sentence(double t, std::string_view source, std::string_view sentence) {
    if (lost_here_ > 0 && !note_loss()) return lose();
    return append([&] { writer_.write(t, source, sentence); }, true) || lose();
  }

  /// Writes what is buffered, as far as the file takes it.
  void flush() {
    std::size_t off = 0;
    while (off < text_.size()) {
      const ssize_t n = ::write(fd_, text_.data() + off, text_.size() - off);
      if (n > 0) {
        account(off, static_cast<std::size_t>(n));
        off += static_cast<std::size_t>(n);
        bytes_ += static_cast<std::uint64_t>(n);
        continue;
      }
      if (n < 0 && errno == EINTR) continue;
      if (n < 0 && errno == EAGAIN) break;  // a pipe that is full: the next flush
      error_ = n < 0 ? errno : EIO;
      ++errors_;
      break;
    }
    text_.erase(0, off);
    kinds_.erase(0, kinds_head_);
    kinds_head_ = 0;
    if (off > 0 && text_.empty()) error_ = 0;  // everything is out: the file takes lines again
  }
  bool wants_flush() const { return text_.size() >= kFlushBytes; }

  /// The last flush before close: what still waits is lost (and counted); then fsync and close.
  void close() {
    if (fd_ < 0) return;
    flush();
    lost_ += sentences_buffered_;
    sentences_buffered_ = 0;
    text_.clear();
    kinds_.clear();
    kinds_head_ = 0;
    ::fsync(fd_);  // durable; a FIFO answers EINVAL, which changes nothing
    ::close(fd_);
    fd_ = -1;
  }

  std::uint64_t written() const { return written_; }   // sentences the file has taken
  std::uint64_t bytes() const { return bytes_; }       // bytes the file has taken
  std::uint64_t lost() const { return lost_; }         // sentences never written
  std::uint64_t buffered() const { return sentences_buffered_; }
  std::uint64_t errors() const { return errors_; }     // failed write() calls
  int error() const { return error_; }                 // the current failure's errno, 0: none

 private:
  static constexpr mode_t kFileMode = 0644;
  static constexpr std::size_t kShortestLine = 16;  // "<t> <src> $..*hh": for the reserve only

  /// Appends to a string up to a capacity; past it, fails and remembers so.
  class BoundedBuf : public std::streambuf {
   public:
    BoundedBuf(std::string& s, std::size_t cap) : s_(s), cap_(cap) {}
    bool overflowed = false;

   protected:
    int_type overflow(int_type c) override {
      if (traits_type::eq_int_type(c, traits_type::eof())) return traits_type::not_eof(c);
      if (s_.size() + 1 > cap_) {
        overflowed = true;
        return traits_type::eof();
      }
      s_.push_back(traits_type::to_char_type(c));
      return c;
    }
    std::streamsize xsputn(const char* p, std::streamsize n) override {
      if (s_.size() + static_cast<std::size_t>(n) > cap_) {
        overflowed = true;
        return 0;
      }
      s_.append(p, static_cast<std::size_t>(n));
      return n;
    }

   private:
    std::string& s_;
    std::size_t cap_;
  };

  template <class Write>
  bool append(Write&& write, bool is_sentence) {
    const std::size_t before = text_.size();
    buf_.overflowed = false;
    bool ok = true;
    try {
      write();
    } catch (const std::exception&) {
      ok = false;
    }
    out_.clear();
    if (!ok || buf_.overflowed) {
      text_.resize(before);  // no partial line
      return false;
    }
    kinds_ += is_sentence ? 'S' : 'C';
    if (is_sentence) ++sentences_buffered_;
    return true;
  }

  bool lose() {
    ++lost_;
    ++lost_here_;
    return false;
  }

  /// The comment that marks where lines were lost, before the next line that fits.
  bool note_loss() {
    const std::uint64_t n = lost_here_;
    lost_here_ = 0;
    if (append([&] { writer_.comment("lost " + std::to_string(n) + " sentences here (record buffer full)"); }, false))
      return true;
    lost_here_ = n;
    return false;
  }

  /// Counts the lines whose end is in text_[off, off + n).
  void account(std::size_t off, std::size_t n) {
    for (std::size_t i = off; i < off + n; ++i) {
      if (text_[i] != '\n') continue;
      if (kinds_head_ < kinds_.size() && kinds_[kinds_head_++] == 'S') {
        ++written_;
        --sentences_buffered_;
      }
    }
  }

  int fd_ = -1;
  std::string text_;   // formatted, not yet written
  std::string kinds_;  // per buffered line: 'S' sentence, 'C' comment
  std::size_t kinds_head_ = 0;  // kinds_[0, head) are written
  BoundedBuf buf_;
  std::ostream out_;
  usv_fusion::LogWriter writer_;
  std::uint64_t bytes_ = 0;
  std::uint64_t written_ = 0, lost_ = 0, lost_here_ = 0, sentences_buffered_ = 0, errors_ = 0;
  int error_ = 0;
};

}  // namespace usv_fusiond

#pragma once
// Bytes from a control connection -> lines, each at most max_length bytes (no I/O; the buffer is
// reserved once). A line ends at LF; a CR before it is dropped. A longer line is not kept: its
// bytes are discarded up to the next LF and it is reported once, as too long.
#include <cstddef>
#include <string>
#include <string_view>

namespace usv_fusiond {

class LineAssembler {
 public:
  explicit LineAssembler(std::size_t max_length) : max_(max_length) { buf_.reserve(max_length); }

  /// Calls on_line(std::string_view line, bool too_long) for every line completed by `bytes`
  /// (line is empty when too_long).
  template <class F> void feed(std::string_view bytes, F&& on_line) {
    for (char c : bytes) {
      if (c == '\n') {
        if (overflow_) {
          overflow_ = false;
          on_line(std::string_view(), true);
        } else {
          std::string_view l(buf_);
          if (!l.empty() && l.back() == '\r') l.remove_suffix(1);
          on_line(l, false);
        }
        buf_.clear();
        continue;
      }
      if (overflow_) continue;
      if (buf_.size() >= max_) {
        overflow_ = true;
        buf_.clear();
        continue;
      }
      buf_.push_back(c);
    }
  }

  /// Bytes of an incomplete line held (0 while discarding an overlong one).
  std::size_t pending() const { return buf_.size(); }
  bool discarding() const { return overflow_; }

 private:
  std::size_t max_;
  std::string buf_;
  bool overflow_ = false;
};

}  // namespace usv_fusiond

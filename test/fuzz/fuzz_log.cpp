// Fuzz target: the log reader (format_reader.hpp FormatLogReader; LogReader for the usv format), as
// fuse_log reads a file or a pipe, in each of the formats usv, nmea, stamped and auto.
// Input: byte 0 chooses how the stream delivers its bytes (all buffered, or in pieces of 1..N as a
// pipe does); the rest is the log text. Invariants checked (a failure aborts):
//   - the lines read do not depend on how the stream delivers its bytes;
//   - every input line is counted once: lines = comments + blank + timestamped + raw + malformed;
//   - a line returned ok has a non-empty sentence without line breaks ('$' or '!' first when it
//     has no time), a finite time when it has one, and a source exactly when it has a time; no
//     view is longer than kMaxLogLineLength;
//   - line numbers increase; a clean end of input leaves no read error;
//   - nmea: the times given to raw sentences never decrease, and the timer's counts add up to
//     the sentences read.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <sstream>
#include <streambuf>
#include <string>
#include <string_view>
#include <vector>

#include <usv_fusion/replay/format_reader.hpp>

#include "fuzz_check.hpp"

using namespace usv_fusion;

namespace {

/// A stream buffer that hands out its text in pieces: in_avail() shows only the current piece,
/// as a pipe shows only what has arrived.
class PieceBuf : public std::streambuf {
 public:
  PieceBuf(std::string_view s, unsigned seed) : s_(s), x_(seed * 2654435761u + 7u), max_(1 + seed % 61) {}

 protected:
  int_type underflow() override {
    if (gptr() < egptr()) return traits_type::to_int_type(*gptr());
    if (pos_ >= s_.size()) return traits_type::eof();
    x_ = x_ * 1664525u + 1013904223u;
    const std::size_t n = std::min<std::size_t>(1 + (x_ >> 8) % max_, s_.size() - pos_);
    char* b = const_cast<char*>(s_.data()) + pos_;
    setg(b, b, b + n);
    pos_ += n;
    return traits_type::to_int_type(*gptr());
  }

 private:
  std::string_view s_;
  std::size_t pos_ = 0;
  std::uint32_t x_;
  std::size_t max_;
};

struct Line {
  std::size_t line_no;
  std::optional<double> t;
  std::string source, sentence;
  LogError error;
  bool operator==(const Line& o) const {
    return line_no == o.line_no && t == o.t && source == o.source && sentence == o.sentence && error == o.error;
  }
};

std::vector<Line> read_all(std::istream& in, LogCounters& counters, LogFormat format) {
  std::vector<Line> out;
  LogReadOptions o;
  o.format = format;
  FormatLogReader reader(in, o);
  LogLine l;
  std::size_t last_no = 0;
  std::optional<double> last_t;
  while (reader.next(l)) {
    FUZZ_CHECK(l.line_no > last_no);
    last_no = l.line_no;
    FUZZ_CHECK(l.sentence.size() <= kMaxLogLineLength && l.source.size() <= kMaxLogLineLength);
    if (l.ok()) {
      FUZZ_CHECK(!l.sentence.empty());
      // A raw line is a sentence; a timestamped line's third token is checked by the decoder.
      if (!l.t) FUZZ_CHECK(l.sentence[0] == '$' || l.sentence[0] == '!');
      FUZZ_CHECK(l.sentence.find_first_of("\r\n") == std::string_view::npos);
      FUZZ_CHECK(!l.t || std::isfinite(*l.t));
      FUZZ_CHECK(l.t.has_value() == !l.source.empty());
    }
    if (reader.report().format == LogFormat::nmea && l.ok() && l.t) {
      FUZZ_CHECK(!last_t || *l.t >= *last_t);
      last_t = l.t;
    }
    out.push_back(Line{l.line_no, l.t, std::string(l.source), std::string(l.sentence), l.error});
  }
  FUZZ_CHECK(!reader.read_error());
  const LogReport report = reader.report();
  const LogCounters& c = report.lines;
  if (report.format == LogFormat::nmea) {
    const NmeaTimeCounters& n = report.nmea_times;
    FUZZ_CHECK(n.timed() + n.untimed == c.timestamped + c.raw);
    FUZZ_CHECK(n.timed() == c.timestamped);
  }
  FUZZ_CHECK(c.lines == c.comments + c.blank + c.timestamped + c.raw + c.malformed);
  FUZZ_CHECK(c.timestamped + c.raw + c.malformed == out.size());
  FUZZ_CHECK(c.lines >= last_no);
  counters = c;
  return out;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string_view text(reinterpret_cast<const char*>(data + 1), size - 1);

  for (LogFormat format : {LogFormat::usv, LogFormat::nmea, LogFormat::stamped, LogFormat::automatic}) {
    std::istringstream whole{std::string(text)};
    LogCounters cw;
    const std::vector<Line> a = read_all(whole, cw, format);

    PieceBuf buf(text, data[0]);
    std::istream piecewise(&buf);
    LogCounters cp;
    const std::vector<Line> b = read_all(piecewise, cp, format);
    FUZZ_CHECK(a == b);
    FUZZ_CHECK(cw.lines == cp.lines && cw.comments == cp.comments && cw.blank == cp.blank);
  }
  return 0;
}

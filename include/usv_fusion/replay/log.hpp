#pragma once
// Sensor logs: text, one sentence per line, in one of the formats of replay/log_format.hpp. The
// project's own format (usv) is
//     <t> <source> <sentence>
// t: receive time, decimal seconds on one monotonic time base; source: a device token (gps,
// compass, imu, ...); a line whose first non-blank character is '#' is a comment. Raw NMEA
// captures (lines starting with '$' or '!') are read too, with t and source empty. Line
// recognition is per line, so a file may mix both; a line that is neither is LogError::not_nmea.
// The other formats: nmea (raw sentences only; their times come from replay/nmea_timer.hpp) and
// stamped ("<ISO-8601 or Unix time> [<source>] <sentence>", the source routed from the sentence
// when absent, replay/source_routing.hpp).
// Lines end at LF, CR or CR LF, in any mixture (old loggers write CR only).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <ios>
#include <istream>
#include <optional>
#include <ostream>
#include <stdexcept>
#include <streambuf>
#include <string_view>
#include <system_error>

#include "usv_fusion/nmea/fields.hpp"
#include "usv_fusion/replay/log_format.hpp"
#include "usv_fusion/replay/source_routing.hpp"
#include "usv_fusion/replay/time_stamp.hpp"

namespace usv_fusion {

/// Longest log line read; longer lines are rejected (LogError::too_long) and skipped, so a
/// stream without line breaks never grows a buffer. Room for time, source and a sentence of
/// nmea::kMaxSentenceLength with plenty to spare.
inline constexpr std::size_t kMaxLogLineLength = 512;

enum class LogError : std::uint8_t {
  none = 0,
  too_long,     // line longer than kMaxLogLineLength
  bad_time,     // the time is not a finite decimal number ("nan", "inf", "1e400", "1.2.3"), or
                // the line is shaped "<t> <source> $..." with a first token that is not a time
                // (stamped: "<stamp> $..." with a stamp that is neither ISO-8601 nor Unix time)
  no_source,    // a time but no source token
  no_sentence,  // a time and a source but no sentence
  not_nmea,     // neither a sentence ('$' or '!' first) nor a timestamped line: stray text, or
                // a fragment such as a capture that starts mid-sentence
};

constexpr const char* to_string(LogError e) {
  switch (e) {
    case LogError::none: return "none";
    case LogError::too_long: return "too_long";
    case LogError::bad_time: return "bad_time";
    case LogError::no_source: return "no_source";
    case LogError::no_sentence: return "no_sentence";
    case LogError::not_nmea: return "not_nmea";
  }
  return "unknown";
}

struct LogLine {
  std::size_t line_no = 0;     // 1-based line number in the input
  std::optional<double> t;     // empty for raw NMEA lines
  std::string_view source;     // empty for raw NMEA lines
  std::string_view sentence;   // without the line ending; valid until the next next()
  LogError error = LogError::none;
  bool ok() const { return error == LogError::none; }
};

struct LogCounters {
  std::uint64_t lines = 0;        // every input line, including skipped ones
  std::uint64_t comments = 0;
  std::uint64_t blank = 0;
  std::uint64_t timestamped = 0;  // well-formed "<t> <source> <sentence>"
  std::uint64_t raw = 0;          // lines without a time
  std::uint64_t malformed = 0;    // returned with an error
};

namespace detail {
constexpr bool is_blank(char c) { return c == ' ' || c == '\t'; }
constexpr char lower_ascii(char c) { return (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : c; }
constexpr bool equals_lower(std::string_view s, std::string_view lower) {
  if (s.size() != lower.size()) return false;
  for (std::size_t i = 0; i < s.size(); ++i)
    if (lower_ascii(s[i]) != lower[i]) return false;
  return true;
}
/// A token written as a number, finite or not: [+-] then digits, '.', exponent characters
/// only (at least one digit), or inf / infinity / nan / nan(...) in any case.
constexpr bool number_like(std::string_view tok) {
  if (!tok.empty() && (tok[0] == '+' || tok[0] == '-')) tok.remove_prefix(1);
  if (equals_lower(tok, "inf") || equals_lower(tok, "infinity") || equals_lower(tok, "nan") ||
      (tok.size() >= 4 && equals_lower(tok.substr(0, 4), "nan(") && tok.back() == ')'))
    return true;
  bool digit = false;
  for (char c : tok) {
    if (c >= '0' && c <= '9') digit = true;
    else if (c != '.' && c != 'e' && c != 'E' && c != '+' && c != '-') return false;
  }
  return digit;
}
}  // namespace detail

/// Reads lines from a stream. It buffers what it has read (4 KiB): do not read the same stream
/// elsewhere while a reader uses it. No allocation.
class LogReader {
 public:
  /// format automatic: the first line that is not a comment or blank decides (format() then says
  /// which; lines before one that decides are read as usv).
  explicit LogReader(std::istream& in, LogFormat format = LogFormat::usv) : in_(in), format_(format) {}

  /// Next non-comment, non-blank line. false at the end of input or on a read error
  /// (read_error() then says why). A malformed line still returns true, with out.error set
  /// (and counted).
  bool next(LogLine& out) {
    for (;;) {
      bool too_long = false;
      std::string_view line;
      if (!read_line(line, too_long)) return false;
      ++counters_.lines;
      out = LogLine{};
      out.line_no = line_no_;
      if (too_long) {
        ++counters_.malformed;
        out.error = LogError::too_long;
        return true;
      }
      std::size_t i = 0;
      while (i < line.size() && detail::is_blank(line[i])) ++i;
      line.remove_prefix(i);
      if (line.empty()) {
        ++counters_.blank;
        continue;
      }
      if (line[0] == '#') {
        ++counters_.comments;
        continue;
      }
      if (format_ == LogFormat::automatic)
        if (const auto f = detect_log_format(line)) format_ = *f;
      switch (format_) {
        case LogFormat::automatic:
        case LogFormat::usv: parse(line, out); break;
        case LogFormat::nmea: parse_raw(line, out); break;
        case LogFormat::stamped: parse_stamped(line, out); break;
      }
      if (out.error != LogError::none) ++counters_.malformed;
      else if (out.t) ++counters_.timestamped;
      else ++counters_.raw;
      return true;
    }
  }

  const LogCounters& counters() const { return counters_; }
  LogFormat format() const { return format_; }

  /// The reason reading stopped early (e.g. "Is a directory"), empty after a clean end of input.
  const std::error_code& read_error() const { return read_error_; }

 private:
  /// One line into buf_, without its line end (LF, CR or CR LF). A line longer than
  /// kMaxLogLineLength is consumed to its end and flagged. false at the end of input or on a
  /// read error.
  bool read_line(std::string_view& line, bool& too_long) {
    if (done_) return false;
    std::size_t n = 0;
    bool any = false;  // a byte of this line (or its line end) was read
    for (;;) {
      if (bpos_ == bend_ && !refill()) {
        if (read_error_ || !any) return false;
        break;  // last line without a line end
      }
      if (after_cr_) {  // skip the LF of a CR LF, even when a refill split the pair
        after_cr_ = false;
        if (block_[bpos_] == '\n') {
          ++bpos_;
          continue;
        }
      }
      const char* const p = block_.data() + bpos_;
      const char* const e = block_.data() + bend_;
      const char* const q = block_.data() + next_eol();
      const std::size_t run = static_cast<std::size_t>(q - p);
      const std::size_t keep = std::min(run, kMaxLogLineLength - n);
      std::memcpy(buf_.data() + n, p, keep);
      n += keep;
      if (keep < run) too_long = true;
      bpos_ += run;
      any = any || run > 0;
      if (q != e) {
        ++bpos_;
        after_cr_ = (*q == '\r');
        break;
      }
    }
    ++line_no_;
    line = std::string_view(buf_.data(), n);
    return true;
  }

  /// Index in block_ of the first CR or LF at or after bpos_ (bend_ when none). memchr for each,
  /// remembered until passed, so a file with only one of them is scanned once.
  std::size_t next_eol() {
    auto find = [this](char c, std::size_t& at) {
      if (at >= bpos_ && at != kNotSearched) return;
      const void* f = std::memchr(block_.data() + bpos_, c, bend_ - bpos_);
      at = f ? static_cast<std::size_t>(static_cast<const char*>(f) - block_.data()) : bend_;
    };
    find('\n', next_lf_);
    find('\r', next_cr_);
    return std::min(next_lf_, next_cr_);
  }

  /// Next bytes of the stream into block_: what is buffered or known to be waiting (no
  /// blocking beyond one byte, so a live pipe is read as it arrives). false at the end of
  /// input or on a read error (read_error_ set); the stream's eofbit / badbit is set.
  bool refill() {
    bpos_ = bend_ = 0;
    next_lf_ = next_cr_ = kNotSearched;
    try {
      std::streambuf* sb = in_.rdbuf();
      if (!sb) throw std::ios_base::failure("no stream buffer");
      const std::streamsize avail = sb->in_avail();
      if (avail > 0) {
        const auto want = std::min<std::streamsize>(avail, static_cast<std::streamsize>(block_.size()));
        bend_ = static_cast<std::size_t>(sb->sgetn(block_.data(), want));
      }
      if (bend_ == 0) {
        const int c = sb->sbumpc();  // blocks for one byte, or end of input
        if (c != std::char_traits<char>::eof()) block_[bend_++] = static_cast<char>(c);
      }
    } catch (const std::ios_base::failure& e) {
      read_error_ = e.code();
      if (!read_error_) read_error_ = std::make_error_code(std::io_errc::stream);
      set_state(std::ios_base::badbit);
      done_ = true;
      return false;
    }
    if (bend_ == 0) {
      set_state(std::ios_base::eofbit);
      done_ = true;
      return false;
    }
    return true;
  }

  void set_state(std::ios_base::iostate bits) {
    try {
      in_.setstate(bits);
    } catch (...) {  // the stream's exception mask: the state is set, the reader reports itself
    }
  }

  static void parse(std::string_view line, LogLine& out) {
    if (line[0] == '$' || line[0] == '!') {
      out.sentence = line;  // raw NMEA
      return;
    }
    std::size_t i = 0;
    while (i < line.size() && !detail::is_blank(line[i])) ++i;
    const std::string_view tok = line.substr(0, i);
    while (i < line.size() && detail::is_blank(line[i])) ++i;
    std::size_t j = i;
    while (j < line.size() && !detail::is_blank(line[j])) ++j;
    const std::string_view source = line.substr(i, j - i);
    while (j < line.size() && detail::is_blank(line[j])) ++j;
    std::string_view sentence = line.substr(j);
    while (!sentence.empty() && detail::is_blank(sentence.back())) sentence.remove_suffix(1);

    // The time: [+-]digits[.digits], finite (correctly rounded, as from_chars; no "inf", "nan", "1e5").
    double t = 0.0;
    const bool is_time = nmea::parse_decimal(tok, t) && std::isfinite(t);
    if (!is_time) {
      const bool shaped = !source.empty() && !sentence.empty() && (sentence[0] == '$' || sentence[0] == '!');
      out.error = (detail::number_like(tok) || shaped) ? LogError::bad_time : LogError::not_nmea;
      out.sentence = line;
      return;
    }
    out.t = t;
    out.source = source;
    if (out.source.empty()) {
      out.error = LogError::no_source;
      return;
    }
    out.sentence = sentence;
    if (out.sentence.empty()) out.error = LogError::no_sentence;
  }

  /// nmea: a sentence, or not_nmea.
  static void parse_raw(std::string_view line, LogLine& out) {
    out.sentence = line;
    if (line[0] != '$' && line[0] != '!') out.error = LogError::not_nmea;
  }

  /// stamped: "<stamp> <sentence>" or "<stamp> <source> <sentence>"; a raw sentence has no time.
  static void parse_stamped(std::string_view line, LogLine& out) {
    if (line[0] == '$' || line[0] == '!') {
      out.sentence = line;
      return;
    }
    std::size_t i = 0;
    while (i < line.size() && !detail::is_blank(line[i])) ++i;
    const std::string_view tok = line.substr(0, i);
    while (i < line.size() && detail::is_blank(line[i])) ++i;
    std::string_view rest = line.substr(i);
    while (!rest.empty() && detail::is_blank(rest.back())) rest.remove_suffix(1);
    const std::optional<double> t = parse_time_stamp(tok);
    if (!t || !std::isfinite(*t)) {
      const bool shaped = !rest.empty() && (rest[0] == '$' || rest[0] == '!');
      out.error = (shaped || detail::number_like(tok)) ? LogError::bad_time : LogError::not_nmea;
      out.sentence = line;
      return;
    }
    out.t = *t;
    if (!rest.empty() && rest[0] != '$' && rest[0] != '!') {  // a source token
      std::size_t j = 0;
      while (j < rest.size() && !detail::is_blank(rest[j])) ++j;
      out.source = rest.substr(0, j);
      while (j < rest.size() && detail::is_blank(rest[j])) ++j;
      out.sentence = rest.substr(j);
    } else {
      out.sentence = rest;
      if (!rest.empty()) out.source = routed_source(rest);
    }
    if (out.sentence.empty()) out.error = LogError::no_sentence;
  }

  std::istream& in_;
  LogFormat format_;
  std::array<char, kMaxLogLineLength> buf_{};
  std::array<char, 4096> block_{};  // bytes read from the stream, [bpos_, bend_) not yet used
  std::size_t bpos_ = 0, bend_ = 0;
  static constexpr std::size_t kNotSearched = static_cast<std::size_t>(-1);
  std::size_t next_lf_ = kNotSearched, next_cr_ = kNotSearched;  // next_eol()'s memo
  std::size_t line_no_ = 0;
  bool after_cr_ = false;  // the last line ended at a CR: skip one LF that follows
  bool done_ = false;
  std::error_code read_error_;
  LogCounters counters_;
};

class LogWriter {
 public:
  explicit LogWriter(std::ostream& out) : out_(out) {}

  /// Write "<t> <source> <sentence>\n"; t with 6 decimals (microseconds, round-trips through
  /// LogReader to within 0.5 us), locale-independent. The sentence's line ending is dropped.
  /// Throws std::invalid_argument for a non-finite t, an empty source or one with blanks,
  /// or a sentence containing a line break (each would make an unreadable line).
  void write(double t, std::string_view source, std::string_view sentence) {
    if (!std::isfinite(t)) throw std::invalid_argument("LogWriter: non-finite time");
    if (source.empty() || source.find_first_of(" \t\r\n#") != std::string_view::npos)
      throw std::invalid_argument("LogWriter: source must be a non-empty token");
    while (!sentence.empty() && (sentence.back() == '\n' || sentence.back() == '\r'))
      sentence.remove_suffix(1);
    if (sentence.find_first_of("\r\n") != std::string_view::npos)
      throw std::invalid_argument("LogWriter: sentence contains a line break");
    char buf[64];
    auto r = std::to_chars(buf, buf + sizeof buf, t, std::chars_format::fixed, 6);
    out_.write(buf, r.ptr - buf);
    out_.put(' ');
    out_.write(source.data(), static_cast<std::streamsize>(source.size()));
    out_.put(' ');
    out_.write(sentence.data(), static_cast<std::streamsize>(sentence.size()));
    out_.put('\n');
  }

  /// Write a comment line "# text".
  void comment(std::string_view text) {
    out_.write("# ", 2);
    out_.write(text.data(), static_cast<std::streamsize>(text.size()));
    out_.put('\n');
  }

 private:
  std::ostream& out_;
};

}  // namespace usv_fusion

#pragma once
// Times for a raw NMEA capture, which has none (docs/logs.md):
//   - A sentence whose UTC (GGA, RMC, GLL, ZDA) is later than every UTC before it is received at
//     that UTC: an anchor. A UTC that does not advance (GLL after GGA of one epoch, ZDA after RMC)
//     is not an anchor.
//   - The lines between two anchors get times spread over the interval by their position: the
//     line count, or with a baud rate the bytes on the wire.
//   - Lines before the first anchor or after the last one are extrapolated at the configured
//     rate (sentences per second, or the baud rate), else at the rate observed between the first
//     and the last anchor; with neither they have no time (counted, as a raw line always was).
//   - Without any UTC in the first kMaxPending lines and a configured rate, the clock runs on the
//     rate alone from 0, and UTC is not used after.
// A date (RMC, ZDA) puts the times on Unix time; the first line is handed on once one is known, or
// after three anchors without one (the times are then seconds of the first UTC day). Lines wait until their time is decided, at
// most kMaxPending of them; then the oldest are decided as above. Order is kept, error lines
// included.
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <optional>
#include <vector>

#include "usv_fusion/replay/log.hpp"
#include "usv_fusion/replay/nmea_clock.hpp"
#include "usv_fusion/replay/source_routing.hpp"

namespace usv_fusion {

struct NmeaTimerOptions {
  double sentence_rate_hz = 0.0;  // > 0: sentences per second where there is no UTC
  double baud = 0.0;              // > 0: the line's baud rate (10 bits a byte): positions in bytes
  bool lenient_checksum = false;  // a sentence without a checksum may carry the UTC
};

/// How the sentences of a raw capture got their times; they add up to the sentences read.
struct NmeaTimeCounters {
  std::uint64_t from_utc = 0;      // anchors: their own UTC
  std::uint64_t between = 0;       // spread between two anchors
  std::uint64_t extrapolated = 0;  // before the first or after the last anchor, at the rate
  std::uint64_t untimed = 0;       // no UTC and no rate: no time (the replay counts them as without time)
  std::uint64_t utc_not_advancing = 0;  // sentences whose UTC was not later than the clock (among the above)
  double observed_rate = 0.0;      // positions per second between the first and the last anchor (0: none)
  bool by_bytes = false;           // positions are bytes (a baud rate given), else lines
  std::uint64_t timed() const { return from_utc + between + extrapolated; }
};

class NmeaTimer {
 public:
  static constexpr std::size_t kMaxPending = 2048;

  explicit NmeaTimer(const NmeaTimerOptions& o) : opt_(o), ring_(kMaxPending) { counters_.by_bytes = o.baud > 0.0; }

  /// No room for push(): decide() and pop() first.
  bool full() const { return size_ == kMaxPending; }

  /// Takes one line the reader returned (copied); not when full().
  void push(const LogLine& line) {
    Entry& e = ring_[(head_ + size_++) % kMaxPending];
    e.meta = line;
    e.len = std::min(line.sentence.size(), e.text.size());
    std::memcpy(e.text.data(), line.sentence.data(), e.len);
    e.meta.sentence = {};
    e.meta.source = {};  // a view into the reader's buffer; routed again when handed on
    if (!line.ok() || line.t) {  // an error, or a line with its own time: passed on as it is
      e.state = State::passed;
      return;
    }
    const std::string_view text(e.text.data(), e.len);
    pos_ += opt_.baud > 0.0 ? static_cast<double>(e.len + 2) : 1.0;  // + CR LF
    e.pos = pos_;
    e.state = State::waiting;
    if (on_rate_only_) {
      set_time(e, last_t_ + (e.pos - last_pos_) / opt_rate(), counters_.extrapolated);
      last_t_ = e.t;
      last_pos_ = e.pos;
      return;
    }
    const SentenceTime st = sentence_time(text, opt_.lenient_checksum);
    if (!st.utc_s) return;
    const double c = clock_.continuous(*st.utc_s);
    if (st.day) clock_.date(*st.day, c);
    if ((anchors_ > 0 && !(c > last_anchor_t_)) || (have_ref_ && !(c > last_t_))) {
      ++counters_.utc_not_advancing;
      return;
    }
    anchor(e, c);
  }

  /// The oldest line if its time is decided (its sentence valid until the next pop()).
  bool pop(LogLine& out) {
    if (size_ == 0) return false;
    Entry& e = ring_[head_];
    if (e.state == State::waiting) return false;
    if (!offset_) {
      if (!clock_.unix_offset() && anchors_ < 3 && !decided_) return false;  // a date may follow
      offset_ = clock_.unix_offset().value_or(0.0);
    }
    out = e.meta;
    std::memcpy(out_.data(), e.text.data(), e.len);
    out.sentence = std::string_view(out_.data(), e.len);
    if (e.state == State::timed) {
      out.t = e.t + *offset_;
      out.source = routed_source(out.sentence);
    }
    head_ = (head_ + 1) % kMaxPending;
    --size_;
    return true;
  }

  /// Decides every waiting line now (at the end of the input, or when full()): extrapolated at
  /// the rate, else no time.
  void decide() {
    decided_ = true;
    decide_waiting();
  }

  const NmeaTimeCounters& counters() const { return counters_; }

 private:
  enum class State : std::uint8_t { waiting, timed, untimed, passed };
  struct Entry {
    LogLine meta;
    std::array<char, kMaxLogLineLength> text{};
    std::size_t len = 0;
    double pos = 0.0, t = 0.0;
    State state = State::passed;
  };

  double opt_rate() const {
    if (opt_.baud > 0.0) return opt_.baud / 10.0;
    return opt_.sentence_rate_hz > 0.0 ? opt_.sentence_rate_hz : 0.0;
  }
  /// The rate for extrapolation: configured, else observed (0: none).
  double rate() const { return opt_rate() > 0.0 ? opt_rate() : counters_.observed_rate; }

  void set_time(Entry& e, double t, std::uint64_t& counter) {
    e.t = t;
    e.state = State::timed;
    ++counter;
  }

  template <class F> void for_waiting(F&& f) {
    for (std::size_t i = 0; i < size_; ++i) {
      Entry& e = ring_[(head_ + i) % kMaxPending];
      if (e.state == State::waiting) f(e);
    }
  }

  void anchor(Entry& a, double c) {
    set_time(a, c, counters_.from_utc);
    if (anchors_ == 0) {
      first_anchor_t_ = c;
      first_anchor_pos_ = a.pos;
      if (opt_rate() > 0.0) decide_before_first(opt_rate());
    } else {
      for_waiting([&](Entry& e) {
        if (e.pos > last_pos_ && e.pos < a.pos)
          set_time(e, last_t_ + (c - last_t_) * (e.pos - last_pos_) / (a.pos - last_pos_), counters_.between);
      });
      counters_.observed_rate = (a.pos - first_anchor_pos_) / (c - first_anchor_t_);
      decide_before_first(rate());
    }
    ++anchors_;
    last_anchor_t_ = last_t_ = c;
    last_pos_ = a.pos;
    have_ref_ = true;
  }

  void decide_before_first(double r) {
    for_waiting([&](Entry& e) {
      if (e.pos < first_anchor_pos_) set_time(e, first_anchor_t_ - (first_anchor_pos_ - e.pos) / r, counters_.extrapolated);
    });
  }

  void decide_waiting() {
    if (!have_ref_ && opt_rate() > 0.0) {  // no UTC so far: the rate alone, from 0
      on_rate_only_ = have_ref_ = true;
      last_t_ = last_pos_ = 0.0;
    }
    const double r = rate();
    for_waiting([&](Entry& e) {
      if (!have_ref_ || !(r > 0.0)) {
        e.state = State::untimed;
        ++counters_.untimed;
      } else if (anchors_ > 0 && e.pos < first_anchor_pos_) {
        set_time(e, first_anchor_t_ - (first_anchor_pos_ - e.pos) / r, counters_.extrapolated);
      } else {
        set_time(e, last_t_ + (e.pos - last_pos_) / r, counters_.extrapolated);
        last_t_ = e.t;
        last_pos_ = e.pos;
      }
    });
  }

  NmeaTimerOptions opt_;
  std::vector<Entry> ring_;
  std::size_t head_ = 0, size_ = 0;
  std::array<char, kMaxLogLineLength> out_{};
  UtcClock clock_;
  std::optional<double> offset_;  // Unix time minus the clock's, fixed at the first line handed on
  double pos_ = 0.0;              // position of the latest sentence (lines, or bytes with a baud rate)
  std::uint64_t anchors_ = 0;
  double first_anchor_t_ = 0.0, first_anchor_pos_ = 0.0, last_anchor_t_ = 0.0;
  bool have_ref_ = false;         // last_t_ / last_pos_: the latest line with a time
  double last_t_ = 0.0, last_pos_ = 0.0;
  bool on_rate_only_ = false;
  bool decided_ = false;          // decide() was called
  NmeaTimeCounters counters_;
};

}  // namespace usv_fusion

#pragma once
// FormatLogReader: a sensor log in any of the formats of replay/log_format.hpp, as LogLines with
// receive times. usv and stamped lines carry their own; raw NMEA sentences get theirs from
// NmeaTimer. With the usv format it is exactly LogReader.
#include <istream>
#include <memory>
#include <system_error>

#include "usv_fusion/replay/log.hpp"
#include "usv_fusion/replay/log_format.hpp"
#include "usv_fusion/replay/nmea_timer.hpp"

namespace usv_fusion {

struct LogReadOptions {
  LogFormat format = LogFormat::usv;
  NmeaTimerOptions nmea;  // the nmea format's rates
};

/// What a read log held: its format (as detected for automatic) and counts.
struct LogReport {
  LogFormat format = LogFormat::usv;
  LogCounters lines;             // timestamped: lines with a time, from the log or from the timer
  NmeaTimeCounters nmea_times;   // the nmea format only
};

class FormatLogReader {
 public:
  FormatLogReader(std::istream& in, const LogReadOptions& o) : reader_(in, o.format), nmea_(o.nmea) {}

  /// As LogReader::next().
  bool next(LogLine& out) {
    if (reader_.format() == LogFormat::usv) return reader_.next(out);
    for (;;) {
      if (timer_ && timer_->pop(out)) return true;
      if (timer_ && timer_->full()) {
        timer_->decide();
        continue;
      }
      if (!reader_.next(line_)) {
        if (timer_ && !decided_) {
          decided_ = true;
          timer_->decide();
          continue;
        }
        return false;
      }
      if (reader_.format() != LogFormat::nmea) {
        out = line_;
        return true;
      }
      if (!timer_) timer_ = std::make_unique<NmeaTimer>(nmea_);
      timer_->push(line_);
    }
  }

  LogReport report() const {
    LogReport r;
    r.format = reader_.format();
    r.lines = reader_.counters();
    if (timer_) {
      r.nmea_times = timer_->counters();
      const std::uint64_t timed = r.nmea_times.timed();
      r.lines.raw -= std::min(r.lines.raw, timed);
      r.lines.timestamped += timed;
    }
    return r;
  }

  const std::error_code& read_error() const { return reader_.read_error(); }

 private:
  LogReader reader_;
  NmeaTimerOptions nmea_;
  std::unique_ptr<NmeaTimer> timer_;  // made at the first raw sentence of an nmea log
  LogLine line_;
  bool decided_ = false;
};

}  // namespace usv_fusion

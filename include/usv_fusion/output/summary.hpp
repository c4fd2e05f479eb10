#pragma once
// Human-readable summary of a replay's counts (input lines, decoder, engine), for standard error.
#include <algorithm>
#include <cstdint>
#include <ostream>

#include "usv_fusion/engine/compass_policy.hpp"
#include "usv_fusion/engine/counters.hpp"
#include "usv_fusion/nmea/decoder.hpp"
#include "usv_fusion/replay/replay.hpp"

namespace usv_fusion {

/// One line per counter group (kOutcomes, then kEvents, of the group): "engine: gps fixes used 12, ...".
inline void write_engine_counters(std::ostream& os, const EngineCounters& c) {
  for (std::size_t g = 0; g < static_cast<std::size_t>(CounterGroup::count_); ++g) {
    const auto group = static_cast<CounterGroup>(g);
    os << "engine:";
    if (*to_string(group)) os << " " << to_string(group);
    const char* sep = " ";
    auto item = [&](const CounterInfo& k) {
      if (k.group != group) return;
      os << sep << k.label << " " << c.*k.field;
      sep = ", ";
    };
    for (const CounterInfo& k : kOutcomes) item(k);
    for (const CounterInfo& k : kEvents) item(k);
    os << "\n";
  }
}

inline void write_decoder_counters(std::ostream& os, const nmea::DecodeCounters& c) {
  os << "decoder: accepted";
  for (std::size_t i = 0; i < nmea::kNumSentenceTypes; ++i)
    if (c.accepted[i]) os << " " << nmea::to_string(static_cast<nmea::SentenceType>(i)) << "=" << c.accepted[i];
  os << "\ndecoder: rejected";
  bool any = false;
  for (std::size_t i = 1; i < nmea::kNumErrors; ++i)
    if (c.rejected[i]) {
      os << " " << nmea::to_string(static_cast<nmea::Error>(i)) << "=" << c.rejected[i];
      any = true;
    }
  if (!any) os << " none";
  os << "\ndecoder: informative fields left absent " << c.informative_dropped << ", GSA values after VDOP ignored "
     << c.gsa_unknown_trailing << "\n";
}

/// The replay's input and output counts; rows_refused: rows the CSV writer refused.
inline void write_replay_counters(std::ostream& os, const ReplayCounters& r, std::uint64_t rows_refused = 0) {
  os << "input: sentences " << r.lines << ", without time " << r.no_time << ", malformed log lines " << r.log_errors;
  if (r.log_errors) {
    const char* sep = " (";
    for (std::size_t i = 1; i < kNumLogErrors; ++i)
      if (r.log_error_kinds[i]) {
        os << sep << to_string(static_cast<LogError>(i)) << "=" << r.log_error_kinds[i];
        sep = ", ";
      }
    os << ")";
  }
  os << ", times out of range " << r.time_out_of_range << ", corrupt " << r.rejected << ", unused types " << r.unused
     << ", samples " << r.samples << "\n";
  os << "output: rows written " << (r.outputs - std::min(rows_refused, r.outputs)) << "; not written: "
     << r.rows_no_state << " without a valid state (gap, time jump, re-initialisation, beyond the prediction horizon), "
     << r.rows_backwards << " at or before the last row (an earlier time base), " << rows_refused
     << " refused by the writer (non-finite or out-of-range values)\n";
}

/// The log's lines, which add up to its line count, and for a raw NMEA capture how its sentences
/// got their times.
inline void write_log_report(std::ostream& os, const LogReport& r) {
  const LogCounters& c = r.lines;
  os << "input: lines " << c.lines << " (format " << to_string(r.format) << "): comments " << c.comments << ", blank "
     << c.blank << ", with a time " << c.timestamped << ", without a time " << c.raw << ", malformed " << c.malformed
     << "\n";
  if (r.format != LogFormat::nmea) return;
  const NmeaTimeCounters& t = r.nmea_times;
  os << "input: times of the raw sentences: their own UTC " << t.from_utc << ", between two UTCs " << t.between
     << ", extrapolated " << t.extrapolated << ", none " << t.untimed << " (UTCs not later than the clock "
     << t.utc_not_advancing << "; observed " << t.observed_rate << (t.by_bytes ? " bytes" : " lines") << " per second)\n";
}

/// A warning line when samples did not match their line's source token.
template <class ReplayT> void write_source_warning(std::ostream& os, const ReplayT& replay) {
  const std::uint64_t n = replay.counters().source_mismatch;
  if (!n) return;
  const SourceMismatch& m = replay.first_source_mismatch();
  os << "warning: " << n << " sample" << (n == 1 ? "" : "s") << " of another kind than the line's source token, used as "
     << "their sentence says (first: line " << m.line_no << ", source " << to_string(m.source) << ", a "
     << to_string(m.sample) << " sentence " << m.address.data() << ")\n";
}

template <class ReplayT, class EngineT>
void write_summary(std::ostream& os, const ReplayT& replay, const EngineT& engine, std::uint64_t rows_refused = 0) {
  write_log_report(os, replay.log_report());
  write_replay_counters(os, replay.counters(), rows_refused);
  write_source_warning(os, replay);
  write_decoder_counters(os, replay.decoder().counters());
  write_engine_counters(os, engine.counters());
  const auto& v = engine.magnetic_variation();
  os << "engine: magnetic variation in force " << v.deg << " deg (" << to_string(v.source) << ")\n";
}

}  // namespace usv_fusion

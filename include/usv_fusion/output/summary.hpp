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

inline void write_engine_counters(std::ostream& os, const EngineCounters& c) {
  os << "engine: imu used " << c.imu_used << ", rejected " << c.imu_rejected << ", implausible " << c.imu_implausible
     << "\n"
     << "engine: gps fixes used " << c.gps_used << ", no fix " << c.gps_no_fix << ", not measured (estimated, "
     << "manual, simulated) " << c.gps_not_measured << ", low quality " << c.gps_low_quality
     << ", redundant (same epoch) " << c.gps_redundant << ", gated " << c.gps_gated << ", implausible "
     << c.gps_implausible << ", resets " << c.gps_resets << "\n"
     << "engine: gps velocity used " << c.velocity_used << ", unusable " << c.velocity_unusable << ", not measured "
     << c.velocity_not_measured << ", redundant " << c.velocity_redundant << ", gated " << c.velocity_gated
     << ", implausible " << c.velocity_implausible << ", resets " << c.velocity_resets << "\n"
     << "engine: gst received " << c.gst_received << "; compass used " << c.compass_used << ", redundant "
     << c.compass_redundant << ", gated " << c.compass_gated << ", resets " << c.compass_resets << "\n"
     << "engine: before initialisation " << c.waiting_for_init << ", out of order " << c.out_of_order
     << ", time suspect " << c.time_suspect << ", non-finite " << c.non_finite << ", filter faults "
     << c.filter_faults << "\n"
     << "engine: initialisations " << c.initialisations << ", time jumps bridged " << c.time_jumps
     << ", time resets " << c.time_resets << ", gap re-initialisations " << c.gap_reinits
     << ", fault re-initialisations " << c.fault_reinits << ", resets refused " << c.resets_refused
     << ", late-fusion faults " << c.late_faults << "\n";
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
  write_replay_counters(os, replay.counters(), rows_refused);
  write_source_warning(os, replay);
  write_decoder_counters(os, replay.decoder().counters());
  write_engine_counters(os, engine.counters());
  const auto& v = engine.magnetic_variation();
  os << "engine: magnetic variation in force " << v.deg << " deg (" << to_string(v.source) << ")\n";
}

}  // namespace usv_fusion

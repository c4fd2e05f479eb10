#pragma once
// What became of every sample the engine was given, and the engine's events.
// Counting is by construction: each push() yields exactly one SampleOutcome and the engine
// increments exactly that counter, in one place; samples() sums the same table.
#include <cstddef>
#include <cstdint>

namespace usv_fusion {

/// The fate of one sample.
enum class SampleOutcome : std::uint8_t {
  imu_used, imu_rejected, imu_implausible,
  gps_used, gps_no_fix, gps_not_measured, gps_low_quality, gps_redundant, gps_gated, gps_implausible,
  velocity_used, velocity_unusable, velocity_not_measured, velocity_redundant, velocity_gated, velocity_implausible,
  gst_received,
  compass_used, compass_redundant, compass_gated,
  waiting_for_init, out_of_order, time_suspect, non_finite, filter_faults,
  count_
};
inline constexpr std::size_t kNumSampleOutcomes = static_cast<std::size_t>(SampleOutcome::count_);

struct EngineCounters {
  // Samples: every pushed sample lands in exactly one of these (SampleOutcome).
  std::uint64_t imu_used = 0;
  std::uint64_t imu_rejected = 0;         // non-finite-free but corrupt magnitude (imu.max_*)
  std::uint64_t imu_implausible = 0;      // levelled acceleration or turn rate beyond plausibility.*
  std::uint64_t gps_used = 0;
  std::uint64_t gps_no_fix = 0;           // the receiver says no fix / void
  std::uint64_t gps_not_measured = 0;     // quality or mode estimated (dead reckoning), manual, simulated
  std::uint64_t gps_low_quality = 0;      // too few satellites, HDOP too large
  std::uint64_t gps_redundant = 0;        // a second sentence of an epoch already used
  std::uint64_t gps_gated = 0;            // innovation beyond the gate
  std::uint64_t gps_implausible = 0;      // implies a speed beyond plausibility.max_speed_mps
  std::uint64_t velocity_used = 0;
  std::uint64_t velocity_unusable = 0;    // no course at speed, or velocity use switched off
  std::uint64_t velocity_not_measured = 0;
  std::uint64_t velocity_redundant = 0;
  std::uint64_t velocity_gated = 0;
  std::uint64_t velocity_implausible = 0; // speed or implied acceleration beyond plausibility.*
  std::uint64_t gst_received = 0;
  std::uint64_t compass_used = 0;
  std::uint64_t compass_redundant = 0;    // another heading sentence type of the same compass is preferred
  std::uint64_t compass_gated = 0;
  std::uint64_t waiting_for_init = 0;     // measurements seen before initialisation (used to initialise or not)
  std::uint64_t out_of_order = 0;         // older than the filter by more than the tolerance: dropped
  std::uint64_t time_suspect = 0;         // a time jump not (yet) confirmed by other samples: dropped
  std::uint64_t non_finite = 0;           // NaN/inf time or value: dropped
  std::uint64_t filter_faults = 0;        // an update or predict fault (sample dropped)
  // Events (not samples).
  std::uint64_t gps_resets = 0, velocity_resets = 0, compass_resets = 0;
  std::uint64_t resets_refused = 0;       // a run of rejections that did not agree with itself: no reset
  std::uint64_t time_jumps = 0;           // confirmed forward jumps bridged by prediction
  std::uint64_t time_resets = 0, gap_reinits = 0, fault_reinits = 0, initialisations = 0;
  std::uint64_t late_faults = 0;          // a deferred re-propagation of late measurements that faulted (not in the state)

  /// Samples accounted for: equals the number of samples pushed.
  std::uint64_t samples() const;
  std::uint64_t& operator[](SampleOutcome o);
  std::uint64_t operator[](SampleOutcome o) const { return const_cast<EngineCounters&>(*this)[o]; }
};

/// The sample counter of each outcome, in SampleOutcome order.
inline constexpr std::uint64_t EngineCounters::*kOutcomeCounter[] = {
    &EngineCounters::imu_used,          &EngineCounters::imu_rejected,         &EngineCounters::imu_implausible,
    &EngineCounters::gps_used,          &EngineCounters::gps_no_fix,           &EngineCounters::gps_not_measured,
    &EngineCounters::gps_low_quality,   &EngineCounters::gps_redundant,        &EngineCounters::gps_gated,
    &EngineCounters::gps_implausible,   &EngineCounters::velocity_used,        &EngineCounters::velocity_unusable,
    &EngineCounters::velocity_not_measured, &EngineCounters::velocity_redundant, &EngineCounters::velocity_gated,
    &EngineCounters::velocity_implausible, &EngineCounters::gst_received,     &EngineCounters::compass_used,
    &EngineCounters::compass_redundant, &EngineCounters::compass_gated,        &EngineCounters::waiting_for_init,
    &EngineCounters::out_of_order,      &EngineCounters::time_suspect,         &EngineCounters::non_finite,
    &EngineCounters::filter_faults};
static_assert(sizeof(kOutcomeCounter) / sizeof(kOutcomeCounter[0]) == kNumSampleOutcomes,
              "one counter per SampleOutcome");

inline std::uint64_t& EngineCounters::operator[](SampleOutcome o) {
  return this->*kOutcomeCounter[static_cast<std::size_t>(o)];
}

inline std::uint64_t EngineCounters::samples() const {
  std::uint64_t n = 0;
  for (auto m : kOutcomeCounter) n += this->*m;
  return n;
}

}  // namespace usv_fusion

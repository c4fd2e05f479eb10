#pragma once
// What became of every sample the engine was given, and the engine's events, in one table.
// Counting is by construction: each push() yields exactly one SampleOutcome and the engine
// increments exactly that counter, in one place; samples() sums the same table. Every front end
// (the summary, the daemon's STATUS, the ROS diagnostics) names and orders the counters from
// kOutcomes and kEvents, so a new outcome is added here and nowhere else.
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
  // Samples: every pushed sample lands in exactly one of these (SampleOutcome; meanings in kOutcomes).
  std::uint64_t imu_used = 0, imu_rejected = 0, imu_implausible = 0;
  std::uint64_t gps_used = 0, gps_no_fix = 0, gps_not_measured = 0, gps_low_quality = 0, gps_redundant = 0,
                gps_gated = 0, gps_implausible = 0;
  std::uint64_t velocity_used = 0, velocity_unusable = 0, velocity_not_measured = 0, velocity_redundant = 0,
                velocity_gated = 0, velocity_implausible = 0;
  std::uint64_t gst_received = 0;
  std::uint64_t compass_used = 0, compass_redundant = 0, compass_gated = 0;
  std::uint64_t waiting_for_init = 0, out_of_order = 0, time_suspect = 0, non_finite = 0, filter_faults = 0;
  // Events, not samples (kEvents).
  std::uint64_t gps_resets = 0, velocity_resets = 0, compass_resets = 0, resets_refused = 0;
  std::uint64_t initialisations = 0, time_jumps = 0, time_resets = 0, gap_reinits = 0, fault_reinits = 0,
                late_faults = 0;

  /// Samples accounted for: equals the number of samples pushed.
  std::uint64_t samples() const;
  /// The counter of an outcome.
  std::uint64_t& operator[](SampleOutcome o);
  std::uint64_t operator[](SampleOutcome o) const { return const_cast<EngineCounters&>(*this)[o]; }
};

/// The channel a counter belongs to: the summary's lines, in this order.
enum class CounterGroup : std::uint8_t { imu, gps_fix, gps_velocity, gst, compass, time, engine, count_ };

/// A counter: the outcome it counts (count_ for an event), its name (the STATUS and diagnostics key),
/// its group, the words the summary prints, and its field.
struct CounterInfo {
  SampleOutcome outcome;
  const char* name;
  CounterGroup group;
  const char* label;
  std::uint64_t EngineCounters::*field;
};

// One row per counter: its name is the identifier of its field and of its outcome.
#define USV_FUSION_OUTCOME(id, group, label) \
  { SampleOutcome::id, #id, CounterGroup::group, label, &EngineCounters::id }
#define USV_FUSION_EVENT(id, group, label) \
  { SampleOutcome::count_, #id, CounterGroup::group, label, &EngineCounters::id }

/// Every sample outcome, in SampleOutcome order.
inline constexpr CounterInfo kOutcomes[] = {
    USV_FUSION_OUTCOME(imu_used, imu, "used"),
    USV_FUSION_OUTCOME(imu_rejected, imu, "rejected"),  // corrupt magnitude (imu.max_*)
    USV_FUSION_OUTCOME(imu_implausible, imu, "implausible"),  // beyond plausibility.*
    USV_FUSION_OUTCOME(gps_used, gps_fix, "used"),
    USV_FUSION_OUTCOME(gps_no_fix, gps_fix, "no fix"),  // the receiver says no fix / void
    USV_FUSION_OUTCOME(gps_not_measured, gps_fix, "not measured (estimated, manual, simulated)"),
    USV_FUSION_OUTCOME(gps_low_quality, gps_fix, "low quality"),  // satellites, HDOP
    USV_FUSION_OUTCOME(gps_redundant, gps_fix, "redundant (same epoch)"),
    USV_FUSION_OUTCOME(gps_gated, gps_fix, "gated"),  // innovation beyond the gate
    USV_FUSION_OUTCOME(gps_implausible, gps_fix, "implausible"),  // implied speed
    USV_FUSION_OUTCOME(velocity_used, gps_velocity, "used"),
    USV_FUSION_OUTCOME(velocity_unusable, gps_velocity, "unusable"),  // no course
    USV_FUSION_OUTCOME(velocity_not_measured, gps_velocity, "not measured"),
    USV_FUSION_OUTCOME(velocity_redundant, gps_velocity, "redundant"),
    USV_FUSION_OUTCOME(velocity_gated, gps_velocity, "gated"),
    USV_FUSION_OUTCOME(velocity_implausible, gps_velocity, "implausible"),
    USV_FUSION_OUTCOME(gst_received, gst, "received"),
    USV_FUSION_OUTCOME(compass_used, compass, "used"),
    USV_FUSION_OUTCOME(compass_redundant, compass, "redundant"),  // another type preferred
    USV_FUSION_OUTCOME(compass_gated, compass, "gated"),
    USV_FUSION_OUTCOME(waiting_for_init, time, "before initialisation"),
    USV_FUSION_OUTCOME(out_of_order, time, "out of order"),  // older than the tolerance
    USV_FUSION_OUTCOME(time_suspect, time, "time suspect"),  // an unconfirmed jump
    USV_FUSION_OUTCOME(non_finite, time, "non-finite"),  // NaN/inf time or value
    USV_FUSION_OUTCOME(filter_faults, time, "filter faults"),  // sample dropped
};
static_assert(sizeof(kOutcomes) / sizeof(kOutcomes[0]) == kNumSampleOutcomes, "one row per SampleOutcome");
constexpr bool outcome_rows_in_order() {
  for (std::size_t i = 0; i < kNumSampleOutcomes; ++i)
    if (kOutcomes[i].outcome != static_cast<SampleOutcome>(i)) return false;
  return true;
}
static_assert(outcome_rows_in_order(), "kOutcomes in SampleOutcome order");

/// The engine's events (not samples).
inline constexpr CounterInfo kEvents[] = {
    USV_FUSION_EVENT(gps_resets, gps_fix, "resets"),
    USV_FUSION_EVENT(velocity_resets, gps_velocity, "resets"),
    USV_FUSION_EVENT(compass_resets, compass, "resets"),
    USV_FUSION_EVENT(initialisations, engine, "initialisations"),
    USV_FUSION_EVENT(time_jumps, engine, "time jumps bridged"),
    USV_FUSION_EVENT(time_resets, engine, "time resets"),
    USV_FUSION_EVENT(gap_reinits, engine, "gap re-initialisations"),
    USV_FUSION_EVENT(fault_reinits, engine, "fault re-initialisations"),
    // a run of rejections that did not agree with itself: no reset
    USV_FUSION_EVENT(resets_refused, engine, "resets refused"),
    // a deferred re-propagation of late measurements that faulted (not in the state)
    USV_FUSION_EVENT(late_faults, engine, "late-fusion faults"),
};
#undef USV_FUSION_OUTCOME
#undef USV_FUSION_EVENT

inline constexpr std::size_t kNumEngineEvents = sizeof(kEvents) / sizeof(kEvents[0]);
static_assert(sizeof(EngineCounters) == (kNumSampleOutcomes + kNumEngineEvents) * sizeof(std::uint64_t),
              "every field of EngineCounters is in kOutcomes or kEvents");

/// The name of an outcome (its STATUS and diagnostics key).
constexpr const char* to_string(SampleOutcome o) { return kOutcomes[static_cast<std::size_t>(o)].name; }

/// The summary's words for a group (none for the sample-wide and engine-wide lines).
constexpr const char* to_string(CounterGroup g) {
  switch (g) {
    case CounterGroup::imu: return "imu";
    case CounterGroup::gps_fix: return "gps fixes";
    case CounterGroup::gps_velocity: return "gps velocity";
    case CounterGroup::gst: return "gst";
    case CounterGroup::compass: return "compass";
    case CounterGroup::time:
    case CounterGroup::engine:
    case CounterGroup::count_: return "";
  }
  return "unknown";
}

inline std::uint64_t& EngineCounters::operator[](SampleOutcome o) {
  return this->*kOutcomes[static_cast<std::size_t>(o)].field;
}

inline std::uint64_t EngineCounters::samples() const {
  std::uint64_t n = 0;
  for (const CounterInfo& c : kOutcomes) n += this->*c.field;
  return n;
}

}  // namespace usv_fusion

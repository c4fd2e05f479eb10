#pragma once
// AidSource<Meas>: one aiding source of the engine (a GPS fix of one quality class, GPS velocity,
// a compass heading) as one record: its gated channel, the History events it records when used
// and when reset, its two sample outcomes, its reset counter, and when it was last used. The
// engine fuses every source the same way through it (as PX4's EKF2 keeps one status per aid source).
#include <cstdint>
#include <limits>

#include "usv_fusion/engine/counters.hpp"
#include "usv_fusion/engine/gated_channel.hpp"
#include "usv_fusion/engine/history.hpp"

namespace usv_fusion {

template <class Meas> struct AidSource {
  AidSource(GatedChannel<Meas> ch, HistoryEventKind used_event, HistoryEventKind reset_event, SampleOutcome used_outcome,
            SampleOutcome gated_outcome, std::uint64_t EngineCounters::*reset_counter)
      : channel(ch), event(used_event), reset(reset_event), used(used_outcome), gated(gated_outcome),
        resets(reset_counter) {}

  GatedChannel<Meas> channel;
  HistoryEventKind event, reset;        // recorded when the channel used the measurement, or reset to it
  SampleOutcome used, gated;            // the sample's outcome when used; when gated, refused or reset
  std::uint64_t EngineCounters::*resets;
  double last_used_t = -std::numeric_limits<double>::infinity();  // engine time of the last use or reset

  /// The sample's outcome of the channel's result r at engine time t, counted in c where it is an
  /// event (a reset, a refused reset). A fault is filter_faults.
  SampleOutcome outcome(ChannelResult r, double t, EngineCounters& c) {
    switch (r) {
      case ChannelResult::used: last_used_t = t; return used;
      case ChannelResult::gated: return gated;
      case ChannelResult::refused: ++c.resets_refused; return gated;
      case ChannelResult::reset: ++(c.*resets); last_used_t = t; return gated;
      case ChannelResult::fault: break;
    }
    return SampleOutcome::filter_faults;
  }
  /// A new start (an initialisation): no run of rejections; last used at t.
  void restart(double t) {
    channel.clear();
    last_used_t = t;
  }
};

}  // namespace usv_fusion

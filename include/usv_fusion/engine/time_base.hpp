#pragma once
// TimeBase: the engine's one clock (receive time, docs/design.md Time) and the decision for each
// sample's time. One bad timestamp must not redefine time: a sample far from the engine's time is
// a suspected jump and is dropped until timing.jump_confirm_samples samples agree with it; only then
// is it a new time base, a gap or a bridged jump. A forward jump short of a gap is also confirmed by
// a GPS fix whose UTC advanced as much as its receive time did.
#include <cmath>
#include <cstdint>
#include <optional>

#include "usv_fusion/engine/config/engine_config.hpp"

namespace usv_fusion {

enum class TimeDecision : std::uint8_t {
  first,                 // the first sample: the clock starts here
  apply,                 // at or after the engine's time (predict to it)
  apply_at_filter_time,  // slightly older than the engine (<= backward_tolerance_s): use at the engine's time
  out_of_order,          // older than the tolerance: drop
  suspect,               // a jump not (yet) confirmed: drop
  jump,                  // a confirmed forward jump up to max_gap_s: predict across it
  gap,                   // a confirmed forward jump beyond max_gap_s: re-initialise
  new_base,              // a confirmed jump back beyond time_reset_s: re-initialise on the new base
};

class TimeBase {
 public:
  explicit TimeBase(const TimingConfig& c) : c_(c) {}

  /// The decision for a sample at receive time t; utc_s: the UTC of the day a GPS fix carries.
  /// The engine's time moves only through commit().
  TimeDecision decide(double t, std::optional<double> utc_s = std::nullopt) {
    if (!have_time_) return TimeDecision::first;
    const double dt = t - time_;
    if (dt >= -c_.backward_tolerance_s && dt <= c_.jump_s) {
      candidate_n_ = 0;  // the current base holds: a pending candidate was an outlier
      return dt < 0.0 ? TimeDecision::apply_at_filter_time : TimeDecision::apply;
    }
    if (dt < 0.0 && dt >= -c_.time_reset_s) return TimeDecision::out_of_order;
    if (!confirmed(t, dt, utc_s)) return TimeDecision::suspect;
    candidate_n_ = 0;
    if (dt < 0.0) return TimeDecision::new_base;
    return dt > c_.max_gap_s ? TimeDecision::gap : TimeDecision::jump;
  }

  /// The engine used a sample at t (after decide() allowed it): its time moves to t unless t is older.
  void commit(double t) {
    if (!have_time_ || t > time_) time_ = t;
    have_time_ = true;
  }
  /// After a new base or a gap, the clock restarts at t.
  void restart(double t) {
    time_ = t;
    have_time_ = true;
    candidate_n_ = 0;
    last_fix_.reset();
  }
  /// A GPS fix with UTC was used at receive time t: the reference for UTC-confirmed jumps.
  void note_fix_utc(double t, double utc_s) { last_fix_ = FixStamp{t, utc_s}; }

  bool has_time() const { return have_time_; }
  double time() const { return time_; }

 private:
  struct FixStamp {
    double t, utc_s;
  };

  bool confirmed(double t, double dt, std::optional<double> utc_s) {
    // A forward jump the engine can bridge: the receiver's clock moving as far as the receive time
    // did confirms it. A gap or a new base re-initialises, so it always needs agreeing samples.
    if (utc_s && last_fix_ && dt > 0.0 && dt <= c_.max_gap_s) {
      double dutc = std::remainder(*utc_s - last_fix_->utc_s, 86400.0);
      if (dt > 43200.0) dutc += 86400.0 * std::round((dt - dutc) / 86400.0);  // whole days of silence
      if (std::abs(dutc - (t - last_fix_->t)) < kUtcAgreementS) return true;
    }
    // Agreement: each sample of a candidate run follows the previous within the jump window.
    if (candidate_n_ > 0 && t >= candidate_last_ - c_.backward_tolerance_s && t <= candidate_last_ + c_.jump_s) {
      ++candidate_n_;
      if (t > candidate_last_) candidate_last_ = t;
    } else {
      candidate_n_ = 1;
      candidate_last_ = t;
    }
    return candidate_n_ >= c_.jump_confirm_samples;
  }

  static constexpr double kUtcAgreementS = 1.0;

  TimingConfig c_;
  bool have_time_ = false;
  double time_ = 0.0;
  int candidate_n_ = 0;
  double candidate_last_ = 0.0;
  std::optional<FixStamp> last_fix_;
};

}  // namespace usv_fusion

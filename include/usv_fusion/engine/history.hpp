#pragma once
// History: the filter's recent past, so that a late measurement (a GPS fix received 0.1-0.3 s
// after its epoch) is fused at the time it was measured, and the output is still the current
// state (as robot_localization's history and PX4's delayed horizon do, here by re-propagation):
//   - snapshots of the filter and the propagator at most every kSnapshotSpacingS, over
//     timing.history_s;
//   - every event that changed the filter since the oldest snapshot: IMU inputs, used
//     measurements, resets.
// fuse_late(): restore the newest snapshot at or before the measurement time, replay the events up
// to it, apply the late measurement there (gated as usual) and snapshot. finish_replay(): replay the
// rest and predict to now, into the live filter. Between the two, a late measurement at or after
// that time (RMC's velocity after GGA's position, one epoch) continues from there, so the epoch
// costs one replay, not two.
// Buffers are allocated once, at construction; replayed measurements are applied without a
// second gate (they were accepted when they arrived).
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "usv_fusion/engine/gated_channel.hpp"
#include "usv_fusion/engine/propagator.hpp"
#include "usv_fusion/filter/status.hpp"
#include "usv_fusion/models/measurements.hpp"

namespace usv_fusion {

/// What changed the filter at a History event: an IMU interval (alone or a whole batch), a used
/// measurement, or a channel's reset to a measurement.
enum class HistoryEventKind : std::uint8_t {
  imu, imu_batch, position, rtk_position, velocity, heading,
  position_reset, rtk_position_reset, velocity_reset, heading_reset
};

template <class Filter, class Model> class History {
 public:
  using Input = typename Model::Input;
  using Prop = Propagator<Model>;
  using Kind = HistoryEventKind;
  struct Event {
    double t = 0.0;
    Kind kind = Kind::imu;
    Input interval{}, held{};                                // imu, imu_batch: the interval's input, the new held one
    Eigen::Vector2d z = Eigen::Vector2d::Zero();             // measurement (heading: z[0])
    Eigen::Matrix2d R = Eigen::Matrix2d::Zero();             // its covariance (heading: R(0, 0))
  };
  enum class LateResult : std::uint8_t { fused, too_old, fault };

  History(double window_s, bool enabled) : window_(window_s), enabled_(enabled) {
    if (!enabled_) return;
    // Regular snapshots, and as many again after late measurements (at least kSnapshotSpacingS / 2 apart).
    snaps_.resize(2 * static_cast<std::size_t>(std::ceil(window_s / kSnapshotSpacingS)) + 4);
    events_.resize(static_cast<std::size_t>(std::ceil(window_s * kMaxEventRateHz)) + 64);
  }

  bool enabled() const { return enabled_; }
  void clear() {
    base_ += n_events_;
    n_snaps_ = n_events_ = 0;
    deferred_ = false;
  }

  /// A late measurement was fused: the live filter lacks it until finish_replay().
  bool replay_deferred() const { return deferred_; }

  /// The deferred replay, into live (the filter at the engine's time, without the late measurements).
  LateResult finish_replay(Filter& live) {
    if (!deferred_) return LateResult::fused;
    deferred_ = false;
    for (; cur_i_ < n_events_; ++cur_i_)
      if (!replay(cur_f_, cur_p_, cur_t_, event(cur_i_), cur_i_)) return LateResult::fault;
    if (cur_now_ > cur_t_ && !cur_p_.predict(cur_f_, cur_t_, cur_now_)) return LateResult::fault;
    live = cur_f_;
    return LateResult::fused;
  }

  /// What finish_replay() would give, into out, leaving the history unchanged (for const reads).
  LateResult replayed(Filter& out) const {
    out = cur_f_;
    Prop p = cur_p_;
    double t = cur_t_;
    for (std::size_t i = cur_i_; i < n_events_; ++i)
      if (!apply_event(out, p, t, event(i))) return LateResult::fault;
    if (cur_now_ > t && !p.predict(out, t, cur_now_)) return LateResult::fault;
    return LateResult::fused;
  }

  /// The live engine changed the filter at time e.t (events arrive in time order).
  void record(const Event& e) {
    if (!enabled_) return;
    if (n_events_ == events_.size()) drop_oldest_event();
    event(n_events_++) = e;
  }

  /// The filter and propagator at time t (after the IMU sample at t was applied); forgets what is
  /// older than the window (one snapshot at or before now - window is kept).
  void snapshot(double t, const Filter& f, const Prop& p) {
    if (!enabled_) return;
    take_snapshot(t, f, p, base_ + n_events_);
    while (n_snaps_ > 2 && snap(1).t <= t - window_) drop_oldest_snapshot();
    while (n_events_ > 0 && base_ < snap(0).first_event) drop_oldest_event();
  }

  /// Fuses a measurement taken at t_late < t_now at its time; finish_replay() brings it to t_now, into
  /// the live filter. apply(filter) performs the gated update on the restored filter and returns what
  /// it did (the engine's channel result) and the event to record (kind, z, R), or nothing to record;
  /// ChannelFault means the filter must not be used.
  template <class Apply> LateResult fuse_late(double t_late, double t_now, Apply&& apply) {
    if (!(deferred_ && t_late >= cur_t_)) {  // else: continue the deferred replay from its time
      std::size_t s = n_snaps_;
      while (s > 0 && snap(s - 1).t > t_late) --s;
      if (s == 0) return LateResult::too_old;
      if (snap(s - 1).first_event < base_) return LateResult::too_old;  // its events are gone
      // (An earlier time than a deferred replay's: that replay is redone from here, its event included.)
      cur_f_ = snap(s - 1).filter;
      cur_p_ = snap(s - 1).prop;
      cur_t_ = snap(s - 1).t;
      cur_i_ = static_cast<std::size_t>(snap(s - 1).first_event - base_);
      n_snaps_ = s;  // later snapshots are rebuilt by the replay
    }
    deferred_ = false;
    Filter& f = cur_f_;
    Prop& p = cur_p_;
    double& t = cur_t_;
    std::size_t& i = cur_i_;
    for (; i < n_events_ && event(i).t <= t_late; ++i)
      if (!replay(f, p, t, event(i), i)) return LateResult::fault;
    // To t_late inside the next IMU event's interval: with that interval's input (an IMU batch's
    // mean), so that the two parts of the split interval sum to what the live filter predicted.
    // (A batch's part in one step, as the batch was.)
    const bool split_imu = i < n_events_ && is_imu(event(i).kind);
    if (!(split_imu ? predict_interval(f, p, t, t_late, event(i)) : p.predict(f, t, t_late))) return LateResult::fault;
    t = t_late;
    Event late;
    bool record_late = false;
    if (!apply(f, late, record_late)) return LateResult::fault;
    if (record_late) {
      late.t = t_late;
      insert(i, late);
      ++i;
    }
    // The filter at t_late, so that a second measurement of the same epoch (RMC's velocity after
    // GGA's position) replays from here, not from the snapshot before.
    take_snapshot(t_late, f, p, base_ + i, kSnapshotSpacingS / 2);
    deferred_ = true;
    cur_now_ = t_now;
    return LateResult::fused;
  }

 private:
  // At most 20 snapshots per second: each is a copy of the filter; a late fix replays at most
  // 0.05 s more than with denser snapshots (IMU batches of imu.batch_s are one event each).
  static constexpr double kSnapshotSpacingS = 0.05;
  static constexpr double kMaxEventRateHz = 1200.0;  // a 1 kHz IMU plus every other sensor

  struct Snapshot {
    double t = 0.0;
    std::uint64_t first_event = 0;  // absolute index of the first event it does not include
    Filter filter;
    Prop prop;
  };
  using Position = GpsPositionOf<Model>;
  using RtkPosition = GpsPosition<double, Model>;
  using Velocity = GpsVelocityEnu<double, Model>;
  using Heading = CompassYaw<double, Model>;

  /// Replays event e (at relative index i) on (f, p), which are at time t; a snapshot after an IMU event.
  bool replay(Filter& f, Prop& p, double& t, const Event& e, std::size_t i) {
    if (!apply_event(f, p, t, e)) return false;
    // (no trimming here: the replay walks the event indices)
    if (is_imu(e.kind)) take_snapshot(e.t, f, p, base_ + i + 1);
    return true;
  }

  static bool is_imu(Kind k) { return k == Kind::imu || k == Kind::imu_batch; }
  /// (f, p) from t0 to t1 within IMU event e's interval, with its input, as the live engine predicted it.
  static bool predict_interval(Filter& f, const Prop& p, double t0, double t1, const Event& e) {
    return e.kind == Kind::imu_batch ? p.predict_batch(f, t0, t1, e.interval) : p.predict(f, t0, t1, e.interval);
  }

  /// Event e applied to (f, p), which are at time t.
  static bool apply_event(Filter& f, Prop& p, double& t, const Event& e) {
    if (e.t > t) {
      if (!(is_imu(e.kind) ? predict_interval(f, p, t, e.t, e) : p.predict(f, t, e.t))) return false;
      t = e.t;
    }
    switch (e.kind) {
      case Kind::imu:
      case Kind::imu_batch:
        p.hold(e.t, e.held);
        return true;
      // Position and RtkPosition are one type for a model without a GPS error state: the same code there.
      // NOLINTBEGIN(bugprone-branch-clone)
      case Kind::position: return f.template update<Position>(e.z, e.R).status != FilterStatus::fault_not_pd;
      case Kind::rtk_position: return f.template update<RtkPosition>(e.z, e.R).status != FilterStatus::fault_not_pd;
      // NOLINTEND(bugprone-branch-clone)
      case Kind::velocity: return f.template update<Velocity>(e.z, e.R).status != FilterStatus::fault_not_pd;
      case Kind::heading:
        return f.template update<Heading>(typename Heading::Vector(e.z[0]), typename Heading::Cov(e.R(0, 0))).status !=
               FilterStatus::fault_not_pd;
      case Kind::position_reset: return reset_measured_states<Position>(f, e.z, e.R);
      case Kind::rtk_position_reset: return reset_measured_states<RtkPosition>(f, e.z, e.R);
      case Kind::velocity_reset: return reset_measured_states<Velocity>(f, e.z, e.R);
      case Kind::heading_reset:
        return reset_measured_states<Heading>(f, typename Heading::Vector(e.z[0]), typename Heading::Cov(e.R(0, 0)));
    }
    return false;
  }

  void take_snapshot(double t, const Filter& f, const Prop& p, std::uint64_t first_event,
                     double spacing = kSnapshotSpacingS) {
    if (n_snaps_ > 0 && t - snap(n_snaps_ - 1).t < spacing) return;
    if (n_snaps_ == snaps_.size()) drop_oldest_snapshot();
    Snapshot& s = snap(n_snaps_++);
    s.t = t;
    s.first_event = first_event;
    s.filter = f;
    s.prop = p;
  }

  // Rings: element k (0 = oldest) lives at (head + k) % capacity.
  Event& event(std::size_t k) { return events_[(event_head_ + k) % events_.size()]; }
  const Event& event(std::size_t k) const { return events_[(event_head_ + k) % events_.size()]; }
  Snapshot& snap(std::size_t k) { return snaps_[(snap_head_ + k) % snaps_.size()]; }
  void drop_oldest_event() {
    event_head_ = (event_head_ + 1) % events_.size();
    --n_events_;
    ++base_;
  }
  void drop_oldest_snapshot() {
    snap_head_ = (snap_head_ + 1) % snaps_.size();
    --n_snaps_;
  }
  void insert(std::size_t at, const Event& e) {
    if (n_events_ == events_.size()) {
      if (at == 0) return;
      drop_oldest_event();
      --at;
    }
    for (std::size_t k = n_events_; k > at; --k) event(k) = event(k - 1);
    event(at) = e;
    ++n_events_;
  }

  double window_;
  bool enabled_;
  std::vector<Snapshot> snaps_;
  std::vector<Event> events_;
  std::size_t snap_head_ = 0, n_snaps_ = 0, event_head_ = 0, n_events_ = 0;
  std::uint64_t base_ = 0;  // absolute index of event(0)
  // The replay in progress (fuse_late), or deferred: (f, p) at cur_t_, the next event to replay, the
  // time it ends at.
  Filter cur_f_{};
  Prop cur_p_{};
  double cur_t_ = 0.0, cur_now_ = 0.0;
  std::size_t cur_i_ = 0;
  bool deferred_ = false;
};

}  // namespace usv_fusion

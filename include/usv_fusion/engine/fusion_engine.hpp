#pragma once
// BasicFusionEngine: typed sensor samples in (receive-time order), NavState out (the data flow of
// docs/design.md). An orchestrator of parts that each own one policy:
//   TimeBase         the decision per sample's time (apply, drop, confirmed jump, gap, new base)
//   Propagator       IMU hold and its timeout, Q, sub-steps (eqs. 6-11)
//   ImuBatch         consecutive IMU intervals as one input: one predict per imu.batch_s
//   ImuLeveller      the 3-D form of eq. 1: the specific force levelled, the yaw rate about the vertical
//   GpsPolicy        usability, R, GST, epochs, plausibility of fixes and velocities
//   CompassPolicy    one heading type per compass, the magnetic variation in force
//   Initialiser      confirmed fixes + heading -> initial state and covariance
//   AidSource<M>     one aiding source: its GatedChannel<M> (the gate, the run of rejections and the
//                    reset, eq. 5 rows), its outcomes, counters and last use
//   MeasurementTime  when a GPS sentence was measured (latency, UTC epochs)
//   History          the recent past: a late measurement is fused at the time it was measured
//   NavStateBuilder  the output state and its flags
// Every push() ends in exactly one SampleOutcome, counted in one place. No heap allocation after
// construction.
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>

#include "usv_fusion/core/angles.hpp"
#include "usv_fusion/core/geodesy.hpp"
#include "usv_fusion/core/nav_state.hpp"
#include "usv_fusion/core/samples.hpp"
#include "usv_fusion/engine/aid_source.hpp"
#include "usv_fusion/engine/compass_policy.hpp"
#include "usv_fusion/engine/config/engine_config.hpp"
#include "usv_fusion/engine/config/validation.hpp"
#include "usv_fusion/engine/counters.hpp"
#include "usv_fusion/engine/gated_channel.hpp"
#include "usv_fusion/engine/gps_policy.hpp"
#include "usv_fusion/engine/history.hpp"
#include "usv_fusion/engine/imu_batch.hpp"
#include "usv_fusion/engine/imu_leveller.hpp"
#include "usv_fusion/engine/initialiser.hpp"
#include "usv_fusion/engine/measurement_time.hpp"
#include "usv_fusion/engine/nav_state_builder.hpp"
#include "usv_fusion/engine/propagator.hpp"
#include "usv_fusion/engine/time_base.hpp"
#include "usv_fusion/filter/ukf.hpp"
#include "usv_fusion/models/measurements.hpp"
#include "usv_fusion/models/usv_bias_model.hpp"
#include "usv_fusion/models/usv_gps_error_model.hpp"
#include "usv_fusion/models/usv_model.hpp"

namespace usv_fusion {

namespace detail {
template <class F> struct filter_model;
template <template <class> class F, class M> struct filter_model<F<M>> {
  using type = M;
};
template <class Filter> Filter make_filter(const EngineConfig& c) {
  if constexpr (std::is_constructible_v<Filter, UkfParams<double>>) {
    return Filter(UkfParams<double>{c.ukf.alpha, c.ukf.beta, c.ukf.kappa, c.ukf.covariance_interval});
  } else {
    return Filter();
  }
}
template <class Filter, class = void> struct has_covariance_block : std::false_type {};
template <class Filter>
struct has_covariance_block<
    Filter, std::void_t<decltype(std::declval<const Filter&>().template covariance_block<NavLayout::kNavDim>())>>
    : std::true_type {};
}  // namespace detail

/// Filter: Ukf<M> or Ekf<M> with M one of the models: UsvGpsErrorModel<double> (the product's,
/// FusionEngine), UsvBiasModel<double>, or the paper's UsvModel<double> (PaperFusionEngine).
template <class Filter> class BasicFusionEngine {
 public:
  using Model = typename detail::filter_model<Filter>::type;
  using State = typename Model::State;
  using StateCov = typename Model::StateCov;
  using Input = typename Model::Input;

  /// Throws std::invalid_argument, naming the key, when the configuration is not valid.
  explicit BasicFusionEngine(const EngineConfig& config = {});

  /// One sample, in receive-time order. Counted in exactly one counter (counters()).
  void push(const SensorSample& s);
  void push(const ImuSample& s);
  void push(const GpsFix& s);
  void push(const GpsVelocity& s);
  void push(const GpsNoise& s);
  void push(const CompassHeading& s);

  /// An initial state was confirmed, and no re-initialisation has happened since.
  bool initialised() const { return initialised_; }
  /// The engine's time: that of the last sample it took (receive time base).
  double time() const { return time_.time(); }
  /// What became of every sample pushed, and the engine's events (engine/counters.hpp).
  const EngineCounters& counters() const { return counters_; }
  /// The configuration in force, as validated.
  const EngineConfig& config() const { return cfg_; }
  /// The filter, at time() or, while an IMU batch is pending, at that batch's start (state() is at
  /// time()); after settle(), with every late measurement in it.
  const Filter& filter() const { return filter_; }

  /// Completes the deferred re-propagation of late measurements (History: one replay per GPS epoch,
  /// not one per sentence) into the filter. Optional: every push and read is correct without it;
  /// state() and state_at() are constant time again after it. Replay (fuse_log, the daemon) calls it
  /// before output. A fault there leaves the filter without them, flagged and counted (late_faults).
  void settle();
  /// The magnetic variation used for the last magnetic heading, and where it came from.
  const MagneticVariation& magnetic_variation() const { return compass_.variation(); }

  /// The state at the engine's time (the last sample's).
  NavState state() const;

  /// The state predicted to t, leaving the engine unchanged; constant time. Earlier t: state();
  /// t within 1 ns after the last sample: its state, stamped t. Beyond timing.max_horizon_s past
  /// the last sample: the last state, flagged kNavStale.
  NavState state_at(double t) const;

 private:
  using Past = History<Filter, Model>;
  using Kind = typename Past::Kind;

  static constexpr double kLateS = 1e-3;  // measured this much before the filter's time: fused in the past

  static EngineConfig checked(const EngineConfig& c) {
    const std::string err = validate(c);
    if (!err.empty()) throw std::invalid_argument("FusionEngine config: " + err);
    return c;
  }

  SampleOutcome handle(const ImuSample& s) {
    if (!s.accel_mps2.allFinite() || !s.gyro_rps.allFinite() || !std::isfinite(s.t)) return SampleOutcome::non_finite;
    if (!(s.accel_mps2.norm() <= cfg_.imu.max_accel_mps2) || !(s.gyro_rps.norm() <= cfg_.imu.max_rate_rps))
      return SampleOutcome::imu_rejected;
    const LevelledImu l = leveller_(s);
    const double max_a = cfg_.plausibility.max_accel_mps2;  // |a| <= max_a, without hypot's cost
    if (!(l.ax * l.ax + l.ay * l.ay <= max_a * max_a) ||
        !(std::abs(l.yaw_rate) <= deg2rad(cfg_.plausibility.max_turn_rate_dps)))
      return SampleOutcome::imu_implausible;
    const Input u{l.ax, l.ay, l.yaw_rate};
    const Input interval = propagator_.interval_input(s.t, u);
    if (auto drop = advance(s.t, std::nullopt, &interval)) return *drop;  // (settled: an IMU sample)
    propagator_.hold(s.t, u);
    if (initialised_ && !batch_.pending()) record_imu(interval, Kind::imu);  // predicted now, not batched
    return SampleOutcome::imu_used;
  }

  /// The filter moved to time() with the IMU input `interval` (kind: imu, or imu_batch when predicted
  /// in one step by flush()): the history's event and snapshot.
  void record_imu(const Input& interval, Kind kind) {
    typename Past::Event e;
    e.t = time();
    e.kind = kind;
    e.interval = interval;
    e.held = propagator_.held();
    history_.record(e);
    history_.snapshot(time(), filter_, propagator_);
  }

  /// The pending IMU batch predicted, in one step (Propagator::predict_batch): the filter at time().
  /// False on a filter fault.
  bool flush() {
    if (!batch_.pending()) return true;
    const Input u = batch_.input();
    const double t0 = batch_.start();
    batch_.clear();
    if (!propagator_.predict_batch(filter_, t0, time(), u)) return false;
    record_imu(u, Kind::imu_batch);
    return true;
  }

  /// The output path: f (a copy of the filter) predicted to t >= time() through the pending batch
  /// and then the held reading, the held part in one step (as Propagator::predict_bounded). False on a fault.
  bool predict_output(Filter& f, double t) const {
    if (!batch_.pending()) return propagator_.predict_bounded(f, time(), t);
    ImuBatch<Model> b = batch_;
    const double t_held = propagator_.held_until(time(), t);
    if (t_held > time()) b.add(time(), t_held - time(), propagator_.held());
    return propagator_.predict_bounded(f, b.start(), t, b.input());
  }

  std::optional<SampleOutcome> filter_fault(double t) {
    ++counters_.fault_reinits;
    reinitialise(t);
    return SampleOutcome::filter_faults;
  }

  SampleOutcome handle(const GpsNoise& s) {
    if (!std::isfinite(s.t) || !(s.std_lat_m >= 0) || !(s.std_lon_m >= 0) || !std::isfinite(s.std_lat_m) ||
        !std::isfinite(s.std_lon_m))
      return SampleOutcome::non_finite;
    gps_.note_gst(s);
    return SampleOutcome::gst_received;
  }

  SampleOutcome handle(const GpsFix& s) {
    if (!std::isfinite(s.t)) return SampleOutcome::non_finite;
    if (s.has_position() && !(std::abs(s.lat_deg) <= 90.0 && std::abs(s.lon_deg) <= 180.0))
      return SampleOutcome::non_finite;
    if (auto drop = advance(s.t, s.utc_s)) return *drop;
    if (s.mag_variation_deg) compass_.note_gps_variation(*s.mag_variation_deg);
    if (auto r = gps_.unusable(s)) return *r;
    if (gps_.redundant(s)) return SampleOutcome::gps_redundant;
    gps_.note_used(s);
    if (s.utc_s) time_.note_fix_utc(s.t, *s.utc_s);
    const Eigen::Vector2d sd = gps_.std_en(s);
    if (!initialised_) {
      init_.offer_fix(s.t, s.lat_deg, s.lon_deg, sd);
      try_initialise();
      return SampleOutcome::waiting_for_init;
    }
    const Eigen::Vector2d z = plane_->to_en(s.lat_deg, s.lon_deg);
    if (gps_.implausible(s.t, z, sd)) return SampleOutcome::gps_implausible;
    const Eigen::Matrix2d R = sd.cwiseAbs2().asDiagonal();
    const double t_meas = measurement_time_.of(s.t, s.utc_s);
    auto fuse = [&](auto& source) {
      const double used_before = source.last_used_t;
      const SampleOutcome o = measure(source, t_meas, z, R);
      if (source.last_used_t != used_before) gps_.note_position(s.t, z, sd);
      return o;
    };
    const bool rtk = s.quality == FixQuality::rtk_fixed || s.quality == FixQuality::rtk_float;
    return rtk ? fuse(rtk_source_) : fuse(fix_source_);
  }

  SampleOutcome handle(const GpsVelocity& s) {
    if (!std::isfinite(s.t) || !std::isfinite(s.speed_mps) || s.speed_mps < 0 ||
        (s.course_true_deg && !std::isfinite(*s.course_true_deg)) || (s.vel_en_mps && !s.vel_en_mps->allFinite()))
      return SampleOutcome::non_finite;
    if (auto drop = advance(s.t, s.utc_s)) return *drop;
    gps_.note_seen(s);
    Eigen::Vector2d z;
    if (auto r = gps_.unusable(s, z)) return *r;
    if (gps_.redundant(s)) return SampleOutcome::velocity_redundant;
    gps_.note_used(s);
    if (!initialised_) {
      init_.offer_velocity(s.t, z);
      try_initialise();
      return SampleOutcome::waiting_for_init;
    }
    if (!cfg_.gps.use_velocity) return SampleOutcome::velocity_unusable;
    const Eigen::Matrix2d R = Eigen::Matrix2d::Identity() * (gps_.velocity_std() * gps_.velocity_std());
    return measure(velocity_source_, measurement_time_.of(s.t, s.utc_s), z, R);
  }

  SampleOutcome handle(const CompassHeading& s) {
    if (!std::isfinite(s.t) || !std::isfinite(s.heading_deg) ||
        (s.variation_deg && !std::isfinite(*s.variation_deg)))
      return SampleOutcome::non_finite;
    if (auto drop = advance(s.t)) return *drop;
    if (compass_.redundant(s)) return SampleOutcome::compass_redundant;
    const Eigen::Matrix<double, 1, 1> z(heading_deg_to_yaw(compass_.true_heading_deg(s)));
    const double sd = deg2rad(compass_.std_deg(s));
    if (!initialised_) {
      init_.offer_yaw(s.t, z[0], sd);
      try_initialise();
      return SampleOutcome::waiting_for_init;
    }
    const Eigen::Matrix<double, 1, 1> R(sd * sd);
    return measure(heading_source_, time(), z, R);
  }

  /// Moves the engine to time t as TimeBase decides; the outcome that drops the sample, or nullopt.
  /// imu_interval: the input for the interval that ends at an IMU sample.
  std::optional<SampleOutcome> advance(double t, std::optional<double> utc_s = std::nullopt,
                                       const Input* imu_interval = nullptr) {
    switch (time_.decide(t, utc_s)) {
      case TimeDecision::out_of_order: return SampleOutcome::out_of_order;
      case TimeDecision::suspect: return SampleOutcome::time_suspect;
      case TimeDecision::apply_at_filter_time: return std::nullopt;
      case TimeDecision::gap: ++counters_.gap_reinits; return reinitialise(t);
      case TimeDecision::new_base: ++counters_.time_resets; return reinitialise(t);
      case TimeDecision::jump: ++counters_.time_jumps; break;
      case TimeDecision::first:
      case TimeDecision::apply: break;
    }
    if (imu_interval || t > time()) settle();  // the filter moves, or an IMU event is recorded
    if (initialised_ && t > time()) {
      if (imu_interval && cfg_.imu.batch_s > 0.0 && propagator_.fresh(t)) {  // into the batch
        if (batch_.full_before(t, cfg_.imu.batch_s) && !flush()) return filter_fault(t);
        batch_.add(time(), t - time(), *imu_interval);
        time_.commit(t);
        return std::nullopt;
      }
      if (!flush()) return filter_fault(t);
      const bool ok = imu_interval ? propagator_.predict(filter_, time(), t, *imu_interval)
                                   : propagator_.predict(filter_, time(), t);
      if (!ok) return filter_fault(t);
    } else if (!imu_interval && !flush()) {  // a measurement at the filter's time
      return filter_fault(t);
    }
    time_.commit(t);
    return std::nullopt;
  }

  /// One gated update of an aiding source, at the measurement time t_meas: now, or, when that is in
  /// the past and the history reaches it, at t_meas by re-propagation (History). The sample's outcome.
  template <class Meas>
  SampleOutcome measure(AidSource<Meas>& source, double t_meas, const typename Meas::Vector& z,
                        const typename Meas::Cov& R) {
    SampleOutcome outcome = source.gated;
    auto apply = [&](Filter& f, typename Past::Event& e, bool& record) {
      const ChannelResult r = source.channel.update(f, t_meas, z, R);
      outcome = source.outcome(r, time(), counters_);
      if (r == ChannelResult::fault) fault_since_init_ = true;
      record = r == ChannelResult::used || r == ChannelResult::reset;
      if (record) e = event(r == ChannelResult::reset ? source.reset : source.event, z, R);
      return r != ChannelResult::fault;
    };
    if (history_.enabled() && t_meas < time() - kLateS) {
      switch (history_.fuse_late(t_meas, time(), apply)) {
        case Past::LateResult::fused: return outcome;  // in filter_ at the next settle()
        case Past::LateResult::fault: fault_since_init_ = true; return SampleOutcome::filter_faults;
        case Past::LateResult::too_old: break;  // older than the history: fused now
      }
    }
    settle();
    typename Past::Event e;
    bool record = false;
    apply(filter_, e, record);
    if (record) {
      e.t = time();
      history_.record(e);
    }
    return outcome;
  }

  template <class Vec, class Cov> static typename Past::Event event(Kind kind, const Vec& z, const Cov& R) {
    typename Past::Event e;
    e.kind = kind;
    e.z.template head<Vec::RowsAtCompileTime>() = z;
    e.R.template topLeftCorner<Vec::RowsAtCompileTime, Vec::RowsAtCompileTime>() = R;
    return e;
  }

  void try_initialise() {
    if (!init_.position_confirmed(time())) return;
    if (!plane_) plane_.emplace(init_.lat_deg(), init_.lon_deg(), 0.0);  // the origin: a confirmed fix
    State x;
    StateCov P;
    if (!init_.build(time(), *plane_, x, P)) return;
    if (filter_.reset(x, P) != FilterStatus::ok) {
      fault_since_init_ = true;
      return;
    }
    initialised_ = true;
    fault_since_init_ = false;
    constexpr double kNever = -std::numeric_limits<double>::infinity();
    fix_source_.restart(init_.fix_time());
    rtk_source_.restart(kNever);
    velocity_source_.restart(kNever);
    heading_source_.restart(init_.yaw_time());
    gps_.note_position(init_.fix_time(), Model::position.of(x), Model::position.cov(P).diagonal().cwiseSqrt());
    history_.clear();
    batch_.clear();
    ++counters_.initialisations;
  }

  /// Forget the state (not the origin): a new initialisation from confirmed fixes follows.
  std::optional<SampleOutcome> reinitialise(double t) {
    initialised_ = false;
    time_.restart(t);
    propagator_.reset();
    leveller_.reset();
    gps_.reset();
    compass_.reset();
    init_.reset();
    measurement_time_.clear();
    history_.clear();
    batch_.clear();
    return std::nullopt;
  }

  AidingStatus aiding(double t) const {
    AidingStatus a;
    a.gps_used_t = std::max(fix_source_.last_used_t, rtk_source_.last_used_t);
    a.compass_used_t = heading_source_.last_used_t;
    a.imu_fresh = propagator_.fresh(t);
    a.fault = fault_since_init_;
    return a;
  }

  /// f (a copy of filter_) with the deferred replay in it, the history unchanged. False on a fault.
  bool settled(Filter& f) const {
    return !history_.replay_deferred() || history_.replayed(f) == Past::LateResult::fused;
  }

  /// The state at time() (the deferred replay and the pending batch predicted into a copy), stamped `stamp`.
  NavState current(double stamp, AidingStatus a) const;
  /// A state_at time this close after time() is time() (no prediction over a rounding).
  static constexpr double kSameTimeS = 1e-9;

  NavState build(const Filter& f, double t, const AidingStatus& a) const {
    return builder_.template build<Model>(f.state(), nav_covariance(f), t, initialised_ ? &*plane_ : nullptr, a);
  }
  /// The output's block of P: of the sigma points' head alone when the filter can (Ukf::covariance_block).
  static NavCovariance nav_covariance(const Filter& f) {
    if constexpr (detail::has_covariance_block<Filter>::value) {
      return f.template covariance_block<NavLayout::kNavDim>();
    } else {
      const StateCov P = f.covariance();
      return Model::nav.cov(P);
    }
  }

  EngineConfig cfg_;
  Filter filter_;
  TimeBase time_;
  Propagator<Model> propagator_;
  ImuBatch<Model> batch_;  // IMU intervals not yet predicted: the filter is at batch_.start() while pending
  ImuLeveller leveller_;
  GpsPolicy gps_;
  CompassPolicy compass_;
  Initialiser<Model> init_;
  AidSource<GpsPositionOf<Model>> fix_source_;        // a fix with the receiver's correlated error
  AidSource<GpsPosition<double, Model>> rtk_source_;  // RTK: carrier phase, not that error
  AidSource<GpsVelocityEnu<double, Model>> velocity_source_;
  AidSource<CompassYaw<double, Model>> heading_source_;
  MeasurementTime measurement_time_;
  Past history_;
  NavStateBuilder builder_;
  std::optional<LocalTangentPlane> plane_;
  EngineCounters counters_;
  bool initialised_ = false;
  bool fault_since_init_ = false;
};

// The members every caller reaches the engine through (construction, push, settle, the reads),
// defined out of the class so that they are not inline: with the compiled engine
// (engine/instances.hpp) a program then compiles none of the engine. One overload per sample type,
// not a member template: an explicit instantiation does not cover member templates, so every
// program would compile handle() again.
template <class Filter>
BasicFusionEngine<Filter>::BasicFusionEngine(const EngineConfig& config)
    : cfg_(checked(config)), filter_(detail::make_filter<Filter>(cfg_)), time_(cfg_.timing), propagator_(cfg_),
      leveller_(cfg_.imu), gps_(cfg_.gps, cfg_.plausibility), compass_(cfg_.compass), init_(cfg_),
      fix_source_({cfg_.gate.probability, cfg_.gate.max_consecutive_rejections, cfg_.plausibility.max_speed_mps},
                  Kind::position, Kind::position_reset, SampleOutcome::gps_used, SampleOutcome::gps_gated,
                  &EngineCounters::gps_resets),
      rtk_source_({cfg_.gate.probability, cfg_.gate.max_consecutive_rejections, cfg_.plausibility.max_speed_mps},
                  Kind::rtk_position, Kind::rtk_position_reset, SampleOutcome::gps_used, SampleOutcome::gps_gated,
                  &EngineCounters::gps_resets),
      velocity_source_({cfg_.gate.probability, cfg_.gate.max_consecutive_rejections, cfg_.plausibility.max_accel_mps2},
                       Kind::velocity, Kind::velocity_reset, SampleOutcome::velocity_used, SampleOutcome::velocity_gated,
                       &EngineCounters::velocity_resets),
      heading_source_({cfg_.gate.probability, cfg_.gate.max_consecutive_rejections,
                       deg2rad(cfg_.plausibility.max_turn_rate_dps)},
                      Kind::heading, Kind::heading_reset, SampleOutcome::compass_used, SampleOutcome::compass_gated,
                      &EngineCounters::compass_resets),
      measurement_time_(cfg_.gps), history_(cfg_.timing.history_s, cfg_.gps.latency_s > 0.0 || cfg_.gps.align_utc),
      builder_(cfg_) {
  if (cfg_.datum.use_configured) plane_.emplace(cfg_.datum.lat_deg, cfg_.datum.lon_deg, cfg_.datum.alt_m);
}
template <class Filter> void BasicFusionEngine<Filter>::settle() {
  if (!history_.replay_deferred()) return;
  if (history_.finish_replay(filter_) == Past::LateResult::fault) {
    ++counters_.late_faults;
    fault_since_init_ = true;
  }
}
template <class Filter> void BasicFusionEngine<Filter>::push(const SensorSample& s) {
  ++counters_[std::visit([this](const auto& v) { return this->handle(v); }, s)];
}
template <class Filter> void BasicFusionEngine<Filter>::push(const ImuSample& s) { ++counters_[handle(s)]; }
template <class Filter> void BasicFusionEngine<Filter>::push(const GpsFix& s) { ++counters_[handle(s)]; }
template <class Filter> void BasicFusionEngine<Filter>::push(const GpsVelocity& s) { ++counters_[handle(s)]; }
template <class Filter> void BasicFusionEngine<Filter>::push(const GpsNoise& s) { ++counters_[handle(s)]; }
template <class Filter> void BasicFusionEngine<Filter>::push(const CompassHeading& s) { ++counters_[handle(s)]; }
template <class Filter> NavState BasicFusionEngine<Filter>::state_at(double t) const {
  if (!initialised_ || !(t > time())) return state();
  AidingStatus a = aiding(t);
  if (t - time() <= kSameTimeS) return current(t, a);  // a grid time's rounding: nothing to predict
  if (t - time() > cfg_.timing.max_horizon_s) {  // the state at time(), flagged
    a.stale = true;
    return current(t, a);
  }
  Filter f = filter_;
  if (!settled(f) || !predict_output(f, t)) {
    a.fault = true;
    return build(filter_, batch_.start_or(time()), a);  // the filter's own time
  }
  return build(f, t, a);
}
template <class Filter> NavState BasicFusionEngine<Filter>::state() const { return current(time(), aiding(time())); }
template <class Filter> NavState BasicFusionEngine<Filter>::current(double stamp, AidingStatus a) const {
  if (!initialised_ || (!batch_.pending() && !history_.replay_deferred())) return build(filter_, stamp, a);
  Filter f = filter_;
  if (settled(f) && predict_output(f, time())) return build(f, stamp, a);
  a.fault = true;  // the batch could not be predicted: the state at the batch's start, flagged
  return build(filter_, batch_.start(), a);
}

/// The product's engine: the paper's UKF on the paper's model with the IMU biases and the GPS
/// receiver's correlated error estimated (UsvGpsErrorModel, 10 states).
using FusionEngine = BasicFusionEngine<Ukf<UsvGpsErrorModel<double>>>;
/// The paper's model with the IMU biases only (8 states): the model before the GPS error states.
using BiasFusionEngine = BasicFusionEngine<Ukf<UsvBiasModel<double>>>;
/// The paper's filter exactly: UKF on the 5-state model of eq. 2 and 4.
using PaperFusionEngine = BasicFusionEngine<Ukf<UsvModel<double>>>;

}  // namespace usv_fusion

// The project's instrumented builds compile the engines once (no effect without its macro).
#include "usv_fusion/engine/instances.hpp"

#pragma once
// FusionEngine: typed sensor samples in (receive-time order), NavState out (DESIGN.md data flow).
// One engine serves the offline replay, the simulator, the on-board daemon and the ROS node.
//
// Time: the filter lives at the time of the last sample. Each sample first predicts the filter
// to its own time (eq. 6-11) with the latest IMU input held, then is used:
//   ImuSample       -> the next input (the interval up to it uses the mean of the last two)
//   GpsFix          -> position update (eq. 5 rows 1-2), R from fix quality / HDOP / GST
//   GpsVelocity     -> velocity update (beyond the paper; gps.use_velocity)
//   CompassHeading  -> heading update (eq. 5 row 3)
//   GpsNoise (GST)  -> replaces the HDOP noise model for the next fixes
// Every update is gated (Mahalanobis vs. the chi-square quantile of its dimension); after a run
// of rejections the state is reset to the measurement. No heap allocation after construction.
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <variant>

#include "usv_fusion/angles.hpp"
#include "usv_fusion/chi_square.hpp"
#include "usv_fusion/config.hpp"
#include "usv_fusion/geodesy.hpp"
#include "usv_fusion/models/measurements.hpp"
#include "usv_fusion/models/usv_bias_model.hpp"
#include "usv_fusion/models/usv_model.hpp"
#include "usv_fusion/nav_state.hpp"
#include "usv_fusion/samples.hpp"
#include "usv_fusion/ukf.hpp"

namespace usv_fusion {

/// Why a configuration is unusable, or an empty string when it is fine.
inline std::string validate(const EngineConfig& c) {
  auto pos = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!pos(c.gps.std_m_at_hdop1) || !pos(c.gps.min_std_m) || !pos(c.gps.dgps_factor) ||
      !pos(c.gps.rtk_fixed_std_m) || !pos(c.gps.rtk_float_std_m) || !pos(c.gps.hdop_when_absent))
    return "gps noise parameters must be positive";
  if (!pos(c.gps.velocity_std_mps)) return "gps.velocity_std_mps must be positive";
  if (!pos(c.gps.timeout_s) || !pos(c.compass.timeout_s) || !pos(c.imu.timeout_s)) return "timeouts must be positive";
  if (!pos(c.compass.std_deg)) return "compass.std_deg must be positive";
  if (!std::isfinite(c.compass.magnetic_variation_deg)) return "compass.magnetic_variation_deg must be finite";
  if (!pos(c.imu.accel_psd) || !pos(c.imu.yaw_rate_psd) || !pos(c.imu.accel_psd_without_imu) ||
      !pos(c.imu.yaw_rate_psd_without_imu))
    return "imu process noise PSDs must be positive";
  if (!pos(c.imu.accel_bias_psd) || !pos(c.imu.yaw_rate_bias_psd) || !pos(c.init.accel_bias_std_mps2) ||
      !pos(c.init.yaw_rate_bias_std_rps))
    return "imu bias parameters must be positive";
  if (!(c.gate.probability > 0.0 && c.gate.probability < 1.0)) return "gate.probability must lie in (0, 1)";
  if (c.gate.max_consecutive_rejections < 1) return "gate.max_consecutive_rejections must be at least 1";
  if (!pos(c.init.velocity_std_mps)) return "init.velocity_std_mps must be positive";
  if (!pos(c.timing.max_predict_step_s) || !(c.timing.backward_tolerance_s >= 0.0) ||
      !pos(c.timing.time_reset_s) || !pos(c.timing.max_gap_s))
    return "timing parameters must be positive";
  if (!pos(c.ukf.alpha) || !std::isfinite(c.ukf.beta) || !std::isfinite(c.ukf.kappa)) return "ukf parameters invalid";
  if (c.datum.use_configured && !(std::abs(c.datum.lat_deg) <= 90.0 && std::abs(c.datum.lon_deg) <= 180.0))
    return "datum lat/lon out of range";
  return {};
}

namespace detail {
template <class F> struct filter_model;
template <template <class> class F, class M> struct filter_model<F<M>> {
  using type = M;
};
}  // namespace detail

/// Filter: Ukf<M> or Ekf<M> with M = UsvBiasModel<double> (the product's default) or the paper's
/// UsvModel<double>.
template <class Filter> class BasicFusionEngine {
 public:
  using Model = typename detail::filter_model<Filter>::type;
  static constexpr bool kEstimatesImuBias = Model::kStateDim > 5;
  using State = typename Model::State;
  using StateCov = typename Model::StateCov;
  using Input = typename Model::Input;

  explicit BasicFusionEngine(const EngineConfig& config = {}) : cfg_(config), filter_(make_filter(config)) {
    const std::string err = validate(cfg_);
    if (!err.empty()) throw std::invalid_argument("FusionEngine config: " + err);
    gate1_ = chi_square_quantile(cfg_.gate.probability, 1);
    gate2_ = chi_square_quantile(cfg_.gate.probability, 2);
    if (cfg_.datum.use_configured)
      plane_.emplace(cfg_.datum.lat_deg, cfg_.datum.lon_deg, cfg_.datum.alt_m);
  }

  void push(const SensorSample& s) {
    std::visit([this](const auto& v) { this->push(v); }, s);
  }

  void push(const ImuSample& s) {
    if (!finite(s.accel_mps2) || !finite(s.gyro_rps) || !std::isfinite(s.t)) return count(counters_.non_finite);
    if (s.accel_mps2.head<2>().norm() > cfg_.imu.max_accel_mps2 || std::abs(s.gyro_rps.z()) > cfg_.imu.max_rate_rps)
      return count(counters_.imu_rejected);
    const Input u{s.accel_mps2.x(), s.accel_mps2.y(), s.gyro_rps.z()};
    const Input before = held_input_;
    if (imu_fresh(s.t)) {
      // The interval since the last IMU sample uses the mean of both inputs (trapezoidal hold).
      held_input_ = Input{0.5 * (before.ax + u.ax), 0.5 * (before.ay + u.ay), 0.5 * (before.yaw_rate + u.yaw_rate)};
    }
    if (!advance_to(s.t)) {
      held_input_ = before;
      return;
    }
    held_input_ = u;
    last_imu_t_ = s.t;
    have_imu_ = true;
    count(counters_.imu_used);
  }

  void push(const GpsNoise& s) {
    if (!std::isfinite(s.t) || !std::isfinite(s.std_lat_m) || !std::isfinite(s.std_lon_m) || s.std_lat_m < 0 ||
        s.std_lon_m < 0)
      return count(counters_.non_finite);
    gst_ = s;
    count(counters_.gst_received);
  }

  void push(const GpsFix& s) {
    if (!std::isfinite(s.t)) return count(counters_.non_finite);
    if (!s.has_position()) {
      if (advance_to(s.t)) count(counters_.gps_no_fix);
      return;
    }
    if (!std::isfinite(s.lat_deg) || !std::isfinite(s.lon_deg) || std::abs(s.lat_deg) > 90.0 ||
        std::abs(s.lon_deg) > 180.0)
      return count(counters_.non_finite);
    if (!fix_usable(s)) {
      if (advance_to(s.t)) count(counters_.gps_low_quality);
      return;
    }
    // GGA, RMC and GLL repeat one epoch's fix: prefer GGA (it carries quality and HDOP).
    const bool is_gga = s.origin == Origin::gga;
    if (is_gga) last_gga_t_ = s.t;
    const bool redundant = (!is_gga && last_gga_t_ && std::abs(s.t - *last_gga_t_) < kGgaPreferWindowS) ||
                           (last_fix_t_ && std::abs(s.t - *last_fix_t_) < kSameEpochS) ||
                           (s.utc_s && last_fix_utc_ && std::abs(*s.utc_s - *last_fix_utc_) < 1e-3);
    if (!advance_to(s.t)) return;
    if (redundant) return count(counters_.gps_redundant);
    if (!plane_) plane_.emplace(s.lat_deg, s.lon_deg, s.alt_m.value_or(0.0));
    const Eigen::Vector2d z = plane_->to_en(s.lat_deg, s.lon_deg);
    const Eigen::Vector2d sd = gps_std(s);
    last_fix_t_ = s.t;
    last_fix_utc_ = s.utc_s;
    if (!initialised_) {
      pending_pos_ = Pending2{s.t, z, sd};
      if (first_fix_t_ < 0) first_fix_t_ = s.t;
      count(counters_.waiting_for_init);
      return try_initialise();
    }
    Eigen::Matrix2d R = sd.cwiseAbs2().asDiagonal();
    gated_update<GpsPosition<double, Model>>(z, R, gate2_, gps_gate_, counters_.gps_used, counters_.gps_gated,
                                      counters_.gps_resets, last_gps_used_t_);
  }

  void push(const GpsVelocity& s) {
    if (!std::isfinite(s.t) || !std::isfinite(s.speed_mps) || s.speed_mps < 0 ||
        (s.course_true_deg && !std::isfinite(*s.course_true_deg)))
      return count(counters_.non_finite);
    const bool redundant = last_vel_t_ && std::abs(s.t - *last_vel_t_) < kSameEpochS;
    if (!advance_to(s.t)) return;
    if (redundant) return count(counters_.velocity_redundant);
    Eigen::Vector2d z;
    if (s.course_true_deg) {
      const double c = deg2rad(*s.course_true_deg);
      z = Eigen::Vector2d(s.speed_mps * std::sin(c), s.speed_mps * std::cos(c));  // ENU from speed and course
    } else if (s.speed_mps < cfg_.gps.min_speed_for_course_mps) {
      z.setZero();  // no course because (nearly) stationary
    } else {
      return count(counters_.velocity_unusable);
    }
    last_vel_t_ = s.t;
    if (!initialised_) {
      pending_vel_ = Pending2{s.t, z, Eigen::Vector2d::Constant(cfg_.gps.velocity_std_mps)};
      count(counters_.waiting_for_init);
      return try_initialise();
    }
    if (!cfg_.gps.use_velocity) return count(counters_.velocity_unusable);
    const double var = cfg_.gps.velocity_std_mps * cfg_.gps.velocity_std_mps;
    const Eigen::Matrix2d R = Eigen::Matrix2d::Identity() * var;
    gated_update<GpsVelocityEnu<double, Model>>(z, R, gate2_, vel_gate_, counters_.velocity_used, counters_.velocity_gated,
                                         counters_.velocity_resets, last_vel_used_t_);
  }

  void push(const CompassHeading& s) {
    if (!std::isfinite(s.t) || !std::isfinite(s.heading_deg)) return count(counters_.non_finite);
    if (!advance_to(s.t)) return;
    const double true_deg = true_heading_deg(s, cfg_.compass.magnetic_variation_deg);
    const Eigen::Matrix<double, 1, 1> z(heading_deg_to_yaw(true_deg));
    const double sd = deg2rad(cfg_.compass.std_deg);
    if (!initialised_) {
      pending_yaw_ = PendingYaw{s.t, z[0], sd};
      count(counters_.waiting_for_init);
      return try_initialise();
    }
    const Eigen::Matrix<double, 1, 1> R(sd * sd);
    gated_update<CompassYaw<double, Model>>(z, R, gate1_, compass_gate_, counters_.compass_used, counters_.compass_gated,
                                     counters_.compass_resets, last_compass_used_t_);
  }

  bool initialised() const { return initialised_; }
  double time() const { return time_; }
  const EngineCounters& counters() const { return counters_; }
  const EngineConfig& config() const { return cfg_; }
  const Filter& filter() const { return filter_; }

  /// The state at the engine's time (the last sample's).
  NavState state() const { return make_state(filter_, time_); }

  /// The state predicted to t (t >= time()), leaving the engine unchanged. Earlier t: state().
  NavState state_at(double t) const {
    if (!initialised_ || !(t > time_)) return state();
    Filter f = filter_;
    if (!predict_span(f, t - time_, time_)) return make_state(filter_, time_, true);
    return make_state(f, t);
  }

 private:
  static constexpr double kSameEpochS = 0.1;        // sentences of one GPS epoch arrive within this
  static constexpr double kGgaPreferWindowS = 2.5;  // RMC/GLL positions are skipped while GGA flows

  struct Pending2 {
    double t;
    Eigen::Vector2d z, std;
  };
  struct PendingYaw {
    double t, yaw, std;
  };
  struct GateState {
    int consecutive = 0;
  };

  static Filter make_filter(const EngineConfig& c) {
    if constexpr (std::is_constructible_v<Filter, UkfParams<double>>) {
      UkfParams<double> p;
      p.alpha = c.ukf.alpha;
      p.beta = c.ukf.beta;
      p.kappa = c.ukf.kappa;
      return Filter(p);
    } else {
      return Filter();
    }
  }

  static void count(std::uint64_t& c) { ++c; }
  template <class V> static bool finite(const V& v) { return v.allFinite(); }

  bool imu_fresh(double t) const { return have_imu_ && (t - last_imu_t_) <= cfg_.imu.timeout_s; }

  bool fix_usable(const GpsFix& s) const {
    if (s.quality) {
      switch (*s.quality) {
        case FixQuality::invalid:
        case FixQuality::estimated:
        case FixQuality::manual: return false;
        default: break;
      }
    }
    if (s.num_sats && *s.num_sats < cfg_.gps.min_sats) return false;
    if (s.hdop && !(*s.hdop <= cfg_.gps.max_hdop)) return false;
    return true;
  }

  /// 1-sigma (east, north) of a fix: GST when recent, else the fix-quality and HDOP model.
  Eigen::Vector2d gps_std(const GpsFix& s) const {
    const double floor = cfg_.gps.min_std_m;
    if (gst_ && std::abs(s.t - gst_->t) <= cfg_.gps.gst_max_age_s && gst_->std_lat_m > 0 && gst_->std_lon_m > 0)
      return Eigen::Vector2d(std::max(gst_->std_lon_m, floor), std::max(gst_->std_lat_m, floor));
    double sd = cfg_.gps.std_m_at_hdop1 * s.hdop.value_or(cfg_.gps.hdop_when_absent);
    if (s.quality) {
      switch (*s.quality) {
        case FixQuality::dgps:
        case FixQuality::pps: sd *= cfg_.gps.dgps_factor; break;
        case FixQuality::rtk_fixed: sd = cfg_.gps.rtk_fixed_std_m; break;
        case FixQuality::rtk_float: sd = cfg_.gps.rtk_float_std_m; break;
        default: break;
      }
    }
    sd = std::max(sd, floor);
    return Eigen::Vector2d(sd, sd);
  }

  /// Moves the engine's time to t, predicting the filter. False: drop the sample (counted here).
  bool advance_to(double t) {
    if (!have_time_) {
      time_ = t;
      have_time_ = true;
      return true;
    }
    const double dt = t - time_;
    if (dt < 0.0) {
      if (-dt <= cfg_.timing.backward_tolerance_s) return true;  // applied at the filter's time
      if (-dt > cfg_.timing.time_reset_s) {                       // a new time base
        count(counters_.time_resets);
        reinitialise(t);
        return true;
      }
      count(counters_.out_of_order);
      return false;
    }
    if (dt > cfg_.timing.max_gap_s) {
      count(counters_.gap_reinits);
      reinitialise(t);
      return true;
    }
    if (initialised_ && dt > 0.0) {
      if (!predict_span(filter_, dt, time_)) {
        count(counters_.filter_faults);
        count(counters_.fault_reinits);
        reinitialise(t);
        return true;
      }
    }
    time_ = t;
    return true;
  }

  /// Predicts f over dt from time t0 in steps of at most timing.max_predict_step_s.
  bool predict_span(Filter& f, double dt, double t0) const {
    const bool imu = imu_fresh(t0);
    Input u = imu ? held_input_ : Input{};
    const double qa = imu ? cfg_.imu.accel_psd : cfg_.imu.accel_psd_without_imu;
    const double qg = imu ? cfg_.imu.yaw_rate_psd : cfg_.imu.yaw_rate_psd_without_imu;
    const int n = std::max(1, static_cast<int>(std::ceil(dt / cfg_.timing.max_predict_step_s - 1e-9)));
    const double h = dt / n;
    StateCov Q;
    if constexpr (kEstimatesImuBias) {
      Q = Model::process_noise(h, qa, qg, cfg_.imu.accel_bias_psd, cfg_.imu.yaw_rate_bias_psd);
      if (!imu) {  // no IMU: zero motion input, i.e. the input that the bias correction cancels
        const State& x = f.state();
        u = Input{x[Model::BAX], x[Model::BAY], x[Model::BW]};
      }
    } else {
      Q = Model::process_noise(h, qa, qg);
    }
    for (int i = 0; i < n; ++i)
      if (f.predict(h, u, Q) != FilterStatus::ok) return false;
    return true;
  }

  template <class Meas>
  void gated_update(const typename Meas::Vector& z, const typename Meas::Cov& R, double gate, GateState& gs,
                    std::uint64_t& used, std::uint64_t& gated, std::uint64_t& resets, double& last_used_t) {
    const auto r = filter_.template update<Meas>(z, R, gate);
    if (r.status == FilterStatus::ok) {
      gs.consecutive = 0;
      last_used_t = time_;
      return count(used);
    }
    if (r.status != FilterStatus::rejected) {
      fault_since_init_ = true;
      return count(counters_.filter_faults);
    }
    count(gated);
    if (++gs.consecutive < cfg_.gate.max_consecutive_rejections) return;
    // A run of rejections: the filter, not the sensor, is wrong. Reset the measured part.
    gs.consecutive = 0;
    reset_to<Meas>(z, R);
    last_used_t = time_;
    count(resets);
  }

  /// Sets the measured components of the state to z with covariance R, decorrelated from the rest.
  template <class Meas> void reset_to(const typename Meas::Vector& z, const typename Meas::Cov& R) {
    // Each row of the selection matrix H picks one state component.
    int idx[Meas::kDim];
    const auto H = Meas::H();
    for (int i = 0; i < Meas::kDim; ++i) {
      idx[i] = 0;
      for (int j = 0; j < Model::kStateDim; ++j)
        if (H(i, j) != 0.0) idx[i] = j;
    }
    State x = filter_.state();
    StateCov P = filter_.covariance();
    for (int i = 0; i < Meas::kDim; ++i) {
      x[idx[i]] = idx[i] == Model::THETA ? wrap_pi(z[i]) : z[i];
      P.row(idx[i]).setZero();
      P.col(idx[i]).setZero();
    }
    for (int i = 0; i < Meas::kDim; ++i)
      for (int i2 = 0; i2 < Meas::kDim; ++i2) P(idx[i], idx[i2]) = R(i, i2);
    filter_.reset(x, P);
  }

  void try_initialise() {
    if (!pending_pos_ || !plane_) return;
    if (time_ - pending_pos_->t > cfg_.gps.timeout_s) return;
    double yaw = 0.0, yaw_sd = 0.0;
    const bool vel_recent = pending_vel_ && (time_ - pending_vel_->t) <= cfg_.gps.timeout_s;
    if (pending_yaw_ && (time_ - pending_yaw_->t) <= cfg_.compass.timeout_s) {
      yaw = pending_yaw_->yaw;
      yaw_sd = pending_yaw_->std;
    } else if (vel_recent && (time_ - first_fix_t_) >= cfg_.init.compass_wait_s &&
               pending_vel_->z.norm() >= cfg_.init.heading_from_cog_min_speed_mps) {
      yaw = std::atan2(pending_vel_->z.y(), pending_vel_->z.x());  // course over ground as heading
      yaw_sd = deg2rad(10.0);
    } else {
      return;
    }
    State x = State::Zero();
    x.template head<5>() << pending_pos_->z, Eigen::Vector2d::Zero(), yaw;
    StateCov P = StateCov::Zero();
    P(0, 0) = pending_pos_->std.x() * pending_pos_->std.x();
    P(1, 1) = pending_pos_->std.y() * pending_pos_->std.y();
    const double vsd = vel_recent ? cfg_.gps.velocity_std_mps : cfg_.init.velocity_std_mps;
    if (vel_recent) x.template segment<2>(2) = pending_vel_->z;
    P(2, 2) = P(3, 3) = vsd * vsd;
    P(4, 4) = yaw_sd * yaw_sd;
    if constexpr (kEstimatesImuBias) {
      P(Model::BAX, Model::BAX) = P(Model::BAY, Model::BAY) = cfg_.init.accel_bias_std_mps2 * cfg_.init.accel_bias_std_mps2;
      P(Model::BW, Model::BW) = cfg_.init.yaw_rate_bias_std_rps * cfg_.init.yaw_rate_bias_std_rps;
    }
    filter_.reset(x, P);
    initialised_ = true;
    fault_since_init_ = false;
    last_gps_used_t_ = pending_pos_->t;
    last_compass_used_t_ = pending_yaw_ ? pending_yaw_->t : -std::numeric_limits<double>::infinity();
    gps_gate_ = vel_gate_ = compass_gate_ = GateState{};
    count(counters_.initialisations);
  }

  void reinitialise(double t) {
    initialised_ = false;
    time_ = t;
    pending_pos_.reset();
    pending_vel_.reset();
    pending_yaw_.reset();
    last_fix_t_.reset();
    last_fix_utc_.reset();
    last_gga_t_.reset();
    last_vel_t_.reset();
    gst_.reset();
    have_imu_ = false;
    held_input_ = Input{};
    first_fix_t_ = -1.0;
  }

  NavState make_state(const Filter& f, double t, bool fault = false) const {
    NavState s;
    s.t = t;
    if (!initialised_ || !plane_) return s;
    const State& x = f.state();
    const StateCov& P = f.covariance();
    if (!x.allFinite() || !P.allFinite()) {
      s.flags = kNavFault;
      return s;
    }
    s.flags = kNavInitialised;
    if (t - last_gps_used_t_ <= cfg_.gps.timeout_s) s.flags |= kNavGpsAided;
    else s.flags |= kNavDeadReckoning;
    if (t - last_compass_used_t_ <= cfg_.compass.timeout_s) s.flags |= kNavCompassAided;
    if (imu_fresh(t)) s.flags |= kNavImuOk;
    if (fault || fault_since_init_) s.flags |= kNavFault;
    s.east_m = x[Model::PX];
    s.north_m = x[Model::PY];
    s.ve_mps = x[Model::VX];
    s.vn_mps = x[Model::VY];
    s.yaw_rad = wrap_pi(x[Model::THETA]);
    s.heading_deg = yaw_to_heading_deg(s.yaw_rad);
    s.covariance = P.template topLeftCorner<5, 5>();
    if constexpr (kEstimatesImuBias) {
      s.accel_bias_mps2 = Eigen::Vector2d(x[Model::BAX], x[Model::BAY]);
      s.yaw_rate_bias_rps = x[Model::BW];
    }
    s.std_east_m = std::sqrt(std::max(0.0, P(0, 0)));
    s.std_north_m = std::sqrt(std::max(0.0, P(1, 1)));
    s.std_ve_mps = std::sqrt(std::max(0.0, P(2, 2)));
    s.std_vn_mps = std::sqrt(std::max(0.0, P(3, 3)));
    s.std_heading_deg = rad2deg(std::sqrt(std::max(0.0, P(4, 4))));
    const auto ll = plane_->from_en(Eigen::Vector2d(s.east_m, s.north_m));
    s.lat_deg = ll.lat_deg;
    s.lon_deg = ll.lon_deg;
    s.origin_lat_deg = plane_->lat0_deg();
    s.origin_lon_deg = plane_->lon0_deg();
    return s;
  }

  EngineConfig cfg_;
  Filter filter_;
  double gate1_ = 0.0, gate2_ = 0.0;
  std::optional<LocalTangentPlane> plane_;
  EngineCounters counters_;

  bool have_time_ = false;
  bool initialised_ = false;
  bool fault_since_init_ = false;
  double time_ = 0.0;

  bool have_imu_ = false;
  double last_imu_t_ = 0.0;
  Input held_input_{};

  std::optional<Pending2> pending_pos_, pending_vel_;
  std::optional<PendingYaw> pending_yaw_;
  double first_fix_t_ = -1.0;
  std::optional<double> last_fix_t_, last_fix_utc_, last_gga_t_, last_vel_t_;
  std::optional<GpsNoise> gst_;

  double last_gps_used_t_ = -std::numeric_limits<double>::infinity();
  double last_vel_used_t_ = -std::numeric_limits<double>::infinity();
  double last_compass_used_t_ = -std::numeric_limits<double>::infinity();
  GateState gps_gate_, vel_gate_, compass_gate_;
};

/// The product's engine: the paper's UKF on the paper's model with the IMU biases estimated.
using FusionEngine = BasicFusionEngine<Ukf<UsvBiasModel<double>>>;
/// The paper's filter exactly: UKF on the 5-state model of eq. 2 and 4.
using PaperFusionEngine = BasicFusionEngine<Ukf<UsvModel<double>>>;

}  // namespace usv_fusion

#pragma once
// Runs a scenario with a seed: truth at the IMU rate and the sensor log (GGA + RMC [+ GST] from
// "gps", HDG from "compass", VNYMR from "imu") in receive-time order, with faults injected. The
// hull's motion (sim/hull.hpp: current, heel, trim, waves) drives every sensor. Output goes to
// callbacks (no storage, no allocation per record) or, for convenience, into memory.
// Deterministic: the same scenario, config and seed give the same bytes.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "usv_fusion/nmea/sentence_writer.hpp"
#include "usv_fusion/sim/faults.hpp"
#include "usv_fusion/sim/hull.hpp"
#include "usv_fusion/sim/scenarios.hpp"
#include "usv_fusion/sim/sensors.hpp"
#include "usv_fusion/sim/trajectory.hpp"

namespace usv_fusion::sim {

/// Log source names (the timestamped log's device token).
inline constexpr const char* kSourceGps = "gps";
inline constexpr const char* kSourceCompass = "compass";
inline constexpr const char* kSourceImu = "imu";

struct SimConfig {
  GpsParams gps;
  CompassParams compass;
  ImuParams imu;
  HullParams hull;        // sea-keeping: waves, trim, heel (default: a level hull)
  CurrentParams current;  // tidal stream (default: none)
  FaultConfig faults;
  double utc_start_s = 10.0 * 3600.0;  // UTC of t = 0 (10:00:00)
  int start_day = 3, start_month = 6, start_year = 2024;
  bool truth_lat_lon = true;           // fill TruthSample lat/lon (costs one from_en per sample)
};

/// Truth at one IMU tick: the hull's reference point (roll/pitch centre) and attitude.
struct TruthSample {
  double t = 0.0;
  double lat_deg = 0.0, lon_deg = 0.0;  // NaN when SimConfig::truth_lat_lon is false
  double east_m = 0.0, north_m = 0.0;   // in the scenario datum's ENU plane
  double ve_mps = 0.0, vn_mps = 0.0;    // velocity over ground
  double yaw_rad = 0.0;                 // hull heading as ENU yaw, (-pi, pi]
  double heading_deg = 0.0;             // hull heading, true, CW from North, [0, 360)
  double course_deg = 0.0;              // course over ground, true, CW from North (= heading without current)
  double speed_mps = 0.0;               // speed over ground
  double yaw_rate_rps = 0.0;            // hull, CCW (FLU z up)
  double accel_forward_mps2 = 0.0, accel_left_mps2 = 0.0;  // ground acceleration on the hull's level axes (FLU)
  double roll_deg = 0.0, pitch_deg = 0.0;  // 3-2-1 Euler of FRD in NED (starboard down, bow up > 0)
  double heave_m = 0.0;                 // up
  double current_e_mps = 0.0, current_n_mps = 0.0;
};

/// The GPS receiver's error at one emitted epoch (the truth that scores "at sea"): the fix
/// reported = reference point + lever + white + markov.
struct GpsErrorSample {
  double t_fix = 0.0;   // the epoch (UTC - utc_start), on the log's time base
  double t_rx = 0.0;    // receive time in the log: t_fix + latency
  Eigen::Vector2d markov_en = Eigen::Vector2d::Zero();  // correlated (Gauss-Markov) part
  Eigen::Vector2d white_en = Eigen::Vector2d::Zero();
  Eigen::Vector2d lever_en = Eigen::Vector2d::Zero();   // antenna offset from the reference point
  double hdop = 0.0;    // as reported
  bool has_position = true;  // false: a no-fix epoch (outage with send_no_fix)
  Eigen::Vector2d vel_white_en = Eigen::Vector2d::Zero();  // the velocity's white error
};

/// One line of the sensor log.
struct LogRecord {
  double t;                // receive time [s]
  const char* source;      // kSourceGps, kSourceCompass or kSourceImu
  std::string sentence;    // without CR LF
};

/// A fault as actually injected.
struct InjectedFault {
  enum class Kind { gps_jump, compass_jump, gps_outage };
  Kind kind;
  double t_s;        // fix/reading time (outage: start)
  double t_end_s;    // outage end; = t_s for jumps
  double magnitude;  // metres, degrees, or the outage length in seconds
};

struct SimStats {
  std::size_t truth = 0, gga = 0, rmc = 0, gst = 0, hdg = 0, vnymr = 0;
  std::size_t gps_epochs_suppressed = 0;  // in a silent outage
  std::size_t gps_epochs_no_fix = 0;      // in a no-fix outage
  std::size_t write_errors = 0;           // a sentence the writer refused (must stay 0)
  Eigen::Vector3d accel_bias_frd = Eigen::Vector3d::Zero();  // drawn for the seed (the start value when it walks)
  Eigen::Vector3d gyro_bias_frd = Eigen::Vector3d::Zero();
  Eigen::Vector3d final_accel_bias_frd = Eigen::Vector3d::Zero();  // at the end of the run
  Eigen::Vector3d final_gyro_bias_frd = Eigen::Vector3d::Zero();
  std::vector<InjectedFault> faults;
  std::vector<GpsErrorSample> gps_errors;  // every emitted epoch (not those of a silent outage)
};

struct SimulationResult {
  std::vector<TruthSample> truth;
  std::vector<LogRecord> log;
  SimStats stats;
};

/// Civil date plus whole days (Gregorian).
inline void add_days(int& day, int& month, int& year, long days) {
  auto leap = [](int y) { return (y % 4 == 0 && y % 100 != 0) || y % 400 == 0; };
  auto mdays = [&](int m, int y) {
    static constexpr int k[12] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
    return (m == 2 && leap(y)) ? 29 : k[m - 1];
  };
  for (; days > 0; --days) {
    if (++day > mdays(month, year)) { day = 1; if (++month > 12) { month = 1; ++year; } }
  }
}

class Simulator {
 public:
  Simulator(const Scenario& scenario, const SimConfig& config, std::uint64_t seed)
      : hull_(make_trajectory(scenario), config.hull, config.current, scenario.motion.cruise_speed_mps),
        cfg_(config), seed_(seed) {
    if (!(cfg_.imu.rate_hz > 0.0) || !(cfg_.gps.rate_hz > 0.0) || !(cfg_.compass.rate_hz > 0.0))
      throw std::invalid_argument("Simulator: sensor rates must be > 0");
    if (!(cfg_.gps.latency_s >= 0.0)) throw std::invalid_argument("Simulator: gps.latency_s must be >= 0");
    if (cfg_.gps.hdop_amplitude != 0.0 && !(cfg_.gps.hdop_period_s > 0.0))
      throw std::invalid_argument("Simulator: gps.hdop_period_s must be > 0 when the HDOP varies");
    if (!(cfg_.gps.markov_sigma_m >= 0.0) || !(cfg_.compass.markov_sigma_deg >= 0.0) ||
        !(cfg_.imu.accel_bias_walk >= 0.0) || !(cfg_.imu.gyro_bias_walk >= 0.0) ||
        !(cfg_.imu.yaw_markov_sigma_deg >= 0.0) || !(cfg_.imu.pitch_roll_markov_sigma_deg >= 0.0))
      throw std::invalid_argument("Simulator: noise parameters must be >= 0");
    for (const auto& o : cfg_.faults.gps_outages)
      if (!(o.t_end_s > o.t_start_s)) throw std::invalid_argument("Simulator: a GPS outage must end after it starts");
  }

  const Trajectory& trajectory() const { return hull_.trajectory(); }
  /// The hull's motion: the truth of heading, attitude and current at any time.
  const HullMotion& hull() const { return hull_; }
  const SimConfig& config() const { return cfg_; }
  double duration() const { return hull_.duration(); }
  std::uint64_t seed() const { return seed_; }

  /// Run the whole scenario. on_truth(const TruthSample&) at every IMU tick, before that tick's
  /// IMU record; on_record(double t, const char* source, std::string_view sentence) for every
  /// log line in receive-time order (ties: imu, compass, gps). Each run starts from the seed, so
  /// calling run() twice gives the same output.
  template <class OnTruth, class OnRecord>
  SimStats run(OnTruth&& on_truth, OnRecord&& on_record) const {
    SimStats st;
    GpsModel gps(cfg_.gps, seed_);
    CompassModel compass(cfg_.compass, seed_);
    ImuModel imu(cfg_.imu, cfg_.compass.variation_deg, seed_);
    st.accel_bias_frd = imu.accel_bias_frd();
    st.gyro_bias_frd = imu.gyro_bias_frd();
    st.gps_errors.reserve(static_cast<std::size_t>(duration() * cfg_.gps.rate_hz) + 2);
    nmea::SentenceWriter w;

    std::vector<GpsJump> gps_jumps = cfg_.faults.gps_jumps;
    std::vector<CompassJump> compass_jumps = cfg_.faults.compass_jumps;
    std::sort(gps_jumps.begin(), gps_jumps.end(), [](const auto& a, const auto& b) { return a.t_s < b.t_s; });
    std::sort(compass_jumps.begin(), compass_jumps.end(), [](const auto& a, const auto& b) { return a.t_s < b.t_s; });
    for (const auto& o : cfg_.faults.gps_outages)
      st.faults.push_back({InjectedFault::Kind::gps_outage, o.t_start_s, o.t_end_s, o.t_end_s - o.t_start_s});
    std::size_t next_gps_jump = 0, next_compass_jump = 0;

    const double T = duration();
    const double eps = 1e-9;
    const long n_imu = static_cast<long>(std::floor(T * cfg_.imu.rate_hz + eps)) + 1;
    const long n_cmp = static_cast<long>(std::floor(T * cfg_.compass.rate_hz + eps)) + 1;
    const long n_gps = static_cast<long>(std::floor(T * cfg_.gps.rate_hz + eps)) + 1;
    long k = 0, j = 0, i = 0;
    double last_fix_t = 0.0, last_imu_t = 0.0, last_cmp_t = 0.0;
    constexpr double kInf = std::numeric_limits<double>::infinity();

    auto emit = [&](double t, const char* src, std::string_view s, std::size_t& counter) {
      if (s.empty()) { ++st.write_errors; return; }
      ++counter;
      on_record(t, src, s);
    };

    while (k < n_imu || j < n_cmp || i < n_gps) {
      const double t_imu = k < n_imu ? static_cast<double>(k) / cfg_.imu.rate_hz : kInf;
      const double t_cmp = j < n_cmp ? static_cast<double>(j) / cfg_.compass.rate_hz : kInf;
      const double t_fix = i < n_gps ? static_cast<double>(i) / cfg_.gps.rate_hz : kInf;
      const double t_gps = t_fix + cfg_.gps.latency_s;

      if (t_imu <= t_cmp && t_imu <= t_gps) {
        const HullState h = hull_.at(t_imu);
        on_truth(make_truth_sample(h));
        ++st.truth;
        emit(t_imu, kSourceImu, nmea::write_vnymr(w, imu.measure(h, t_imu - last_imu_t)), st.vnymr);
        last_imu_t = t_imu;
        ++k;
      } else if (t_cmp <= t_gps) {
        CompassMeasurement m = compass.measure(hull_.at(t_cmp, cfg_.compass.heeling_residual != 0.0), t_cmp - last_cmp_t);
        last_cmp_t = t_cmp;
        if (next_compass_jump < compass_jumps.size() && compass_jumps[next_compass_jump].t_s <= t_cmp + eps) {
          const auto& jmp = compass_jumps[next_compass_jump++];
          m.heading_mag_deg = wrap_360(m.heading_mag_deg + jmp.offset_deg);
          st.faults.push_back({InjectedFault::Kind::compass_jump, t_cmp, t_cmp, jmp.offset_deg});
        }
        nmea::HdgData h;
        h.talker = cfg_.compass.talker;
        h.heading_mag_deg = m.heading_mag_deg;
        h.deviation_deg = m.deviation_deg;
        h.variation_deg = m.variation_deg;
        emit(t_cmp, kSourceCompass, nmea::write_hdg(w, h), st.hdg);
        ++j;
      } else {
        gps_epoch(t_fix, t_gps, t_fix - last_fix_t, gps, w, gps_jumps, next_gps_jump, st, emit);
        last_fix_t = t_fix;
        ++i;
      }
    }
    std::sort(st.faults.begin(), st.faults.end(), [](const auto& a, const auto& b) { return a.t_s < b.t_s; });
    st.final_accel_bias_frd = imu.accel_bias_frd();
    st.final_gyro_bias_frd = imu.gyro_bias_frd();
    return st;
  }

  /// Convenience: everything in memory.
  SimulationResult run() const {
    SimulationResult r;
    r.truth.reserve(static_cast<std::size_t>(duration() * cfg_.imu.rate_hz) + 2);
    r.log.reserve(static_cast<std::size_t>(duration() * (cfg_.imu.rate_hz + cfg_.compass.rate_hz + 2.0 * cfg_.gps.rate_hz)) + 8);
    r.stats = run([&](const TruthSample& s) { r.truth.push_back(s); },
                  [&](double t, const char* src, std::string_view s) { r.log.push_back({t, src, std::string(s)}); });
    return r;
  }

  TruthSample make_truth_sample(const TruthState& s) const { return make_truth_sample(level_hull(s)); }

  TruthSample make_truth_sample(const HullState& h) const {
    const TruthState& s = h.track;
    TruthSample o;
    o.t = s.t;
    if (cfg_.truth_lat_lon) {
      const LatLon ll = trajectory().lat_lon(s.pos_en);
      o.lat_deg = ll.lat_deg;
      o.lon_deg = ll.lon_deg;
    } else {
      o.lat_deg = o.lon_deg = std::numeric_limits<double>::quiet_NaN();
    }
    o.east_m = s.pos_en.x();
    o.north_m = s.pos_en.y();
    o.ve_mps = s.vel_en.x();
    o.vn_mps = s.vel_en.y();
    o.yaw_rad = h.yaw_rad;
    o.heading_deg = h.heading_deg();
    o.course_deg = h.course_deg();
    o.speed_mps = s.speed_mps;
    o.yaw_rate_rps = h.yaw_rate_rps;
    o.accel_forward_mps2 = h.accel_forward_mps2;
    o.accel_left_mps2 = h.accel_left_mps2;
    o.roll_deg = rad2deg(h.roll_rad);
    o.pitch_deg = rad2deg(h.pitch_rad);
    o.heave_m = h.heave_m;
    o.current_e_mps = h.current_en.x();
    o.current_n_mps = h.current_en.y();
    return o;
  }

 private:
  template <class Emit>
  void gps_epoch(double t_fix, double t_rx, double dt, GpsModel& gps, nmea::SentenceWriter& w,
                 const std::vector<GpsJump>& jumps, std::size_t& next_jump, SimStats& st, Emit& emit) const {
    GpsMeasurement m = gps.measure(hull_.at(t_fix, !cfg_.gps.antenna_lever_arm_frd.isZero(0.0)), dt);  // always drawn: noise stays aligned
    bool jumped = false;
    double jump_m = 0.0;
    if (next_jump < jumps.size() && jumps[next_jump].t_s <= t_fix + 1e-9) {
      const auto& jmp = jumps[next_jump++];
      const double b = deg2rad(jmp.bearing_deg);
      m.pos_en += jmp.offset_m * Eigen::Vector2d(std::sin(b), std::cos(b));
      jumped = true;
      jump_m = jmp.offset_m;
    }
    const GpsOutage* outage = nullptr;
    for (const auto& o : cfg_.faults.gps_outages)
      if (t_fix >= o.t_start_s - 1e-9 && t_fix < o.t_end_s - 1e-9) { outage = &o; break; }
    if (outage && !outage->send_no_fix) { ++st.gps_epochs_suppressed; return; }
    st.gps_errors.push_back({t_fix, t_rx, m.markov_en, m.white_en, m.lever_en, m.hdop, outage == nullptr, m.vel_white_en});

    // UTC and date of the fix.
    const double utc = cfg_.utc_start_s + t_fix;
    int day = cfg_.start_day, month = cfg_.start_month, year = cfg_.start_year;
    add_days(day, month, year, static_cast<long>(std::floor(utc / 86400.0)));

    nmea::GgaData g;
    g.talker = cfg_.gps.talker;
    g.utc_s = utc;
    g.num_sats = cfg_.gps.num_sats;
    g.hdop = m.hdop;
    g.minute_decimals = cfg_.gps.minute_decimals;
    nmea::RmcData r;
    r.talker = cfg_.gps.talker;
    r.utc_s = utc;
    r.day = day; r.month = month; r.year = year;
    r.mag_var_deg = cfg_.compass.variation_deg;
    r.minute_decimals = cfg_.gps.minute_decimals;
    if (outage) {
      g.has_fix = false;
      g.num_sats = 0;
      g.hdop = 0.0;  // empty field
      r.valid = false;
      ++st.gps_epochs_no_fix;
    } else {
      const LatLon ll = trajectory().lat_lon(m.pos_en);
      g.lat_deg = r.lat_deg = ll.lat_deg;
      g.lon_deg = r.lon_deg = ll.lon_deg;
      g.quality = 1;
      g.alt_msl_m = m.alt_msl_m;
      g.geoid_sep_m = cfg_.gps.geoid_sep_m;
      r.sog_mps = m.sog_mps;
      r.cog_true_deg = m.cog_deg;
      if (jumped) st.faults.push_back({InjectedFault::Kind::gps_jump, t_fix, t_fix, jump_m});
    }
    emit(t_rx, kSourceGps, nmea::write_gga(w, g), st.gga);
    emit(t_rx, kSourceGps, nmea::write_rmc(w, r), st.rmc);
    if (cfg_.gps.emit_gst && !outage) {
      nmea::GstData q;
      q.talker = cfg_.gps.talker;
      q.utc_s = utc;
      q.rms_m = m.std_per_axis_m * std::sqrt(2.0);
      q.std_lat_m = q.std_lon_m = q.std_major_m = q.std_minor_m = m.std_per_axis_m;
      q.std_alt_m = cfg_.gps.sigma_alt_m;
      emit(t_rx, kSourceGps, nmea::write_gst(w, q), st.gst);
    }
  }

  HullMotion hull_;
  SimConfig cfg_;
  std::uint64_t seed_;
};

}  // namespace usv_fusion::sim

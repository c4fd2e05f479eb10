#pragma once
// One simulated run, end to end through the product's path: Simulator -> timestamped sentences
// -> Replay (SampleDecoder + FusionEngine, UKF and optionally EKF) -> NavState on the output grid,
// scored against the truth (the hull's reference point and heading, sim/hull.hpp).
// Every error is taken against the truth at the time the quantity refers to: a fused state at its
// output time; a raw fix and its velocity at their epoch (the UTC in the sentence, which precedes
// the receive time by the receiver's latency); a compass reading at its receive time.
// Raw errors are those of the samples exactly as decoded.
#include <cmath>
#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include "usv_fusion/engine.hpp"
#include "usv_fusion/engine/config/presets.hpp"
#include "usv_fusion/eval/metrics.hpp"
#include "usv_fusion/filter/ekf.hpp"
#include "usv_fusion/replay/replay.hpp"
#include "usv_fusion/sim/simulator.hpp"

namespace usv_fusion::eval {

using UkfEngine = FusionEngine;                                    // the product: UKF, biases and GPS error states
using EkfEngine = BasicFusionEngine<Ekf<UsvGpsErrorModel<double>>>;  // the same model templates, EKF
using PaperEngine = PaperFusionEngine;                         // the paper's 5-state UKF

/// The paper's 5-state model has no bias states: its process noise must cover the IMU biases.
inline EngineConfig paper_model_config(EngineConfig c = paper_conditions()) {
  c.imu.accel_psd = 2.0e-3;
  c.imu.yaw_rate_psd = 2.0e-5;
  return c;
}

struct RunOptions {
  EngineConfig engine = paper_conditions();  // the simulator's defaults are the paper's sensors (sim/sensors.hpp)
  EngineConfig paper_engine = paper_model_config();
  sim::SimConfig sim;
  double rate_hz = 10.0;      // fused output grid
  bool run_ekf = true;        // the same log through the EKF engine too
  bool run_paper = false;     // and through the paper's 5-state UKF
  bool keep_tracks = false;   // keep the raw and fused tracks (for CSVs and figures)
  double over_time_bin_s = 1.0;
};

/// A raw position or heading, as the sensor reported it, with its error against truth.
struct RawPoint {
  double t, east_m, north_m, err;
};
struct RawHeading {
  double t, heading_deg, err_deg;
};
/// A fused state in the scenario's plane with its errors.
struct FusedPoint {
  double t, east_m, north_m, heading_deg, pos_err, hdg_err_deg, vel_err, std_east, std_north, std_heading_deg;
  bool dead_reckoning;
};

struct FilterScore {
  Rmse pos, vel, hdg;
  double max_pos_err = 0.0;
  double nees_pos_sum = 0.0;  // position NEES over the grid (dimension 2)
  std::size_t nees_n = 0;
  double nees_pos_mean() const { return nees_n ? nees_pos_sum / static_cast<double>(nees_n) : 0.0; }
  std::vector<FusedPoint> track;  // when keep_tracks
  RmseOverTime pos_t, hdg_t;      // errors binned over time (RunOptions::over_time_bin_s)
  EngineCounters engine;
  ReplayCounters replay;
};

struct RunResult {
  std::uint64_t seed = 0;
  double duration_s = 0.0;
  Rmse raw_pos, raw_vel, raw_hdg;
  Rmse gps_floor;  // the GPS error's correlated (Gauss-Markov) part over the emitted fixes: no filter removes it
  FilterScore ukf, ekf, paper;
  RmseOverTime raw_pos_t, raw_hdg_t;  // raw errors binned over time (over_time_bin_s)
  std::vector<RawPoint> raw_gps;          // when keep_tracks
  std::vector<RawHeading> raw_compass;    // when keep_tracks
  std::vector<sim::TruthSample> truth;    // when keep_tracks (IMU rate, decimated to the output rate)
  sim::SimStats sim;
};

/// The log time of a GPS epoch from the UTC of its sentence (seconds of the day; the day wraps),
/// or `fallback` when the sentence carried none.
inline double epoch_time(const std::optional<double>& utc_s, double utc_start_s, double fallback) {
  if (!utc_s) return fallback;
  double t = *utc_s - utc_start_s;
  if (t < -43200.0) t += 86400.0;
  return t;
}

namespace detail {

inline double heading_diff_deg(double a_deg, double b_deg) { return rad2deg(wrap_pi(deg2rad(a_deg - b_deg))); }

template <class Engine> class ScoredReplay {
 public:
  ScoredReplay(const EngineConfig& cfg, const RunOptions& opt, const sim::HullMotion& truth, const LocalTangentPlane& plane,
               FilterScore& score)
      : engine_(cfg), replay_(engine_, opt.rate_hz), opt_(opt), truth_(truth), plane_(plane), score_(score) {
    score_.pos_t = RmseOverTime(opt.over_time_bin_s);
    score_.hdg_t = RmseOverTime(opt.over_time_bin_s);
  }

  template <class OnSample> void feed(double t, std::string_view sentence, OnSample&& on_sample) {
    replay_.feed(t, sentence, [this](const NavState& s) { score(s); }, on_sample);
  }
  void finish() {
    replay_.finish([this](const NavState& s) { score(s); });
    score_.engine = engine_.counters();
    score_.replay = replay_.counters();
  }

 private:
  void score(const NavState& s) {
    const sim::HullState tr = truth_.at(s.t, false);  // position, velocity, heading
    const Eigen::Vector2d en = plane_.to_en(s.lat_deg, s.lon_deg);  // the truth's plane, via lat/lon
    const Eigen::Vector2d e = en - tr.track.pos_en;
    const double pos_err = e.norm();
    const double vel_err = (Eigen::Vector2d(s.ve_mps, s.vn_mps) - tr.track.vel_en).norm();
    const double hdg_err = heading_diff_deg(s.heading_deg, tr.heading_deg());
    score_.pos.add_sq(pos_err * pos_err);
    score_.vel.add_sq(vel_err * vel_err);
    score_.hdg.add_sq(hdg_err * hdg_err);
    score_.max_pos_err = std::max(score_.max_pos_err, pos_err);
    const Eigen::Matrix2d P = s.covariance.topLeftCorner<2, 2>();
    Eigen::LLT<Eigen::Matrix2d> llt(P);
    if (llt.info() == Eigen::Success) {
      score_.nees_pos_sum += e.dot(llt.solve(e));
      ++score_.nees_n;
    }
    score_.pos_t.add_sq(s.t, pos_err * pos_err);
    score_.hdg_t.add_sq(s.t, hdg_err * hdg_err);
    if (opt_.keep_tracks)
      score_.track.push_back({s.t, en.x(), en.y(), s.heading_deg, pos_err, hdg_err, vel_err, s.std_east_m, s.std_north_m,
                              s.std_heading_deg, s.dead_reckoning()});
  }

  Engine engine_;
  Replay<Engine> replay_;
  const RunOptions& opt_;
  const sim::HullMotion& truth_;
  const LocalTangentPlane& plane_;
  FilterScore& score_;
};

}  // namespace detail

/// Simulates `scenario` with `seed` and scores the fused output (UKF, and EKF if asked).
inline RunResult run_scenario(const sim::Scenario& scenario, const RunOptions& opt, std::uint64_t seed) {
  RunResult r;
  r.seed = seed;
  sim::SimConfig sc = opt.sim;
  sc.truth_lat_lon = opt.keep_tracks;
  const sim::Simulator simulator(scenario, sc, seed);
  r.duration_s = simulator.duration();
  const sim::HullMotion& truth = simulator.hull();
  const LocalTangentPlane plane(scenario.datum.lat_deg, scenario.datum.lon_deg, scenario.datum.h_m);

  r.raw_pos_t = RmseOverTime(opt.over_time_bin_s);
  r.raw_hdg_t = RmseOverTime(opt.over_time_bin_s);
  detail::ScoredReplay<UkfEngine> ukf(opt.engine, opt, truth, plane, r.ukf);
  std::optional<detail::ScoredReplay<EkfEngine>> ekf;
  if (opt.run_ekf) ekf.emplace(opt.engine, opt, truth, plane, r.ekf);
  std::optional<detail::ScoredReplay<PaperEngine>> paper;
  if (opt.run_paper) paper.emplace(opt.paper_engine, opt, truth, plane, r.paper);

  // Raw sensor errors, from the samples exactly as decoded (UKF replay's decoder).
  auto on_sample = [&](const SensorSample& s) {
    if (const auto* f = std::get_if<GpsFix>(&s)) {
      if (!f->has_position() || f->origin != Origin::gga) return;  // GGA only: RMC repeats the same fix
      const sim::TruthState tr = truth.trajectory().at(epoch_time(f->utc_s, sc.utc_start_s, f->t - sc.gps.latency_s));
      const Eigen::Vector2d en = plane.to_en(f->lat_deg, f->lon_deg);
      const double e = (en - tr.pos_en).norm();
      r.raw_pos.add_sq(e * e);
      r.raw_pos_t.add_sq(f->t, e * e);
      if (opt.keep_tracks) r.raw_gps.push_back({f->t, en.x(), en.y(), e});
    } else if (const auto* v = std::get_if<GpsVelocity>(&s)) {
      if (!v->course_true_deg) return;
      const sim::TruthState tr = truth.trajectory().at(epoch_time(v->utc_s, sc.utc_start_s, v->t - sc.gps.latency_s));
      const double c = deg2rad(*v->course_true_deg);
      const double e = (Eigen::Vector2d(v->speed_mps * std::sin(c), v->speed_mps * std::cos(c)) - tr.vel_en).norm();
      r.raw_vel.add_sq(e * e);
    } else if (const auto* h = std::get_if<CompassHeading>(&s)) {
      const double true_deg = true_heading_deg(*h, opt.engine.compass.magnetic_variation_deg);
      const double e = detail::heading_diff_deg(true_deg, truth.at(h->t, false).heading_deg());
      r.raw_hdg.add_sq(e * e);
      r.raw_hdg_t.add_sq(h->t, e * e);
      if (opt.keep_tracks) r.raw_compass.push_back({h->t, true_deg, e});
    }
  };

  const auto decimate = static_cast<long>(std::lround(sc.imu.rate_hz / opt.rate_hz));
  long truth_k = 0;
  r.sim = simulator.run(
      [&](const sim::TruthSample& s) {
        if (opt.keep_tracks && decimate > 0 && truth_k++ % decimate == 0) r.truth.push_back(s);
      },
      [&](double t, const char*, std::string_view sentence) {
        ukf.feed(t, sentence, on_sample);
        if (ekf) ekf->feed(t, sentence, [](const SensorSample&) {});
        if (paper) paper->feed(t, sentence, [](const SensorSample&) {});
      });
  ukf.finish();
  if (ekf) ekf->finish();
  if (paper) paper->finish();
  for (const auto& g : r.sim.gps_errors)
    if (g.has_position) r.gps_floor.add_sq(g.markov_en.squaredNorm());
  return r;
}

}  // namespace usv_fusion::eval

#pragma once
// The "at sea" Monte Carlo: per seed, an at-sea world drawn by sim::at_sea_config, run
// through the product's own path (Simulator -> timestamped sentences -> Replay -> FusionEngine,
// eval/scenario_run.hpp), scored against the truth, and checked against the criteria the engine
// must meet:
//   1. fused position RMSE against the floor, the RMS of the GPS error's correlated part (no filter
//      can remove it, it is indistinguishable from the motion). Whether one seed comes out below the
//      floor is partly chance: even the optimal filter for each seed's exact error model exceeds it
//      on some seeds (eval/floor_bound.hpp). So the verdict is on the mean over seeds of fused/floor,
//      against the optimal filter's mean on the same seeds (the information bound), within
//      AtSeaCriteria::bound_margin; the per-seed counts of both are reported beside it;
//   2. the 2-dof position NEES: the verdict on its mean over seeds, in [1, 4] (per seed beside it);
//   3. fused heading RMSE <= 0.75 x the raw compass's, on every seed;
//   4. fused position RMSE <= the raw GPS's, on every seed (no seed worse than GPS alone);
//   5. no resets (gated resets to a measurement, or re-initialisations of any kind), on every seed.
// Results are in seed order whatever the number of threads.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "usv_fusion/eval/floor_bound.hpp"
#include "usv_fusion/eval/metrics.hpp"
#include "usv_fusion/eval/monte_carlo.hpp"
#include "usv_fusion/eval/scenario_run.hpp"
#include "usv_fusion/sim/at_sea.hpp"

namespace usv_fusion::eval {

struct AtSeaCriteria {
  double nees_min = 1.0, nees_max = 4.0;  // mean 2-dof position NEES (ideal 2)
  double heading_ratio_max = 0.75;        // fused heading RMSE / raw compass RMSE
  double bound_margin = 1.10;             // mean fused/floor at most this times the optimal filter's
};

/// One seed's world, raw sensors and fused result.
struct AtSeaSeed {
  std::uint64_t seed = 0;
  // The GPS error's correlated part (2-D RMS over the emitted fixes) and the raw sensors, each
  // against the truth at the time it refers to.
  double floor_m = 0.0, raw_gps_m = 0.0, raw_vel_mps = 0.0, raw_compass_deg = 0.0;
  double bound_m = 0.0;  // the optimal filter's position RMSE on the same errors (eval/floor_bound.hpp)
  // The engine (UKF) on its output grid.
  double pos_m = 0.0, vel_mps = 0.0, hdg_deg = 0.0, nees_pos = 0.0, worst_pos_m = 0.0;
  std::uint64_t outputs = 0;
  std::uint64_t fixes_used = 0, fixes_gated = 0, velocities_used = 0, velocities_gated = 0;
  std::uint64_t compass_used = 0, compass_gated = 0;
  std::uint64_t resets = 0;  // gps/velocity/compass resets + time-base, gap and fault re-initialisations
  std::uint64_t initialisations = 0, filter_faults = 0, rejected_sentences = 0;
  // The world drawn for the seed (what the report prints beside the numbers).
  double roll_amplitude_deg = 0.0, pitch_amplitude_deg = 0.0, trim_deg = 0.0, current_mps = 0.0;
  double gps_markov_sigma_m = 0.0, gps_markov_tau_s = 0.0, gps_latency_s = 0.0, compass_markov_sigma_deg = 0.0;

  double pos_over_raw() const { return pos_m / raw_gps_m; }
  double pos_over_floor() const { return floor_m > 0.0 ? pos_m / floor_m : std::numeric_limits<double>::infinity(); }
  double bound_over_floor() const {
    return floor_m > 0.0 ? bound_m / floor_m : std::numeric_limits<double>::infinity();
  }
  double hdg_over_raw() const { return hdg_deg / raw_compass_deg; }
};

/// Each criterion for one seed (or, in AtSeaStudy::all_seeds, for every seed; in
/// AtSeaStudy::verdicts, the study's verdict).
struct AtSeaChecks {
  bool pos_within_floor = false;     // 1 (per seed: at or below the floor)
  bool nees_in_range = false;        // 2
  bool heading_reduced = false;      // 3
  bool not_worse_than_gps = false;   // 4
  bool no_resets = false;            // 5
  bool all() const { return pos_within_floor && nees_in_range && heading_reduced && not_worse_than_gps && no_resets; }
};

inline AtSeaChecks check(const AtSeaSeed& s, const AtSeaCriteria& c = {}) {
  AtSeaChecks k;
  k.pos_within_floor = s.pos_m <= s.floor_m;  // a zero floor (white GPS error): nothing is below it
  k.nees_in_range = s.nees_pos >= c.nees_min && s.nees_pos <= c.nees_max;
  k.heading_reduced = s.hdg_deg <= c.heading_ratio_max * s.raw_compass_deg;
  k.not_worse_than_gps = s.pos_m <= s.raw_gps_m;
  k.no_resets = s.resets == 0;
  return k;
}

inline std::uint64_t resets_of(const EngineCounters& c) {
  return c.gps_resets + c.velocity_resets + c.compass_resets + c.time_resets + c.gap_reinits + c.fault_reinits;
}

/// Scores one run (RunResult of run_scenario) of the at-sea config `cfg`.
inline AtSeaSeed score_at_sea(const RunResult& r, const sim::SimConfig& cfg) {
  AtSeaSeed s;
  s.seed = r.seed;
  s.floor_m = r.gps_floor.n ? r.gps_floor.value() : 0.0;
  s.bound_m = optimal_position_rmse(r.sim.gps_errors, cfg.gps);
  s.raw_gps_m = r.raw_pos.value();
  s.raw_vel_mps = r.raw_vel.value();
  s.raw_compass_deg = r.raw_hdg.value();
  s.pos_m = r.ukf.pos.value();
  s.vel_mps = r.ukf.vel.value();
  s.hdg_deg = r.ukf.hdg.value();
  s.nees_pos = r.ukf.nees_pos_mean();
  s.worst_pos_m = r.ukf.max_pos_err;
  s.outputs = r.ukf.replay.outputs;
  const EngineCounters& c = r.ukf.engine;
  s.fixes_used = c.gps_used;
  s.fixes_gated = c.gps_gated;
  s.velocities_used = c.velocity_used;
  s.velocities_gated = c.velocity_gated;
  s.compass_used = c.compass_used;
  s.compass_gated = c.compass_gated;
  s.resets = resets_of(c);
  s.initialisations = c.initialisations;
  s.filter_faults = c.filter_faults;
  s.rejected_sentences = r.ukf.replay.rejected;
  s.roll_amplitude_deg = sim::equivalent_amplitude(cfg.hull.roll_waves);
  s.pitch_amplitude_deg = sim::equivalent_amplitude(cfg.hull.pitch_waves);
  s.trim_deg = cfg.hull.trim_deg;
  s.current_mps = 0.5 * (cfg.current.speed_start_mps + cfg.current.speed_end_mps);
  s.gps_markov_sigma_m = cfg.gps.markov_sigma_m;
  s.gps_markov_tau_s = cfg.gps.markov_sigma_m > 0.0 ? cfg.gps.markov_tau_s : 0.0;
  s.gps_latency_s = cfg.gps.latency_s;
  s.compass_markov_sigma_deg = cfg.compass.markov_sigma_deg;
  return s;
}

struct AtSeaOptions {
  EngineConfig engine;          // the engine under test (default: the embedded defaults)
  sim::AtSeaRanges ranges;      // where the world's parameters are drawn from
  std::uint64_t first_seed = 0;
  bool gst = false;             // the receiver also sends GST
  double rate_hz = 10.0;        // fused output grid
};

/// One effect set on one scenario over seeds.
struct AtSeaStudy {
  std::string scenario;
  double duration_s = 0.0;
  sim::AtSeaEffects effects;
  std::vector<AtSeaSeed> seeds;
  double runtime_s = 0.0;

  /// A per-seed quantity over the seeds (mean, std, min, max).
  template <class F> Spread over(F f) const {
    Spread s;
    for (const auto& x : seeds) s.add(f(x));
    return s;
  }
  /// Sum of a per-seed count.
  std::uint64_t total(std::uint64_t AtSeaSeed::*m) const {
    std::uint64_t n = 0;
    for (const auto& x : seeds) n += x.*m;
    return n;
  }
  /// How many seeds pass the criterion `which` (a member of AtSeaChecks).
  int passing(bool AtSeaChecks::*which, const AtSeaCriteria& c = {}) const {
    int n = 0;
    for (const auto& x : seeds) n += check(x, c).*which ? 1 : 0;
    return n;
  }
  /// The study's verdict on each criterion (see the file comment): 1 and 2 on the means over the
  /// seeds, 3 to 5 on every seed. Criterion 1 fails when there is no floor (white GPS error).
  AtSeaChecks verdicts(const AtSeaCriteria& c = {}) const {
    AtSeaChecks k = all_seeds(c);
    if (seeds.empty()) return k;
    const Spread fused = over([](const AtSeaSeed& x) { return x.pos_over_floor(); });
    const Spread bound = over([](const AtSeaSeed& x) { return x.bound_over_floor(); });
    const Spread nees = over([](const AtSeaSeed& x) { return x.nees_pos; });
    k.pos_within_floor = std::isfinite(bound.mean()) && fused.mean() <= c.bound_margin * bound.mean();
    k.nees_in_range = nees.mean() >= c.nees_min && nees.mean() <= c.nees_max;
    return k;
  }
  /// How many seeds the optimal filter keeps at or below the floor (criterion 1's per-seed chance).
  int bound_within_floor() const {
    int n = 0;
    for (const auto& x : seeds) n += x.bound_m <= x.floor_m ? 1 : 0;
    return n;
  }
  /// Each criterion holds on every seed.
  AtSeaChecks all_seeds(const AtSeaCriteria& c = {}) const {
    AtSeaChecks k{true, true, true, true, true};
    for (const auto& x : seeds) {
      const AtSeaChecks s = check(x, c);
      k.pos_within_floor &= s.pos_within_floor;
      k.nees_in_range &= s.nees_in_range;
      k.heading_reduced &= s.heading_reduced;
      k.not_worse_than_gps &= s.not_worse_than_gps;
      k.no_resets &= s.no_resets;
    }
    if (seeds.empty()) k = AtSeaChecks{};
    return k;
  }
};

/// The SimConfig of one at-sea seed (what run_at_sea simulates; also for writing its log).
inline sim::SimConfig at_sea_sim_config(std::uint64_t seed, const sim::AtSeaEffects& fx, const AtSeaOptions& o) {
  sim::SimConfig c = sim::at_sea_config(seed, fx, o.ranges);
  c.gps.emit_gst = o.gst;
  c.truth_lat_lon = false;
  return c;
}

/// Seeds first_seed .. first_seed + seeds - 1 of `scenario` with effects `fx`.
inline AtSeaStudy run_at_sea(const sim::Scenario& scenario, const sim::AtSeaEffects& fx, const AtSeaOptions& o,
                             int seeds, int threads = 1) {
  const auto t0 = std::chrono::steady_clock::now();
  AtSeaStudy st;
  st.scenario = scenario.name;
  st.effects = fx;
  st.seeds = run_indexed(seeds, threads, [&](int i) {
    const std::uint64_t seed = o.first_seed + static_cast<std::uint64_t>(i);
    RunOptions ro;
    ro.engine = o.engine;
    ro.sim = at_sea_sim_config(seed, fx, o);
    ro.rate_hz = o.rate_hz;
    ro.run_ekf = false;
    ro.run_paper = false;
    const RunResult r = run_scenario(scenario, ro, seed);
    return score_at_sea(r, ro.sim);
  });
  st.duration_s = sim::make_trajectory(scenario).duration();
  st.runtime_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return st;
}

/// The ablation's rows: all effects; without waves; without waves, trim and heel; and also with
/// white GPS error.
struct AblationRow {
  const char* label;
  sim::AtSeaEffects effects;
};
inline std::vector<AblationRow> ablation_rows() {
  sim::AtSeaEffects all = sim::AtSeaEffects::standard();
  sim::AtSeaEffects no_waves = all;
  no_waves.waves = false;
  sim::AtSeaEffects level = no_waves;
  level.trim = level.heel = false;
  sim::AtSeaEffects white = level;
  white.gps_correlated = false;
  return {{"all effects", all},
          {"without waves", no_waves},
          {"without waves, trim and heel", level},
          {"without those, white GPS error", white}};
}

}  // namespace usv_fusion::eval

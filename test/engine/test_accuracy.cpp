// Issue 3 accuracy, end to end (Simulator -> sentences -> SampleDecoder -> FusionEngine):
// RMSE against raw sensors on a scenario with turns, robustness to GPS and compass jumps,
// a 30 s GPS outage, and NEES consistency over a Monte Carlo of 50 seeds.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "usv_fusion/eval/monte_carlo.hpp"
#include "usv_fusion/sim/faults.hpp"
#include "usv_fusion/sim/scenarios.hpp"

using namespace usv_fusion;

namespace {

eval::RunOptions ukf_only() {
  eval::RunOptions o;
  o.run_ekf = false;
  return o;
}

/// A short paper-like run with two turns (8 minutes at 6 m/s) for the Monte Carlo.
sim::Scenario short_turning_scenario() {
  sim::Scenario s = sim::scenario2();
  s.name = "short_turns";
  const LocalTangentPlane p(s.datum.lat_deg, s.datum.lon_deg, 0.0);
  s.waypoints = {p.from_en({0, 0}), p.from_en({1000, 0}), p.from_en({1600, -700}), p.from_en({2600, -500})};
  return s;
}

/// Largest distance between two fused tracks of the same seed, over grid times that pass `keep`.
template <class Keep> double max_track_difference(const eval::FilterScore& a, const eval::FilterScore& b, Keep keep) {
  double worst = 0.0;
  const std::size_t n = std::min(a.track.size(), b.track.size());
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_DOUBLE_EQ(a.track[i].t, b.track[i].t);
    if (!keep(a.track[i].t)) continue;
    worst = std::max(worst, std::hypot(a.track[i].east_m - b.track[i].east_m, a.track[i].north_m - b.track[i].north_m));
  }
  return worst;
}

}  // namespace

TEST(Accuracy, FusedBeatsRawOnTheScenarioWithTurns) {
  const sim::Scenario sc = sim::scenario2();
  double raw_pos = 0, fused_pos = 0, raw_hdg = 0, fused_hdg = 0;
  for (std::uint64_t seed = 0; seed < 3; ++seed) {
    const eval::RunResult r = eval::run_scenario(sc, ukf_only(), seed);
    EXPECT_EQ(r.ukf.replay.rejected, 0u) << "the simulator's sentences must all decode";
    EXPECT_EQ(r.ukf.engine.filter_faults, 0u);
    raw_pos += r.raw_pos.value();
    fused_pos += r.ukf.pos.value();
    raw_hdg += r.raw_hdg.value();
    fused_hdg += r.ukf.hdg.value();
  }
  RecordProperty("pos_ratio", std::to_string(fused_pos / raw_pos));
  RecordProperty("hdg_ratio", std::to_string(fused_hdg / raw_hdg));
  std::cout << "[ measured ] position RMSE fused/raw " << fused_pos / raw_pos << ", heading " << fused_hdg / raw_hdg
            << " (scenario 2, 3 seeds)\n";
  EXPECT_LE(fused_pos / raw_pos, 0.45) << "position RMSE fused " << fused_pos / 3 << " m, raw " << raw_pos / 3 << " m";
  EXPECT_LE(fused_hdg / raw_hdg, 0.30) << "heading RMSE fused " << fused_hdg / 3 << " deg, raw " << raw_hdg / 3;
  EXPECT_GT(raw_pos / 3, 3.0);  // the raw GPS is as noisy as configured (2.5 m per axis)
}

TEST(Accuracy, GpsAndCompassJumpsMoveTheFusedPositionLittle) {
  const sim::Scenario sc = sim::scenario2();
  eval::RunOptions clean = ukf_only();
  clean.keep_tracks = true;
  eval::RunOptions jumps = clean;
  jumps.sim.faults = sim::jumps_and_outage_faults(sim::Simulator(sc, clean.sim, 0).duration());
  jumps.sim.faults.gps_outages.clear();  // jumps only: five 60 m GPS jumps, five 45 deg compass jumps
  ASSERT_EQ(jumps.sim.faults.gps_jumps.size(), 5u);
  ASSERT_EQ(jumps.sim.faults.compass_jumps.size(), 5u);
  for (std::uint64_t seed = 0; seed < 3; ++seed) {
    const eval::RunResult a = eval::run_scenario(sc, clean, seed);
    const eval::RunResult b = eval::run_scenario(sc, jumps, seed);
    const double d = max_track_difference(a.ukf, b.ukf, [](double) { return true; });
    EXPECT_LE(d, 3.0) << "seed " << seed;
    std::cout << "[ measured ] seed " << seed << ": jumps moved the fused track by at most " << d << " m\n";
    // A 60 m jump one second after the last fix is beyond what a vessel can do: rejected as
    // implausible, or by the gate.
    EXPECT_GE(b.ukf.engine.gps_gated + b.ukf.engine.gps_implausible,
              a.ukf.engine.gps_gated + a.ukf.engine.gps_implausible + 5)
        << "every GPS jump rejected";
    EXPECT_GE(b.ukf.engine.compass_gated, a.ukf.engine.compass_gated + 5) << "every compass jump gated";
  }
}

TEST(Accuracy, ThirtySecondGpsOutage) {
  const sim::Scenario sc = sim::scenario2();
  eval::RunOptions clean = ukf_only();
  clean.keep_tracks = true;
  for (std::uint64_t seed = 0; seed < 5; ++seed) {
    eval::RunOptions outage = clean;
    const double t0 = 1262.0;  // 10 s before the second turn, so the boat turns blind
    outage.sim.faults.gps_outages.push_back({t0, t0 + 30.0, false});
    const eval::RunResult a = eval::run_scenario(sc, clean, seed);
    const eval::RunResult b = eval::run_scenario(sc, outage, seed);
    double worst = 0.0;
    bool flagged = false;
    for (const auto& p : b.ukf.track)
      if (p.t >= t0 && p.t <= t0 + 31.0) {
        worst = std::max(worst, p.pos_err);
        flagged = flagged || p.dead_reckoning;
      }
    EXPECT_LE(worst, 10.0) << "seed " << seed << ": error during the outage";
    EXPECT_TRUE(flagged) << "dead reckoning is flagged while GPS is missing";
    // Recovered within 5 s of the fix returning: from then on the error is back in the normal band
    // (the outage-free runs stay under 3 m; their RMSE is ~0.7 m) and the track within 2 m of the
    // outage-free run's (it lost 30 fixes of averaging, so it is not identical).
    const double t_back = t0 + 30.0 + 5.0;
    double worst_after = 0.0;
    for (const auto& p : b.ukf.track)
      if (p.t >= t_back && p.t <= t_back + 120.0) worst_after = std::max(worst_after, p.pos_err);
    EXPECT_LE(worst_after, 3.0) << "seed " << seed << ": not recovered 5 s after the fix returned";
    const double after = max_track_difference(a.ukf, b.ukf, [&](double t) { return t >= t_back; });
    EXPECT_LE(after, 2.0) << "seed " << seed << ": still away from the outage-free track";
    std::cout << "[ measured ] seed " << seed << ": outage error max " << worst << " m, from 5 s after max "
              << worst_after << " m, track difference " << after << " m\n";
  }
}

TEST(Accuracy, PositionNeesIsConsistentOverFiftySeeds) {
  eval::RunOptions o = ukf_only();
  const eval::ScenarioSummary m = eval::run_monte_carlo(short_turning_scenario(), o, 50, 2);
  ASSERT_EQ(m.ukf.nees_pos.n(), 50u);
  const double nees = m.ukf.nees_pos.mean();
  RecordProperty("nees_pos", std::to_string(nees));
  std::cout << "[ measured ] position NEES over 50 seeds " << nees << " (position RMSE fused/raw "
            << m.ukf.pos.mean() / m.raw_pos.mean() << ")\n";
  EXPECT_GE(nees, 0.5 * 2) << "overconfident filters have NEES above, underconfident below";
  EXPECT_LE(nees, 2.0 * 2);
  EXPECT_LE(m.ukf.pos.mean() / m.raw_pos.mean(), 0.45);
}

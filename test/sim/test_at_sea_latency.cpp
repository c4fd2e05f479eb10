// Issue 9, "a test that fails without latency compensation": with fixes received 0.3 s after
// their epoch, and the engine told so (gps.latency_s = 0.3: each fix is fused at its measured
// time, engine/measurement_time.hpp and history.hpp), the fused position RMSE is within 5 % of
// the same run with no latency (gps.latency_s = 0); without compensation (gps.latency_s = 0 on
// the late fixes) it is measurably worse (> 5 %).
//
// Through the product's path (sim -> timestamped log -> Replay -> FusionEngine on its embedded
// defaults, latency_s set per run). The world isolates the latency: at-sea sensor noise with the
// GPS error's Gauss-Markov part and a wandering HDOP, but a level hull, no current and no
// slow compass or IMU errors (AtSeaEffects none + gps_correlated + gps_hdop), on scenario 2
// (6 m/s: 0.3 s is 1.8 m along track, two turns). Changing gps.latency_s in the simulator moves
// only the receive times: every noise draw is the same, so the runs differ by the latency alone.
// Several seeds, the RMSE over all of them (one seed's 5 % is noisy).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "usv_fusion/eval/scenario_run.hpp"
#include "usv_fusion/sim/at_sea.hpp"
#include "usv_fusion/sim/scenarios.hpp"

using namespace usv_fusion;

namespace {

sim::SimConfig world(std::uint64_t seed, double latency_s) {
  sim::AtSeaEffects fx = sim::AtSeaEffects::none();
  fx.gps_correlated = fx.gps_hdop = true;
  sim::SimConfig c = sim::at_sea_config(seed, fx);
  c.gps.latency_s = latency_s;
  c.truth_lat_lon = false;
  return c;
}

/// Position mean square over the run's output grid, and the raw GPS's.
struct Score {
  double pos_ss = 0.0, raw_ss = 0.0;
  std::size_t n = 0;
  void add(const eval::RunResult& r) {
    pos_ss += r.ukf.pos.value() * r.ukf.pos.value();
    raw_ss += r.raw_pos.value() * r.raw_pos.value();
    ++n;
  }
  double rmse() const { return std::sqrt(pos_ss / static_cast<double>(n)); }
  double raw() const { return std::sqrt(raw_ss / static_cast<double>(n)); }
};

Score run(double sim_latency_s, double engine_latency_s) {
  const sim::Scenario sc = sim::scenario2();
  Score s;
  for (std::uint64_t seed = 0; seed < 4; ++seed) {
    eval::RunOptions o;
    o.engine = EngineConfig{};
    o.engine.gps.latency_s = engine_latency_s;
    o.sim = world(seed, sim_latency_s);
    o.run_ekf = false;
    const eval::RunResult r = eval::run_scenario(sc, o, seed);
    EXPECT_EQ(r.ukf.engine.filter_faults, 0u);
    EXPECT_EQ(r.ukf.replay.rejected, 0u);
    EXPECT_EQ(r.ukf.engine.gps_resets, 0u);
    s.add(r);
  }
  return s;
}

}  // namespace

TEST(AtSeaLatency, CompensatedLatencyIsWithin5PercentOfNoLatencyAndUncompensatedIsWorse) {
  const Score zero = run(0.0, 0.0);          // no latency, none configured
  const Score compensated = run(0.3, 0.3);   // 0.3 s late, configured
  const Score uncompensated = run(0.3, 0.0);  // 0.3 s late, not configured
  RecordProperty("rmse_zero_latency", std::to_string(zero.rmse()));
  RecordProperty("rmse_compensated", std::to_string(compensated.rmse()));
  RecordProperty("rmse_uncompensated", std::to_string(uncompensated.rmse()));
  // The same errors went in: raw GPS is scored at each fix's epoch, so the latency does not change it.
  EXPECT_NEAR(compensated.raw(), zero.raw(), 1e-3);
  EXPECT_NEAR(uncompensated.raw(), zero.raw(), 1e-3);
  EXPECT_LT(zero.rmse(), zero.raw());
  EXPECT_LE(std::abs(compensated.rmse() / zero.rmse() - 1.0), 0.05)
      << "compensated " << compensated.rmse() << " m, zero latency " << zero.rmse() << " m";
  EXPECT_GT(uncompensated.rmse(), 1.05 * zero.rmse())
      << "uncompensated " << uncompensated.rmse() << " m, zero latency " << zero.rmse() << " m";
  EXPECT_GT(uncompensated.rmse(), 1.05 * compensated.rmse());
}

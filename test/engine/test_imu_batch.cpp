// IMU batching (engine/imu_batch.hpp, imu.batch_s): one predict per batch of IMU intervals must
// give the per-sample result. The batch's input reproduces the heading and velocity increments
// of the per-interval steps exactly and the position to |da| T^2 / 12; through the engine, a
// turning, rolling at-sea run with batching is as accurate and as consistent as without, and
// counts the same samples; the output between batches is the state at the last sample's time.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "engine/engine_test_util.hpp"
#include "usv_fusion/engine.hpp"
#include "usv_fusion/engine/imu_batch.hpp"
#include "usv_fusion/eval/scenario_run.hpp"
#include "usv_fusion/sim/at_sea.hpp"
#include "usv_fusion/sim/scenarios.hpp"

using namespace usv_fusion;

namespace {
using Model = UsvModel<double>;
using Input = Model::Input;
}  // namespace

TEST(ImuBatch, OneStepReproducesThePerIntervalHeadingAndVelocity) {
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    Model::State x;
    x << 10 * n(rng), -5 * n(rng), 3 * n(rng), 2 * n(rng), wrap_pi(3 * n(rng));
    Model::State seq = x;
    ImuBatch<Model> b;
    const int k = 1 + trial % 6;
    const double w0 = 0.5 * n(rng);  // a hard turn: up to ~1 rad/s
    double t = 0.0, max_a = 0.0;
    for (int i = 0; i < k; ++i) {
      const double dt = 0.02 * (1.0 + 0.01 * n(rng));
      const Input u{1.5 * n(rng), 0.5 * n(rng), w0 + 0.05 * n(rng)};
      max_a = std::max(max_a, std::hypot(u.ax, u.ay));
      b.add(t, dt, u);
      seq = Model::f(seq, u, dt);
      t += dt;
    }
    ASSERT_NEAR(b.span(), t, 1e-15);
    const Model::State one = Model::f(x, b.input(), b.span());
    EXPECT_NEAR(wrap_pi(one[Model::THETA] - seq[Model::THETA]), 0.0, 1e-12) << trial;
    EXPECT_NEAR(one[Model::VX], seq[Model::VX], 1e-12) << trial;
    EXPECT_NEAR(one[Model::VY], seq[Model::VY], 1e-12) << trial;
    // Position: both end with the same velocity; on the way the levelled accelerations (here up to
    // max_a, jumping every interval: far rougher than a hull's) differ from the constant one by at
    // most 2 max_a, so the paths part by less than 2 max_a T^2 / 2.
    const double bound = max_a * t * t;
    EXPECT_LT(std::abs(one[Model::PX] - seq[Model::PX]), bound) << trial;
    EXPECT_LT(std::abs(one[Model::PY] - seq[Model::PY]), bound) << trial;
    if (k == 1) {
      EXPECT_NEAR((one - seq).norm(), 0.0, 1e-12) << "one interval is the interval itself";
    }
  }
}

TEST(ImuBatch, ClearedBatchIsNotPendingAndStartsAtTheNextInterval) {
  ImuBatch<Model> b;
  EXPECT_FALSE(b.pending());
  b.add(3.0, 0.02, Input{1, 0, 0});
  b.add(3.02, 0.02, Input{1, 0, 0});
  EXPECT_TRUE(b.pending());
  EXPECT_DOUBLE_EQ(b.start(), 3.0);
  EXPECT_NEAR(b.input().ax, 1.0, 1e-15);
  b.clear();
  EXPECT_FALSE(b.pending());
  b.add(5.0, 0.02, Input{0, 2, 0.1});
  EXPECT_DOUBLE_EQ(b.start(), 5.0);
  EXPECT_NEAR(b.input().yaw_rate, 0.1, 1e-15);
}

TEST(ImuBatch, FullOnlyPastItsSpanAndTheRoundingOfTheTimes) {
  ImuBatch<Model> b;
  EXPECT_FALSE(b.full_before(1e9, 0.1)) << "an empty batch is never full";
  const double t0 = 1234.56;
  b.add(t0, 0.02, Input{1, 0, 0});
  const double t_end = 1234.66;  // 0.1 s after t0 in decimal: 1234.66 - 1234.56 > 0.1 in binary
  ASSERT_GT(t_end - t0, 0.1) << "the case this test is about: a span a few ulp over batch_s";
  EXPECT_FALSE(b.full_before(t_end, 0.1)) << "batch_s to the rounding of t is not over it";
  EXPECT_FALSE(b.full_before(t0 + 0.1 + 0.5 * kBatchSlackS, 0.1));
  EXPECT_TRUE(b.full_before(t0 + 0.1 + 2.0 * kBatchSlackS, 0.1));
  EXPECT_TRUE(b.full_before(1234.68, 0.1)) << "one sample past batch_s is full";
  b.clear();
  EXPECT_FALSE(b.full_before(1234.68, 0.1));
}

namespace {
eval::RunResult at_sea_run(std::uint64_t seed, double batch_s) {
  eval::RunOptions o;
  o.engine = EngineConfig{};
  o.engine.imu.batch_s = batch_s;
  o.sim = sim::at_sea_config(seed, sim::AtSeaEffects::parse("all"));
  o.sim.truth_lat_lon = false;
  o.run_ekf = false;
  return eval::run_scenario(sim::scenario2(), o, seed);
}
}  // namespace

// Every at-sea effect (waves rolling the hull, turns, latency 0.1-0.3 s fused through the history):
// batched and per-sample runs on the same log agree to centimetres and in consistency.
TEST(ImuBatch, AtSeaRunIsAsAccurateAndConsistentAsPerSamplePredicts) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const eval::RunResult per = at_sea_run(seed, 0.0), bat = at_sea_run(seed, 0.1);
    const double dpos = bat.ukf.pos.value() - per.ukf.pos.value();
    const std::string k = std::to_string(seed);
    RecordProperty("pos_rmse_per_sample_" + k, std::to_string(per.ukf.pos.value()));
    RecordProperty("pos_rmse_batched_" + k, std::to_string(bat.ukf.pos.value()));
    RecordProperty("hdg_rmse_per_sample_" + k, std::to_string(per.ukf.hdg.value()));
    RecordProperty("hdg_rmse_batched_" + k, std::to_string(bat.ukf.hdg.value()));
    RecordProperty("nees_per_sample_" + k, std::to_string(per.ukf.nees_pos_mean()));
    RecordProperty("nees_batched_" + k, std::to_string(bat.ukf.nees_pos_mean()));
    EXPECT_LT(std::abs(dpos), 0.02 + 0.01 * per.ukf.pos.value()) << "seed " << seed << ": per-sample "
                                                                  << per.ukf.pos.value() << " m, batched "
                                                                  << bat.ukf.pos.value() << " m";
    EXPECT_NEAR(bat.ukf.hdg.value(), per.ukf.hdg.value(), 0.01 + 0.01 * per.ukf.hdg.value()) << "seed " << seed;
    EXPECT_NEAR(bat.ukf.nees_pos_mean(), per.ukf.nees_pos_mean(), 0.05 * per.ukf.nees_pos_mean()) << "seed " << seed;
    // The same samples, counted the same way.
    EXPECT_EQ(bat.ukf.engine.samples(), per.ukf.engine.samples());
    EXPECT_EQ(bat.ukf.engine.imu_used, per.ukf.engine.imu_used);
    EXPECT_EQ(bat.ukf.engine.filter_faults, 0u);
    EXPECT_EQ(bat.ukf.engine.initialisations, per.ukf.engine.initialisations);
  }
}

// Between flushes the filter lags the last IMU sample; what the engine reports does not.
TEST(ImuBatch, StateBetweenFlushesIsAtTheLastSampleAndMatchesPerSample) {
  usv_fusion::testing::LineScenario sc;
  sc.heading_deg = 60.0;
  EngineConfig per_cfg, bat_cfg;
  per_cfg.imu.batch_s = 0.0;
  bat_cfg.imu.batch_s = 0.1;
  FusionEngine per(per_cfg), bat(bat_cfg);
  const std::vector<SensorSample> samples = sc.samples(0.0, 40.0);
  std::size_t checked = 0, lagging = 0;
  for (const SensorSample& s : samples) {
    per.push(s);
    bat.push(s);
    if (!bat.initialised() || !std::holds_alternative<ImuSample>(s)) continue;
    const NavState a = per.state(), b = bat.state();
    // The batch is really pending (the filter itself still at its start) while the output is not.
    if (std::abs(bat.filter().state()[Model::PX] - per.filter().state()[Model::PX]) > 1e-3) ++lagging;
    ASSERT_DOUBLE_EQ(b.t, a.t);
    EXPECT_NEAR(b.east_m, a.east_m, 0.01);
    EXPECT_NEAR(b.north_m, a.north_m, 0.01);
    EXPECT_NEAR(b.std_east_m, a.std_east_m, 0.01 * a.std_east_m);
    const double t_ahead = std::get<ImuSample>(s).t + 0.05;
    const NavState a1 = per.state_at(t_ahead), b1 = bat.state_at(t_ahead);
    EXPECT_DOUBLE_EQ(b1.t, a1.t);
    EXPECT_NEAR(b1.east_m, a1.east_m, 0.01);
    ++checked;
  }
  EXPECT_GT(checked, 1500u);
  EXPECT_GT(lagging, checked / 2) << "the batched engine's filter should lag between flushes";
  EXPECT_EQ(bat.counters().samples(), per.counters().samples());
  EXPECT_EQ(bat.counters().imu_used, per.counters().imu_used);
}

// A batch holds imu.batch_s of intervals whatever the binary rounding of the log's times: a 50 Hz
// IMU with a compass at every fifth sample's time (the at-sea log's layout) flushes only at the
// compass, once per 0.1 s. Before kBatchSlackS, 40 % of the spans came out a few ulp over 0.1 s, so
// the IMU sample at the compass's time flushed a four-interval batch and the compass a one-interval one.
TEST(ImuBatch, OnlyTheCompassFlushesWhateverTheRoundingOfTheTimes) {
  for (const double t0 : {0.0, 1234.56, 86399.02, 1.7e9}) {
    usv_fusion::testing::LineScenario sc;
    FusionEngine e;
    auto log_time = [t0](int k) {  // as LogReader reads "%.6f"
      char buf[64];
      std::snprintf(buf, sizeof buf, "%.6f", t0 + k * 0.02);
      return std::strtod(buf, nullptr);
    };
    int imu_flushes = 0, imu_pushes = 0;
    for (int k = 0; k <= 50 * 60; ++k) {
      const double t = log_time(k);
      ImuSample imu;
      imu.t = t;
      imu.accel_mps2 = Eigen::Vector3d(0.0, 0.0, 9.81);
      imu.gyro_rps = Eigen::Vector3d::Zero();
      const FusionEngine::State before = e.filter().state();
      const bool was_initialised = e.initialised();
      e.push(imu);
      if (was_initialised && k % 50 != 1) {  // (the sample after a fix settles the fix's replay)
        ++imu_pushes;
        if (e.filter().state() != before) ++imu_flushes;
      }
      if (k % 5 == 0) e.push(usv_fusion::testing::true_heading(t, sc.heading_deg));
      if (k % 50 == 0) {
        GpsFix f = sc.fix(t, k * 0.02);
        f.t = t;
        e.push(f);
      }
    }
    EXPECT_GT(imu_pushes, 2500) << t0;
    EXPECT_EQ(imu_flushes, 0) << "t0 " << t0 << ": IMU samples that ended a batch before the compass did";
  }
}

// The at-sea evaluation (eval/at_sea.hpp, eval/scenario_run.hpp) measures the at-sea criteria:
// the floor is the RMS of the GPS error's correlated part over the fixes actually sent; raw
// fixes are scored at their epoch (not their late receive time); headings against the hull, not
// the course; the five criteria decide as written; results do not depend on the thread count;
// at_sea_study runs, and the log it writes replays through fuse_log.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>
#include <unistd.h>

#include "usv_fusion/eval/at_sea.hpp"

using namespace usv_fusion;
namespace fs = std::filesystem;

namespace {

sim::Scenario short_scenario() {  // ~400 s, one turn
  sim::Scenario s = sim::scenario2();
  s.name = "short";
  s.waypoints = {{50.7720, -1.2950}, {50.7700, -1.2750}, {50.7650, -1.2650}};
  s.waypoint_names = {"a", "b", "c"};
  s.datum = {s.waypoints.front().lat_deg, s.waypoints.front().lon_deg, 0.0};
  return s;
}

eval::RunOptions ukf_only(const sim::SimConfig& c) {
  eval::RunOptions o;
  o.sim = c;
  o.run_ekf = false;
  return o;
}

std::string run(const std::string& cmd, int& status) {
  std::string out;
  if (FILE* p = ::popen(cmd.c_str(), "r")) {
    char buf[4096];
    std::size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
    status = ::pclose(p);
  } else {
    status = -1;
  }
  return out;
}

}  // namespace

TEST(AtSeaEval, FloorIsTheRmsOfTheCorrelatedPartOverTheFixesSent) {
  const sim::Scenario sc = short_scenario();
  sim::SimConfig c = sim::at_sea_config(3, sim::AtSeaEffects::standard());
  c.faults.gps_outages = {{100.0, 130.0, false}, {200.0, 210.0, true}};  // silent, then no-fix
  const eval::RunResult r = eval::run_scenario(sc, ukf_only(c), 3);
  double ss = 0.0;
  std::size_t n = 0;
  for (const auto& g : r.sim.gps_errors)
    if (g.has_position) { ss += g.markov_en.squaredNorm(); ++n; }
  EXPECT_EQ(r.sim.gps_errors.size(), r.sim.gga);     // silent epochs are not in it
  EXPECT_EQ(n, r.sim.gga - r.sim.gps_epochs_no_fix);  // nor are no-fix epochs in the floor
  EXPECT_EQ(r.gps_floor.n, n);
  EXPECT_DOUBLE_EQ(r.gps_floor.value(), std::sqrt(ss / static_cast<double>(n)));
  EXPECT_EQ(r.raw_pos.n, n);
  // White GPS error: no floor.
  const eval::RunResult w = eval::run_scenario(sc, ukf_only(sim::at_sea_config(3, sim::AtSeaEffects::none())), 3);
  EXPECT_EQ(w.gps_floor.value(), 0.0);
}

TEST(AtSeaEval, RawFixesAreScoredAtTheirEpochNotTheirReceiveTime) {
  const sim::Scenario sc = short_scenario();  // 6 m/s: 0.3 s late is 1.8 m along track
  sim::SimConfig c = sim::at_sea_config(4, sim::AtSeaEffects::standard());
  c.gps.latency_s = 0.3;
  const eval::RunResult r = eval::run_scenario(sc, ukf_only(c), 4);
  double ss = 0.0;
  for (const auto& g : r.sim.gps_errors) ss += (g.markov_en + g.white_en).squaredNorm();
  const double injected = std::sqrt(ss / static_cast<double>(r.sim.gps_errors.size()));
  EXPECT_NEAR(r.raw_pos.value(), injected, 0.005);  // the sentence's 1e-5 minute rounding only
  // Velocity: the noise the simulator adds (0.1 m/s per axis), not the motion over 0.3 s.
  EXPECT_NEAR(r.raw_vel.value(), 0.1 * std::sqrt(2.0), 0.02);
}

TEST(AtSeaEval, HeadingIsScoredAgainstTheHullNotTheCourse) {
  const sim::Scenario sc = short_scenario();
  sim::SimConfig c;
  c.current = {0.6, 0.6, 10.0, 10.0};  // roughly across the first leg: ~5 deg of crab
  c.compass.sigma_deg = 0.01;
  const eval::RunResult r = eval::run_scenario(sc, ukf_only(c), 1);
  EXPECT_LT(r.raw_hdg.value(), 0.1);  // the HDG's 0.1 deg resolution; against the course it would be ~5 deg
}

TEST(AtSeaEval, TheFiveCriteriaDecideAsWritten) {
  eval::AtSeaSeed s;
  s.floor_m = 1.6;
  s.raw_gps_m = 2.0;
  s.raw_compass_deg = 1.4;
  s.pos_m = 1.5;
  s.nees_pos = 2.0;
  s.hdg_deg = 0.9;
  s.resets = 0;
  EXPECT_TRUE(eval::check(s).all());
  auto with = [&](auto f) { eval::AtSeaSeed x = s; f(x); return eval::check(x); };
  EXPECT_FALSE(with([](auto& x) { x.pos_m = 1.61; }).pos_within_floor);
  EXPECT_TRUE(with([](auto& x) { x.pos_m = 1.61; }).not_worse_than_gps);
  EXPECT_FALSE(with([](auto& x) { x.pos_m = 2.01; x.floor_m = 2.5; }).not_worse_than_gps);
  EXPECT_FALSE(with([](auto& x) { x.nees_pos = 0.99; }).nees_in_range);
  EXPECT_FALSE(with([](auto& x) { x.nees_pos = 4.01; }).nees_in_range);
  EXPECT_TRUE(with([](auto& x) { x.nees_pos = 4.0; }).nees_in_range);
  EXPECT_FALSE(with([](auto& x) { x.hdg_deg = 0.75 * 1.4 + 1e-9; }).heading_reduced);
  EXPECT_TRUE(with([](auto& x) { x.hdg_deg = 0.75 * 1.4; }).heading_reduced);
  EXPECT_FALSE(with([](auto& x) { x.resets = 1; }).no_resets);
  EXPECT_FALSE(with([](auto& x) { x.floor_m = 0.0; }).pos_within_floor);  // white GPS: nothing is below a zero floor
  // Resets count every kind.
  EngineCounters k;
  k.gps_resets = 1; k.velocity_resets = 2; k.compass_resets = 3; k.time_resets = 4; k.gap_reinits = 5; k.fault_reinits = 6;
  k.initialisations = 9; k.gps_gated = 100;
  EXPECT_EQ(eval::resets_of(k), 21u);
}

// The study's verdicts: criteria 1 and 2 on the means over the seeds (criterion 1 against the
// optimal filter's mean), 3 to 5 on every seed.
TEST(AtSeaEval, VerdictsJudgeTheMeansAgainstTheBound) {
  eval::AtSeaSeed a;
  a.floor_m = 1.6, a.raw_gps_m = 2.4, a.raw_compass_deg = 1.4, a.hdg_deg = 0.7, a.nees_pos = 2.0;
  eval::AtSeaStudy st;
  for (double fused : {1.40, 1.50, 1.70}) {  // one seed above its floor
    a.pos_m = fused;
    a.bound_m = 1.40;
    st.seeds.push_back(a);
  }
  EXPECT_FALSE(st.all_seeds().pos_within_floor);
  EXPECT_TRUE(st.verdicts().pos_within_floor);  // mean fused/floor 0.9375 <= 1.10 x 0.875
  for (auto& x : st.seeds) x.bound_m = 1.2;     // a bound the fused track is more than 10 % above
  EXPECT_FALSE(st.verdicts().pos_within_floor);
  st.seeds[0].nees_pos = 0.9;  // one conservative seed: the mean decides
  EXPECT_FALSE(st.all_seeds().nees_in_range);
  EXPECT_TRUE(st.verdicts().nees_in_range);
  st.seeds[1].resets = 1;  // every seed
  EXPECT_FALSE(st.verdicts().no_resets);
  for (auto& x : st.seeds) x.floor_m = 0.0;  // white GPS error: no floor, no verdict on it
  EXPECT_FALSE(st.verdicts().pos_within_floor);
}

// The optimal filter's scalar recursion against the same two-state Kalman filter written with
// matrices, on random errors: equal to rounding.
TEST(AtSeaEval, OptimalFilterIsTheTwoStateKalmanFilter) {
  sim::GpsParams p;
  p.markov_sigma_m = 1.3, p.markov_tau_s = 90.0, p.sigma_per_axis_m = 1.0, p.sigma_velocity_mps = 0.1;
  std::mt19937 rng(7);
  std::normal_distribution<double> n01(0.0, 1.0);
  std::vector<sim::GpsErrorSample> epochs;
  Eigen::Vector2d g(1.3 * n01(rng), 1.3 * n01(rng));
  for (int k = 0; k < 1500; ++k) {
    const double phi = std::exp(-1.0 / 90.0);
    if (k) g = phi * g + 1.3 * std::sqrt(1 - phi * phi) * Eigen::Vector2d(n01(rng), n01(rng));
    sim::GpsErrorSample e;
    e.t_fix = k;
    e.hdop = 1.0 + 0.1 * (k % 4);
    e.markov_en = g;
    e.white_en = e.hdop * Eigen::Vector2d(n01(rng), n01(rng));
    e.vel_white_en = 0.1 * Eigen::Vector2d(n01(rng), n01(rng));
    e.has_position = k % 97 != 50;  // a few no-fix epochs
    epochs.push_back(e);
  }
  double sum = 0;
  std::size_t n = 0;
  for (int axis = 0; axis < 2; ++axis) {
    Eigen::Vector2d x = Eigen::Vector2d::Zero();  // [e, g_hat]
    Eigen::Matrix2d P;
    double t_last = 0, v = 0;
    bool first = true;
    const Eigen::RowVector2d H(1, 1);
    for (const auto& e : epochs) {
      if (!e.has_position) continue;
      const double sw = e.hdop;
      if (first) {
        x << e.markov_en[axis] + e.white_en[axis], 0;
        P << sw * sw + 1.69, -1.69, -1.69, 1.69;
        first = false;
      } else {
        const double dt = e.t_fix - t_last, phi = std::exp(-dt / 90.0);
        x[0] += v * dt;
        Eigen::Matrix2d F;
        F << 1, 0, 0, phi;
        x = F * x;
        Eigen::Matrix2d Q = Eigen::Matrix2d::Zero();
        Q(0, 0) = 0.01 * dt * dt;
        Q(1, 1) = 1.69 * (1 - phi * phi);
        P = F * P * F.transpose() + Q;
        const double innov = e.markov_en[axis] + e.white_en[axis] - H * x;
        const double s = (H * P * H.transpose())(0, 0) + sw * sw;
        const Eigen::Vector2d K = P * H.transpose() / s;
        x += K * innov;
        P -= K * H * P;
      }
      t_last = e.t_fix;
      v = e.vel_white_en[axis];
      sum += x[0] * x[0];
      if (axis == 0) ++n;
    }
  }
  const double expected = std::sqrt(sum / static_cast<double>(n));
  EXPECT_NEAR(eval::optimal_position_rmse(epochs, p), expected, 1e-9 * expected);
  EXPECT_GT(expected, 0.3);  // it does not remove the correlated part
}

TEST(AtSeaEval, StudyIsDeterministicAndIndependentOfTheThreadCount) {
  const sim::Scenario sc = short_scenario();
  eval::AtSeaOptions o;
  o.first_seed = 10;
  const eval::AtSeaStudy a = eval::run_at_sea(sc, sim::AtSeaEffects::standard(), o, 3, 1);
  const eval::AtSeaStudy b = eval::run_at_sea(sc, sim::AtSeaEffects::standard(), o, 3, 2);
  ASSERT_EQ(a.seeds.size(), 3u);
  ASSERT_EQ(b.seeds.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    const auto &x = a.seeds[i], &y = b.seeds[i];
    EXPECT_EQ(x.seed, 10 + i);
    EXPECT_EQ(y.seed, 10 + i);
    EXPECT_EQ(x.pos_m, y.pos_m);
    EXPECT_EQ(x.nees_pos, y.nees_pos);
    EXPECT_EQ(x.floor_m, y.floor_m);
    EXPECT_EQ(x.hdg_deg, y.hdg_deg);
    EXPECT_EQ(x.fixes_gated, y.fixes_gated);
    EXPECT_GT(x.floor_m, 0.0);
    EXPECT_GT(x.outputs, 3000u);  // ~400 s at 10 Hz
    EXPECT_EQ(x.rejected_sentences, 0u);
    EXPECT_EQ(x.filter_faults, 0u);
    EXPECT_GE(x.roll_amplitude_deg, 3.0);
    EXPECT_LE(x.roll_amplitude_deg, 6.0);
  }
  // The aggregates agree with the per-seed checks.
  int pass = 0;
  for (const auto& x : a.seeds) pass += eval::check(x).heading_reduced;
  EXPECT_EQ(a.passing(&eval::AtSeaChecks::heading_reduced), pass);
  EXPECT_EQ(a.all_seeds().heading_reduced, pass == 3);
  EXPECT_EQ(a.total(&eval::AtSeaSeed::fixes_gated), a.seeds[0].fixes_gated + a.seeds[1].fixes_gated + a.seeds[2].fixes_gated);
  // The ablation rows are the issue's.
  const auto rows = eval::ablation_rows();
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[0].effects, sim::AtSeaEffects::standard());
  EXPECT_FALSE(rows[1].effects.waves);
  EXPECT_TRUE(rows[1].effects.trim);
  EXPECT_FALSE(rows[2].effects.trim || rows[2].effects.heel || rows[2].effects.waves);
  EXPECT_TRUE(rows[2].effects.gps_correlated);
  EXPECT_FALSE(rows[3].effects.gps_correlated);
  EXPECT_TRUE(rows[3].effects.current && rows[3].effects.gps_latency && rows[3].effects.compass_disturbance);
}

TEST(AtSeaEval, AtSeaStudyRunsAndItsLogReplaysThroughFuseLog) {
  const fs::path bin = fs::path(USV_FUSION_BINARY_DIR) / "examples";
  const fs::path study = bin / "at_sea_study", fuse = bin / "fuse_log";
  if (!fs::exists(study) || !fs::exists(fuse)) GTEST_SKIP() << "at_sea_study / fuse_log not built in " << bin.string();
  int status = 0;
  const std::string out = run(study.string() + " --seeds 2 --scenario 1 --effects all,-waves --threads 2 2>/dev/null", status);
  ASSERT_EQ(status, 0) << out;
  EXPECT_NE(out.find("## scenario1"), std::string::npos) << out;
  EXPECT_NE(out.find("1. mean fused position RMSE / floor <= 1.10 x the optimal filter's"), std::string::npos) << out;
  EXPECT_NE(out.find("| 1 |"), std::string::npos) << out;  // seed 1's row
  EXPECT_TRUE(out.find("ALL CRITERIA PASS") != std::string::npos || out.find("CRITERIA NOT MET") != std::string::npos);

  const fs::path dir = fs::temp_directory_path() / ("at_sea_eval_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path log = dir / "survey_seed4.log", csv = dir / "fused.csv";
  run(study.string() + " --scenario survey --effects every --write-log " + log.string() + " --log-seed 4 2>/dev/null", status);
  ASSERT_EQ(status, 0);
  std::ifstream in(log);
  std::size_t lines = 0, comments = 0;
  for (std::string l; std::getline(in, l); ++lines) comments += !l.empty() && l[0] == '#';
  EXPECT_GE(comments, 3u);
  EXPECT_GT(lines, 1804u * 62u);  // 30 min of 50 Hz VNYMR, 10 Hz HDG and 1 Hz GGA + RMC
  run(fuse.string() + " --input " + log.string() + " --output " + csv.string() + " 2>/dev/null", status);
  ASSERT_EQ(status, 0);
  std::ifstream c(csv);
  std::size_t rows = 0;
  for (std::string l; std::getline(c, l);) ++rows;
  EXPECT_GT(rows, 17000u);  // 10 Hz over ~1800 s
  fs::remove_all(dir);

  run(study.string() + " --effects waves,bogus 2>/dev/null", status);
  EXPECT_NE(status, 0);
}

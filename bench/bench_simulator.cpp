// Time to simulate one whole scenario run (truth + every sentence through a callback sink),
// and to write one VNYMR sentence. The Monte Carlo (100 seeds x 2 scenarios) budget rests on these.
// Paper conditions (GPS and compass faults) and at sea (every effect, sim/at_sea.hpp); and the
// hull's state at one instant, which the IMU, compass, GPS and the scoring each evaluate.
#include <benchmark/benchmark.h>

#include "usv_fusion/sim/at_sea.hpp"
#include "usv_fusion/sim/simulator.hpp"

using namespace usv_fusion::sim;

static void run_scenario(benchmark::State& state, const Scenario& sc, bool truth_lat_lon) {
  SimConfig cfg;
  cfg.truth_lat_lon = truth_lat_lon;
  cfg.faults = jumps_and_outage_faults(make_trajectory(sc).duration());
  std::uint64_t seed = 0;
  std::size_t bytes = 0, records = 0;
  for (auto _ : state) {
    Simulator sim(sc, cfg, seed++);
    sim.run([](const TruthSample& s) { benchmark::DoNotOptimize(s.east_m); },
            [&](double, const char*, std::string_view s) { bytes += s.size(); ++records; });
  }
  state.counters["records_per_s"] = benchmark::Counter(static_cast<double>(records), benchmark::Counter::kIsRate);
  state.SetBytesProcessed(static_cast<std::int64_t>(bytes));
}

static void BM_Scenario1(benchmark::State& s) { run_scenario(s, scenario1(), s.range(0) != 0); }
static void BM_Scenario2(benchmark::State& s) { run_scenario(s, scenario2(), s.range(0) != 0); }
BENCHMARK(BM_Scenario1)->Arg(1)->Arg(0)->ArgName("truth_lat_lon")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Scenario2)->Arg(1)->Arg(0)->ArgName("truth_lat_lon")->Unit(benchmark::kMillisecond);

static void run_at_sea(benchmark::State& state, const Scenario& sc, const AtSeaEffects& fx) {
  std::uint64_t seed = 0;
  std::size_t records = 0;
  for (auto _ : state) {
    SimConfig cfg = at_sea_config(seed, fx);
    cfg.truth_lat_lon = false;
    Simulator sim(sc, cfg, seed++);
    sim.run([](const TruthSample& s) { benchmark::DoNotOptimize(s.east_m); },
            [&](double, const char*, std::string_view s) { benchmark::DoNotOptimize(s.size()); ++records; });
  }
  state.counters["records_per_s"] = benchmark::Counter(static_cast<double>(records), benchmark::Counter::kIsRate);
}
static void BM_AtSeaScenario1(benchmark::State& s) { run_at_sea(s, scenario1(), AtSeaEffects::every()); }
static void BM_AtSeaScenario2(benchmark::State& s) { run_at_sea(s, scenario2(), AtSeaEffects::every()); }
static void BM_AtSeaSurvey(benchmark::State& s) { run_at_sea(s, survey(), AtSeaEffects::every()); }
BENCHMARK(BM_AtSeaScenario1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_AtSeaScenario2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_AtSeaSurvey)->Unit(benchmark::kMillisecond);

static void BM_HullStateAtSea(benchmark::State& state) {
  const Scenario sc = survey();
  const SimConfig cfg = at_sea_config(1, AtSeaEffects::every());
  const HullMotion hull(make_trajectory(sc), cfg.hull, cfg.current, sc.motion.cruise_speed_mps);
  double t = 0.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(hull.at(t).specific_force_frd(cfg.imu.lever_arm_frd, 9.81));
    t += 0.02;
    if (t > hull.duration()) t = 0.0;
  }
}
BENCHMARK(BM_HullStateAtSea);

static void BM_WriteVnymr(benchmark::State& state) {
  usv_fusion::nmea::SentenceWriter w;
  usv_fusion::nmea::VnymrData d;
  d.yaw_deg = -163.711; d.pitch_deg = 0.12; d.roll_deg = -2.5;
  d.mag_gauss[0] = -0.1866; d.mag_gauss[1] = 0.0567; d.mag_gauss[2] = 0.4452;
  d.accel_mps2[0] = 0.25; d.accel_mps2[1] = -0.314; d.accel_mps2[2] = -9.81;
  d.gyro_rps[0] = 1e-4; d.gyro_rps[1] = -2.5e-5; d.gyro_rps[2] = -0.05236;
  for (auto _ : state) {
    d.yaw_deg += 1e-3;
    benchmark::DoNotOptimize(usv_fusion::nmea::write_vnymr(w, d).size());
  }
}
BENCHMARK(BM_WriteVnymr);

BENCHMARK_MAIN();

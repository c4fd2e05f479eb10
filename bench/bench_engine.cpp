// Google Benchmark: the product's filter (UKF on the 10-state UsvGpsErrorModel: marginalised
// predict, argument ukf covariance_interval) and the 8-state bias model's predict, GPS and compass updates; FusionEngine per sample on a realistic stream; the whole replay path per
// sentence (decode + engine). Run: bench_engine --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cmath>
#include <string>
#include <type_traits>
#include <vector>

#include "usv_fusion/engine.hpp"
#include "usv_fusion/filter/ukf.hpp"
#include "usv_fusion/models/measurements.hpp"
#include "usv_fusion/models/usv_bias_model.hpp"
#include "usv_fusion/models/usv_gps_error_model.hpp"
#include "usv_fusion/replay/replay.hpp"
#include "usv_fusion/sim/scenarios.hpp"
#include "usv_fusion/sim/simulator.hpp"

namespace {
using namespace usv_fusion;
using Model = UsvBiasModel<double>;
using Filter = Ukf<Model>;

Filter make_filter() {
  Filter f;
  Model::State x;
  x << 120, -45, 1.5, -0.7, 3.1, 0.01, -0.02, 1e-4;
  Model::StateCov P = Model::StateCov::Identity() * 1e-4;
  P.diagonal().head<5>() << 2, 3, 0.04, 0.05, 0.002;
  P(0, 2) = P(2, 0) = 0.05;
  f.reset(x, P);
  return f;
}

void BM_BiasUkfPredict(benchmark::State& st) {
  Filter f = make_filter();
  const auto Q = Model::process_noise(0.02, 2e-4, 2e-6, 1e-7, 1e-10);
  const Model::Input u{0.1, 0.05, 0.02};
  for (auto _ : st) {
    benchmark::DoNotOptimize(f.predict(0.02, u, Q));
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_BiasUkfPredict);

// UkfParams::covariance_interval where the filter has it (this file also builds against the filter before it).
template <class P, class = void> struct has_interval : std::false_type {};
template <class P> struct has_interval<P, std::void_t<decltype(P::covariance_interval)>> : std::true_type {};
template <class P> P params_with_interval(int n) {
  P p;
  if constexpr (has_interval<P>::value) p.covariance_interval = n;
  return p;
}

/// The product's predict: one 50 Hz IMU step of the 10-state model (sigma points over its 8 head states).
void BM_GpsErrorUkfPredict(benchmark::State& st) {
  using Gm = UsvGpsErrorModel<double>;
  Ukf<Gm> f(params_with_interval<UkfParams<double>>(static_cast<int>(st.range(0))));
  Gm::State x = Gm::State::Zero();
  x.head<8>() << 120, -45, 1.5, -0.7, 3.1, 0.01, -0.02, 1e-4;
  x.tail<2>() << 0.7, -0.4;
  Gm::StateCov P = Gm::StateCov::Identity() * 1e-4;
  P.diagonal().head<5>() << 2, 3, 0.04, 0.05, 0.002;
  P(0, 2) = P(2, 0) = 0.05;
  P(8, 8) = P(9, 9) = 1.5;
  P(0, 8) = P(8, 0) = -0.9;
  f.reset(x, P);
  NoiseDensities<double> q{2e-4, 2e-6, 1e-7, 1e-10, 1.25, 120.0};
  const auto Q = Gm::process_noise(0.02, q);
  Gm::Input u{0.1, 0.05, 0.02};
  u.gps_error_decay = std::exp(-0.02 / 120.0);
  for (auto _ : st) {
    benchmark::DoNotOptimize(f.predict(0.02, u, Q));
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_GpsErrorUkfPredict)->Arg(1)->Arg(5);

// Each iteration restores the prior (a copy of the filter, included in the time: an upper bound).
template <class Meas> void BM_BiasUkfUpdate(benchmark::State& st) {
  Filter f = make_filter();
  const Filter prior = f;
  typename Meas::Vector z = Meas::h(f.state());
  z[0] += 0.3;
  const typename Meas::Cov R = Meas::Cov::Identity() * 0.5;
  for (auto _ : st) {
    f = prior;
    benchmark::DoNotOptimize(f.template update<Meas>(z, R));
    benchmark::ClobberMemory();
  }
}
BENCHMARK_TEMPLATE(BM_BiasUkfUpdate, GpsPosition<double, Model>)->Name("BM_BiasUkfGpsUpdate");
BENCHMARK_TEMPLATE(BM_BiasUkfUpdate, CompassYaw<double, Model>)->Name("BM_BiasUkfCompassUpdate");
BENCHMARK_TEMPLATE(BM_BiasUkfUpdate, GpsVelocityEnu<double, Model>)->Name("BM_BiasUkfVelocityUpdate");

/// Two simulated minutes of scenario 2 (IMU 50 Hz, compass 10 Hz, GGA + RMC 1 Hz) as decoded samples.
struct Stream {
  std::vector<SensorSample> samples;
  std::vector<std::pair<double, std::string>> sentences;
  Stream() {
    sim::SimConfig cfg;
    cfg.truth_lat_lon = false;
    nmea::SampleDecoder dec;
    sim::Simulator(sim::scenario2(), cfg, 1).run([](const sim::TruthSample&) {}, [&](double t, const char*, std::string_view s) {
      if (t > 120.0) return;
      sentences.emplace_back(t, std::string(s));
      const auto r = dec.decode(s, t);
      for (int i = 0; i < r.count; ++i) samples.push_back(r.samples[static_cast<std::size_t>(i)]);
    });
  }
};
const Stream& stream() {
  static const Stream s;
  return s;
}

void BM_EnginePerSample(benchmark::State& st) {
  const auto& s = stream().samples;
  std::size_t n = 0;
  for (auto _ : st) {
    st.PauseTiming();
    FusionEngine e;
    st.ResumeTiming();
    for (const auto& x : s) e.push(x);
    benchmark::DoNotOptimize(e.state());
    n += s.size();
  }
  st.SetItemsProcessed(static_cast<std::int64_t>(n));
}
BENCHMARK(BM_EnginePerSample)->Unit(benchmark::kMillisecond);

void BM_ReplayPerSentence(benchmark::State& st) {
  const auto& s = stream().sentences;
  std::size_t n = 0;
  for (auto _ : st) {
    st.PauseTiming();
    FusionEngine e;
    Replay<FusionEngine> r(e, 10.0);
    st.ResumeTiming();
    double sink = 0.0;
    for (const auto& [t, line] : s) r.feed(t, line, [&](const NavState& ns) { sink += ns.east_m; });
    benchmark::DoNotOptimize(sink);
    n += s.size();
  }
  st.SetItemsProcessed(static_cast<std::int64_t>(n));
}
BENCHMARK(BM_ReplayPerSentence)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();

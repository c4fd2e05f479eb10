// Google Benchmark: Ukf predict, GPS position update, compass update and the combined
// eq. 5 update (double and float), plus the sigma-point update path and the EKF.
// Run: bench_ukf --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include "usv_fusion/filter/ekf.hpp"
#include "usv_fusion/filter/ukf.hpp"
#include "usv_fusion/models/measurements.hpp"
#include "usv_fusion/models/usv_model.hpp"

namespace {
using namespace usv_fusion;

template <class Filter> void init(Filter& f) {
  using S = typename Filter::Scalar;
  using Model = UsvModel<S>;
  typename Model::State x;
  x << S(120), S(-45), S(1.5), S(-0.7), S(3.1);
  typename Model::StateCov P = Model::StateCov::Identity();
  P.diagonal() << S(2), S(3), S(0.04), S(0.05), S(0.002);
  P(0, 2) = P(2, 0) = S(0.05);
  f.reset(x, P);
}

template <class Filter> void BM_Predict(benchmark::State& st) {
  using S = typename Filter::Scalar;
  using Model = UsvModel<S>;
  Filter f;
  init(f);
  const S dt = S(0.02);
  const auto Q = Model::process_noise(dt, S(0.05), S(1e-4));
  typename Model::Input u{S(0.1), S(0.05), S(0.2)};
  for (auto _ : st) {
    benchmark::DoNotOptimize(f.predict(dt, u, Q));
    benchmark::ClobberMemory();
  }
}

// Each iteration restores the same prior (a copy of the filter object, ~0.5 kB, included in
// the time: an upper bound; PauseTiming would cost more than the update itself) and updates.
template <class Filter, class Meas, bool kSigma = false> void BM_Update(benchmark::State& st) {
  using S = typename Filter::Scalar;
  Filter f;
  init(f);
  const Filter prior = f;
  typename Meas::Vector z = Meas::h(f.state());
  z[0] += S(0.5);
  const typename Meas::Cov R = Meas::Cov::Identity() * S(0.5);
  for (auto _ : st) {
    f = prior;
    if constexpr (kSigma) {
      benchmark::DoNotOptimize(f.template update_sigma<Meas>(z, R));
    } else {
      benchmark::DoNotOptimize(f.template update<Meas>(z, R));
    }
    benchmark::ClobberMemory();
  }
}

using UkfD = Ukf<UsvModel<double>>;
using UkfF = Ukf<UsvModel<float>>;
using EkfD = Ekf<UsvModel<double>>;
}  // namespace

// the prior copy alone, to subtract from the update figures
template <class Filter> void BM_CopyPrior(benchmark::State& st) {
  Filter f;
  init(f);
  const Filter prior = f;
  for (auto _ : st) {
    f = prior;
    benchmark::DoNotOptimize(f);
    benchmark::ClobberMemory();
  }
}

BENCHMARK(BM_CopyPrior<UkfD>)->Name("ukf_double/copy_prior_only");
BENCHMARK(BM_Predict<UkfD>)->Name("ukf_double/predict");
BENCHMARK(BM_Update<UkfD, GpsPosition<double>>)->Name("ukf_double/update_gps_position");
BENCHMARK(BM_Update<UkfD, CompassYaw<double>>)->Name("ukf_double/update_compass");
BENCHMARK(BM_Update<UkfD, GpsPositionYaw<double>>)->Name("ukf_double/update_gps_position_yaw");
BENCHMARK(BM_Update<UkfD, GpsPosition<double>, true>)->Name("ukf_double/update_gps_position_sigma_path");
BENCHMARK(BM_Update<UkfD, CompassYaw<double>, true>)->Name("ukf_double/update_compass_sigma_path");
BENCHMARK(BM_Predict<UkfF>)->Name("ukf_float/predict");
BENCHMARK(BM_Update<UkfF, GpsPosition<float>>)->Name("ukf_float/update_gps_position");
BENCHMARK(BM_Update<UkfF, CompassYaw<float>>)->Name("ukf_float/update_compass");
BENCHMARK(BM_Update<UkfF, GpsPositionYaw<float>>)->Name("ukf_float/update_gps_position_yaw");
BENCHMARK(BM_Predict<EkfD>)->Name("ekf_double/predict");
BENCHMARK(BM_Update<EkfD, GpsPosition<double>>)->Name("ekf_double/update_gps_position");
BENCHMARK(BM_Update<EkfD, CompassYaw<double>>)->Name("ekf_double/update_compass");

BENCHMARK_MAIN();

// Our paper UKF (Ukf<UsvModel<double>>, eqs. 6-24) on the peer benchmarks' step file
// (bench/peers/make_stream.cpp ukf_steps.csv), the same model, noise and steps as
// bench/peers/filterpy_ukf.py runs through FilterPy 2.0.0. USV_PEER_DATA names the directory.
// Items = steps (predicts + updates). The final state is a counter (x_px ... x_th), so
// scripts/bench_all.sh can check that both filters ended in the same place.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <usv_fusion/filter/ukf.hpp>
#include <usv_fusion/models/measurements.hpp>
#include <usv_fusion/models/usv_model.hpp>

using namespace usv_fusion;
using Model = UsvModel<double>;

namespace {

// The noise both harnesses use.
constexpr double kAccelPsd = 0.05, kYawRatePsd = 1e-4, kGpsStd = 2.5, kCompassStdDeg = 1.5;

struct Step {
  char kind;  // 'p', 'g', 'c'
  double a, b, c, d;
};
struct Steps {
  Model::State x0;
  Model::StateCov P0 = Model::StateCov::Zero();
  std::vector<Step> steps;
};

Steps load() {
  Steps s;
  const char* dir = std::getenv("USV_PEER_DATA");
  std::ifstream in(std::string(dir ? dir : ".") + "/ukf_steps.csv");
  std::string line;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string tag;
    std::getline(ss, tag, ',');
    std::vector<double> v;
    for (std::string f; std::getline(ss, f, ',');) v.push_back(std::stod(f));
    if (tag == "x0") for (int i = 0; i < 5; ++i) s.x0[i] = v[static_cast<std::size_t>(i)];
    else if (tag == "P0") for (int i = 0; i < 5; ++i) s.P0(i, i) = v[static_cast<std::size_t>(i)];
    else if (tag == "p") s.steps.push_back({'p', v[0], v[1], v[2], v[3]});
    else if (tag == "g") s.steps.push_back({'g', v[0], v[1], 0, 0});
    else if (tag == "c") s.steps.push_back({'c', v[0], 0, 0, 0});
  }
  return s;
}

void BM_PeerUkfSteps(benchmark::State& state) {
  const Steps s = load();
  if (s.steps.empty()) {
    state.SkipWithError("no input: set USV_PEER_DATA");
    return;
  }
  const GpsPosition<double, Model>::Cov Rg = GpsPosition<double, Model>::Cov::Identity() * (kGpsStd * kGpsStd);
  const double sc = deg2rad(kCompassStdDeg);
  const CompassYaw<double, Model>::Cov Rc(sc * sc);
  Ukf<Model> f;
  std::size_t faults = 0;
  for (auto _ : state) {
    f.reset(s.x0, s.P0);
    for (const Step& st : s.steps) {
      FilterStatus r;
      if (st.kind == 'p') {
        r = f.predict(st.a, ImuInput<double>{st.b, st.c, st.d, true}, Model::process_noise(st.a, kAccelPsd, kYawRatePsd));
      } else if (st.kind == 'g') {
        r = f.update<GpsPosition<double, Model>>(GpsPosition<double, Model>::Vector(st.a, st.b), Rg).status;
      } else {
        r = f.update<CompassYaw<double, Model>>(CompassYaw<double, Model>::Vector(st.a), Rc).status;
      }
      faults += r != FilterStatus::ok;
    }
    benchmark::DoNotOptimize(f.state());
  }
  if (faults) state.SkipWithError("a step faulted");
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * s.steps.size()));
  state.counters["steps"] = static_cast<double>(s.steps.size());
  const char* names[] = {"x_px", "x_py", "x_vx", "x_vy", "x_th"};
  for (int i = 0; i < 5; ++i) state.counters[names[i]] = f.state()[i];
}
BENCHMARK(BM_PeerUkfSteps)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();

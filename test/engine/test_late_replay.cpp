// The deferred re-propagation of late measurements (engine/history.hpp, FusionEngine::settle()):
// a late fix's replay waits until the engine's filter is needed, so that the RMC of the same epoch
// continues it and one epoch costs one replay. Deferring changes when the work is done, never what
// the engine reports: at every step the state read without settle() is, bit for bit, the state of
// an engine settled after every push; the same holds when the second measurement of an epoch is
// older than the first (the replay is then redone from an earlier snapshot).
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "usv_fusion/engine.hpp"
#include "usv_fusion/nmea/decoder.hpp"
#include "usv_fusion/sim/at_sea.hpp"
#include "usv_fusion/sim/scenarios.hpp"
#include "usv_fusion/sim/simulator.hpp"

using namespace usv_fusion;

namespace {

/// The at-sea scenario 2 (every effect, GPS latency 0.1-0.3 s) as decoded samples, the first 600 s.
std::vector<SensorSample> at_sea_samples(std::uint64_t seed) {
  sim::SimConfig sc = sim::at_sea_config(seed, sim::AtSeaEffects::parse("all"));
  sc.truth_lat_lon = false;
  const sim::Simulator simulator(sim::scenario2(), sc, seed);
  nmea::SampleDecoder decoder;
  std::vector<SensorSample> out;
  simulator.run([](const sim::TruthSample&) {},
                [&](double t, const char*, std::string_view sentence) {
                  if (t > 600.0) return;
                  const nmea::DecodeResult r = decoder.decode(sentence, t);
                  for (int i = 0; i < r.count; ++i) out.push_back(r.samples[static_cast<std::size_t>(i)]);
                });
  return out;
}

bool same(const NavState& a, const NavState& b) {
  return a.t == b.t && a.flags == b.flags && a.east_m == b.east_m && a.north_m == b.north_m && a.ve_mps == b.ve_mps &&
         a.vn_mps == b.vn_mps && a.yaw_rad == b.yaw_rad && a.covariance == b.covariance;
}

/// Pushes `samples` into an engine settled after every push and one never settled; compares what
/// both report after every push (state(), and state_at() 0.05 s ahead). The pushes after which the
/// unsettled engine's own filter lacked a late measurement (a replay was deferred), or -1 on a mismatch.
long deferred_pushes(const std::vector<SensorSample>& samples) {
  FusionEngine eager, lazy;
  long deferred = 0;
  std::size_t k = 0;
  for (const SensorSample& s : samples) {
    eager.push(s);
    eager.settle();
    lazy.push(s);
    ++k;
    if (!eager.initialised()) continue;
    if (!(eager.filter().state() == lazy.filter().state())) ++deferred;
    const NavState a = eager.state(), b = lazy.state();
    const NavState a1 = eager.state_at(eager.time() + 0.05), b1 = lazy.state_at(lazy.time() + 0.05);
    if (!same(a, b) || !same(a1, b1)) {
      ADD_FAILURE() << "push " << k << " at t " << a.t << ": east " << a.east_m << " / " << b.east_m << ", north "
                    << a.north_m << " / " << b.north_m;
      return -1;
    }
  }
  EXPECT_EQ(lazy.counters().samples(), samples.size());
  EXPECT_EQ(lazy.counters().samples(), eager.counters().samples());
  EXPECT_EQ(lazy.counters().gps_used, eager.counters().gps_used);
  EXPECT_EQ(lazy.counters().velocity_used, eager.counters().velocity_used);
  EXPECT_EQ(lazy.counters().gps_gated, eager.counters().gps_gated);
  EXPECT_EQ(lazy.counters().filter_faults, 0u);
  EXPECT_EQ(lazy.counters().late_faults, 0u);
  lazy.settle();
  EXPECT_TRUE(eager.filter().state() == lazy.filter().state());
  EXPECT_TRUE(eager.filter().covariance() == lazy.filter().covariance());
  return deferred;
}

}  // namespace

TEST(LateReplay, DeferredReplayReportsExactlyWhatAnEagerOneDoes) {
  for (std::uint64_t seed : {1u, 2u}) {
    const std::vector<SensorSample> samples = at_sea_samples(seed);
    const long deferred = deferred_pushes(samples);
    ASSERT_GE(deferred, 0) << "seed " << seed;
    // Every GPS epoch's fix is late: roughly one deferred replay per second of the 600 s.
    EXPECT_GT(deferred, 400) << "seed " << seed << ": the replays were not deferred";
  }
}

// The RMC of each epoch made 0.1 s older than its GGA: the second late measurement precedes the
// deferred replay's time, so the replay is redone from an earlier snapshot, that fix included.
TEST(LateReplay, AnOlderSecondMeasurementRedoesTheDeferredReplay) {
  std::vector<SensorSample> samples = at_sea_samples(3);
  int moved = 0;
  for (SensorSample& s : samples)
    if (auto* v = std::get_if<GpsVelocity>(&s); v && v->utc_s) {
      *v->utc_s -= 0.1;
      ++moved;
    }
  ASSERT_GT(moved, 500);
  const long deferred = deferred_pushes(samples);
  ASSERT_GE(deferred, 0);
  EXPECT_GT(deferred, 400);
}

// FusionEngine's steady state allocates nothing: global operator new is counted here.
#include <gtest/gtest.h>

#include "engine/engine_test_util.hpp"
#include "support/alloc_counter.hpp"
#include "usv_fusion/engine.hpp"
#include "usv_fusion/engine/config/presets.hpp"

using namespace usv_fusion;

TEST(EngineAllocation, SteadyStateAllocatesNothing) {
  usv_fusion::testing::LineScenario sc;
  const auto warmup = sc.samples(0.0, 30.0);
  sc.seed = 2;
  auto steady = sc.samples(30.02, 120.0);
  // The rarer paths too: an implausible and a gated jump, a GST, a no-fix, an out-of-order sample.
  const LatLon far = sc.plane().from_en(sc.truth_en(120.5) + Eigen::Vector2d(60.0, 0.0));
  GpsFix jump;
  jump.t = 120.5;
  jump.lat_deg = far.lat_deg;
  jump.lon_deg = far.lon_deg;
  jump.position_valid = true;
  jump.quality = FixQuality::gps;
  GpsFix off = jump;  // 15 m off: possible for a vessel, but not what the filter predicts
  const LatLon near = sc.plane().from_en(sc.truth_en(120.6) + Eigen::Vector2d(15.0, 0.0));
  off.t = 120.6;
  off.lat_deg = near.lat_deg;
  off.lon_deg = near.lon_deg;
  FusionEngine e(paper_conditions());  // the line scenario has the paper's sensors
  for (const auto& s : warmup) e.push(s);
  ASSERT_TRUE(e.initialised());

  const long before = g_allocs.load();
  double sink = 0.0;
  for (const auto& s : steady) {
    e.push(s);
    sink += e.state().east_m + e.state_at(sample_time(s) + 0.05).north_m;
  }
  GpsNoise gst;
  gst.t = e.time();
  gst.std_lat_m = gst.std_lon_m = 1.0;
  e.push(gst);
  GpsFix nofix;
  nofix.t = e.time();
  e.push(nofix);
  e.push(jump);
  e.push(off);
  CompassHeading old;
  old.t = e.time() - 2.0;
  e.push(old);
  const long after = g_allocs.load();
  EXPECT_EQ(after - before, 0) << "allocations during " << steady.size() << " samples";
  EXPECT_TRUE(std::isfinite(sink));
  EXPECT_GE(e.counters().gps_implausible, 1u);
  EXPECT_GE(e.counters().gps_gated, 1u);
  EXPECT_GE(e.counters().out_of_order, 1u);
}

// Issue 10 in Replay (items 3, 7, 8, 12): the output grid across gaps, negative times, junk times
// and earlier time bases; source tokens checked against the samples; rates and times bounded.
// Inputs: test/data/bad_input/*.log (make_bad_inputs.py), read in-process.
#include <gtest/gtest.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "support/require_input.hpp"
#include "usv_fusion/engine.hpp"
#include "usv_fusion/replay/replay.hpp"

namespace fs = std::filesystem;
using namespace usv_fusion;

namespace {

const fs::path kData = fs::path(USV_FUSION_TEST_DATA_DIR) / "bad_input";

/// (t, source, sentence) of a log.
struct Rec {
  double t;
  std::string source, sentence;
};
std::vector<Rec> records(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  LogReader r(in);
  LogLine l;
  std::vector<Rec> v;
  while (r.next(l))
    if (l.ok() && l.t) v.push_back({*l.t, std::string(l.source), std::string(l.sentence)});
  return v;
}

struct Out {
  std::vector<NavState> states;
  ReplayCounters counters;
  EngineCounters engine;
};

Out replay(const std::vector<Rec>& recs) {
  FusionEngine e;
  Replay<FusionEngine> r(e, 10.0);
  Out o;
  auto on = [&o](const NavState& s) { o.states.push_back(s); };
  for (const Rec& x : recs) {
    LogLine l;
    l.t = x.t;
    l.source = x.source;
    l.sentence = x.sentence;
    r.feed_line(l, on);
  }
  r.finish(on);
  o.counters = r.counters();
  o.engine = e.counters();
  return o;
}

bool strictly_increasing(const std::vector<NavState>& s) {
  for (std::size_t i = 1; i < s.size(); ++i)
    if (!(s[i].t > s[i - 1].t)) return false;
  return true;
}

#define REQUIRE_DATA() \
  USV_FUSION_REQUIRE_INPUT(fs::exists(kData / "base.log"), "regression logs missing at " << kData.string())

}  // namespace

TEST(ReplayBadInput, Item7_NegativeTimesGiveEachGridTimeOnce) {
  REQUIRE_DATA();
  const Out o = replay(records(kData / "issue7_negative_times.log"));
  ASSERT_GT(o.states.size(), 550u);
  for (std::size_t i = 1; i < o.states.size(); ++i) ASSERT_NEAR(o.states[i].t - o.states[i - 1].t, 0.1, 1e-9) << i;
  EXPECT_LT(o.states.front().t, -90.0);
  EXPECT_EQ(o.counters.rows_no_state + o.counters.rows_backwards, 0u);
}

TEST(ReplayBadInput, Item3_AGapOf1e9SecondsIsSkippedInConstantTimeAndCounted) {
  REQUIRE_DATA();
  std::vector<Rec> recs = records(kData / "base.log");
  const std::size_t n = recs.size();
  for (std::size_t i = 0; i < n; ++i) recs.push_back({recs[i].t + 1e9, recs[i].source, recs[i].sentence});
  const auto t0 = std::chrono::steady_clock::now();
  const Out o = replay(recs);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(s, 20.0) << "the gap was iterated";  // a hang detector, not a speed target (1e10 grid times)
  EXPECT_EQ(o.engine.gap_reinits, 1u);
  EXPECT_EQ(o.engine.initialisations, 2u);
  EXPECT_GT(o.counters.rows_no_state, 9'999'000'000u);
  EXPECT_LT(o.counters.rows_no_state, 10'000'001'000u);
  EXPECT_TRUE(strictly_increasing(o.states));
  std::size_t late = 0;
  for (const NavState& x : o.states) late += x.t > 1e9;
  EXPECT_GT(late, 550u) << "the second session was not written";
}

TEST(ReplayBadInput, Item8_AnEarlierTimeBaseNeverSendsTheOutputBackwards) {
  REQUIRE_DATA();
  // Session 1 on 1000..1060 s, then the logger restarts its clock: session 2 on 0..60 s.
  std::vector<Rec> recs = records(kData / "base.log"), early = recs;
  for (Rec& r : recs) r.t += 1000.0;
  recs.insert(recs.end(), early.begin(), early.end());
  const Out o = replay(recs);
  EXPECT_EQ(o.engine.time_resets, 1u);
  EXPECT_TRUE(strictly_increasing(o.states));
  EXPECT_GT(o.counters.rows_backwards, 500u) << "the earlier base's grid times are counted";
  for (const NavState& x : o.states) EXPECT_GE(x.t, 1000.0);
}

TEST(ReplayBadInput, Item8_OneLineAheadOfTheEngineDefersTheGridInsteadOfExtrapolating) {
  REQUIRE_DATA();
  const std::vector<Rec> clean = records(kData / "base.log");
  for (double ahead : {2.5, 4.9, 6.0, 1000.0, 1e9}) {
    std::vector<Rec> recs = clean;
    for (std::size_t i = 0; i < recs.size(); ++i)
      if (recs[i].t == 30.0 && recs[i].source == "imu") {
        recs.insert(recs.begin() + static_cast<long>(i) + 1, {30.0 + ahead, "imu", recs[i].sentence});
        break;
      }
    const Out a = replay(clean), b = replay(recs);
    ASSERT_EQ(a.states.size(), b.states.size()) << ahead;
    for (std::size_t i = 0; i < a.states.size(); ++i) {
      ASSERT_EQ(a.states[i].t, b.states[i].t) << ahead;
      ASSERT_EQ(a.states[i].east_m, b.states[i].east_m) << ahead << " s ahead changed the row at " << a.states[i].t;
    }
    EXPECT_EQ(b.engine.time_suspect, 1u) << ahead;
    EXPECT_EQ(b.engine.out_of_order, 0u) << ahead;
  }
}

TEST(ReplayBadInput, Item12_ASampleOfAnotherKindThanItsSourceIsCountedAndUsed) {
  EXPECT_EQ(source_kind("gps"), SourceKind::gps);
  EXPECT_EQ(source_kind("GPS2"), SourceKind::gps);
  EXPECT_EQ(source_kind("gnss_1"), SourceKind::gps);
  EXPECT_EQ(source_kind("Compass"), SourceKind::compass);
  EXPECT_EQ(source_kind("heading"), SourceKind::compass);
  EXPECT_EQ(source_kind("imu"), SourceKind::imu);
  EXPECT_EQ(source_kind("ins"), SourceKind::unchecked);
  EXPECT_EQ(source_kind(""), SourceKind::unchecked);

  FusionEngine e;
  Replay<FusionEngine> r(e, 10.0);
  auto on = [](const NavState&) {};
  LogLine l;
  l.line_no = 7;
  l.t = 1.0;
  l.source = "compass";
  l.sentence = "$GPGGA,100001.00,5048.00011,N,00118.00122,W,1,10,1.0,0.1,M,47.0,M,,*7C";
  r.feed_line(l, on);
  EXPECT_EQ(r.counters().samples, 1u) << "used";
  EXPECT_EQ(r.counters().source_mismatch, 1u);
  EXPECT_EQ(r.first_source_mismatch().line_no, 7u);
  EXPECT_EQ(r.first_source_mismatch().source, SourceKind::compass);
  EXPECT_EQ(r.first_source_mismatch().sample, SourceKind::gps);
  EXPECT_STREQ(r.first_source_mismatch().address.data(), "$GPGGA");
  l.source = "gps";
  l.t = 2.0;
  r.feed_line(l, on);
  l.source = "logger";  // not a checked token
  r.feed_line(l, on);
  EXPECT_EQ(r.counters().source_mismatch, 1u);
}

TEST(ReplayBadInput, TimesAndRatesOutsideTheirBoundsAreRefused) {
  FusionEngine e;
  for (double bad : {0.0, -1.0, 1e-4, 1000.5, 1e9, std::nan(""), double(INFINITY)})
    EXPECT_THROW(Replay<FusionEngine>(e, bad), std::invalid_argument) << bad;
  EXPECT_NO_THROW(Replay<FusionEngine>(e, kMinReplayRateHz));
  EXPECT_NO_THROW(Replay<FusionEngine>(e, kMaxReplayRateHz));
  Replay<FusionEngine> r(e, 10.0);
  auto on = [](const NavState&) {};
  const std::string gga = "$GPGGA,100001.00,5048.00011,N,00118.00122,W,1,10,1.0,0.1,M,47.0,M,,*7C";
  for (double t : {1e10 + 1.0, -1e11, 1e300, std::nan("")}) r.feed(t, gga, on);
  EXPECT_EQ(r.counters().time_out_of_range, 4u);
  EXPECT_EQ(r.counters().samples, 0u);
  r.feed(-1e10, gga, on);
  EXPECT_EQ(r.counters().samples, 1u) << "the bound itself is a time";
}

TEST(ReplayBadInput, Item10_AReadErrorStopsTheLogAndIsReported) {
  std::ifstream dir(USV_FUSION_TEST_DATA_DIR, std::ios::binary);  // a directory opens, then fails to read
  FusionEngine e;
  Replay<FusionEngine> r(e, 10.0);
  r.feed_log(dir, [](const NavState&) {});
  EXPECT_TRUE(r.read_error()) << "reading a directory must be an error";
  EXPECT_EQ(r.read_error().value(), EISDIR) << r.read_error().message();
}

// Fuzz target: fuse_log's path end to end (replay.hpp): log text -> LogReader -> SampleDecoder ->
// FusionEngine -> NavState on a 10 Hz grid. Invariants checked (a failure aborts):
//   - every NavState emitted is finite (every field and the covariance), its covariance symmetric
//     with a non-negative diagonal, its heading in [0, 360);
//   - the engine accounts for every sample it was given: counters().samples() equals the samples
//     the replay pushed;
//   - state_at() beyond the end is finite too;
//   - the output grid follows replay.hpp's contract: a state is emitted for a grid time before
//     the line being fed (the first later line proves the input up to it complete), predicted
//     no further than timing.jump_s beyond the engine's time (a line further ahead -- a far jump
//     the engine has not confirmed -- must not move the grid), and finish() emits nothing past
//     the engine's time. (A rejected sentence's receive time does move the grid within jump_s:
//     the time passed even if the content was corrupt.)
//   - feed_log with two threads (replay/pipeline.hpp) emits the same states, bit for bit, and
//     ends with the same replay, decoder and engine counters as with one.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include <usv_fusion/engine.hpp>
#include <usv_fusion/replay/replay.hpp>

#include "fuzz_check.hpp"

using namespace usv_fusion;

namespace {
void check_state(const NavState& s) {
  const double v[] = {s.t, s.lat_deg, s.lon_deg, s.east_m, s.north_m, s.ve_mps, s.vn_mps, s.yaw_rad, s.heading_deg,
                      s.std_east_m, s.std_north_m, s.std_ve_mps, s.std_vn_mps, s.std_heading_deg, s.origin_lat_deg,
                      s.origin_lon_deg, s.yaw_rate_bias_rps};
  for (double x : v) FUZZ_CHECK(std::isfinite(x));
  FUZZ_CHECK(s.covariance.allFinite() && s.accel_bias_mps2.allFinite());
  if (s.flags & kNavInitialised) {
    FUZZ_CHECK((s.covariance - s.covariance.transpose()).cwiseAbs().maxCoeff() <=
               1e-9 * (1.0 + s.covariance.cwiseAbs().maxCoeff()));
    FUZZ_CHECK((s.covariance.diagonal().array() >= 0.0).all());
    FUZZ_CHECK(s.heading_deg >= 0.0 && s.heading_deg < 360.0);
  }
}
/// Everything feed_log(in, on_state, threads) gives: the states' values and the counters.
struct Run {
  std::vector<double> values;
  ReplayCounters replay;
  nmea::DecodeCounters decoder;
  EngineCounters engine;
};
Run run_feed_log(const std::string& text, int threads) {
  std::istringstream in{text};
  FusionEngine engine;
  Replay<FusionEngine> replay(engine, 10.0);
  Run r;
  auto on_state = [&r](const NavState& s) {
    r.values.insert(r.values.end(), {s.t, s.lat_deg, s.lon_deg, s.east_m, s.north_m, s.ve_mps, s.vn_mps, s.yaw_rad,
                                     s.std_east_m, s.std_north_m, s.std_heading_deg, static_cast<double>(s.flags)});
  };
  replay.feed_log(in, on_state, threads);
  replay.finish(on_state);
  r.replay = replay.counters();
  r.decoder = replay.decoder().counters();
  r.engine = engine.counters();
  return r;
}
template <class T> bool same_bytes(const T& a, const T& b) {
  static_assert(std::has_unique_object_representations_v<T>, "compared byte by byte");
  return std::memcmp(&a, &b, sizeof(T)) == 0;
}
void check_threads_agree(const std::string& text) {
  const Run one = run_feed_log(text, 1), two = run_feed_log(text, 2);
  FUZZ_CHECK(one.values.size() == two.values.size());
  FUZZ_CHECK(one.values.empty() ||
             std::memcmp(one.values.data(), two.values.data(), one.values.size() * sizeof(double)) == 0);
  FUZZ_CHECK(same_bytes(one.replay, two.replay) && same_bytes(one.decoder, two.decoder) &&
             same_bytes(one.engine, two.engine));
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::istringstream in{text};
  FusionEngine engine;
  constexpr double kRate = 10.0;
  Replay<FusionEngine> replay(engine, kRate);
  std::uint64_t states = 0;
  const double jump_s = engine.config().timing.jump_s;
  double line_t = INFINITY;  // the time of the line being fed (finish(): none)
  double last_emitted = -INFINITY;
  auto on_state = [&](const NavState& s) {
    check_state(s);
    FUZZ_CHECK(s.t > last_emitted);  // emitted times only increase
    last_emitted = s.t;
    FUZZ_CHECK(s.t < line_t);
    FUZZ_CHECK(s.t <= engine.time() + jump_s + 1e-9);
    if (!std::isfinite(line_t)) FUZZ_CHECK(s.t <= engine.time() + 1e-9);
    ++states;
  };
  // Replay::feed_log's loop, with the engine's time noted after every line.
  LogReader reader(in);
  LogLine line;
  while (reader.next(line)) {
    if (line.error != LogError::none || !line.t) continue;
    line_t = *line.t;
    replay.feed(*line.t, line.sentence, on_state);
  }
  line_t = INFINITY;
  replay.finish(on_state);
  FUZZ_CHECK(replay.counters().outputs == states);
  FUZZ_CHECK(engine.counters().samples() == replay.counters().samples);
  if (engine.initialised()) check_state(engine.state_at(engine.time() + 0.5));
  check_threads_agree(text);
  return 0;
}

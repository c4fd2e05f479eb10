// Google Benchmark: fuse_log's whole path in one process (the target: >= 1 M sentences/s) on
// a Section V mixed stream as at_sea_study --write-log writes it (scenario 2, every at-sea effect:
// GGA + RMC 1 Hz with latency, HDG 10 Hz, VNYMR 50 Hz), held in memory: LogReader -> Replay ->
// FusionEngine -> NavCsvWriter (10 Hz rows into a discarding stream). Items are sentences. Argument:
// ukf.covariance_interval. BM_FuseLogThreads: the default configuration with the log read and decoded
// on one thread or on a second (Replay::feed_log's threads), in real time (Google Benchmark's CPU
// time is the main thread's only). Also the decoder alone and the CSV writer alone, to split the figure.
// Run: bench_fuse_log --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cstdint>
#include <sstream>
#include <streambuf>
#include <string>
#include <type_traits>

#include "usv_fusion/engine.hpp"
#include "usv_fusion/eval/at_sea.hpp"
#include "usv_fusion/nmea/decoder.hpp"
#include "usv_fusion/output/csv.hpp"
#include "usv_fusion/replay/log.hpp"
#include "usv_fusion/replay/replay.hpp"
#include "usv_fusion/sim/scenarios.hpp"
#include "usv_fusion/sim/simulator.hpp"

namespace {
using namespace usv_fusion;

/// Ten simulated minutes of scenario 2 at sea (seed 1), as a timestamped log.
struct SeaLog {
  std::string text;
  std::int64_t sentences = 0;
  SeaLog() {
    eval::AtSeaOptions o;
    const sim::AtSeaEffects fx = sim::AtSeaEffects::parse("all");
    std::ostringstream out;
    LogWriter lw(out);
    sim::Simulator(sim::scenario2(), eval::at_sea_sim_config(1, fx, o), 1)
        .run([](const sim::TruthSample&) {}, [&](double t, const char* src, std::string_view s) {
          if (t > 600.0) return;
          lw.write(t, src, s);
          ++sentences;
        });
    text = out.str();
  }
};
const SeaLog& sea_log() {
  static const SeaLog s;
  return s;
}

/// A stream that discards what it is given (the CSV's bytes are still formatted).
class NullBuf : public std::streambuf {
 protected:
  std::streamsize xsputn(const char*, std::streamsize n) override { return n; }
  int overflow(int c) override { return c; }
};

// ukf.covariance_interval where the engine has it (this file also builds against the engine before it).
template <class C, class = void> struct has_interval : std::false_type {};
template <class C> struct has_interval<C, std::void_t<decltype(C::covariance_interval)>> : std::true_type {};
template <class C> void set_interval(C& c, int n) {
  if constexpr (has_interval<C>::value) c.covariance_interval = n;
}

/// The log through Replay (threads: Replay::feed_log's) into CSV rows that are formatted and
/// discarded; the rows written.
std::int64_t replay_once(const SeaLog& log, const EngineConfig& cfg, int threads) {
  std::istringstream in(log.text);
  NullBuf nb;
  std::ostream out(&nb);
  FusionEngine engine(cfg);
  Replay<FusionEngine> replay(engine, 10.0);
  NavCsvWriter csv(out);
  auto on_state = [&](const NavState& s) { csv.write(s); };
  replay.feed_log(in, on_state, threads);
  replay.finish(on_state);
  benchmark::DoNotOptimize(engine.state());
  return static_cast<std::int64_t>(csv.written());
}

void BM_FuseLog(benchmark::State& st) {
  const SeaLog& log = sea_log();
  EngineConfig cfg;
  set_interval(cfg.ukf, static_cast<int>(st.range(0)));
  std::int64_t rows = 0;
  for (auto _ : st) rows += replay_once(log, cfg, 1);
  st.SetItemsProcessed(log.sentences * static_cast<std::int64_t>(st.iterations()));
  st.counters["rows"] = benchmark::Counter(static_cast<double>(rows) / static_cast<double>(st.iterations()));
}
BENCHMARK(BM_FuseLog)->Arg(1)->Arg(5)->Unit(benchmark::kMillisecond);

void BM_FuseLogThreads(benchmark::State& st) {
  const SeaLog& log = sea_log();
  const EngineConfig cfg;
  const int threads = static_cast<int>(st.range(0));
  for (auto _ : st) replay_once(log, cfg, threads);
  st.SetItemsProcessed(log.sentences * static_cast<std::int64_t>(st.iterations()));
}
BENCHMARK(BM_FuseLogThreads)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);

void BM_DecodeOnly(benchmark::State& st) {
  const SeaLog& log = sea_log();
  for (auto _ : st) {
    std::istringstream in(log.text);
    LogReader reader(in);
    nmea::SampleDecoder dec;
    std::int64_t n = 0;
    LogLine line;
    while (reader.next(line)) {
      if (!line.ok() || !line.t) continue;
      n += dec.decode(line.sentence, *line.t).count;
    }
    benchmark::DoNotOptimize(n);
  }
  st.SetItemsProcessed(log.sentences * static_cast<std::int64_t>(st.iterations()));
}
BENCHMARK(BM_DecodeOnly)->Unit(benchmark::kMillisecond);

void BM_CsvRow(benchmark::State& st) {
  NullBuf nb;
  std::ostream out(&nb);
  NavCsvWriter csv(out);
  NavState s;
  s.t = 1234.5;
  s.lat_deg = 50.771990350;
  s.lon_deg = -1.294861454;
  s.east_m = 512.25;
  s.north_m = -77.125;
  s.ve_mps = 5.9234;
  s.vn_mps = -0.687;
  s.heading_deg = 92.701;
  s.std_east_m = s.std_north_m = 2.07;
  s.std_heading_deg = 1.061;
  s.std_ve_mps = s.std_vn_mps = 0.1061;
  for (auto _ : st) {
    benchmark::DoNotOptimize(csv.write(s));
    s.t += 0.1;
  }
  st.SetItemsProcessed(static_cast<std::int64_t>(st.iterations()));
}
BENCHMARK(BM_CsvRow);

}  // namespace

BENCHMARK_MAIN();

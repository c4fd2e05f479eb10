// Replay with a second thread (replay/pipeline.hpp, Replay::feed_log(in, on_state, 2)): the
// same rows, counters and errors as one thread, on every log we have (the bad-input logs, the
// fuzzers' replay regressions, the real captures with receive times added, a simulated log with
// corrupt lines); and ReplayPipeline itself with tiny chunks: order, wrap-around, both sides'
// exceptions, no deadlock.
#include <gtest/gtest.h>

#include <cerrno>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "support/require_input.hpp"
#include "usv_fusion/engine.hpp"
#include "usv_fusion/output/csv.hpp"
#include "usv_fusion/output/summary.hpp"
#include "usv_fusion/replay/log.hpp"
#include "usv_fusion/replay/pipeline.hpp"
#include "usv_fusion/replay/replay.hpp"
#include "usv_fusion/sim/scenarios.hpp"
#include "usv_fusion/sim/simulator.hpp"

namespace fs = std::filesystem;
using namespace usv_fusion;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// What a replay of `log` gives with `threads`: the CSV and fuse_log's summary (every counter).
struct Outcome {
  std::string csv, summary;
  std::error_code read_error;
  std::uint64_t rows = 0;
};
Outcome replay(const std::string& log, int threads) {
  FusionEngine engine;
  Replay<FusionEngine> r(engine, 10.0);
  std::ostringstream csv, summary;
  NavCsvWriter w(csv);
  Outcome o;
  auto on = [&](const NavState& s) {
    w.write(s);
    ++o.rows;
  };
  std::istringstream in(log);
  r.feed_log(in, on, threads);
  r.finish(on);
  write_summary(summary, r, engine, w.refused());
  o.csv = csv.str();
  o.summary = summary.str();
  o.read_error = r.read_error();
  return o;
}

void expect_same_with_two_threads(const std::string& name, const std::string& log, std::uint64_t min_rows = 0) {
  const Outcome one = replay(log, 1), two = replay(log, 2);
  EXPECT_EQ(one.csv, two.csv) << name;
  EXPECT_EQ(one.summary, two.summary) << name;
  EXPECT_EQ(one.read_error, two.read_error) << name;
  EXPECT_GE(one.rows, min_rows) << name << "\n" << one.summary;
}

/// A raw capture as a timestamped log: receive times 0.05 s apart, source "gps".
std::string timestamped(const std::string& raw) {
  std::ostringstream out;
  std::istringstream in(raw);
  std::string line;
  int i = 0;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    out << std::fixed << std::setprecision(3) << 0.05 * i++ << " gps " << line << "\n";
  }
  return out.str();
}

/// Ten simulated minutes of scenario 2 with a corrupt line, a truncated line, a malformed log
/// line, a raw sentence and a sample under the wrong source every 499 sentences.
std::string simulated_log() {
  std::ostringstream out;
  LogWriter w(out);
  sim::SimConfig cfg;
  cfg.truth_lat_lon = false;
  int n = 0;
  sim::Simulator(sim::scenario2(), cfg, 5).run([](const sim::TruthSample&) {}, [&](double t, const char* src, std::string_view s) {
    if (t > 600.0) return;
    w.write(t, src, s);
    if (++n % 499 == 0) {
      std::string bad(s);
      bad.back() = bad.back() == '0' ? '1' : '0';
      w.write(t, src, bad);
      out << t << " " << src << " " << s.substr(0, s.size() / 2) << "\n";
      out << "12.5x gps $GPGGA,garbage\n";
      out << s << "\n";
      w.write(t, "compass", s);
    }
  });
  return out.str();
}

}  // namespace

TEST(ReplayPipeline, TwoThreadsGiveTheRowsAndCountersOfOneOnASimulatedLogWithDefects) {
  const std::string log = simulated_log();
  ASSERT_GT(log.size(), 1000000u) << "long enough to wrap the pipeline's buffers many times";
  const Outcome one = replay(log, 1);
  EXPECT_EQ(one.summary.find("malformed log lines 0,"), std::string::npos) << one.summary;
  EXPECT_EQ(one.summary.find("without time 0,"), std::string::npos) << one.summary;
  EXPECT_EQ(one.summary.find("corrupt 0,"), std::string::npos) << one.summary;
  EXPECT_NE(one.summary.find("of another kind than the line's source token"), std::string::npos) << one.summary;
  expect_same_with_two_threads("simulated", log, 5000);
}

TEST(ReplayPipeline, TwoThreadsGiveTheRowsAndCountersOfOneOnTheBadInputLogs) {
  const fs::path dir = fs::path(USV_FUSION_TEST_DATA_DIR) / "bad_input";
  int logs = 0;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".log") {
      expect_same_with_two_threads(e.path().filename().string(), slurp(e.path()));
      ++logs;
    }
  EXPECT_GE(logs, 10);
  const fs::path fuzz = fs::path(USV_FUSION_SOURCE_DIR) / "test" / "fuzz" / "regressions" / "replay";
  for (const auto& e : fs::directory_iterator(fuzz)) expect_same_with_two_threads(e.path().string(), slurp(e.path()));
}

TEST(ReplayPipeline, TwoThreadsGiveTheRowsAndCountersOfOneOnTheRealCaptures) {
  const fs::path dir = fs::path(USV_FUSION_SOURCE_DIR) / ".." / "shared" / "data" / "nmea";
  USV_FUSION_REQUIRE_INPUT(fs::is_directory(dir), "real captures not found at " << dir.string());
  int logs = 0;
  std::string all;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".log") {
      const std::string log = timestamped(slurp(e.path()));
      expect_same_with_two_threads(e.path().filename().string(), log);
      all += log;
      ++logs;
    }
  EXPECT_GE(logs, 10);
  expect_same_with_two_threads("all captures, one after another (times go back at each)", all);
}

TEST(ReplayPipeline, AReadErrorIsReportedAsWithOneThread) {
  for (int threads : {1, 2}) {
    std::ifstream dir(USV_FUSION_TEST_DATA_DIR, std::ios::binary);  // a directory opens, then fails to read
    FusionEngine e;
    Replay<FusionEngine> r(e, 10.0);
    r.feed_log(dir, [](const NavState&) {}, threads);
    EXPECT_EQ(r.read_error().value(), EISDIR) << threads << ": " << r.read_error().message();
  }
}

TEST(ReplayPipeline, AnOutputThatThrowsStopsTheReplayAndTheExceptionReachesTheCaller) {
  const std::string log = simulated_log();
  FusionEngine e;
  Replay<FusionEngine> r(e, 10.0);
  std::istringstream in(log);
  int rows = 0;
  EXPECT_THROW(r.feed_log(in,
                          [&](const NavState&) {
                            if (++rows == 100) throw std::runtime_error("disk full");
                          },
                          2),
               std::runtime_error);
  EXPECT_EQ(rows, 100);
  EXPECT_LT(r.counters().lines, 2000u) << "stopped at the row, not at the end of the log";
}

// ReplayPipeline on its own, with chunks of 3 items in 2 buffers.
using Tiny = ReplayPipeline<int, 3, 2>;

TEST(ReplayPipeline, EveryItemArrivesOnceInOrderWhateverTheCountAgainstTheChunk) {
  for (int count : {0, 1, 2, 3, 4, 5, 6, 7, 1000}) {
    Tiny pipe;
    std::vector<int> got;
    pipe.run(
        [count](auto&& put) {
          for (int i = 0; i < count; ++i) put() = i;
        },
        [&got](const int& v) { got.push_back(v); });
    ASSERT_EQ(got.size(), static_cast<std::size_t>(count));
    for (int i = 0; i < count; ++i) ASSERT_EQ(got[static_cast<std::size_t>(i)], i) << count;
  }
}

TEST(ReplayPipeline, AConsumerExceptionStopsTheProducerAndIsRethrown) {
  Tiny pipe;
  int produced = 0, consumed = 0;
  EXPECT_THROW(pipe.run(
                   [&produced](auto&& put) {
                     for (;;) put() = produced++;  // endless: only the stop ends it
                   },
                   [&consumed](const int& v) {
                     EXPECT_EQ(v, consumed);
                     if (++consumed == 10) throw std::logic_error("consumer");
                   }),
               std::logic_error);
  EXPECT_EQ(consumed, 10);
  EXPECT_LE(produced, 10 + 3 * 2 + 1) << "the producer is at most the buffers ahead";
}

TEST(ReplayPipeline, AProducerExceptionComesAfterEveryFinishedItem) {
  Tiny pipe;
  std::vector<int> got;
  EXPECT_THROW(pipe.run(
                   [](auto&& put) {
                     for (int i = 0; i < 50; ++i) put() = i;
                     int& half = put();  // handed out, then the producer fails while filling it
                     half = -1;
                     throw std::runtime_error("producer");
                   },
                   [&got](const int& v) { got.push_back(v); }),
               std::runtime_error);
  ASSERT_EQ(got.size(), 50u) << "every finished item, not the one being filled";
  for (int i = 0; i < 50; ++i) EXPECT_EQ(got[static_cast<std::size_t>(i)], i);
}

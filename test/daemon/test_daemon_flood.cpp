// A flood: 20 000 sentences per second for 10 s over three pseudo-terminals, in the mix of the
// nominal rates (GPS 2, compass 10, IMU 50 sentences per second of 62). The counters of every
// stage must account for every sentence: bytes and lines per device, queued / discarded /
// overflowed, decoded or rejected, samples into the engine, recorded or overflowed, and the
// record file itself.
#include <gtest/gtest.h>

#include <atomic>
#include <regex>
#include <thread>

#include "daemon/harness.hpp"
#include "daemon/sentences.hpp"
#include "usv_fusion/replay/log.hpp"

using namespace daemon_test;

TEST(DaemonFlood, TwentyThousandSentencesPerSecondAreAllAccountedFor) {
  if (!fs::exists(daemon_exe())) GTEST_SKIP();
  Scratch dir("flood");
  const char* roles[3] = {"gps", "compass", "imu"};
  const double share[3] = {2.0 / 62.0, 10.0 / 62.0, 50.0 / 62.0};
  constexpr double kRate = 20000.0, kSeconds = 10.0;

  std::vector<std::string> pool[3];
  for (const auto& r : scenario_records(120.0)) {
    const int k = std::string(r.source) == "gps" ? 0 : std::string(r.source) == "compass" ? 1 : 2;
    pool[k].push_back(r.sentence + "\r\n");
  }
  std::vector<std::unique_ptr<PtySensor>> ports;
  for (const char* r : roles) ports.push_back(std::make_unique<PtySensor>(dir / r));
  Daemon d(dir, {"--gps", (dir / "gps").string(), "--compass", (dir / "compass").string(), "--imu",
                 (dir / "imu").string(), "--autostart", "--record", (dir / "rec.log").string()});
  ASSERT_TRUE(d.ready()) << d.process().err();
  {
    Conn c;
    ASSERT_TRUE(c.connect(d.port()));
    ASSERT_TRUE(eventually([&] {
      const auto st = c.status();
      return device(st, "gps")["connected"] == true && device(st, "compass")["connected"] == true &&
             device(st, "imu")["connected"] == true;
    }, 10));
  }

  // One writer per port, each at its share of the rate, in 1 ms batches on absolute deadlines.
  std::uint64_t written[3] = {}, bytes[3] = {};
  double elapsed[3] = {};
  std::vector<std::thread> writers;
  writers.reserve(3);
  const double t_begin = mono_s() + 0.05;
  for (int k = 0; k < 3; ++k)
    writers.emplace_back([&, k] {
      const double rate = kRate * share[k];
      const auto total = static_cast<std::uint64_t>(rate * kSeconds);
      std::size_t next = 0;
      std::string batch;
      while (written[k] < total) {
        const double now = mono_s();
        const auto due = std::min<std::uint64_t>(total, static_cast<std::uint64_t>(std::max(0.0, now - t_begin) * rate));
        batch.clear();
        for (; written[k] < due; ++written[k]) {
          batch += pool[k][next];
          next = (next + 1) % pool[k].size();
        }
        if (!batch.empty()) {
          ports[static_cast<std::size_t>(k)]->write(batch);
          bytes[k] += batch.size();
        }
        sleep_s(0.001);
      }
      elapsed[k] = mono_s() - t_begin;
    });
  for (auto& w : writers) w.join();
  for (auto& p : ports) EXPECT_TRUE(p->drained(20.0));
  const std::uint64_t total = written[0] + written[1] + written[2];
  const double achieved = static_cast<double>(total) / std::max({elapsed[0], elapsed[1], elapsed[2]});
  std::printf("flood: wrote %llu sentences (gps %llu, compass %llu, imu %llu) in %.2f s: %.0f sentences/s\n",
              static_cast<unsigned long long>(total), static_cast<unsigned long long>(written[0]),
              static_cast<unsigned long long>(written[1]), static_cast<unsigned long long>(written[2]),
              std::max({elapsed[0], elapsed[1], elapsed[2]}), achieved);
  EXPECT_GE(total, static_cast<std::uint64_t>(kRate * kSeconds) - 3);
  EXPECT_GT(achieved, 10000.0) << "the writers themselves fell far behind (machine overloaded?)";

  Conn c;
  ASSERT_TRUE(c.connect(d.port()));
  ASSERT_TRUE(eventually([&] {
    const auto st = c.status();
    return st.contains("fusion") && st["fusion"]["lines"].get<std::uint64_t>() + u64(device(st, "gps"), "queue_overflows") +
                                            u64(device(st, "compass"), "queue_overflows") +
                                            u64(device(st, "imu"), "queue_overflows") >= total;
  }, 30));
  const auto st = c.status();
  std::uint64_t lines = 0, forwarded = 0, overflow = 0;
  for (int k = 0; k < 3; ++k) {
    const auto dev = device(st, roles[k]);
    EXPECT_EQ(u64(dev, "lines"), written[k]) << roles[k];
    EXPECT_EQ(u64(dev, "bytes"), bytes[k]) << roles[k];
    for (const char* e : {"framing", "too_long", "non_printable", "cut_off", "partial_at_disconnect"})
      EXPECT_EQ(dev["framing_errors"][e].get<int>(), 0) << roles[k] << " " << e;
    EXPECT_EQ(u64(dev, "discarded_stopped"), 0u);
    EXPECT_EQ(u64(dev, "forwarded") + u64(dev, "queue_overflows"), u64(dev, "lines")) << roles[k];
    lines += u64(dev, "lines");
    forwarded += u64(dev, "forwarded");
    overflow += u64(dev, "queue_overflows");
  }
  EXPECT_EQ(lines, total);
  const auto& f = st["fusion"];
  EXPECT_EQ(f["lines"].get<std::uint64_t>(), forwarded);
  EXPECT_EQ(f["replay"]["lines"].get<std::uint64_t>(), forwarded);
  EXPECT_EQ(f["decoder"]["accepted_total"].get<std::uint64_t>() + f["decoder"]["rejected_total"].get<std::uint64_t>(), forwarded);
  EXPECT_EQ(f["decoder"]["rejected_total"].get<std::uint64_t>(), 0u);
  EXPECT_EQ(f["replay"]["samples"].get<std::uint64_t>(), f["engine"]["samples"].get<std::uint64_t>())
      << "every sample reached the engine and was counted there";
  EXPECT_EQ(f["decoder"]["samples"].get<std::uint64_t>(), f["engine"]["samples"].get<std::uint64_t>());
  EXPECT_EQ(f["records_queued"].get<std::uint64_t>() + f["record_overflows"].get<std::uint64_t>(), forwarded);
  std::printf("flood: %llu lines, %llu queued, %llu queue overflows, %llu samples, %llu record overflows\n",
              static_cast<unsigned long long>(lines), static_cast<unsigned long long>(forwarded),
              static_cast<unsigned long long>(overflow), static_cast<unsigned long long>(f["engine"]["samples"].get<std::uint64_t>()),
              static_cast<unsigned long long>(f["record_overflows"].get<std::uint64_t>()));
  for (const auto& t : st["tasks"])
    std::printf("flood: task %-12s runs %8llu  exec max %8.1f us  response max %8.1f us  misses %llu\n",
                t["name"].get<std::string>().c_str(), static_cast<unsigned long long>(t["activations"].get<std::uint64_t>()),
                t["exec_max_us"].get<double>(), t["response_max_us"].get<double>(),
                static_cast<unsigned long long>(t["deadline_misses"].get<std::uint64_t>()));

  // Shut down; the record file holds every recorded sentence, and the daemon says how many.
  ASSERT_EQ(d.terminate(30), 0) << d.process().err();
  std::ifstream in(dir / "rec.log");
  usv_fusion::LogReader reader(in);
  usv_fusion::LogLine line;
  std::uint64_t in_file = 0;
  while (reader.next(line)) {
    ASSERT_TRUE(line.ok() && line.t) << "record line " << line.line_no;
    ++in_file;
  }
  const std::string err = d.process().err();
  std::smatch m;
  ASSERT_TRUE(std::regex_search(err, m, std::regex("recorded (\\d+) sentences .*\\((\\d+) record overflows, (\\d+) write errors")))
      << err;
  EXPECT_EQ(std::stoull(m[1]), in_file);
  EXPECT_EQ(std::stoull(m[1]) + std::stoull(m[2]), forwarded);
  EXPECT_EQ(std::stoull(m[3]), 0u);
}

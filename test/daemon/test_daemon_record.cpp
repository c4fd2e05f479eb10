// The record log when the disk will not take it: a device that is always full (every write
// fails: counted, reported at once, nothing counted as recorded), and a file system that fills
// up and then has room again (the record resumes, and the file is complete), and a FIFO whose
// reader stops (the streams and shutdown go on; the lines that could not wait are counted).
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/mount.h>
#include <sys/stat.h>

#include <cmath>

#include "daemon/harness.hpp"
#include "daemon/sentences.hpp"
#include "usv_fusion/replay/log.hpp"

using namespace daemon_test;

namespace {

/// A small tmpfs for the test's lifetime (needs CAP_SYS_ADMIN; the test is skipped without).
class SmallDisk {
 public:
  SmallDisk(const fs::path& at, const std::string& size) : at_(at) {
    fs::create_directories(at_);
    mounted_ = ::mount("tmpfs", at_.c_str(), "tmpfs", 0, ("size=" + size).c_str()) == 0;
  }
  ~SmallDisk() {
    if (mounted_) ::umount2(at_.c_str(), MNT_DETACH);
  }
  bool mounted() const { return mounted_; }

 private:
  fs::path at_;
  bool mounted_ = false;
};

constexpr int kKeptRecordFiles = 9;  // the daemon's RecordTask::kKeptFiles

/// Sentences in a record, every line checked.
std::uint64_t sentences_in(const std::string& rec) {
  std::istringstream in(rec);
  usv_fusion::LogReader reader(in);
  usv_fusion::LogLine line;
  std::uint64_t n = 0;
  while (reader.next(line)) {
    EXPECT_TRUE(line.ok() && line.t) << "line " << line.line_no;
    ++n;
  }
  return n;
}

}  // namespace

TEST(DaemonRecord, WriteFailuresAreCountedAndReportedAtOnce) {
  if (!have_programs()) GTEST_SKIP();
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "needs /dev/full";
  Scratch dir("devfull");
  PtySensor gps(dir / "gps");
  Daemon d(dir, {"--gps", (dir / "gps").string(), "--autostart", "--record", "/dev/full"});
  ASSERT_TRUE(d.ready()) << d.process().err();
  ASSERT_TRUE(eventually([&] { return device(status_of(d), "gps")["connected"] == true; }, 10));
  constexpr int kLines = 50;
  for (int i = 0; i < kLines; ++i) gps.line(gga(i));
  ASSERT_TRUE(gps.drained());
  ASSERT_TRUE(eventually([&] { return status_of(d)["output"].value("record_failed", false); }, 5))
      << status_of(d)["output"].dump();
  const auto out = status_of(d)["output"];
  EXPECT_EQ(u64(out, "records"), 0u) << "nothing reached the file: " << out.dump();
  EXPECT_GE(u64(out, "record_errors"), 1u);
  EXPECT_NE(out.value("record_error", "").find("No space"), std::string::npos) << out.dump();
  // On stderr while it happens, not only in the summary at exit.
  EXPECT_TRUE(eventually([&] { return d.process().err().find("record: cannot write '/dev/full'") != std::string::npos; }, 5))
      << d.process().err();
  EXPECT_EQ(d.terminate(), 1) << "an incomplete record is a failed run";
  const std::string err = d.process().err();
  EXPECT_NE(err.find("recorded 0 sentences"), std::string::npos) << err;
  EXPECT_NE(err.find(std::to_string(kLines) + " lost"), std::string::npos) << err;
}

TEST(DaemonRecord, DiskFullThenSpaceReturnsAndTheRecordResumesComplete) {
  if (!have_programs()) GTEST_SKIP();
  Scratch dir("diskfull");
  SmallDisk disk(dir / "disk", "4m");
  if (!disk.mounted()) GTEST_SKIP() << "cannot mount a tmpfs here";
  // Leave 64 KiB free: the record fills it within a second or two.
  {
    std::ofstream filler(dir / "disk" / "filler", std::ios::binary);
    const std::string block(64 << 10, 'x');
    for (int i = 0; i < 63; ++i) filler.write(block.data(), static_cast<std::streamsize>(block.size()));
  }
  const auto recs = scenario_records(60.0);
  write_log((dir / "in.log").string(), recs);
  const std::string src = "log:" + (dir / "in.log").string() + "@10x";
  const fs::path rec = dir / "disk" / "rec.log";
  Daemon d(dir, {"--gps", src, "--compass", src, "--imu", src, "--autostart", "--record", rec.string()});
  ASSERT_TRUE(d.ready()) << d.process().err();
  ASSERT_TRUE(eventually([&] { return status_of(d)["output"].value("record_failed", false); }, 20))
      << status_of(d)["output"].dump();
  EXPECT_TRUE(eventually([&] { return d.process().err().find("record: cannot write") != std::string::npos; }, 5));
  fs::remove(dir / "disk" / "filler");  // space returns
  ASSERT_TRUE(eventually([&] { return !status_of(d)["output"].value("record_failed", true); }, 5))
      << status_of(d)["output"].dump();
  EXPECT_TRUE(eventually([&] { return d.process().err().find("record: writing again") != std::string::npos; }, 5));
  // Every sentence of the log, then the end.
  ASSERT_TRUE(eventually([&] { return u64(device(status_of(d), "imu"), "lines") > 0 &&
                                      u64(status_of(d)["fusion"], "lines") == recs.size(); }, 30));
  ASSERT_TRUE(eventually([&] { return u64(status_of(d)["output"], "records") == recs.size(); }, 5))
      << status_of(d)["output"].dump();
  EXPECT_EQ(d.terminate(), 0) << d.process().err();
  const std::string text = slurp(rec);
  ASSERT_FALSE(text.empty());
  EXPECT_EQ(text.back(), '\n');
  EXPECT_EQ(sentences_in(text), recs.size());
  EXPECT_NE(text.find("# end of record: " + std::to_string(recs.size()) + " sentences\n"), std::string::npos);
  EXPECT_NE(d.process().err().find(", 0 lost"), std::string::npos) << d.process().err();
}

TEST(DaemonRecord, AStalledFifoHoldsBackNeitherTheStreamsNorShutdown) {
  if (!have_programs()) GTEST_SKIP();
  Scratch dir("fifo");
  const fs::path fifo = dir / "rec.fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // A reader that opens the FIFO and never reads: its 64 KiB fill within a second.
  const int reader = ::open(fifo.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  ASSERT_GE(reader, 0);
  write_log((dir / "in.log").string(), scenario_records(120.0));
  const std::string src = "log:" + (dir / "in.log").string() + "@10x";
  Daemon d(dir, {"--gps", src, "--compass", src, "--imu", src, "--autostart", "--record", fifo.string()});
  ASSERT_TRUE(d.ready()) << d.process().err();
  Conn c;
  ASSERT_TRUE(c.connect(d.port()));
  ASSERT_EQ(c.command("STREAM json"), "OK stream json");
  // The 10 Hz grid of receive times: every state comes, on the grid, while the record waits.
  std::vector<double> ts;
  const double until = mono_s() + 5.0;
  while (mono_s() < until)
    if (auto l = c.line(0.5); l && !l->empty() && (*l)[0] == '{') {
      const auto j = nlohmann::json::parse(*l);
      ts.push_back(j["t"].get<double>());
    }
  EXPECT_GE(ts.size(), 40u) << "the stream stalled behind the record";
  std::size_t gaps = 0;
  for (std::size_t i = 1; i < ts.size(); ++i)
    if (std::abs(ts[i] - ts[i - 1] - 0.1) > 1e-6) ++gaps;
  EXPECT_EQ(gaps, 0u);
  const auto out = c.status()["output"];
  EXPECT_GT(u64(out, "record_buffered") + u64(out, "records_lost"), 0u) << out.dump();
  const double t0 = mono_s();
  EXPECT_EQ(d.terminate(10.0), 1) << "exits, and says the record is incomplete: " << d.process().err();
  EXPECT_LT(mono_s() - t0, 5.0);
  EXPECT_NE(d.process().err().find(" lost"), std::string::npos);
  ::close(reader);
}

TEST(DaemonRecord, AFloodOfJunkLinesIsCappedInTheRecordAndCounted) {
  if (!have_programs()) GTEST_SKIP();
  Scratch dir("junk");
  PtySensor gps(dir / "gps");
  const fs::path rec = dir / "rec.log";
  Daemon d(dir, {"--gps", (dir / "gps").string(), "--autostart", "--record", rec.string()});
  ASSERT_TRUE(d.ready()) << d.process().err();
  ASSERT_TRUE(eventually([&] { return device(status_of(d), "gps")["connected"] == true; }, 10));
  // Lines that frame but that no decoder knows, far more in a second than the allowance.
  constexpr int kJunk = 3000, kGood = 10;
  for (int i = 0; i < kJunk; ++i) gps.line("$GPZZZ,junk," + std::to_string(i));
  for (int i = 0; i < kGood; ++i) gps.line(gga(i));
  ASSERT_TRUE(gps.drained());
  ASSERT_TRUE(eventually([&] { return u64(status_of(d)["fusion"], "lines") == kJunk + kGood; }, 10));
  const auto st = status_of(d);
  const std::uint64_t dropped = u64(st["fusion"], "record_junk_dropped");
  EXPECT_GE(dropped, static_cast<std::uint64_t>(kJunk) / 2) << st["fusion"].dump();
  EXPECT_EQ(u64(st["fusion"], "records_queued") + dropped, static_cast<std::uint64_t>(kJunk + kGood))
      << "every line is either queued for the record or counted";
  EXPECT_EQ(st["fusion"]["decoder"]["accepted"]["GGA"].get<int>(), kGood);
  EXPECT_EQ(d.terminate(), 0) << d.process().err();
  const std::string text = slurp(rec);
  EXPECT_EQ(sentences_in(text), static_cast<std::uint64_t>(kJunk + kGood) - dropped);
  EXPECT_NE(text.find("$GPGGA"), std::string::npos) << "the good lines are all recorded";
}

TEST(DaemonRecord, RecordMaxBytesRotatesIntoCompleteFilesAndCountsThem) {
  if (!have_programs()) GTEST_SKIP();
  Scratch dir("rotate");
  PtySensor gps(dir / "gps");
  const fs::path rec = dir / "rec.log";
  constexpr int kMaxBytes = 4096;
  Daemon d(dir, {"--gps", (dir / "gps").string(), "--autostart", "--record", rec.string(), "--record-max-bytes",
                 std::to_string(kMaxBytes)});
  ASSERT_TRUE(d.ready()) << d.process().err();
  ASSERT_TRUE(eventually([&] { return device(status_of(d), "gps")["connected"] == true; }, 10));
  // About 10 KiB a second for 3.5 s: rotated at the once-a-second flushes.
  int sent = 0;
  for (int s = 0; s < 35; ++s) {
    for (int i = 0; i < 12; ++i) gps.line(gga(sent++));
    sleep_s(0.1);
  }
  ASSERT_TRUE(gps.drained());
  ASSERT_TRUE(eventually([&] { return u64(status_of(d)["output"], "record_rotations") >= 2; }, 10))
      << status_of(d)["output"].dump();
  EXPECT_EQ(d.terminate(), 0) << d.process().err();
  const std::string err = d.process().err();
  EXPECT_NE(err.find("recorded " + std::to_string(sent) + " sentences"), std::string::npos) << err;
  std::uint64_t total = 0;
  int files = 0;
  for (int k = kKeptRecordFiles; k >= 0; --k) {
    const fs::path p = k == 0 ? rec : fs::path(rec.string() + "." + std::to_string(k));
    if (!fs::exists(p)) continue;
    ++files;
    const std::string text = slurp(p);
    EXPECT_EQ(text.rfind("# usv_fusiond", 0), 0u) << p << " starts with the header";
    EXPECT_NE(text.find("# end of record: "), std::string::npos) << p << " ends with the end line";
    EXPECT_EQ(text.back(), '\n');
    total += sentences_in(text);
  }
  EXPECT_GE(files, 3);
  EXPECT_EQ(total, static_cast<std::uint64_t>(sent)) << "every sentence in exactly one file";
}

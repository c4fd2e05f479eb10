// End to end: sensor_emulator writes a simulated scenario onto pseudo-terminals, usv_fusiond reads
// them, control_client drives it (AUTH, STREAM json, START, STOP, START, GET, STATUS, QUIT). Checks:
//   - every command gets exactly one reply, and each is OK;
//   - START and STOP are obeyed: nothing is received, fused or recorded before START or while
//     stopped, and the stream resumes after the second START;
//   - the fused stream is as accurate as fuse_log on the same sentences (against the truth);
//   - the recorded log, replayed through fuse_log, gives the same result: the same rows, to the
//     printed digit, as the daemon streamed.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <unordered_map>

#include "daemon/harness.hpp"
#include "usv_fusion/core/angles.hpp"
#include "usv_fusion/core/geodesy.hpp"
#include "usv_fusion/replay/log.hpp"
#include "usv_fusion/sim/scenarios.hpp"
#include "usv_fusion/sim/simulator.hpp"

using namespace daemon_test;
using namespace usv_fusion;

namespace {

constexpr std::uint64_t kSeed = 7;

const char* const kCsvFields[] = {"t",        "lat",       "lon",             "east",   "north",  "ve",    "vn",
                                  "heading_deg", "std_east", "std_north", "std_heading_deg", "std_ve", "std_vn", "flags"};

std::string json_raw(const std::string& obj, const std::string& key) {
  const std::string k = "\"" + key + "\":";
  const auto p = obj.find(k);
  if (p == std::string::npos) return "<missing>";
  const auto b = p + k.size();
  return obj.substr(b, obj.find_first_of(",}", b) - b);
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s) {
    if (c == sep) {
      out.push_back(cur);
      cur.clear();
    } else {
      cur.push_back(c);
    }
  }
  out.push_back(cur);
  return out;
}

struct ClientLine {
  double t;
  bool sent;
  std::string text;
};

std::vector<ClientLine> read_client(const fs::path& p) {
  std::vector<ClientLine> out;
  for (const auto& l : lines_of(slurp(p))) {
    const auto sp = l.find(' ');
    if (sp == std::string::npos) continue;
    ClientLine c{std::stod(l.substr(0, sp)), false, l.substr(sp + 1)};
    if (c.text.rfind("> ", 0) == 0) {
      c.sent = true;
      c.text = c.text.substr(2);
    }
    out.push_back(c);
  }
  return out;
}

struct Rows {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
};

Rows read_csv(const fs::path& p) {
  Rows r;
  const auto ls = lines_of(slurp(p));
  if (ls.empty()) return r;
  r.header = split(ls[0], ',');
  for (std::size_t i = 1; i < ls.size(); ++i) r.rows.push_back(split(ls[i], ','));
  return r;
}

/// Truth at time t (linear between the simulator's IMU-rate samples), in the scenario's ENU plane.
struct Truth {
  std::vector<sim::TruthSample> s;
  const sim::TruthSample* at(double t, sim::TruthSample& tmp) const {
    if (s.empty() || t < s.front().t || t > s.back().t) return nullptr;
    auto it = std::lower_bound(s.begin(), s.end(), t, [](const sim::TruthSample& a, double v) { return a.t < v; });
    if (it == s.begin()) return &*it;
    const auto& b = *it;
    const auto& a = *(it - 1);
    const double w = (t - a.t) / (b.t - a.t);
    tmp = a;
    tmp.t = t;
    tmp.east_m = a.east_m + w * (b.east_m - a.east_m);
    tmp.north_m = a.north_m + w * (b.north_m - a.north_m);
    tmp.heading_deg = wrap_360(a.heading_deg + w * rad2deg(wrap_pi(deg2rad(b.heading_deg - a.heading_deg))));
    return &tmp;
  }
};

struct Score {
  double pos_rmse = NAN, heading_rmse = NAN;
  std::size_t n = 0;
};

/// Position and heading RMSE of (t, lat, lon, heading) rows against the truth, for t in [t0, t1).
template <class Rowsource>
Score score(const Rowsource& rows, const Truth& truth, const LocalTangentPlane& plane, double t0, double t1) {
  double sp = 0, sh = 0;
  Score s;
  for (const auto& r : rows) {
    const double t = r[0], lat = r[1], lon = r[2], hdg = r[3];
    if (t < t0 || t >= t1) continue;
    sim::TruthSample tmp;
    const auto* tr = truth.at(t, tmp);
    if (!tr) continue;
    const Eigen::Vector2d en = plane.to_en(lat, lon);
    sp += std::pow(en.x() - tr->east_m, 2) + std::pow(en.y() - tr->north_m, 2);
    sh += std::pow(rad2deg(wrap_pi(deg2rad(hdg - tr->heading_deg))), 2);
    ++s.n;
  }
  if (s.n) {
    s.pos_rmse = std::sqrt(sp / static_cast<double>(s.n));
    s.heading_rmse = std::sqrt(sh / static_cast<double>(s.n));
  }
  return s;
}

}  // namespace

TEST(DaemonEndToEnd, EmulatorDaemonAndClientAgreeWithFuseLog) {
  for (const auto& exe : {daemon_exe(), emulator_exe(), client_exe(), fuse_log_exe()})
    if (!fs::exists(exe)) GTEST_SKIP() << exe << " not built";
  Scratch dir("e2e");
  {
    std::ofstream(dir / "token") << "e2e-0f3c9a7d51b24e68\n";
    ::chmod((dir / "token").c_str(), 0600);
  }

  // The emulator creates the three pseudo-terminals and starts the scenario at once.
  Process emu;
  ASSERT_TRUE(emu.start({emulator_exe().string(), "--pty", "--gps", (dir / "gps").string(), "--compass",
                         (dir / "compass").string(), "--imu", (dir / "imu").string(), "--scenario", "1", "--seed",
                         std::to_string(kSeed), "--duration", "45", "--stats", (dir / "emu.json").string()},
                        dir / "emu.out", dir / "emu.err"));
  ASSERT_TRUE(eventually([&] { return fs::exists(dir / "gps") && fs::exists(dir / "compass") && fs::exists(dir / "imu"); }, 10))
      << emu.err();

  Daemon d(dir, {"--gps", (dir / "gps").string(), "--compass", (dir / "compass").string(), "--imu",
                 (dir / "imu").string(), "--token-file", (dir / "token").string(), "--record", (dir / "rec.log").string()});
  ASSERT_TRUE(d.ready()) << d.process().err();

  Process client;
  ASSERT_TRUE(client.start({client_exe().string(), "--connect", "127.0.0.1:" + std::to_string(d.port()), "--token-file",
                            (dir / "token").string(), "--timestamps", "--output", (dir / "client.txt").string(), "STATUS",
                            "STREAM json", "sleep 1.5", "START", "sleep 17", "STOP", "sleep 3", "START", "sleep 5", "GET",
                            "STATUS", "QUIT"},
                           dir / "client.out", dir / "client.err"));
  ASSERT_EQ(client.wait(90), 0) << client.err();
  ASSERT_EQ(d.terminate(), 0) << d.process().err();
  emu.signal(SIGTERM);
  emu.wait(10);

  // ---- replies and the START/STOP timeline, from the client's timestamped transcript
  const auto tr = read_client(dir / "client.txt");
  std::vector<std::string> sent, replies;
  std::vector<double> sent_t, reply_t;
  std::vector<std::pair<double, std::string>> stream;
  for (const auto& l : tr) {
    if (l.sent) {
      sent.push_back(l.text);
      sent_t.push_back(l.t);
    } else if (l.text.rfind("OK", 0) == 0 || l.text.rfind("ERR", 0) == 0) {
      replies.push_back(l.text);
      reply_t.push_back(l.t);
    } else if (!l.text.empty() && l.text[0] == '{') {
      stream.emplace_back(l.t, l.text);
    } else {
      ADD_FAILURE() << "unexpected line from the daemon: " << l.text;
    }
  }
  const std::vector<std::string> expected_cmds = {"AUTH e2e-0f3c9a7d51b24e68", "STATUS", "STREAM json", "START", "STOP",
                                                  "START", "GET", "STATUS", "QUIT"};
  ASSERT_EQ(sent, expected_cmds);
  ASSERT_EQ(replies.size(), sent.size()) << "one reply per command";
  for (const auto& r : replies) EXPECT_EQ(r.rfind("OK", 0), 0u) << r;
  EXPECT_EQ(replies[3], "OK started");
  EXPECT_EQ(replies[4], "OK stopped");
  EXPECT_EQ(replies[5], "OK started");
  EXPECT_EQ(replies[6].rfind("OK {", 0), 0u);
  const auto get = nlohmann::json::parse(replies[6].substr(3));
  EXPECT_TRUE(get["initialised"].get<bool>()) << replies[6];
  const auto status1 = nlohmann::json::parse(replies[1].substr(3));
  EXPECT_FALSE(status1["acquiring"].get<bool>()) << "acquisition starts suspended until START";
  const double start1 = sent_t[3], stop_sent = sent_t[4], stop_ok = reply_t[4], start2 = sent_t[5];

  ASSERT_GT(stream.size(), 100u);
  EXPECT_GT(stream.front().first, start1) << "nothing is fused before START";
  std::size_t while_stopped = 0, after_restart = 0;
  for (const auto& [t, l] : stream) {
    if (t > stop_ok + 0.3 && t < start2) ++while_stopped;
    if (t > start2) ++after_restart;
  }
  EXPECT_EQ(while_stopped, 0u) << "stream lines arrived while stopped";
  EXPECT_GT(after_restart, 20u) << "the stream did not resume after START";

  // ---- the record log: nothing received before START or while stopped, and complete
  std::vector<std::pair<double, std::string>> rec;
  {
    std::ifstream in(dir / "rec.log");
    LogReader reader(in);
    LogLine line;
    while (reader.next(line)) {
      ASSERT_TRUE(line.ok() && line.t) << "record line " << line.line_no;
      rec.emplace_back(*line.t, std::string(line.sentence));
    }
  }
  ASSERT_GT(rec.size(), 500u);
  std::size_t rec_before = 0, rec_stopped = 0;
  for (const auto& [t, s] : rec) {
    if (t < start1 - 2e-6) ++rec_before;
    if (t > stop_ok + 2e-6 && t < start2 - 2e-6) ++rec_stopped;
  }
  EXPECT_EQ(rec_before, 0u);
  EXPECT_EQ(rec_stopped, 0u);
  const std::string derr = d.process().err();
  EXPECT_NE(derr.find("recorded " + std::to_string(rec.size()) + " sentences"), std::string::npos)
      << "the record log has every sentence the daemon counted\n" << derr;

  // ---- replay identity: fuse_log on the record gives the rows the daemon streamed
  {
    Process fl;
    ASSERT_TRUE(fl.start({fuse_log_exe().string(), "--input", (dir / "rec.log").string(), "--output",
                          (dir / "rec.csv").string(), "--rate", "10"},
                         dir / "fl.out", dir / "fl.err"));
    ASSERT_EQ(fl.wait(60), 0) << fl.err();
  }
  const Rows csv = read_csv(dir / "rec.csv");
  ASSERT_EQ(csv.header.size(), 14u);
  for (std::size_t i = 0; i < 14; ++i) ASSERT_EQ(csv.header[i], kCsvFields[i]);
  const std::string first_t = json_raw(stream.front().second, "t"), last_t = json_raw(stream.back().second, "t");
  std::size_t k = 0;
  while (k < csv.rows.size() && csv.rows[k][0] != first_t) ++k;
  ASSERT_LT(k, csv.rows.size()) << "the daemon's first state " << first_t << " is not in fuse_log's output";
  std::size_t compared = 0;
  for (const auto& [t, obj] : stream) {
    ASSERT_LT(k, csv.rows.size());
    const auto& row = csv.rows[k++];
    for (std::size_t i = 0; i < 14; ++i)
      ASSERT_EQ(json_raw(obj, kCsvFields[i]), row[i]) << kCsvFields[i] << " at t=" << row[0];
    ++compared;
  }
  EXPECT_EQ(compared, stream.size());
  EXPECT_EQ(csv.rows[k - 1][0], last_t);

  // ---- accuracy against the truth: the daemon's stream and fuse_log on the same sentences
  sim::SimConfig cfg;
  cfg.truth_lat_lon = false;
  const sim::Scenario sc = sim::scenario1();
  sim::Simulator simulator(sc, cfg, kSeed);
  Truth truth;
  std::unordered_map<std::string, double> sim_time;  // sentences that occur once (HDG repeats; it is left out)
  std::unordered_map<std::string, int> seen;
  std::vector<sim::LogRecord> sim_log;
  simulator.run([&](const sim::TruthSample& s) { if (s.t < 60.0) truth.s.push_back(s); },
                [&](double t, const char* src, std::string_view s) {
                  if (t >= 60.0) return;
                  sim_log.push_back({t, src, std::string(s)});
                  if (++seen[std::string(s)] == 1) sim_time.emplace(std::string(s), t);
                  else sim_time.erase(std::string(s));
                });
  // Daemon time -> scenario time, from the record's sentences (each is unique in the scenario).
  std::vector<double> offsets;
  double first_sim = 1e9, last_sim_seg1 = -1;
  for (const auto& [t, s] : rec) {
    auto it = sim_time.find(s);
    if (it == sim_time.end()) continue;
    offsets.push_back(t - it->second);
    first_sim = std::min(first_sim, it->second);
    if (t < stop_sent) last_sim_seg1 = std::max(last_sim_seg1, it->second);
  }
  ASSERT_GT(offsets.size(), rec.size() / 2) << "record sentences not found in the scenario";
  std::nth_element(offsets.begin(), offsets.begin() + static_cast<long>(offsets.size() / 2), offsets.end());
  const double offset = offsets[offsets.size() / 2];

  // fuse_log on exactly the scenario's sentences the daemon received before STOP, at scenario times.
  {
    std::ofstream out(dir / "sim.log");
    LogWriter w(out);
    for (const auto& r : sim_log)
      if (r.t >= first_sim && r.t <= last_sim_seg1) w.write(r.t, r.source, r.sentence);
  }
  {
    Process fl;
    ASSERT_TRUE(fl.start({fuse_log_exe().string(), "--input", (dir / "sim.log").string(), "--output",
                          (dir / "sim.csv").string(), "--rate", "10"},
                         dir / "fl2.out", dir / "fl2.err"));
    ASSERT_EQ(fl.wait(60), 0) << fl.err();
  }
  const LocalTangentPlane plane(sc.datum.lat_deg, sc.datum.lon_deg, sc.datum.h_m);
  const Rows sim_csv = read_csv(dir / "sim.csv");
  ASSERT_FALSE(sim_csv.rows.empty());
  const double t_init = std::stod(sim_csv.rows.front()[0]);
  const double w0 = t_init + 5.0, w1 = last_sim_seg1;  // converged, before STOP
  ASSERT_GT(w1 - w0, 5.0) << "the accuracy window is too short";
  std::vector<std::array<double, 4>> daemon_rows, fuse_rows;
  for (const auto& [t, obj] : stream)
    daemon_rows.push_back({std::stod(json_raw(obj, "t")) - offset, std::stod(json_raw(obj, "lat")),
                           std::stod(json_raw(obj, "lon")), std::stod(json_raw(obj, "heading_deg"))});
  for (const auto& r : sim_csv.rows) fuse_rows.push_back({std::stod(r[0]), std::stod(r[1]), std::stod(r[2]), std::stod(r[7])});
  const Score ds = score(daemon_rows, truth, plane, w0, w1), fs_ = score(fuse_rows, truth, plane, w0, w1);
  std::printf("accuracy over scenario t in [%.1f, %.1f): daemon %zu states, position RMSE %.3f m, heading RMSE %.3f deg;"
              " fuse_log %zu states, %.3f m, %.3f deg (offset daemon - scenario time %.4f s)\n",
              w0, w1, ds.n, ds.pos_rmse, ds.heading_rmse, fs_.n, fs_.pos_rmse, fs_.heading_rmse, offset);
  ASSERT_GT(ds.n, 40u);
  ASSERT_GT(fs_.n, 40u);
  EXPECT_LT(fs_.pos_rmse, 2.5) << "fuse_log itself is off: the comparison would prove nothing";
  EXPECT_LT(fs_.heading_rmse, 1.0);
  EXPECT_LE(ds.pos_rmse, 1.1 * fs_.pos_rmse + 0.05);
  EXPECT_LE(ds.heading_rmse, 1.1 * fs_.heading_rmse + 0.05);
}

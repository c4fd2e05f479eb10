// fuse_log contract: CSV header and rate, corrupt lines counted and skipped (never fatal),
// a summary on standard error, the same bytes for the same input, clear errors for bad arguments
// with the documented exit codes (bad input at large: test_programs_fuse_log).
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>

#include "support/require_input.hpp"
#include "usv_fusion/replay/log.hpp"
#include "usv_fusion/sim/scenarios.hpp"
#include "usv_fusion/sim/simulator.hpp"

namespace fs = std::filesystem;
using namespace usv_fusion;

namespace {

const fs::path kExe = fs::path(USV_FUSION_BINARY_DIR) / "examples" / "fuse_log";

fs::path scratch(const std::string& name) {
  return fs::temp_directory_path() / ("fuse_log_" + std::to_string(::getpid()) + "_" + name);
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

int run(const std::string& args, const fs::path& err) {
  const std::string cmd = kExe.string() + " " + args + " 2> " + err.string();
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

/// Five simulated minutes of scenario 1 as a timestamped log, with corrupt lines mixed in.
fs::path make_log(int* corrupt_lines) {
  fs::path log = scratch("in.log");
  std::ofstream out(log, std::ios::binary);
  LogWriter w(out);
  w.comment("fuse_log test: scenario 1, seed 3, first 300 s");
  sim::SimConfig cfg;
  cfg.truth_lat_lon = false;
  int n = 0;
  *corrupt_lines = 0;
  sim::Simulator(sim::scenario1(), cfg, 3).run([](const sim::TruthSample&) {}, [&](double t, const char* src, std::string_view s) {
    if (t > 300.0) return;
    w.write(t, src, s);
    if (++n % 997 == 0) {  // a flipped checksum digit, a truncated line, garbage
      std::string bad(s);
      bad.back() = bad.back() == '0' ? '1' : '0';
      w.write(t, src, bad);
      out << t << " " << src << " " << s.substr(0, s.size() / 2) << "\n";
      out << "#not a comment? yes it is\n";
      out << "12.5x gps $GPGGA,garbage\n";
      *corrupt_lines += 3;
    }
  });
  return log;
}

}  // namespace

TEST(FuseLog, ContractOnASimulatedLog) {
  USV_FUSION_REQUIRE_INPUT(fs::exists(kExe), "fuse_log not built at " << kExe.string());
  int corrupt = 0;
  const fs::path log = make_log(&corrupt);
  ASSERT_GT(corrupt, 0);
  const fs::path csv1 = scratch("1.csv"), csv2 = scratch("2.csv"), err = scratch("err.txt");
  ASSERT_EQ(run("--input " + log.string() + " --output " + csv1.string(), err), 0) << slurp(err);
  ASSERT_EQ(run("--input " + log.string() + " --output " + csv2.string() + " --rate 10", err), 0) << slurp(err);
  const std::string a = slurp(csv1), b = slurp(csv2);
  EXPECT_EQ(a, b) << "the same input must give the same bytes";
  // One thread or two (the log read and decoded on a second): the same CSV and summary.
  const fs::path err2 = scratch("err2.txt");
  ASSERT_EQ(run("--input " + log.string() + " --output " + csv2.string() + " --threads 1", err), 0) << slurp(err);
  ASSERT_EQ(run("--input " + log.string() + " --output " + csv1.string() + " --threads 2", err2), 0) << slurp(err2);
  EXPECT_EQ(slurp(csv1), a);
  EXPECT_EQ(slurp(csv2), a);
  EXPECT_EQ(slurp(err), slurp(err2));
  EXPECT_EQ(run("--input " + log.string() + " --output " + csv2.string() + " --threads 3", err2), 2);
  EXPECT_NE(slurp(err2).find("--threads"), std::string::npos) << slurp(err2);
  fs::remove(err2);

  std::istringstream lines(a);
  std::string header, row;
  std::getline(lines, header);
  EXPECT_EQ(header.rfind("t,lat,lon,east,north,ve,vn,heading_deg,std_east,std_north,std_heading_deg", 0), 0u) << header;
  int rows = 0;
  double first_t = -1, last_t = -1, prev_t = -1;
  bool heading_in_range = true, monotonic = true;
  while (std::getline(lines, row)) {
    double t, lat, lon, e, n, ve, vn, hdg;
    ASSERT_EQ(std::sscanf(row.c_str(), "%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf", &t, &lat, &lon, &e, &n, &ve, &vn, &hdg), 8) << row;
    if (first_t < 0) first_t = t;
    monotonic = monotonic && t > prev_t;
    prev_t = last_t = t;
    heading_in_range = heading_in_range && hdg >= 0.0 && hdg < 360.0;
    EXPECT_NEAR(lat, 50.79, 0.05);
    EXPECT_NEAR(lon, -1.28, 0.05);
    ++rows;
  }
  EXPECT_TRUE(monotonic);
  EXPECT_TRUE(heading_in_range);
  EXPECT_NEAR((last_t - first_t) * 10.0 + 1, rows, 1.5) << "10 Hz by default";
  EXPECT_GT(rows, 2900);

  const std::string summary = slurp(err);
  EXPECT_NE(summary.find("corrupt"), std::string::npos) << summary;
  EXPECT_NE(summary.find("engine:"), std::string::npos) << summary;
  EXPECT_NE(summary.find("checksum="), std::string::npos) << summary;
  EXPECT_NE(summary.find("output: rows written " + std::to_string(rows) + ";"), std::string::npos) << summary;

  // Another rate.
  ASSERT_EQ(run("--input " + log.string() + " --output " + csv2.string() + " --rate 2", err), 0);
  std::istringstream l2(slurp(csv2));
  int rows2 = -1;
  while (std::getline(l2, row)) ++rows2;
  EXPECT_NEAR(rows2, rows / 5.0, 3.0);
  for (const auto& p : {log, csv1, csv2, err}) fs::remove(p);
}

TEST(FuseLog, BadArgumentsAreClearErrors) {
  USV_FUSION_REQUIRE_INPUT(fs::exists(kExe), "fuse_log not built at " << kExe.string());
  const fs::path err = scratch("err2.txt"), csv = scratch("x.csv");
  EXPECT_EQ(run("--input /nonexistent.log --output " + csv.string(), err), 1);
  EXPECT_NE(slurp(err).find("cannot read '/nonexistent.log': No such file or directory"), std::string::npos) << slurp(err);
  EXPECT_EQ(run("--output " + csv.string(), err), 2);  // --input is required
  EXPECT_EQ(run("--input /dev/null --output " + csv.string() + " --rate -1", err), 2);
  EXPECT_EQ(run("--input /dev/null --output " + csv.string() + " --format csv", err), 2);
  EXPECT_NE(slurp(err).find("csv not in {auto,usv,nmea,stamped}"), std::string::npos) << slurp(err);
  EXPECT_EQ(run("--input /dev/null --output " + csv.string() + " --format nmea --baud 4800 --sentence-rate 10", err), 2);
  EXPECT_NE(slurp(err).find("excludes"), std::string::npos) << slurp(err);
  EXPECT_EQ(run("--input /dev/null --output " + csv.string() + " --format nmea --baud 10", err), 2);
  EXPECT_NE(slurp(err).find("10 is outside [300, 1e+07] baud"), std::string::npos) << slurp(err);
  EXPECT_EQ(run("--input /dev/null --output " + csv.string() + " --format nmea --sentence-rate nan", err), 2);
  // An empty log is not an error: a header and no rows.
  EXPECT_EQ(run("--input /dev/null --output " + csv.string(), err), 0) << slurp(err);
  for (const char* format : {"auto", "nmea", "stamped"}) {
    EXPECT_EQ(run("--input /dev/null --output " + csv.string() + " --format " + format, err), 0) << slurp(err);
    EXPECT_NE(slurp(err).find("input: lines 0"), std::string::npos) << slurp(err);
  }
  EXPECT_EQ(slurp(csv).find('\n'), slurp(csv).size() - 1);
  fs::remove(err);
  fs::remove(csv);
}

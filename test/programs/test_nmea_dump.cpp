// nmea_dump contract: one JSON object per non-empty, non-comment line; exit codes 0 (input read
// to the end, all output written), 1 (I/O error, with the path and the reason on stderr),
// 2 (usage). Runs the built example program; without it the tests skip, or fail under
// USV_FUSION_REQUIRE_ALL=1 (require_input.hpp).
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "support/require_input.hpp"

namespace fs = std::filesystem;

namespace {
const fs::path kExe = fs::path(USV_FUSION_BINARY_DIR) / "examples" / "nmea_dump";

#define REQUIRE_NMEA_DUMP() USV_FUSION_REQUIRE_INPUT(fs::exists(kExe), "nmea_dump not built at " << kExe.string())

fs::path scratch(const std::string& name) {
  return fs::temp_directory_path() / ("nmea_dump_" + std::to_string(::getpid()) + "_" + name);
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

struct DumpRun {
  int status = -1;  // exit status, -1 when it did not exit normally
  std::vector<std::string> lines;
  std::string err;
};

/// Runs "nmea_dump <args>" with `redirects` (e.g. "< file", "> /dev/full"); stdout and stderr
/// captured unless redirected.
DumpRun run_raw(const std::string& args, const std::string& redirects) {
  const fs::path out = scratch("out.txt"), err = scratch("err.txt");
  std::string cmd = kExe.string() + " " + args + " " + redirects;
  if (redirects.find('>') == std::string::npos) cmd += " > " + out.string();
  cmd += " 2> " + err.string();
  const int rc = std::system(cmd.c_str());
  DumpRun r;
  r.status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  r.lines = split_lines(slurp(out));
  r.err = slurp(err);
  fs::remove(out);
  fs::remove(err);
  return r;
}

DumpRun run_dump(const std::string& args, const std::string& input) {
  const fs::path in = scratch("in.txt");
  { std::ofstream(in, std::ios::binary) << input; }
  DumpRun r = run_raw(args, "< " + in.string());
  fs::remove(in);
  return r;
}
}  // namespace

TEST(NmeaDump, Contract) {
  REQUIRE_NMEA_DUMP();
  const std::string input =
      "# a comment\n"
      "\n"
      "12.5 gps $GPGGA,,,,,,0,,,,M,,M,,*66\r\n"
      "$GPGGA,132820.60,4134.49821229,N,09345.03351845,W,2,09,1.0,278.020,M,-31.442,M,7.6,0133*7E\n"
      "$HEHDT,4.0,T*2C\n"
      "$HEHDT,4.0,T\n"
      "$GPGSV,3,2,12,18,50,135,50,19,15,291,46,21,59,069,51,22,30,169,49*75\n"
      "13.0 compass $HCHDG,100.0,2.0,W,5.0,E*56\n"
      "$GPRMC,093802,A,5213.1439,N,02100.6511,E,000.0,226.0,160305,004.2,W,D*07\n"
      "garbage\n";
  const DumpRun r = run_dump("", input);
  EXPECT_EQ(r.status, 0);
  EXPECT_EQ(r.err, "");
  ASSERT_EQ(r.lines.size(), 8u);
  EXPECT_EQ(r.lines[0],
            R"({"line":3,"t":12.5,"source":"gps","ok":true,"talker":"GP","type":"GGA","utc_s":null,"lat":null,"lon":null,"fix_quality":0,"num_sats":null,"hdop":null,"alt_m":null})");
  EXPECT_NE(r.lines[1].find(R"({"line":4,"ok":true,"talker":"GP","type":"GGA","utc_s":48500.6,"lat":41.5749702048)"), std::string::npos) << r.lines[1];
  EXPECT_NE(r.lines[1].find(R"(,"lon":-93.7505586408)"), std::string::npos) << r.lines[1];
  EXPECT_NE(r.lines[1].find(R"(,"fix_quality":2,"num_sats":9,"hdop":1,"alt_m":278.02})"), std::string::npos) << r.lines[1];
  // a sentence that fails validation still shows its talker and type
  EXPECT_EQ(r.lines[2], R"({"line":5,"ok":false,"error":"checksum","talker":"HE","type":"HDT"})");
  EXPECT_EQ(r.lines[3], R"({"line":6,"ok":false,"error":"no_checksum","talker":"HE","type":"HDT"})");
  EXPECT_EQ(r.lines[4], R"({"line":7,"ok":false,"error":"unsupported","talker":"GP","type":"GSV"})");
  EXPECT_EQ(r.lines[5], R"({"line":8,"t":13,"source":"compass","ok":true,"talker":"HC","type":"HDG","heading_mag_deg":100,"deviation_deg":-2,"variation_deg":5,"heading_true_deg":103})");
  EXPECT_NE(r.lines[6].find(R"("mag_var_deg":-4.2)"), std::string::npos) << r.lines[6];
  // neither NMEA nor a log line: its own error (was `framing`, and `bad_time` after a digit)
  EXPECT_EQ(r.lines[7], R"({"line":10,"ok":false,"error":"not_nmea"})");
  // lenient: the sentence without a checksum is accepted
  const DumpRun l = run_dump("--lenient", "$HEHDT,4.0,T\n");
  ASSERT_EQ(l.lines.size(), 1u);
  EXPECT_EQ(l.lines[0], R"({"line":1,"ok":true,"talker":"HE","type":"HDT","heading_true_deg":4})");
}

TEST(NmeaDump, ErrorsAndCountsOfIssues7And10) {
  REQUIRE_NMEA_DUMP();
  const DumpRun r = run_dump("",
                             "1.7,-30.40,M,-13.9,M,,*7D\n"
                             "nan gps $GPGGA,,,,,,0,,,,M,,M,,*66\n"
                             "$GPGSA,A,3,25,32,,,,,,,,,,,5.1,1.3,4.9,3.3*3D\n"
                             "$GPRMC,212607.891,V,,,,,,,181207,0,N*5C\n"
                             "$GPGGA,000012.00,8960.0000,N,00000.0000,E,0,00,99.9,,M,,M,,*60\n"
                             "$GPGGA,132820.60,41x4.4982,N,09345.0335,W,2,09,1.0,278.0,M,-31.4,M,,*00\r"
                             "$GNGSA,A,3,44,34,25,,,,,,,,,,2.5,1.7,1.8,4*3C\r\n");
  EXPECT_EQ(r.status, 0) << r.err;
  ASSERT_EQ(r.lines.size(), 7u);
  EXPECT_EQ(r.lines[0], R"({"line":1,"ok":false,"error":"not_nmea"})");
  EXPECT_EQ(r.lines[1], R"({"line":2,"ok":false,"error":"bad_time"})");
  EXPECT_EQ(r.lines[2], R"({"line":3,"ok":true,"talker":"GP","type":"GSA","fix_type":3,"pdop":5.1,"hdop":1.3,"vdop":4.9,"system_id":null,"unknown_trailing":1})");
  EXPECT_NE(r.lines[3].find(R"("ok":true,"talker":"GP","type":"RMC")"), std::string::npos) << r.lines[3];
  EXPECT_NE(r.lines[3].find(R"("mag_var_deg":null,"mode":null,"nav_status":null,"informative_dropped":1})"), std::string::npos) << r.lines[3];
  EXPECT_EQ(r.lines[4], R"({"line":5,"ok":false,"error":"bad_coordinate","talker":"GP","type":"GGA"})");
  EXPECT_EQ(r.lines[5], R"({"line":6,"ok":false,"error":"checksum","talker":"GP","type":"GGA"})");  // CR-only line end
  EXPECT_EQ(r.lines[6], R"({"line":7,"ok":true,"talker":"GN","type":"GSA","fix_type":3,"pdop":2.5,"hdop":1.7,"vdop":1.8,"system_id":4})");
}

TEST(NmeaDump, ExitCodes) {
  REQUIRE_NMEA_DUMP();
  const fs::path in = scratch("ok.log");
  { std::ofstream(in, std::ios::binary) << "$HEHDT,4.0,T*2B\n"; }
  // 0: read to the end, all written (from a file, from "-" = standard input)
  DumpRun r = run_raw(in.string(), "");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.lines.size(), 1u);
  EXPECT_EQ(r.err, "");
  r = run_raw("-", "< " + in.string());
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.lines.size(), 1u);
  // 1: a directory (it opens, but read() fails): the path and the reason
  r = run_raw(fs::temp_directory_path().string(), "");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("cannot read " + fs::temp_directory_path().string()), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("Is a directory"), std::string::npos) << r.err;
  r = run_raw("", "< " + fs::temp_directory_path().string());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("cannot read standard input: Is a directory"), std::string::npos) << r.err;
  // 1: a file that does not exist
  r = run_raw("/nonexistent/nmea.log", "");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("cannot open /nonexistent/nmea.log: No such file or directory"), std::string::npos) << r.err;
  // 1: output that cannot be written (a full disk), or a closed standard output
  if (fs::exists("/dev/full")) {
    r = run_raw(in.string(), "> /dev/full");
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.err.find("error writing standard output: No space left on device"), std::string::npos) << r.err;
  }
  r = run_raw(in.string(), ">&-");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("error writing standard output"), std::string::npos) << r.err;
  // 2: usage errors
  for (const std::string& args : std::vector<std::string>{"--bogus", in.string() + " " + in.string(), "-x " + in.string()}) {
    r = run_raw(args, "< /dev/null");
    EXPECT_EQ(r.status, 2) << args;
    EXPECT_NE(r.err.find("usage: nmea_dump"), std::string::npos) << args;
    EXPECT_TRUE(r.lines.empty()) << args;
  }
  // --help: usage on standard output, 0
  r = run_raw("--help", "");
  EXPECT_EQ(r.status, 0);
  ASSERT_EQ(r.lines.size(), 1u);
  EXPECT_EQ(r.lines[0].rfind("usage: nmea_dump", 0), 0u);
  fs::remove(in);
}

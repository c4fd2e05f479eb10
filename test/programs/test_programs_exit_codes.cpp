// The exit status of every program, as the README documents it (program/exit_codes.hpp):
//   0 success; 1 an input/output error or a failed run (path and reason on standard error);
//   2 a usage or configuration error. CLI11's own codes (105-114) never leak out.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "support/program_runner.hpp"

namespace fs = std::filesystem;
using usv_fusion::test::example_program;
using usv_fusion::test::RunOptions;
using usv_fusion::test::ScratchDir;

namespace {

const fs::path kBadInput = fs::path(USV_FUSION_TEST_DATA_DIR) / "bad_input";
const std::string kLog = (kBadInput / "base.log").string();
const std::string kBadConfig = (kBadInput / "config" / "duplicate_section.yaml").string();
// Item 4: these aborted every program that loads a configuration.
const std::string kNonScalarKey = (kBadInput / "config" / "nonscalar_key_in_section.yaml").string();
const std::string kConfigDir = (kBadInput / "config").string();

struct Case {
  Case(std::vector<std::string> a, int code, std::string s, std::string out = {})
      : args(std::move(a)), exit_code(code), says(std::move(s)), stdout_path(std::move(out)) {}
  std::vector<std::string> args;
  int exit_code;
  std::string says;          // in standard error (or standard output for --help)
  std::string stdout_path;   // empty: captured
};

void check(const std::string& program, const std::vector<Case>& cases) {
  const fs::path exe = example_program(program);
  for (const Case& c : cases) {
    RunOptions o;
    o.stdout_path = c.stdout_path;
    const auto r = usv_fusion::test::run_program(exe, c.args, o);
    std::string cmd = program;
    for (const auto& a : c.args) cmd += " " + a;
    EXPECT_EQ(r.exit_code, c.exit_code) << cmd << ": " << r.describe();
    EXPECT_NE((r.err + r.out).find(c.says), std::string::npos) << cmd << ": " << r.err;
  }
}

}  // namespace

TEST(ExitCodes, FuseLog) {
  USV_FUSION_REQUIRE_PROGRAM(example_program("fuse_log"));
  ScratchDir d("exit_fuse");
  const std::string out = (d / "x.csv").string();
  check("fuse_log", {
                        {{"--input", kLog, "--output", out}, 0, "rows written"},
                        {{"--help"}, 0, "--input"},
                        {{"--output", out}, 2, "--input is required"},
                        {{"--input", kLog, "--output", out, "--bogus"}, 2, "--bogus"},
                        {{"--input", kLog, "--output", out, "--rate", "1e9"}, 2, "outside [0.001, 1000] Hz"},
                        {{"--input", kLog, "--output", out, "--config", kBadConfig}, 2, "appears twice"},
                        {{"--input", kLog, "--output", out, "--config", kNonScalarKey}, 2, "not a plain name"},
                        {{"--input", kLog, "--output", out, "--config", kConfigDir}, 2, "Is a directory"},
                        {{"--input", kLog, "--output", kLog}, 2, "is the input"},
                        {{"--input", d.path().string(), "--output", out}, 1, "Is a directory"},
                        {{"--input", kLog, "--output", "/dev/full"}, 1, "No space left on device"},
                    });
}

TEST(ExitCodes, SimulateScenarios) {
  USV_FUSION_REQUIRE_PROGRAM(example_program("simulate_scenarios"));
  ScratchDir d("exit_sim");
  { std::ofstream(d / "file") << "x"; }
  check("simulate_scenarios", {
                                  {{"--help"}, 0, "--out"},
                                  {{}, 2, "--out is required"},
                                  {{"--out", (d / "o").string(), "--seeds", "0"}, 2, "--seeds"},
                                  {{"--out", (d / "o").string(), "--bogus"}, 2, "--bogus"},
                                  {{"--out", (d / "o").string(), "--config", kBadConfig}, 2, "appears twice"},
                                  {{"--out", (d / "o").string(), "--config", kNonScalarKey}, 2, "not a plain name"},
                                  {{"--out", (d / "o").string(), "--config", kConfigDir}, 2, "Is a directory"},
                                  {{"--out", (d / "file").string(), "--seeds", "1", "--no-plots"}, 1, "file"},
                              });
}

TEST(ExitCodes, OutageStudy) {
  USV_FUSION_REQUIRE_PROGRAM(example_program("outage_study"));
  check("outage_study", {
                            {{"--help"}, 0, "--seeds"},
                            {{"--seeds", "0"}, 2, "--seeds"},
                            {{"--bogus"}, 2, "--bogus"},
                            {{"--config", kBadConfig}, 2, "appears twice"},
                            {{"--config", kNonScalarKey}, 2, "not a plain name"},
                            {{"--config", kConfigDir}, 2, "Is a directory"},
                            {{"--seeds", "1"}, 1, "outage_study: error writing standard output: No space left on device",
                             "/dev/full"},
                            {{"--seeds", "1"}, 0, "outage error above 10 m"},
                        });
}

TEST(ExitCodes, AtSeaStudy) {
  USV_FUSION_REQUIRE_PROGRAM(example_program("at_sea_study"));
  ScratchDir d("exit_at_sea");
  check("at_sea_study", {
                            {{"--help"}, 0, "--seeds"},
                            {{"--seeds", "0"}, 2, "--seeds"},
                            {{"--bogus"}, 2, "--bogus"},
                            {{"--effects", "waves,bogus"}, 2, "bogus"},
                            {{"--config", kBadConfig}, 2, "appears twice"},
                            {{"--config", kConfigDir}, 2, "Is a directory"},
                            {{"--write-log", "/dev/full"}, 1, "cannot write '/dev/full': No space left on device"},
                            {{"--write-log", d.path().string()}, 1, "Is a directory"},
                        });
  EXPECT_TRUE(d.files().empty());
}

// nmea_dump is the nmea engineer's; its codes follow the same scheme.
TEST(ExitCodes, NmeaDump) {
  USV_FUSION_REQUIRE_PROGRAM(example_program("nmea_dump"));
  ScratchDir d("exit_dump");
  check("nmea_dump", {
                         {{kLog}, 0, "\"ok\":true"},
                         {{"--bogus"}, 2, "usage"},
                         {{kLog, kLog}, 2, "usage"},
                         {{(d / "missing.log").string()}, 1, "No such file or directory"},
                         {{d.path().string()}, 1, "Is a directory"},
                         {{kLog}, 1, "No space left on device", "/dev/full"},
                     });
}

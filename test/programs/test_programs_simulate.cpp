// Issue 10 at the program level, simulate_scenarios: the results folder reaches the plot script
// as one argument without a shell (item 2), plotting failures and write failures are exit
// status 1 naming the cause, and no half file or temporary is left (item 10).
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "support/program_runner.hpp"

namespace fs = std::filesystem;
using usv_fusion::test::example_program;
using usv_fusion::test::RunOptions;
using usv_fusion::test::ScratchDir;
using usv_fusion::test::slurp;

namespace {

const fs::path kExe = example_program("simulate_scenarios");
const fs::path kFakePlot = fs::path(USV_FUSION_TEST_DATA_DIR) / "bad_input" / "fake_plot.py";
const std::vector<std::string> kQuick = {"--seeds", "1", "--sea-seeds", "1", "--threads", "1", "--no-ekf", "--no-paper-model"};

std::vector<std::string> args_for(const fs::path& out, std::vector<std::string> extra = {}) {
  std::vector<std::string> a{"--out", out.string()};
  a.insert(a.end(), kQuick.begin(), kQuick.end());
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

/// Every file under dir whose name holds ".tmp." (a temporary left behind).
std::vector<std::string> temporaries(const fs::path& dir) {
  std::vector<std::string> t;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.path().filename().string().find(".tmp.") != std::string::npos) t.push_back(e.path().string());
  return t;
}

}  // namespace

TEST(SimulateScenariosBadInput, Item2_TheResultsFolderIsOneArgumentNeverShellSyntax) {
  USV_FUSION_REQUIRE_PROGRAM(kExe);
  ScratchDir d("sim_inject");
  for (const char* name : {"out'; touch PWNED; echo '", "with space \"and\" $(touch PWNED2) `touch PWNED3`"}) {
    const fs::path out = d / name;
    RunOptions o;
    o.cwd = d.path().string();
    o.env = {{"USV_FUSION_PLOT_SCRIPT", kFakePlot.string()}, {"USV_FAKE_PLOT_RECORD", (d / "argv.json").string()}};
    const auto r = usv_fusion::test::run_program(kExe, args_for(out), o);
    ASSERT_EQ(r.exit_code, 0) << name << ": " << r.describe();
    const auto argv = nlohmann::json::parse(slurp(d / "argv.json"));
    ASSERT_EQ(argv.size(), 2u) << argv.dump();
    EXPECT_EQ(argv[0].get<std::string>(), kFakePlot.string());
    EXPECT_EQ(argv[1].get<std::string>(), out.string()) << "the path did not arrive as it was given";
    EXPECT_TRUE(fs::exists(out / "summary.json"));
    for (const char* pwned : {"PWNED", "PWNED2", "PWNED3"}) EXPECT_FALSE(fs::exists(d / pwned)) << "shell injection: " << pwned;
    fs::remove(d / "argv.json");
  }
}

TEST(SimulateScenariosBadInput, Item2_APlottingFailureIsExitStatus1WithTheReason) {
  USV_FUSION_REQUIRE_PROGRAM(kExe);
  ScratchDir d("sim_plotfail");
  RunOptions o;
  o.env = {{"USV_FUSION_PLOT_SCRIPT", kFakePlot.string()}, {"USV_FAKE_PLOT_RECORD", (d / "argv.json").string()},
           {"USV_FAKE_PLOT_EXIT", "3"}};
  auto r = usv_fusion::test::run_program(kExe, args_for(d / "out"), o);
  EXPECT_EQ(r.exit_code, 1) << r.describe();
  EXPECT_NE(r.err.find("plotting failed"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("exit status 3"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(d / "out" / "summary.json")) << "the CSVs and summary stay written";
  o.env = {{"USV_FUSION_PLOT_SCRIPT", (d / "no_such_script.py").string()}};
  r = usv_fusion::test::run_program(kExe, args_for(d / "out2"), o);
  EXPECT_EQ(r.exit_code, 1) << r.describe();
  EXPECT_NE(r.err.find("plotting failed"), std::string::npos) << r.err;
}

TEST(SimulateScenariosBadInput, Item10_AFileSizeLimitIsExitStatus1NamingTheFileAndLeavesNoHalfFile) {
  USV_FUSION_REQUIRE_PROGRAM(kExe);
  ScratchDir d("sim_fsize");
  RunOptions o;
  o.file_size_limit_bytes = 200000;  // scenario 1's truth.csv (the first file) is larger
  const auto r = usv_fusion::test::run_program(kExe, args_for(d / "out", {"--no-plots"}), o);
  EXPECT_EQ(r.exit_code, 1) << r.describe();
  EXPECT_NE(r.err.find("cannot write '" + (d / "out").string()), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("': File too large"), std::string::npos) << r.err;
  EXPECT_EQ(temporaries(d.path()), std::vector<std::string>{});
  for (const auto& e : fs::recursive_directory_iterator(d.path()))  // what was written is whole
    if (e.is_regular_file()) {
      const std::string text = slurp(e.path());
      EXPECT_TRUE(text.empty() || text.back() == '\n') << e.path() << " was cut mid-line";
    }
}

TEST(SimulateScenariosBadInput, Item10_AnOutputFolderThatCannotBeMadeIsExitStatus1) {
  USV_FUSION_REQUIRE_PROGRAM(kExe);
  ScratchDir d("sim_outfile");
  { std::ofstream(d / "a_file") << "x"; }
  const auto r = usv_fusion::test::run_program(kExe, args_for(d / "a_file", {"--no-plots"}));
  EXPECT_EQ(r.exit_code, 1) << r.describe();
  EXPECT_NE(r.err.find("a_file"), std::string::npos) << r.err;
  EXPECT_EQ(slurp(d / "a_file"), "x");
}

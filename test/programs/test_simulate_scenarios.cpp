// Issue 4: the paper's Section V as a regression test. A reduced Monte Carlo (10 seeds) of both
// scenarios must keep fused position and heading RMSE at most 50 % of raw; simulate_scenarios
// writes the contracted folder (summary.json keys, CSVs), Section V on paper_conditions() and
// the at-sea criteria (summary.json "at_sea") on the embedded defaults.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <unistd.h>

#include "usv_fusion/eval/monte_carlo.hpp"
#include "usv_fusion/sim/scenarios.hpp"

namespace fs = std::filesystem;
using namespace usv_fusion;

TEST(SectionV, ReducedMonteCarloHalvesTheErrors) {
  eval::RunOptions o;
  o.run_ekf = true;
  for (const sim::Scenario& sc : sim::paper_scenarios()) {
    const eval::ScenarioSummary m = eval::run_monte_carlo(sc, o, 10, 2);
    ASSERT_EQ(m.raw_pos.n(), 10u);
    const double pos = m.ukf.pos.mean() / m.raw_pos.mean(), hdg = m.ukf.hdg.mean() / m.raw_hdg.mean();
    RecordProperty(sc.name + "_pos_ratio", std::to_string(pos));
    RecordProperty(sc.name + "_hdg_ratio", std::to_string(hdg));
    EXPECT_LE(pos, 0.5) << sc.name << ": position " << m.raw_pos.mean() << " -> " << m.ukf.pos.mean() << " m";
    EXPECT_LE(hdg, 0.5) << sc.name << ": heading " << m.raw_hdg.mean() << " -> " << m.ukf.hdg.mean() << " deg";
    EXPECT_LE(m.ekf.pos.mean() / m.raw_pos.mean(), 0.5) << sc.name << ": EKF on the same model";
    EXPECT_EQ(m.ukf.rejected_sentences, 0u);
    EXPECT_EQ(m.ukf.filter_faults, 0u);
    // Nothing is lost: the decoder saw exactly the sentences the simulator wrote.
    const auto& s = m.first.sim;
    EXPECT_EQ(m.first.ukf.replay.lines, s.gga + s.rmc + s.hdg + s.vnymr);
  }
}

TEST(SectionV, SimulateScenariosWritesTheContractedFolder) {
  const fs::path exe = fs::path(USV_FUSION_BINARY_DIR) / "examples" / "simulate_scenarios";
  if (!fs::exists(exe)) GTEST_SKIP() << "simulate_scenarios not built at " << exe.string();
  const fs::path out = fs::temp_directory_path() / ("simulate_scenarios_" + std::to_string(::getpid()));
  const std::string cmd = exe.string() + " --out " + out.string() + " --seeds 2 --sea-seeds 2 --no-plots 2> /dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  std::ifstream in(out / "summary.json");
  ASSERT_TRUE(in) << "summary.json missing";
  const nlohmann::json j = nlohmann::json::parse(in);
  for (const char* sc : {"scenario1", "scenario2"}) {
    ASSERT_TRUE(j.contains(sc)) << sc;
    const auto& s = j[sc];
    EXPECT_EQ(s["seeds"].get<int>(), 2);
    for (const char* k : {"pos_rmse_raw", "pos_rmse_fused", "hdg_rmse_raw", "hdg_rmse_fused"}) {
      ASSERT_TRUE(s.contains(k)) << sc << "." << k;
      EXPECT_GT(s[k].get<double>(), 0.0) << sc << "." << k;
    }
    EXPECT_LT(s["pos_rmse_fused"].get<double>(), s["pos_rmse_raw"].get<double>());
    for (const char* f : {"truth.csv", "raw_gps.csv", "raw_compass.csv", "fused_ukf.csv", "fused_ekf.csv",
                          "rmse_over_time.csv", "seeds.csv", "seed0.log"})
      EXPECT_TRUE(fs::exists(out / sc / f)) << sc << "/" << f;
  }
  EXPECT_TRUE(fs::exists(out / "summary.md"));
  // Section V ran on the paper's conditions: its fused position is well under half of raw (on the
  // at-sea defaults, which expect correlated GPS error, it is ~1/3).
  EXPECT_NE(j["section_v_engine"].get<std::string>().find("paper_conditions"), std::string::npos);
  EXPECT_LT(j["scenario1"]["pos_rmse_fused"].get<double>(), 0.25 * j["scenario1"]["pos_rmse_raw"].get<double>());
  // At sea: both scenarios, the five criteria with per-seed pass counts, on the embedded defaults.
  ASSERT_TRUE(j.contains("at_sea"));
  const auto& sea = j["at_sea"];
  EXPECT_EQ(sea["seeds"].get<int>(), 2);
  EXPECT_NE(sea["engine"].get<std::string>().find("embedded defaults"), std::string::npos);
  for (const char* sc : {"scenario1", "scenario2"}) {
    ASSERT_TRUE(sea.contains(sc)) << sc;
    const auto& s = sea[sc];
    for (const char* c : {"fused_within_floor", "nees_in_range", "heading_reduced", "not_worse_than_gps", "no_resets"}) {
      ASSERT_TRUE(s["criteria"].contains(c)) << sc << "." << c;
      EXPECT_EQ(s["criteria"][c]["seeds"].get<int>(), 2);
      const int pass = s["criteria"][c]["seeds_passing"].get<int>();
      EXPECT_TRUE(pass >= 0 && pass <= 2);
      EXPECT_EQ(s["criteria"][c]["every_seed"].get<bool>(), pass == 2);
      ASSERT_TRUE(s["criteria"][c].contains("verdict")) << sc << "." << c;
    }
    // Criterion 1's bound: the optimal filter on the same seeds' errors, below the floor on average.
    EXPECT_GT(s["optimal_over_floor"]["mean"].get<double>(), 0.5) << sc;
    EXPECT_LT(s["optimal_over_floor"]["mean"].get<double>(), 1.0) << sc;
    for (const char* k : {"fused_over_floor", "nees_pos", "heading_over_raw_compass", "fused_over_raw_gps"}) {
      ASSERT_TRUE(s.contains(k)) << sc << "." << k;
      EXPECT_GT(s[k]["mean"].get<double>(), 0.0) << sc << "." << k;
      EXPECT_GE(s[k]["max"].get<double>(), s[k]["mean"].get<double>()) << sc << "." << k;
    }
    EXPECT_EQ(s["resets"].get<int>(), 0) << sc;
    EXPECT_LT(s["heading_over_raw_compass"]["max"].get<double>(), 0.75) << sc;
    EXPECT_TRUE(fs::exists(out / "at_sea" / (std::string(sc) + "_seeds.csv"))) << sc;
  }
  std::ifstream md(out / "summary.md");
  const std::string text((std::istreambuf_iterator<char>(md)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("# At sea: the five criteria"), std::string::npos);
  EXPECT_NE(text.find("1. mean fused position RMSE / floor <= 1.10 x the optimal filter's"), std::string::npos);
  fs::remove_all(out);
}

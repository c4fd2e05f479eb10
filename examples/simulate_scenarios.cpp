// simulate_scenarios: the paper's Section V and the "at sea" Monte Carlo through the
// product's own path.
//   simulate_scenarios --out DIR [--seeds N] [--sea-seeds N] [--threads N] [--config YAML] [--no-plots]
// Section V, for each scenario: a Monte Carlo over seeds of Simulator -> timestamped log ->
// SampleDecoder -> FusionEngine (UKF; and the EKF and the paper's 5-state UKF on the same log),
// under the paper's conditions (the simulator's defaults) with the engine on paper_conditions()
// (engine/config/presets.hpp). At sea (eval/at_sea.hpp): both scenarios with every
// standard at-sea effect, --sea-seeds seeds, the engine on its embedded defaults (EngineConfig{},
// tuned for a consumer receiver at sea), scored by the five criteria. With --config
// both parts use that file. Writes CSVs of truth, raw and fused (seed 0), RMSE over time across
// seeds, per-seed RMSEs, at_sea/<scenario>_seeds.csv and _seed0_{fused,gps}.csv, summary.json ("scenario1", "scenario2",
// "at_sea"), summary.md, and the figures (scripts/plot_results.py, matplotlib, run without a shell).
// Every file is written whole or not at all (program/output_file.hpp). Exit status
// (program/exit_codes.hpp): 0 done; 1 a file cannot be written or plotting failed (path and reason on
// standard error; the files written before stay complete); 2 usage or configuration error.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <string>
#include <thread>
#include <unistd.h>

#include "usv_fusion/engine/config/presets.hpp"
#include "usv_fusion/engine/config/yaml.hpp"
#include "usv_fusion/eval/at_sea.hpp"
#include "usv_fusion/eval/monte_carlo.hpp"
#include "usv_fusion/program/cli.hpp"
#include "usv_fusion/program/exit_codes.hpp"
#include "usv_fusion/program/output_file.hpp"
#include "usv_fusion/program/run_program.hpp"
#include "usv_fusion/replay/log.hpp"
#include "usv_fusion/sim/scenarios.hpp"

namespace fs = std::filesystem;
using namespace usv_fusion;

namespace {

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

/// Writes the file at p with fill(std::ostream&): complete, or not at all (program::Error names it).
template <class Fill> void write_file(const fs::path& p, Fill&& fill) {
  program::OutputFile f(p.string());
  fill(f.stream());
  f.commit();
}

void write_tracks(const fs::path& dir, const eval::RunResult& r) {
  write_file(dir / "truth.csv", [&](std::ostream& o) {
    o << "t,lat,lon,east,north,ve,vn,heading_deg\n";
    char b[256];
    for (const auto& s : r.truth) {
      std::snprintf(b, sizeof b, "%.2f,%.9f,%.9f,%.3f,%.3f,%.4f,%.4f,%.3f\n", s.t, s.lat_deg, s.lon_deg, s.east_m,
                    s.north_m, s.ve_mps, s.vn_mps, s.heading_deg);
      o << b;
    }
  });
  write_file(dir / "raw_gps.csv", [&](std::ostream& o) {
    o << "t,east,north,pos_err\n";
    char b[128];
    for (const auto& p : r.raw_gps) {
      std::snprintf(b, sizeof b, "%.3f,%.3f,%.3f,%.3f\n", p.t, p.east_m, p.north_m, p.err);
      o << b;
    }
  });
  write_file(dir / "raw_compass.csv", [&](std::ostream& o) {
    o << "t,heading_deg,hdg_err_deg\n";
    char b[128];
    for (const auto& p : r.raw_compass) {
      std::snprintf(b, sizeof b, "%.3f,%.3f,%.3f\n", p.t, p.heading_deg, p.err_deg);
      o << b;
    }
  });
  auto fused = [&](const char* name, const eval::FilterScore& f) {
    write_file(dir / name, [&](std::ostream& o) {
    o << "t,east,north,heading_deg,pos_err,hdg_err_deg,vel_err,std_east,std_north,std_heading_deg,dead_reckoning\n";
    char b[256];
    for (const auto& p : f.track) {
      std::snprintf(b, sizeof b, "%.2f,%.3f,%.3f,%.3f,%.3f,%.3f,%.4f,%.3f,%.3f,%.3f,%d\n", p.t, p.east_m, p.north_m,
                    p.heading_deg, p.pos_err, p.hdg_err_deg, p.vel_err, p.std_east, p.std_north, p.std_heading_deg,
                    p.dead_reckoning ? 1 : 0);
      o << b;
    }
    });
  };
  fused("fused_ukf.csv", r.ukf);
  if (!r.ekf.track.empty()) fused("fused_ekf.csv", r.ekf);
  if (!r.paper.track.empty()) fused("fused_paper_ukf.csv", r.paper);
}

void write_over_time(const fs::path& dir, const eval::ScenarioSummary& m) {
  write_file(dir / "rmse_over_time.csv", [&](std::ostream& o) {
  o << "t,raw_pos,ukf_pos,ekf_pos,paper_pos,raw_hdg,ukf_hdg,ekf_hdg,paper_hdg\n";
  const std::size_t n = m.ukf.pos_t.size();
  auto v = [](const eval::RmseOverTime& s, std::size_t k) -> std::string {
    return (k < s.size() && s.at(k).n) ? fmt("%.4f", s.at(k).value()) : std::string();
  };
  for (std::size_t k = 0; k < n; ++k)
    o << fmt("%.1f", m.ukf.pos_t.time(k)) << "," << v(m.raw_pos_t, k) << "," << v(m.ukf.pos_t, k) << ","
      << v(m.ekf.pos_t, k) << "," << v(m.paper.pos_t, k) << "," << v(m.raw_hdg_t, k) << "," << v(m.ukf.hdg_t, k)
      << "," << v(m.ekf.hdg_t, k) << "," << v(m.paper.hdg_t, k) << "\n";
  });
}

void write_seeds(const fs::path& dir, const eval::ScenarioSummary& m) {
  write_file(dir / "seeds.csv", [&](std::ostream& o) {
  o << "seed,raw_pos,ukf_pos,ekf_pos,paper_pos,raw_hdg,ukf_hdg,ekf_hdg,paper_hdg,raw_vel,ukf_vel,ukf_nees_pos\n";
  auto at = [](const eval::Spread& s, std::size_t i) { return i < s.n() ? fmt("%.4f", s.values[i]) : std::string(); };
  for (std::size_t i = 0; i < m.raw_pos.n(); ++i)
    o << i << "," << at(m.raw_pos, i) << "," << at(m.ukf.pos, i) << "," << at(m.ekf.pos, i) << "," << at(m.paper.pos, i)
      << "," << at(m.raw_hdg, i) << "," << at(m.ukf.hdg, i) << "," << at(m.ekf.hdg, i) << "," << at(m.paper.hdg, i)
      << "," << at(m.raw_vel, i) << "," << at(m.ukf.vel, i) << "," << at(m.ukf.nees_pos, i) << "\n";
  });
}

nlohmann::json spread_json(const eval::Spread& s) {
  return {{"mean", s.mean()}, {"std", s.stddev()}, {"min", s.min()}, {"max", s.max()}};
}

nlohmann::json filter_json(const eval::FilterSummary& f, const eval::ScenarioSummary& m) {
  return {{"pos_rmse", spread_json(f.pos)},
          {"vel_rmse", spread_json(f.vel)},
          {"hdg_rmse", spread_json(f.hdg)},
          {"pos_reduction_pct", 100.0 * (1.0 - f.pos.mean() / m.raw_pos.mean())},
          {"hdg_reduction_pct", 100.0 * (1.0 - f.hdg.mean() / m.raw_hdg.mean())},
          {"nees_pos", spread_json(f.nees_pos)},
          {"max_pos_err_m", spread_json(f.max_pos_err)},
          {"gps_gated", f.gps_gated},
          {"compass_gated", f.compass_gated},
          {"resets", f.resets},
          {"filter_faults", f.filter_faults},
          {"rejected_sentences", f.rejected_sentences}};
}

nlohmann::json scenario_json(const eval::ScenarioSummary& m, const sim::Scenario& sc) {
  nlohmann::json j = {{"seeds", m.seeds},
                      {"description", sc.description},
                      {"duration_s", m.duration_s},
                      {"pos_rmse_raw", m.raw_pos.mean()},
                      {"pos_rmse_fused", m.ukf.pos.mean()},
                      {"hdg_rmse_raw", m.raw_hdg.mean()},
                      {"hdg_rmse_fused", m.ukf.hdg.mean()},
                      {"vel_rmse_raw", m.raw_vel.mean()},
                      {"vel_rmse_fused", m.ukf.vel.mean()},
                      {"pos_rmse_raw_std", m.raw_pos.stddev()},
                      {"pos_rmse_fused_std", m.ukf.pos.stddev()},
                      {"hdg_rmse_raw_std", m.raw_hdg.stddev()},
                      {"hdg_rmse_fused_std", m.ukf.hdg.stddev()},
                      {"pos_reduction_pct", 100.0 * (1.0 - m.ukf.pos.mean() / m.raw_pos.mean())},
                      {"hdg_reduction_pct", 100.0 * (1.0 - m.ukf.hdg.mean() / m.raw_hdg.mean())},
                      {"ukf", filter_json(m.ukf, m)},
                      {"runtime_s", m.runtime_s}};
  if (m.ekf.pos.n()) {
    j["ekf"] = filter_json(m.ekf, m);
    j["ukf_vs_ekf_pos_pct"] = 100.0 * (1.0 - m.ukf.pos.mean() / m.ekf.pos.mean());
    j["ukf_vs_ekf_hdg_pct"] = 100.0 * (1.0 - m.ukf.hdg.mean() / m.ekf.hdg.mean());
  }
  if (m.paper.pos.n()) j["paper_model_ukf"] = filter_json(m.paper, m);
  nlohmann::json wp = nlohmann::json::array();
  for (std::size_t i = 0; i < sc.waypoints.size(); ++i)
    wp.push_back({{"lat", sc.waypoints[i].lat_deg},
                  {"lon", sc.waypoints[i].lon_deg},
                  {"name", i < sc.waypoint_names.size() ? sc.waypoint_names[i] : ""}});
  j["waypoints"] = wp;
  return j;
}

std::string pm(const eval::Spread& s, const char* f) { return fmt(f, s.mean()) + " ± " + fmt(f, s.stddev()); }

std::string markdown(const std::vector<std::pair<eval::ScenarioSummary, sim::Scenario>>& all, const std::string& engine_name) {
  std::ostringstream o;
  const int seeds = all.empty() ? 0 : all.front().first.seeds;
  o << "# Section V results: raw sensors against fused (mean ± std over " << seeds << " seeds)\n\n";
  o << "The paper's conditions (white GPS noise, level hull, no latency); engine: " << engine_name << ".\n\n";
  o << "| scenario | quantity | raw | fused (UKF) | reduction | EKF (same model) | paper's 5-state UKF |\n";
  o << "|---|---|---|---|---|---|---|\n";
  for (const auto& [m, sc] : all) {
    auto row = [&](const char* q, const eval::Spread& raw, const eval::Spread& ukf, const eval::Spread& ekf,
                   const eval::Spread& paper, const char* f) {
      o << "| " << sc.name << " | " << q << " | " << pm(raw, f) << " | " << pm(ukf, f) << " | "
        << fmt("%.0f %%", 100.0 * (1.0 - ukf.mean() / raw.mean())) << " | " << (ekf.n() ? pm(ekf, f) : "-") << " | "
        << (paper.n() ? pm(paper, f) : "-") << " |\n";
    };
    row("position RMSE [m]", m.raw_pos, m.ukf.pos, m.ekf.pos, m.paper.pos, "%.3f");
    row("velocity RMSE [m/s]", m.raw_vel, m.ukf.vel, m.ekf.vel, m.paper.vel, "%.3f");
    row("heading RMSE [deg]", m.raw_hdg, m.ukf.hdg, m.ekf.hdg, m.paper.hdg, "%.3f");
  }
  o << "\nRaw: every GGA fix, every compass reading (true heading from HDG), every RMC velocity, against truth at "
       "its time. Fused: the engine's state on its 10 Hz output grid from initialisation to the end. Position NEES "
       "of the UKF (dimension 2, consistent between 1 and 4):";
  for (const auto& [m, sc] : all) o << " " << sc.name << " " << fmt("%.2f", m.ukf.nees_pos.mean()) << ";";
  o << "\n";
  return o.str();
}


// --- at sea ---

const char* verdict(bool ok) { return ok ? "PASS" : "FAIL"; }

struct SeaCriterion {
  const char* key;
  const char* text;
  bool eval::AtSeaChecks::*which;
};
static_assert(eval::AtSeaCriteria{}.bound_margin == 1.10 && eval::AtSeaCriteria{}.heading_ratio_max == 0.75,
              "the criteria's texts below state the margins");
const SeaCriterion kSeaCriteria[] = {
    {"fused_within_floor",
     "1. mean fused position RMSE / floor <= 1.10 x the optimal filter's (the information bound); per seed: at or "
     "below the floor",
     &eval::AtSeaChecks::pos_within_floor},
    {"nees_in_range", "2. mean position NEES (2 dof) over seeds in [1, 4]; per seed: in range",
     &eval::AtSeaChecks::nees_in_range},
    {"heading_reduced", "3. heading RMSE <= 0.75 x raw compass, every seed", &eval::AtSeaChecks::heading_reduced},
    {"not_worse_than_gps", "4. fused position RMSE <= raw GPS, every seed", &eval::AtSeaChecks::not_worse_than_gps},
    {"no_resets", "5. no resets, every seed", &eval::AtSeaChecks::no_resets},
};

nlohmann::json at_sea_json(const eval::AtSeaStudy& s) {
  const int n = static_cast<int>(s.seeds.size());
  const eval::AtSeaChecks all = s.all_seeds(), v = s.verdicts();
  nlohmann::json crit = nlohmann::json::object();
  for (const auto& c : kSeaCriteria)
    crit[c.key] = {{"seeds_passing", s.passing(c.which)}, {"seeds", n}, {"every_seed", all.*c.which},
                   {"verdict", v.*c.which}};
  crit["fused_within_floor"]["optimal_seeds_passing"] = s.bound_within_floor();
  const auto flo = s.over([](const eval::AtSeaSeed& x) { return x.pos_over_floor(); });
  nlohmann::json failures = nlohmann::json::array();
  for (const auto& x : s.seeds) {
    const eval::AtSeaChecks k = eval::check(x);
    if (k.all()) continue;
    nlohmann::json f = {{"seed", x.seed}, {"fused_over_floor", x.pos_over_floor()}, {"nees_pos", x.nees_pos},
                        {"gps_markov_sigma_m", x.gps_markov_sigma_m}, {"gps_markov_tau_s", x.gps_markov_tau_s},
                        {"gps_latency_s", x.gps_latency_s}};
    nlohmann::json failed = nlohmann::json::array();
    for (const auto& c : kSeaCriteria)
      if (!(k.*c.which)) failed.push_back(c.key);
    f["failed"] = failed;
    failures.push_back(f);
  }
  return {{"seeds", n},
          {"duration_s", s.duration_s},
          {"effects", s.effects.to_string()},
          {"criteria", crit},
          {"all_criteria_every_seed", all.all()},
          {"all_criteria_pass", v.all()},
          {"fused_over_floor", spread_json(flo)},
          {"optimal_over_floor", spread_json(s.over([](const eval::AtSeaSeed& x) { return x.bound_over_floor(); }))},
          {"floor_m", spread_json(s.over([](const eval::AtSeaSeed& x) { return x.floor_m; }))},
          {"pos_rmse_fused", spread_json(s.over([](const eval::AtSeaSeed& x) { return x.pos_m; }))},
          {"pos_rmse_raw", spread_json(s.over([](const eval::AtSeaSeed& x) { return x.raw_gps_m; }))},
          {"fused_over_raw_gps", spread_json(s.over([](const eval::AtSeaSeed& x) { return x.pos_over_raw(); }))},
          {"nees_pos", spread_json(s.over([](const eval::AtSeaSeed& x) { return x.nees_pos; }))},
          {"heading_over_raw_compass", spread_json(s.over([](const eval::AtSeaSeed& x) { return x.hdg_over_raw(); }))},
          {"hdg_rmse_fused", spread_json(s.over([](const eval::AtSeaSeed& x) { return x.hdg_deg; }))},
          {"hdg_rmse_raw", spread_json(s.over([](const eval::AtSeaSeed& x) { return x.raw_compass_deg; }))},
          {"worst_pos_err_m", spread_json(s.over([](const eval::AtSeaSeed& x) { return x.worst_pos_m; }))},
          {"resets", s.total(&eval::AtSeaSeed::resets)},
          {"fixes_gated", s.total(&eval::AtSeaSeed::fixes_gated)},
          {"filter_faults", s.total(&eval::AtSeaSeed::filter_faults)},
          {"rejected_sentences", s.total(&eval::AtSeaSeed::rejected_sentences)},
          {"failing_seeds", failures},
          {"runtime_s", s.runtime_s}};
}

void write_at_sea_seeds(const fs::path& p, const eval::AtSeaStudy& s) {
  write_file(p, [&](std::ostream& o) {
    o << "seed,floor_m,raw_gps_m,fused_m,fused_over_floor,nees_pos,raw_compass_deg,fused_hdg_deg,resets,"
         "gps_markov_sigma_m,gps_markov_tau_s,gps_latency_s,roll_amplitude_deg,current_mps,";
    for (const auto& c : kSeaCriteria) o << c.key << (&c == &kSeaCriteria[4] ? "\n" : ",");
    char b[512];
    for (const auto& x : s.seeds) {
      std::snprintf(b, sizeof b, "%llu,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%llu,%.3f,%.1f,%.3f,%.2f,%.3f,",
                    static_cast<unsigned long long>(x.seed), x.floor_m, x.raw_gps_m, x.pos_m, x.pos_over_floor(),
                    x.nees_pos, x.raw_compass_deg, x.hdg_deg, static_cast<unsigned long long>(x.resets),
                    x.gps_markov_sigma_m, x.gps_markov_tau_s, x.gps_latency_s, x.roll_amplitude_deg, x.current_mps);
      o << b;
      const eval::AtSeaChecks k = eval::check(x);
      for (const auto& c : kSeaCriteria) o << (k.*c.which ? 1 : 0) << (&c == &kSeaCriteria[4] ? "\n" : ",");
    }
  });
}

/// Seed 0's error over time at sea (for the figure): the fused error on the output grid, and per
/// fix the raw GPS error and the norm of its Gauss-Markov part (what the floor is the RMS of).
void write_at_sea_track(const fs::path& dir, const std::string& name, const sim::Scenario& sc,
                        const eval::AtSeaOptions& sea) {
  eval::RunOptions ro;
  ro.engine = sea.engine;
  ro.sim = eval::at_sea_sim_config(0, sim::AtSeaEffects::standard(), sea);
  ro.rate_hz = sea.rate_hz;
  ro.run_ekf = false;
  ro.keep_tracks = true;
  const eval::RunResult r = eval::run_scenario(sc, ro, 0);
  write_file(dir / (name + "_seed0_fused.csv"), [&](std::ostream& o) {
    o << "t,pos_err,std_east,std_north\n";
    char b[128];
    for (const auto& p : r.ukf.track) {
      std::snprintf(b, sizeof b, "%.2f,%.3f,%.3f,%.3f\n", p.t, p.pos_err, p.std_east, p.std_north);
      o << b;
    }
  });
  write_file(dir / (name + "_seed0_gps.csv"), [&](std::ostream& o) {
    o << "t,raw_err,gm_err\n";
    char b[128];
    const std::size_t n = std::min(r.raw_gps.size(), r.sim.gps_errors.size());
    for (std::size_t i = 0; i < n; ++i) {
      std::snprintf(b, sizeof b, "%.2f,%.3f,%.3f\n", r.sim.gps_errors[i].t_fix, r.raw_gps[i].err,
                    r.sim.gps_errors[i].markov_en.norm());
      o << b;
    }
  });
}

std::string at_sea_markdown(const std::vector<eval::AtSeaStudy>& studies, const std::string& engine_name) {
  std::ostringstream o;
  if (studies.empty()) return {};
  o << "\n# At sea: the five criteria (" << studies.front().seeds.size() << " seeds per scenario)\n\n";
  o << "Effects: " << studies.front().effects.to_string() << " (docs/scenarios.md, \"At sea\"); engine: " << engine_name
    << ".\n\n";
  o << "| criterion |";
  for (const auto& s : studies) o << " " << s.scenario << " |";
  o << "\n|---|";
  for (std::size_t i = 0; i < studies.size(); ++i) o << "---|";
  o << "\n";
  for (const auto& c : kSeaCriteria) {
    o << "| " << c.text << " |";
    for (const auto& s : studies)
      o << " " << verdict(s.verdicts().*c.which) << " (" << s.passing(c.which) << "/" << s.seeds.size() << ") |";
    o << "\n";
  }
  auto row = [&](const char* label, auto f, const char* fm) {
    o << "| " << label << " |";
    for (const auto& s : studies) {
      const auto v = s.over(f);
      o << " " << fmt(fm, v.mean()) << " (" << fmt(fm, v.min()) << "-" << fmt(fm, v.max()) << ") |";
    }
    o << "\n";
  };
  row("fused position RMSE / floor, mean (min-max)", [](const eval::AtSeaSeed& x) { return x.pos_over_floor(); }, "%.2f");
  row("the optimal filter's RMSE / floor, same seeds", [](const eval::AtSeaSeed& x) { return x.bound_over_floor(); },
      "%.2f");
  o << "| seeds at or below the floor: the optimal filter |";
  for (const auto& s : studies) o << " " << s.bound_within_floor() << "/" << s.seeds.size() << " |";
  o << "\n";
  row("fused position RMSE / raw GPS", [](const eval::AtSeaSeed& x) { return x.pos_over_raw(); }, "%.2f");
  row("mean position NEES (ideal 2)", [](const eval::AtSeaSeed& x) { return x.nees_pos; }, "%.2f");
  row("heading RMSE / raw compass", [](const eval::AtSeaSeed& x) { return x.hdg_over_raw(); }, "%.2f");
  row("floor [m]", [](const eval::AtSeaSeed& x) { return x.floor_m; }, "%.2f");
  o << "| resets (summed over seeds) |";
  for (const auto& s : studies) o << " " << s.total(&eval::AtSeaSeed::resets) << " |";
  o << "\n\nThe floor is the RMS of the simulated GPS error's Gauss-Markov part over the fixes sent: no filter can "
       "remove it (it looks like motion). On 20-40 minute runs even the optimal filter for each seed's exact error "
       "model exceeds it on some seeds, so criteria 1 and 2 are judged on the means over the seeds, criterion 1 "
       "against that optimal filter run on the same seeds' errors (eval/floor_bound.hpp); the counts in brackets are "
       "the seeds that meet them one by one (docs/scenarios.md).\n";
  for (const auto& s : studies)
    for (const auto& x : s.seeds) {
      const eval::AtSeaChecks k = eval::check(x);
      if (k.all()) continue;
      o << "- " << s.scenario << " seed " << x.seed << ": fused/floor " << fmt("%.3f", x.pos_over_floor()) << ", NEES "
        << fmt("%.2f", x.nees_pos) << ", GM " << fmt("%.2f", x.gps_markov_sigma_m) << " m / "
        << fmt("%.0f", x.gps_markov_tau_s) << " s, latency " << fmt("%.2f", x.gps_latency_s) << " s; not met on this seed alone:";
      for (const auto& c : kSeaCriteria)
        if (!(k.*c.which)) o << " " << c.key;
      o << "\n";
    }
  return o.str();
}

fs::path exe_dir() {
  char buf[4096];
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) return {};
  buf[n] = 0;
  return fs::path(buf).parent_path();
}

/// The plotting script: $USV_FUSION_PLOT_SCRIPT, the installed copy, or the source tree's.
fs::path find_plot_script() {
  if (const char* e = std::getenv("USV_FUSION_PLOT_SCRIPT")) return e;
  const fs::path installed = exe_dir() / ".." / "share" / "usv_fusion" / "scripts" / "plot_results.py";
  if (fs::exists(installed)) return installed;
#ifdef USV_FUSION_SOURCE_DIR
  const fs::path src = fs::path(USV_FUSION_SOURCE_DIR) / "scripts" / "plot_results.py";
  if (fs::exists(src)) return src;
#endif
  return {};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Section V of the paper: Monte Carlo of both scenarios through the product's fusion path"};
  std::string out_dir, config_path;
  int seeds = 100, sea_seeds = 20;
  int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  bool no_plots = false, no_ekf = false, no_paper = false;
  app.add_option("--out", out_dir, "results folder to write")->required();
  app.add_option("--seeds", seeds, "Section V: Monte Carlo seeds per scenario")->check(CLI::Range(1, 100000));
  app.add_option("--sea-seeds", sea_seeds, "at sea: seeds per scenario (0: skip)")->check(CLI::Range(0, 100000));
  app.add_option("--threads", threads, "worker threads")->check(CLI::Range(1, 256));
  app.add_option("--config", config_path,
                 "engine configuration (YAML) for both parts; default: paper_conditions() for Section V, the embedded "
                 "defaults at sea");
  app.add_flag("--no-plots", no_plots, "write the CSVs and tables only");
  app.add_flag("--no-ekf", no_ekf, "skip the EKF comparison");
  app.add_flag("--no-paper-model", no_paper, "skip the paper's 5-state UKF");
  if (const auto rc = program::parse_command_line(app, argc, argv)) return *rc;
  program::prepare_signals_for_output();

  eval::RunOptions opt;
  eval::AtSeaOptions sea;
  if (auto c = load_config_or_report(config_path, "simulate_scenarios", std::cerr)) {
    opt.engine = config_path.empty() ? paper_conditions() : *c;  // the paper's sensors
    sea.engine = *c;                                             // EngineConfig{} without --config
  } else {
    return program::kExitUsage;
  }
  const std::string section_v_engine = config_path.empty() ? "paper_conditions() (engine/config/presets.hpp)" : config_path;
  const std::string sea_engine = config_path.empty() ? "embedded defaults (EngineConfig{})" : config_path;
  opt.run_ekf = !no_ekf;
  opt.run_paper = !no_paper;
  opt.keep_tracks = true;

  try {
    const fs::path out(out_dir);
    fs::create_directories(out);
    nlohmann::json summary;
    std::vector<std::pair<eval::ScenarioSummary, sim::Scenario>> all;
    for (const sim::Scenario& sc : sim::paper_scenarios()) {
      std::cerr << "simulate_scenarios: " << sc.name << ", " << seeds << " seeds on " << threads << " threads ...\n";
      eval::ScenarioSummary m = eval::run_monte_carlo(sc, opt, seeds, threads);
      const fs::path dir = out / sc.name;
      fs::create_directories(dir);
      write_tracks(dir, m.first);
      write_over_time(dir, m);
      write_seeds(dir, m);
      // seed 0's sensor log, so that anyone can replay it with fuse_log or inspect it with nmea_dump
      write_file(dir / "seed0.log", [&](std::ostream& lf) {
        LogWriter lw(lf);
        lw.comment(sc.name + ", seed 0: " + sc.description);
        sim::SimConfig simcfg = opt.sim;
        simcfg.truth_lat_lon = false;
        sim::Simulator(sc, simcfg, 0).run([](const sim::TruthSample&) {},
                                           [&](double t, const char* src, std::string_view s) { lw.write(t, src, s); });
      });
      summary[sc.name] = scenario_json(m, sc);
      std::cerr << "simulate_scenarios: " << sc.name << " done in " << fmt("%.1f", m.runtime_s) << " s: position "
                << fmt("%.2f", m.raw_pos.mean()) << " -> " << fmt("%.2f", m.ukf.pos.mean()) << " m, heading "
                << fmt("%.2f", m.raw_hdg.mean()) << " -> " << fmt("%.2f", m.ukf.hdg.mean()) << " deg\n";
      all.emplace_back(std::move(m), sc);
    }
    summary["section_v_engine"] = section_v_engine;

    std::vector<eval::AtSeaStudy> studies;
    if (sea_seeds > 0) {
      nlohmann::json js = {{"engine", sea_engine}, {"seeds", sea_seeds}, {"seed0_tracks", true}};
      fs::create_directories(out / "at_sea");
      for (const sim::Scenario& sc : sim::paper_scenarios()) {
        std::cerr << "simulate_scenarios: at sea, " << sc.name << ", " << sea_seeds << " seeds on " << threads
                  << " threads ...\n";
        eval::AtSeaStudy st = eval::run_at_sea(sc, sim::AtSeaEffects::standard(), sea, sea_seeds, threads);
        write_at_sea_seeds(out / "at_sea" / (sc.name + "_seeds.csv"), st);
        write_at_sea_track(out / "at_sea", sc.name, sc, sea);
        js[sc.name] = at_sea_json(st);
        const eval::AtSeaChecks k = st.verdicts();
        std::cerr << "simulate_scenarios: at sea, " << sc.name << " done in " << fmt("%.1f", st.runtime_s)
                  << " s: fused <= floor on " << st.passing(&eval::AtSeaChecks::pos_within_floor) << "/" << sea_seeds
                  << " (the optimal filter on " << st.bound_within_floor() << "), NEES in [1,4] on "
                  << st.passing(&eval::AtSeaChecks::nees_in_range) << "/" << sea_seeds
                  << (k.all() ? ": all criteria pass\n" : ": criteria not met\n");
        studies.push_back(std::move(st));
      }
      summary["at_sea"] = js;
    }
    write_file(out / "summary.json", [&](std::ostream& o) { o << summary.dump(2) << "\n"; });
    write_file(out / "summary.md",
               [&](std::ostream& o) { o << markdown(all, section_v_engine) << at_sea_markdown(studies, sea_engine); });

    if (!no_plots) {
      const fs::path script = find_plot_script();
      if (script.empty()) {
        std::cerr << "simulate_scenarios: plot_results.py not found (set USV_FUSION_PLOT_SCRIPT); CSVs are written\n";
        return program::kExitFailure;
      }
      // An argument vector, no shell: the folder's name is passed as it is, quotes and all.
      const std::string py = fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
      const program::ProgramResult r = program::run_program({py, script.string(), out.string()});
      if (!r.ok()) {
        std::cerr << "simulate_scenarios: plotting failed (" << py << " " << script.string() << ": " << r.describe()
                  << "); CSVs and summary are written\n";
        return program::kExitFailure;
      }
    }
  } catch (const std::exception& e) {  // program::Error names the file; filesystem_error the folder
    std::cerr << "simulate_scenarios: " << e.what() << "\n";
    return program::kExitFailure;
  }
  return program::kExitOk;
}

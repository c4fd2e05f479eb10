// simulate_scenarios: the paper's Section V through the product's own path.
//   simulate_scenarios --out DIR [--seeds N] [--threads N] [--config YAML] [--no-plots]
// For each scenario: a Monte Carlo over seeds of Simulator -> timestamped log -> SampleDecoder ->
// FusionEngine (UKF; and the EKF and the paper's 5-state UKF on the same log). Writes CSVs of
// truth, raw and fused (seed 0), RMSE over time across seeds, per-seed RMSEs, summary.json,
// summary.md, and the figures (scripts/plot_results.py, matplotlib).
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <thread>
#include <unistd.h>

#include "usv_fusion/eval/monte_carlo.hpp"
#include "usv_fusion/log.hpp"
#include "usv_fusion/sim/scenarios.hpp"
#include "usv_fusion/engine/config_yaml.hpp"

namespace fs = std::filesystem;
using namespace usv_fusion;

namespace {

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

void write_tracks(const fs::path& dir, const eval::RunResult& r) {
  {
    std::ofstream o(dir / "truth.csv");
    o << "t,lat,lon,east,north,ve,vn,heading_deg\n";
    char b[256];
    for (const auto& s : r.truth) {
      std::snprintf(b, sizeof b, "%.2f,%.9f,%.9f,%.3f,%.3f,%.4f,%.4f,%.3f\n", s.t, s.lat_deg, s.lon_deg, s.east_m,
                    s.north_m, s.ve_mps, s.vn_mps, s.heading_deg);
      o << b;
    }
  }
  {
    std::ofstream o(dir / "raw_gps.csv");
    o << "t,east,north,pos_err\n";
    char b[128];
    for (const auto& p : r.raw_gps) {
      std::snprintf(b, sizeof b, "%.3f,%.3f,%.3f,%.3f\n", p.t, p.east_m, p.north_m, p.err);
      o << b;
    }
  }
  {
    std::ofstream o(dir / "raw_compass.csv");
    o << "t,heading_deg,hdg_err_deg\n";
    char b[128];
    for (const auto& p : r.raw_compass) {
      std::snprintf(b, sizeof b, "%.3f,%.3f,%.3f\n", p.t, p.heading_deg, p.err_deg);
      o << b;
    }
  }
  auto fused = [&](const char* name, const eval::FilterScore& f) {
    std::ofstream o(dir / name);
    o << "t,east,north,heading_deg,pos_err,hdg_err_deg,vel_err,std_east,std_north,std_heading_deg,dead_reckoning\n";
    char b[256];
    for (const auto& p : f.track) {
      std::snprintf(b, sizeof b, "%.2f,%.3f,%.3f,%.3f,%.3f,%.3f,%.4f,%.3f,%.3f,%.3f,%d\n", p.t, p.east_m, p.north_m,
                    p.heading_deg, p.pos_err, p.hdg_err_deg, p.vel_err, p.std_east, p.std_north, p.std_heading_deg,
                    p.dead_reckoning ? 1 : 0);
      o << b;
    }
  };
  fused("fused_ukf.csv", r.ukf);
  if (!r.ekf.track.empty()) fused("fused_ekf.csv", r.ekf);
  if (!r.paper.track.empty()) fused("fused_paper_ukf.csv", r.paper);
}

void write_over_time(const fs::path& dir, const eval::ScenarioSummary& m) {
  std::ofstream o(dir / "rmse_over_time.csv");
  o << "t,raw_pos,ukf_pos,ekf_pos,paper_pos,raw_hdg,ukf_hdg,ekf_hdg,paper_hdg\n";
  const std::size_t n = m.ukf.pos_t.size();
  auto v = [](const eval::RmseOverTime& s, std::size_t k) -> std::string {
    return (k < s.size() && s.at(k).n) ? fmt("%.4f", s.at(k).value()) : std::string();
  };
  for (std::size_t k = 0; k < n; ++k)
    o << fmt("%.1f", m.ukf.pos_t.time(k)) << "," << v(m.raw_pos_t, k) << "," << v(m.ukf.pos_t, k) << ","
      << v(m.ekf.pos_t, k) << "," << v(m.paper.pos_t, k) << "," << v(m.raw_hdg_t, k) << "," << v(m.ukf.hdg_t, k)
      << "," << v(m.ekf.hdg_t, k) << "," << v(m.paper.hdg_t, k) << "\n";
}

void write_seeds(const fs::path& dir, const eval::ScenarioSummary& m) {
  std::ofstream o(dir / "seeds.csv");
  o << "seed,raw_pos,ukf_pos,ekf_pos,paper_pos,raw_hdg,ukf_hdg,ekf_hdg,paper_hdg,raw_vel,ukf_vel,ukf_nees_pos\n";
  auto at = [](const eval::Spread& s, std::size_t i) { return i < s.n() ? fmt("%.4f", s.values[i]) : std::string(); };
  for (std::size_t i = 0; i < m.raw_pos.n(); ++i)
    o << i << "," << at(m.raw_pos, i) << "," << at(m.ukf.pos, i) << "," << at(m.ekf.pos, i) << "," << at(m.paper.pos, i)
      << "," << at(m.raw_hdg, i) << "," << at(m.ukf.hdg, i) << "," << at(m.ekf.hdg, i) << "," << at(m.paper.hdg, i)
      << "," << at(m.raw_vel, i) << "," << at(m.ukf.vel, i) << "," << at(m.ukf.nees_pos, i) << "\n";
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

std::string markdown(const std::vector<std::pair<eval::ScenarioSummary, sim::Scenario>>& all) {
  std::ostringstream o;
  const int seeds = all.empty() ? 0 : all.front().first.seeds;
  o << "# Section V results: raw sensors against fused (mean ± std over " << seeds << " seeds)\n\n";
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
  int seeds = 100;
  int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  bool no_plots = false, no_ekf = false, no_paper = false;
  app.add_option("--out", out_dir, "results folder to write")->required();
  app.add_option("--seeds", seeds, "Monte Carlo seeds per scenario")->check(CLI::Range(1, 100000));
  app.add_option("--threads", threads, "worker threads")->check(CLI::Range(1, 256));
  app.add_option("--config", config_path, "engine configuration (YAML)");
  app.add_flag("--no-plots", no_plots, "write the CSVs and tables only");
  app.add_flag("--no-ekf", no_ekf, "skip the EKF comparison");
  app.add_flag("--no-paper-model", no_paper, "skip the paper's 5-state UKF");
  CLI11_PARSE(app, argc, argv);

  eval::RunOptions opt;
  if (auto c = load_config_or_report(config_path, "simulate_scenarios", std::cerr)) {
    opt.engine = *c;
  } else {
    return 2;
  }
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
      {  // seed 0's sensor log, so that anyone can replay it with fuse_log or inspect it with nmea_dump
        std::ofstream lf(dir / "seed0.log");
        LogWriter lw(lf);
        lw.comment(sc.name + ", seed 0: " + sc.description);
        sim::SimConfig simcfg = opt.sim;
        simcfg.truth_lat_lon = false;
        sim::Simulator(sc, simcfg, 0).run([](const sim::TruthSample&) {},
                                           [&](double t, const char* src, std::string_view s) { lw.write(t, src, s); });
      }
      summary[sc.name] = scenario_json(m, sc);
      std::cerr << "simulate_scenarios: " << sc.name << " done in " << fmt("%.1f", m.runtime_s) << " s: position "
                << fmt("%.2f", m.raw_pos.mean()) << " -> " << fmt("%.2f", m.ukf.pos.mean()) << " m, heading "
                << fmt("%.2f", m.raw_hdg.mean()) << " -> " << fmt("%.2f", m.ukf.hdg.mean()) << " deg\n";
      all.emplace_back(std::move(m), sc);
    }
    std::ofstream(out / "summary.json") << summary.dump(2) << "\n";
    std::ofstream(out / "summary.md") << markdown(all);

    if (!no_plots) {
      const fs::path script = find_plot_script();
      if (script.empty()) {
        std::cerr << "simulate_scenarios: plot_results.py not found (set USV_FUSION_PLOT_SCRIPT); CSVs are written\n";
        return 1;
      }
      const char* py = fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
      const std::string cmd = std::string(py) + " '" + script.string() + "' '" + out.string() + "'";
      if (std::system(cmd.c_str()) != 0) {
        std::cerr << "simulate_scenarios: plotting failed (" << cmd << "); CSVs and summary are written\n";
        return 1;
      }
    }
  } catch (const std::exception& e) {
    std::cerr << "simulate_scenarios: " << e.what() << "\n";
    return 2;
  }
  return 0;
}

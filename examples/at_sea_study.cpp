// at_sea_study: the "at sea" Monte Carlo through the product's own path
// (Simulator -> timestamped log -> Replay -> FusionEngine), with the effects a small USV meets in
// the Solent, and the per-seed check of the criteria the engine must meet.
//   at_sea_study [--seeds N] [--scenario 1|2|survey|all] [--effects LIST | --ablation]
//                [--config YAML] [--threads N] [--first-seed S] [--gst]
//                [--write-log FILE [--log-seed S]]
// Effects: docs/scenarios.md, "At sea". LIST is comma separated: names, all, every, none, -name.
// Prints a table (rows: effect sets) and, for the first effect set, each seed's numbers and
// PASS/FAIL per criterion. Exit status (program/exit_codes.hpp): 0 also when the criteria fail (it is a
// study); 1 when the log or standard output cannot be written; 2 on a usage or configuration error.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "usv_fusion/engine/config/yaml.hpp"
#include "usv_fusion/eval/at_sea.hpp"
#include "usv_fusion/program/cli.hpp"
#include "usv_fusion/program/exit_codes.hpp"
#include "usv_fusion/program/guarded_main.hpp"
#include "usv_fusion/program/output_file.hpp"
#include "usv_fusion/program/standard_output.hpp"
#include "usv_fusion/replay/log.hpp"
#include "usv_fusion/sim/scenarios.hpp"

using namespace usv_fusion;

namespace {

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

const char* verdict(bool ok) { return ok ? "PASS" : "FAIL"; }

void print_table(const std::vector<std::pair<std::string, eval::AtSeaStudy>>& rows) {
  std::printf("| effects | position RMSE / raw GPS | heading RMSE / raw compass | mean position NEES (2 dof, ideal 2) "
              "| worst position error | position RMSE / floor | floor | gated fixes | gated velocities | resets |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
  for (const auto& [label, s] : rows) {
    const auto pos = s.over([](const eval::AtSeaSeed& x) { return x.pos_over_raw(); });
    const auto hdg = s.over([](const eval::AtSeaSeed& x) { return x.hdg_over_raw(); });
    const auto nees = s.over([](const eval::AtSeaSeed& x) { return x.nees_pos; });
    const auto worst = s.over([](const eval::AtSeaSeed& x) { return x.worst_pos_m; });
    const auto flo = s.over([](const eval::AtSeaSeed& x) { return x.pos_over_floor(); });
    const auto floor_m = s.over([](const eval::AtSeaSeed& x) { return x.floor_m; });
    std::uint64_t fixes = 0, vels = 0;
    for (const auto& x : s.seeds) { fixes += x.fixes_used + x.fixes_gated; vels += x.velocities_used + x.velocities_gated; }
    std::printf("| %s | %.2f (%.2f-%.2f) | %.2f (%.2f-%.2f) | %.2f (%.2f-%.2f) | %.1f m (max %.1f) | %s | %s | %llu of %llu "
                "| %llu of %llu | %llu |\n",
                label.c_str(), pos.mean(), pos.min(), pos.max(), hdg.mean(), hdg.min(), hdg.max(), nees.mean(), nees.min(),
                nees.max(), worst.mean(), worst.max(),
                floor_m.max() > 0.0 ? (fmt("%.2f", flo.mean()) + " (" + fmt("%.2f", flo.min()) + "-" + fmt("%.2f", flo.max()) + ")").c_str() : "-",
                floor_m.max() > 0.0 ? (fmt("%.2f m", floor_m.mean())).c_str() : "0 (white)",
                static_cast<unsigned long long>(s.total(&eval::AtSeaSeed::fixes_gated)), static_cast<unsigned long long>(fixes),
                static_cast<unsigned long long>(s.total(&eval::AtSeaSeed::velocities_gated)), static_cast<unsigned long long>(vels),
                static_cast<unsigned long long>(s.total(&eval::AtSeaSeed::resets)));
  }
  std::printf("(mean over seeds, min-max in brackets; ratios are per seed; gated and resets summed over seeds)\n");
}

void print_criteria(const eval::AtSeaStudy& s, const eval::AtSeaCriteria& c) {
  std::printf("\nCriteria on \"%s\", per seed:\n", s.effects.to_string().c_str());
  std::printf("| seed | roll amp deg | current m/s | GM sigma m / tau s | latency s | floor m | raw GPS m | fused m "
              "| optimal m | NEES | raw compass deg | fused hdg deg | resets | fused<=floor | NEES in [%.0f,%.0f] "
              "| hdg<=%.2f raw | fused<=GPS | no resets |\n",
              c.nees_min, c.nees_max, c.heading_ratio_max);
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const auto& x : s.seeds) {
    const eval::AtSeaChecks k = eval::check(x, c);
    std::printf("| %llu | %.1f | %.2f | %.2f / %.0f | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f | %llu "
                "| %s | %s | %s | %s | %s |\n",
                static_cast<unsigned long long>(x.seed), x.roll_amplitude_deg, x.current_mps, x.gps_markov_sigma_m,
                x.gps_markov_tau_s, x.gps_latency_s, x.floor_m, x.raw_gps_m, x.pos_m, x.bound_m, x.nees_pos, x.raw_compass_deg,
                x.hdg_deg, static_cast<unsigned long long>(x.resets), verdict(k.pos_within_floor), verdict(k.nees_in_range),
                verdict(k.heading_reduced), verdict(k.not_worse_than_gps), verdict(k.no_resets));
  }
  const int n = static_cast<int>(s.seeds.size());
  const eval::AtSeaChecks v = s.verdicts(c);
  const auto nees = s.over([](const eval::AtSeaSeed& x) { return x.nees_pos; });
  const auto fused = s.over([](const eval::AtSeaSeed& x) { return x.pos_over_floor(); });
  const auto bound = s.over([](const eval::AtSeaSeed& x) { return x.bound_over_floor(); });
  std::printf("\n| criterion | measured | per seed | verdict |\n|---|---|---|---|\n");
  std::printf("| 1. mean fused position RMSE / floor <= %.2f x the optimal filter's (the information bound) "
              "| %.2f against %.2f | at or below the floor: fused %d/%d, optimal filter %d/%d | %s |\n",
              c.bound_margin, fused.mean(), bound.mean(), s.passing(&eval::AtSeaChecks::pos_within_floor, c), n,
              s.bound_within_floor(), n, verdict(v.pos_within_floor));
  std::printf("| 2. mean position NEES over seeds in [%.0f, %.0f] | %.2f | in range %d/%d | %s |\n", c.nees_min,
              c.nees_max, nees.mean(), s.passing(&eval::AtSeaChecks::nees_in_range, c), n, verdict(v.nees_in_range));
  std::printf("| 3. heading RMSE <= %.2f x raw compass, every seed | | %d/%d | %s |\n", c.heading_ratio_max,
              s.passing(&eval::AtSeaChecks::heading_reduced, c), n, verdict(v.heading_reduced));
  std::printf("| 4. no seed worse than raw GPS | | %d/%d | %s |\n",
              s.passing(&eval::AtSeaChecks::not_worse_than_gps, c), n, verdict(v.not_worse_than_gps));
  std::printf("| 5. no resets, every seed | | %d/%d | %s |\n", s.passing(&eval::AtSeaChecks::no_resets, c), n,
              verdict(v.no_resets));
  std::printf("%s: %s\n", s.scenario.c_str(), v.all() ? "ALL CRITERIA PASS" : "CRITERIA NOT MET");
}

void write_log(const std::string& path, const sim::Scenario& sc, const sim::AtSeaEffects& fx, std::uint64_t seed,
               const eval::AtSeaOptions& o) {
  program::OutputFile out(path);  // whole or not at all; program::Error names the path and the reason
  std::ostream& f = out.stream();
  sim::SimConfig cfg = eval::at_sea_sim_config(seed, fx, o);
  LogWriter lw(f);
  lw.comment(sc.name + ", seed " + std::to_string(seed) + ", at sea: " + fx.to_string());
  lw.comment("roll amplitude " + fmt("%.2f", sim::equivalent_amplitude(cfg.hull.roll_waves)) + " deg, pitch " +
             fmt("%.2f", sim::equivalent_amplitude(cfg.hull.pitch_waves)) + " deg, heave " +
             fmt("%.2f", sim::equivalent_amplitude(cfg.hull.heave_waves)) + " m, trim " + fmt("%.2f", cfg.hull.trim_deg) +
             " deg, heel " + fmt("%.1f", cfg.hull.heel_deg_per_mps2) + " deg per m/s^2");
  lw.comment("current " + fmt("%.2f", cfg.current.speed_start_mps) + "-" + fmt("%.2f", cfg.current.speed_end_mps) +
             " m/s setting " + fmt("%.0f", cfg.current.set_start_deg) + "-" + fmt("%.0f", cfg.current.set_end_deg) + " deg");
  lw.comment("GPS white " + fmt("%.2f", cfg.gps.sigma_per_axis_m) + " m x HDOP " + fmt("%.2f", cfg.gps.hdop) + " +- " +
             fmt("%.2f", cfg.gps.hdop_amplitude) + ", Gauss-Markov " + fmt("%.2f", cfg.gps.markov_sigma_m) + " m tau " +
             fmt("%.0f", cfg.gps.markov_tau_s) + " s, latency " + fmt("%.3f", cfg.gps.latency_s) + " s");
  lw.comment("compass white " + fmt("%.2f", cfg.compass.sigma_deg) + " deg, disturbance " +
             fmt("%.2f", cfg.compass.markov_sigma_deg) + " deg tau " + fmt("%.0f", cfg.compass.markov_tau_s) + " s");
  sim::Simulator(sc, cfg, seed).run([](const sim::TruthSample&) {},
                                    [&](double t, const char* src, std::string_view s) { lw.write(t, src, s); });
  out.commit();
}

}  // namespace

static int program_main(int argc, char** argv) {
  CLI::App app{"The at-sea Monte Carlo through the product's fusion path, with the engine's criteria per seed"};
  int seeds = 20, threads = 2;
  std::string scenario = "all", effects, config_path, log_path;
  bool ablation = false, gst = false;
  std::uint64_t first_seed = 0, log_seed = 0;
  app.add_option("--seeds", seeds, "seeds per scenario and effect set")->check(CLI::Range(1, 100000));
  app.add_option("--scenario", scenario, "1, 2, survey or all")->check(CLI::IsMember({"1", "2", "survey", "all"}));
  auto* eff = app.add_option("--effects", effects, "comma-separated effects (all, every, none, name, -name)");
  auto* abl = app.add_flag("--ablation", ablation, "the ablation's rows: all; without waves; without waves, trim, heel; white GPS");
  eff->excludes(abl);
  abl->excludes(eff);
  app.add_option("--config", config_path, "engine configuration (YAML); default: the embedded defaults");
  app.add_option("--threads", threads, "worker threads")->check(CLI::Range(1, 256));
  app.add_option("--first-seed", first_seed, "first seed");
  app.add_flag("--gst", gst, "the receiver also sends GST");
  app.add_option("--write-log", log_path, "write one seed's timestamped log (first scenario, first effect set) and exit");
  app.add_option("--log-seed", log_seed, "the seed of --write-log");
  if (const auto rc = program::parse_command_line(app, argc, argv)) return *rc;
  program::prepare_signals_for_output();

  eval::AtSeaOptions opt;
  if (auto c = load_config_or_report(config_path, "at_sea_study", std::cerr)) {
    opt.engine = *c;
  } else {
    return 2;
  }
  opt.first_seed = first_seed;
  opt.gst = gst;

  std::vector<eval::AblationRow> rows;
  try {
    if (!effects.empty()) rows.push_back({"", sim::AtSeaEffects::parse(effects)});
    else rows = eval::ablation_rows();
  } catch (const std::exception& e) {
    std::cerr << "at_sea_study: " << e.what() << "\n";
    return 2;
  }
  std::vector<sim::Scenario> scenarios;
  if (scenario == "1" || scenario == "all") scenarios.push_back(sim::scenario1());
  if (scenario == "2" || scenario == "all") scenarios.push_back(sim::scenario2());
  if (scenario == "survey" || scenario == "all") scenarios.push_back(sim::survey());

  try {
    if (!log_path.empty()) {
      write_log(log_path, scenarios.front(), rows.front().effects, log_seed, opt);
      std::cerr << "at_sea_study: wrote " << scenarios.front().name << " seed " << log_seed << " ("
                << rows.front().effects.to_string() << ") to " << log_path << "\n";
      return 0;
    }
    std::printf("# At sea: %d seeds from %llu, engine %s, GST %s\n", seeds,
                static_cast<unsigned long long>(first_seed), config_path.empty() ? "embedded defaults" : config_path.c_str(),
                gst ? "on" : "off");
    for (const auto& sc : scenarios) {
      std::vector<std::pair<std::string, eval::AtSeaStudy>> results;
      double runtime = 0.0;
      for (const auto& row : rows) {
        eval::AtSeaStudy s = eval::run_at_sea(sc, row.effects, opt, seeds, threads);
        runtime += s.runtime_s;
        results.emplace_back(row.label[0] ? row.label : row.effects.to_string(), std::move(s));
      }
      std::printf("\n## %s (%.1f min): %s\n\n", sc.name.c_str(), results.front().second.duration_s / 60.0,
                  sc.description.c_str());
      print_table(results);
      print_criteria(results.front().second, eval::AtSeaCriteria{});
      if (!program::flush_stdout("at_sea_study")) return program::kExitFailure;
      std::fprintf(stderr, "at_sea_study: %s: %zu effect set(s) x %d seeds in %.1f s\n", sc.name.c_str(), rows.size(), seeds,
                   runtime);
    }
  } catch (const std::exception& e) {  // program::Error names the file
    std::cerr << "at_sea_study: " << e.what() << "\n";
    return program::kExitFailure;
  }
  return program::close_stdout("at_sea_study") ? program::kExitOk : program::kExitFailure;
}

int main(int argc, char** argv) { return usv_fusion::program::guarded_main("at_sea_study", argc, argv, program_main); }

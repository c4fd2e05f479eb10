// outage_study: how the product's engine and the paper's 5-state engine ride out GPS and compass faults
// (five 60 m GPS jumps, five 45 deg compass jumps, a 30 s GPS outage) on scenario 2, seed by seed,
// and what GPS velocity updates are worth.
//   outage_study [--seeds N] [--config YAML]
// Without --config the product's engine runs on paper_conditions() (engine/config/presets.hpp):
// this reproduces the paper's conditions (white GPS noise, no latency), which the simulator's
// defaults are.
// Exit status (program/exit_codes.hpp): 0 done; 1 standard output cannot be written (the reason on
// standard error); 2 usage or configuration error.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <iostream>

#include "usv_fusion/engine/config/presets.hpp"
#include "usv_fusion/engine/config/yaml.hpp"
#include "usv_fusion/eval/scenario_run.hpp"
#include "usv_fusion/program/cli.hpp"
#include "usv_fusion/program/exit_codes.hpp"
#include "usv_fusion/program/guarded_main.hpp"
#include "usv_fusion/program/standard_output.hpp"
#include "usv_fusion/sim/faults.hpp"
#include "usv_fusion/sim/scenarios.hpp"

using namespace usv_fusion;

namespace {
struct OutageErrors {
  double during = 0.0, after = 0.0;  // largest error in the outage, and from 5 s after it to +120 s
};
OutageErrors outage_errors(const eval::FilterScore& f, double t0, double t1) {
  OutageErrors e;
  for (const auto& p : f.track) {
    if (p.t >= t0 && p.t <= t1 + 1.0) e.during = std::max(e.during, p.pos_err);
    if (p.t >= t1 + 5.0 && p.t <= t1 + 120.0) e.after = std::max(e.after, p.pos_err);
  }
  return e;
}
}  // namespace

static int program_main(int argc, char** argv) {
  CLI::App app{"GPS and compass jumps and a GPS outage on scenario 2: the product's 8-state UKF against the paper's 5-state UKF"};
  int seeds = 20;
  std::string config_path;
  app.add_option("--seeds", seeds, "seeds")->check(CLI::Range(1, 10000));
  app.add_option("--config", config_path, "engine configuration (YAML) for the product's engine; default: paper_conditions()");
  if (const auto rc = program::parse_command_line(app, argc, argv)) return *rc;

  eval::RunOptions o;
  if (auto c = load_config_or_report(config_path, "outage_study", std::cerr)) {
    o.engine = config_path.empty() ? paper_conditions() : *c;  // the paper's sensors, as simulated
  } else {
    return program::kExitUsage;
  }
  const sim::Scenario sc = sim::scenario2();
  o.run_ekf = false;
  o.run_paper = true;
  o.keep_tracks = true;
  o.sim.faults = sim::jumps_and_outage_faults(sim::Simulator(sc, o.sim, 0).duration());
  const double t0 = o.sim.faults.gps_outages.at(0).t_start_s, t1 = o.sim.faults.gps_outages.at(0).t_end_s;
  eval::RunOptions no_vel = o;
  no_vel.engine.gps.use_velocity = false;
  no_vel.run_paper = false;

  std::printf("scenario2 with GPS and compass faults; outage %.0f..%.0f s. Max position error [m]:\n", t0, t1);
  std::printf("seed | 8-state UKF: in outage, 5..120 s after | paper 5-state UKF: in outage, after | 8-state pos RMSE with / without GPS velocity [m]\n");
  int product_over = 0, paper_over = 0;
  double worst_product = 0.0, worst_paper = 0.0;
  for (int s = 0; s < seeds; ++s) {
    const eval::RunResult r = eval::run_scenario(sc, o, static_cast<std::uint64_t>(s));
    const eval::RunResult nv = eval::run_scenario(sc, no_vel, static_cast<std::uint64_t>(s));
    const OutageErrors a = outage_errors(r.ukf, t0, t1), b = outage_errors(r.paper, t0, t1);
    product_over += a.during > 10.0;
    paper_over += b.during > 10.0;
    worst_product = std::max(worst_product, a.during);
    worst_paper = std::max(worst_paper, b.during);
    std::printf("%4d | %8.2f %8.2f | %8.2f %8.2f | %.3f / %.3f (raw %.3f)\n", s, a.during, a.after, b.during, b.after,
                r.ukf.pos.value(), nv.ukf.pos.value(), r.raw_pos.value());
    if (!program::flush_stdout("outage_study")) return program::kExitFailure;  // each seed takes seconds: stop at once
  }
  std::printf("outage error above 10 m: 8-state UKF %d of %d seeds (worst %.2f m), paper 5-state UKF %d of %d (worst %.2f m)\n",
              product_over, seeds, worst_product, paper_over, seeds, worst_paper);
  return program::close_stdout("outage_study") ? program::kExitOk : program::kExitFailure;
}

int main(int argc, char** argv) { return usv_fusion::program::guarded_main("outage_study", argc, argv, program_main); }

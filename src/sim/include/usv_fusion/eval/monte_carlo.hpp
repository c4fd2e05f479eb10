#pragma once
// Monte Carlo over seeds of one scenario: runs in parallel, aggregated in seed order (so the
// result does not depend on the number of threads).
#include <atomic>
#include <chrono>
#include <cstdint>
#include <exception>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "usv_fusion/eval/scenario_run.hpp"

namespace usv_fusion::eval {

struct FilterSummary {
  Spread pos, vel, hdg, nees_pos, max_pos_err;  // one value per seed
  RmseOverTime pos_t, hdg_t;                    // across seeds
  std::uint64_t gps_gated = 0, compass_gated = 0, resets = 0, filter_faults = 0, rejected_sentences = 0;

  void add(const FilterScore& s) {
    pos.add(s.pos.value());
    vel.add(s.vel.value());
    hdg.add(s.hdg.value());
    nees_pos.add(s.nees_pos_mean());
    max_pos_err.add(s.max_pos_err);
    pos_t.merge(s.pos_t);
    hdg_t.merge(s.hdg_t);
    gps_gated += s.engine.gps_gated;
    compass_gated += s.engine.compass_gated;
    resets += s.engine.gps_resets + s.engine.compass_resets + s.engine.velocity_resets;
    filter_faults += s.engine.filter_faults;
    rejected_sentences += s.replay.rejected;
  }
};

struct ScenarioSummary {
  std::string name;
  int seeds = 0;
  double duration_s = 0.0;
  double runtime_s = 0.0;
  Spread raw_pos, raw_vel, raw_hdg;
  RmseOverTime raw_pos_t, raw_hdg_t;
  FilterSummary ukf, ekf, paper;
  RunResult first;  // seed 0 (with tracks when RunOptions::keep_tracks)
};

/// Calls run(i) for i = 0..n-1 on `threads` threads and returns the results in index order (so
/// they do not depend on the number of threads). The first exception is rethrown.
template <class Run> auto run_indexed(int n, int threads, Run&& run) {
  using R = decltype(run(0));
  std::vector<std::optional<R>> out(static_cast<std::size_t>(std::max(n, 0)));
  std::atomic<int> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto worker = [&] {
    for (int s; (s = next.fetch_add(1)) < n;) {
      try {
        out[static_cast<std::size_t>(s)] = run(s);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
      }
    }
  };
  std::vector<std::thread> pool;
  for (int i = 1; i < std::max(threads, 1); ++i) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  std::vector<R> r;
  r.reserve(out.size());
  for (auto& o : out) r.push_back(std::move(*o));
  return r;
}

/// Runs seeds 0..seeds-1 of `scenario` on `threads` threads. keep_tracks applies to seed 0 only.
inline ScenarioSummary run_monte_carlo(const sim::Scenario& scenario, const RunOptions& options, int seeds,
                                       int threads = 1) {
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<RunResult> runs = run_indexed(seeds, threads, [&](int s) {
    RunOptions o = options;
    o.keep_tracks = options.keep_tracks && s == 0;
    return run_scenario(scenario, o, static_cast<std::uint64_t>(s));
  });

  ScenarioSummary m;
  m.name = scenario.name;
  m.seeds = seeds;
  m.raw_pos_t = RmseOverTime(options.over_time_bin_s);
  m.raw_hdg_t = RmseOverTime(options.over_time_bin_s);
  for (auto* f : {&m.ukf, &m.ekf, &m.paper}) f->pos_t = f->hdg_t = RmseOverTime(options.over_time_bin_s);
  for (auto& r : runs) {
    m.duration_s = r.duration_s;
    m.raw_pos.add(r.raw_pos.value());
    m.raw_vel.add(r.raw_vel.value());
    m.raw_hdg.add(r.raw_hdg.value());
    m.raw_pos_t.merge(r.raw_pos_t);
    m.raw_hdg_t.merge(r.raw_hdg_t);
    m.ukf.add(r.ukf);
    if (options.run_ekf) m.ekf.add(r.ekf);
    if (options.run_paper) m.paper.add(r.paper);
  }
  if (!runs.empty()) m.first = std::move(runs.front());
  m.runtime_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return m;
}

}  // namespace usv_fusion::eval

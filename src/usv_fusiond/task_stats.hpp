#pragma once
// Run-time statistics of one task (the paper's five prioritised tasks, docs/design.md): activations,
// measured period, execution time (mean, last, worst case), response time from release to
// completion, and deadline misses. One thread (the task) writes; any thread reads.
//   periodic task: release = its absolute wake-up time, deadline = its period;
//   event task:    release = when its input came into being (a line's receive time, a state's
//                  production time), deadline = a configured response time.
#include <algorithm>
#include <atomic>
#include <cstdint>

namespace usv_fusiond {

struct TaskStatsView {
  const char* name = "";
  int priority_level = 0;     // the paper's PL, 0..4
  bool realtime = false;      // SCHED_FIFO granted
  int sched_priority = 0;     // SCHED_FIFO priority when realtime
  double period_s = 0.0;      // nominal; 0 for an event-driven task
  double deadline_s = 0.0;
  std::uint64_t activations = 0;
  double mean_period_s = 0.0; // measured between releases
  double exec_last_s = 0.0, exec_mean_s = 0.0, exec_max_s = 0.0;
  double response_max_s = 0.0;
  std::uint64_t deadline_misses = 0;
  std::uint64_t skipped_periods = 0;  // periodic: releases missed entirely (woke more than a period late)
};

class TaskStats {
 public:
  TaskStats(const char* name, int priority_level, double period_s, double deadline_s)
      : name_(name), pl_(priority_level), period_s_(period_s), deadline_ns_(static_cast<std::int64_t>(deadline_s * 1e9)) {}

  void set_policy(bool realtime, int sched_priority) {
    realtime_.store(realtime, std::memory_order_relaxed);
    sched_priority_.store(sched_priority, std::memory_order_relaxed);
  }

  /// One activation: released at release_ns, ran from start_ns to end_ns (CLOCK_MONOTONIC).
  void record(std::int64_t release_ns, std::int64_t start_ns, std::int64_t end_ns) {
    const std::int64_t exec = std::max<std::int64_t>(0, end_ns - start_ns);
    const std::int64_t response = std::max<std::int64_t>(0, end_ns - release_ns);
    const std::uint64_t n = activations_.load(std::memory_order_relaxed);
    if (n == 0) first_release_.store(release_ns, std::memory_order_relaxed);
    last_release_.store(release_ns, std::memory_order_relaxed);
    exec_sum_.store(exec_sum_.load(std::memory_order_relaxed) + exec, std::memory_order_relaxed);
    exec_last_.store(exec, std::memory_order_relaxed);
    if (exec > exec_max_.load(std::memory_order_relaxed)) exec_max_.store(exec, std::memory_order_relaxed);
    if (response > response_max_.load(std::memory_order_relaxed)) response_max_.store(response, std::memory_order_relaxed);
    if (response > deadline_ns_) misses_.store(misses_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
    activations_.store(n + 1, std::memory_order_release);
  }

  void skipped(std::uint64_t periods) {
    skipped_.store(skipped_.load(std::memory_order_relaxed) + periods, std::memory_order_relaxed);
    misses_.store(misses_.load(std::memory_order_relaxed) + periods, std::memory_order_relaxed);
  }

  TaskStatsView view() const {
    TaskStatsView v;
    v.name = name_;
    v.priority_level = pl_;
    v.realtime = realtime_.load(std::memory_order_relaxed);
    v.sched_priority = sched_priority_.load(std::memory_order_relaxed);
    v.period_s = period_s_;
    v.deadline_s = static_cast<double>(deadline_ns_) * 1e-9;
    v.activations = activations_.load(std::memory_order_acquire);
    const double n = static_cast<double>(v.activations);
    if (v.activations > 1)
      v.mean_period_s = static_cast<double>(last_release_.load(std::memory_order_relaxed) -
                                            first_release_.load(std::memory_order_relaxed)) * 1e-9 / (n - 1.0);
    if (v.activations > 0) v.exec_mean_s = static_cast<double>(exec_sum_.load(std::memory_order_relaxed)) * 1e-9 / n;
    v.exec_last_s = static_cast<double>(exec_last_.load(std::memory_order_relaxed)) * 1e-9;
    v.exec_max_s = static_cast<double>(exec_max_.load(std::memory_order_relaxed)) * 1e-9;
    v.response_max_s = static_cast<double>(response_max_.load(std::memory_order_relaxed)) * 1e-9;
    v.deadline_misses = misses_.load(std::memory_order_relaxed);
    v.skipped_periods = skipped_.load(std::memory_order_relaxed);
    return v;
  }

  const char* name() const { return name_; }
  int priority_level() const { return pl_; }

 private:
  const char* name_;
  int pl_;
  double period_s_;
  std::int64_t deadline_ns_;
  std::atomic<bool> realtime_{false};
  std::atomic<int> sched_priority_{0};
  std::atomic<std::uint64_t> activations_{0}, misses_{0}, skipped_{0};
  std::atomic<std::int64_t> first_release_{0}, last_release_{0}, exec_sum_{0}, exec_last_{0}, exec_max_{0}, response_max_{0};
};

}  // namespace usv_fusiond

#pragma once
// Three of the five tasks (docs/design.md, the task table); acquisition (PL3) and command
// response (PL4) have their own headers.
//   data management (PL2): lines -> Replay (SampleDecoder + FusionEngine) -> states on the output
//                          grid; forwards the raw lines to the record log (record_task.hpp)
//   output control (PL1):  states -> JSON lines / fused NMEA for the subscribed clients, decimated
//                          per client
//   status display (PL0):  sensor rates; the terminal status screen, twice a second
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "usv_fusion/engine.hpp"
#include "usv_fusion/engine/config/engine_config.hpp"
#include "usv_fusion/output/json_line.hpp"
#include "usv_fusion/output/nav_nmea.hpp"
#include "usv_fusion/replay/log.hpp"
#include "usv_fusion/replay/replay.hpp"
#include "usv_fusiond/pipeline.hpp"
#include "usv_fusiond/status.hpp"

namespace usv_fusiond {

class FusionTask {
 public:
  FusionTask(Pipeline& pipe, const usv_fusion::EngineConfig& config, double rate_hz, bool record,
             usv_fusion::nmea::DecodeOptions options);
  /// Runs until stop(), then drains what is queued.
  void run();
  void stop();

 private:
  void drain();
  void publish();

  static constexpr std::size_t kRecordWakeThreshold = 4096;
  // Lines the decoder rejects (junk, or types it does not decode such as GSV) are recorded up to
  // this many a second: enough for a receiver's own extra sentences, while a flood of framable
  // junk cannot fill the disk. The rest are counted (record_junk_dropped), not recorded.
  static constexpr std::uint64_t kRecordRejectedPerSecond = 200;
  static constexpr std::int64_t kRecordRejectedWindowNs = 1000000000LL;
  bool record_rejected_allowed(std::int64_t stamp_ns);
  Pipeline& pipe_;
  usv_fusion::FusionEngine engine_;
  usv_fusion::Replay<usv_fusion::FusionEngine> replay_;
  bool record_;
  std::atomic<bool> stop_{false};
  FusionSnapshot snap_;
  usv_fusion::NavState last_state_;
  double last_gga_t_ = -1e9;
  bool pushed_ = false;
  std::int64_t rejected_window_ns_ = 0;  // start of the current second of rejected lines
  std::uint64_t rejected_in_window_ = 0;
};

class OutputTask {
 public:
  explicit OutputTask(Pipeline& pipe);
  void run();
  void stop();

 private:
  void drain_states();

  Pipeline& pipe_;
  std::atomic<bool> stop_{false};
  usv_fusion::output::NavJsonWriter json_;
  usv_fusion::output::NavNmeaComposer nmea_;
  NetItem item_;
  std::uint32_t gen_[kMaxClients] = {};
  std::int64_t last_k_[kMaxClients] = {};
  std::int64_t release_ = -1;
};

class StatusTask {
 public:
  StatusTask(Pipeline& pipe, const DaemonInfo& info, bool draw, double period_s = 0.5);
  void run();
  void stop() { stop_.store(true); }

 private:
  void update_rates(std::int64_t now);
  void report_record();

  Pipeline& pipe_;
  const DaemonInfo& info_;
  bool draw_;
  std::int64_t period_ns_;
  std::atomic<bool> stop_{false};
  static constexpr int kWindow = 11;  // rate over the last 10 periods (5 s)
  std::int64_t t_hist_[kWindow] = {};
  std::uint64_t n_hist_[kNumRoles][kWindow] = {};
  int ticks_ = 0;
  bool record_failing_ = false;
  std::int64_t record_failing_since_ = 0;
};

}  // namespace usv_fusiond

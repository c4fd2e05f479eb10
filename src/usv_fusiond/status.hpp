#pragma once
// What STATUS reports and the status screen shows, gathered from the pipeline's counters and
// snapshots (any thread may gather), as one JSON object or as a terminal screen.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "usv_fusiond/device_spec.hpp"
#include "usv_fusiond/pipeline.hpp"

namespace usv_fusiond {

/// Fixed facts of this run.
struct DaemonInfo {
  std::string version;
  std::string listen;         // actual address and port
  std::string nmea_listen;    // the read-only NMEA feed's, when there is one
  std::string record_path;    // empty: not recording
  bool auth_required = false;
  bool memory_locked = false;
  std::string memory_note;    // why not, when not
  double output_rate_hz = 10.0;
  std::int64_t start_ns = 0;
  std::array<bool, kNumRoles> configured{};
  std::array<std::string, kNumRoles> device_text;
  std::array<SourceKind, kNumRoles> device_kind{};
};

struct DeviceStatus {
  std::string role, spec, kind;
  bool connected = false, finished = false;
  std::uint64_t bytes = 0, lines = 0, forwarded = 0, discarded_stopped = 0, overflow = 0;
  std::uint64_t framing = 0, too_long = 0, non_printable = 0, cut_off = 0, partial_at_disconnect = 0;
  std::uint64_t log_malformed = 0, log_untimed = 0;
  std::uint64_t opens = 0, reconnects = 0, open_failures = 0, disconnects = 0;
  std::uint64_t in_use_refusals = 0, device_changes = 0;
  double rate_hz = 0.0, gap_total_s = 0.0, last_gap_s = 0.0;
  double age_s = -1.0;   // since the last line; -1: none yet
  double down_s = 0.0;   // disconnected for this long
  std::string last_error;
};

struct StatusData {
  double now_s = 0.0, uptime_s = 0.0;
  bool acquiring = false;
  std::uint64_t starts = 0, stops = 0;
  std::vector<DeviceStatus> devices;
  FusionSnapshot fusion;
  std::uint64_t out_states = 0, out_json = 0, out_nmea = 0, out_net_overflows = 0, records = 0, record_errors = 0;
  bool recording = false, record_failed = false;
  std::uint64_t records_lost = 0, record_buffered = 0;
  std::uint64_t record_rotations = 0, record_rotation_failures = 0, record_files_removed = 0;
  std::string record_error;  // the current write failure, when record_failed
  int clients = 0;
  std::uint64_t accepted = 0, rejected_busy = 0, dropped_slow = 0, timed_out = 0, auth_failures = 0, auth_drops = 0;
  std::uint64_t commands = 0, command_errors = 0, too_long = 0, stream_lines = 0, bytes_sent = 0, closed = 0;
  std::uint64_t internal_errors = 0;  // a reply that could not be composed (answered "ERR internal")
  std::uint64_t auth_timeouts = 0, unauth_evicted = 0, auth_rate_limited = 0;
  std::uint64_t reads_paced = 0, accepts_paced = 0, accept_errors = 0;
  int feed_clients = 0;
  std::uint64_t feed_accepted = 0, feed_rejected = 0;
  std::array<TaskStatsView, kNumTasks> tasks;
  DaemonInfo info;
};

StatusData gather_status(const Pipeline& pipe, const DaemonInfo& info);

/// The STATUS reply's object (one line, no line ending).
std::string status_json(const StatusData& s);

/// The GET reply's object: the last fused state as a JSON line (navigation fields null before
/// the first state), t = now when there is none.
std::string state_json(const FusionSnapshot& f, double now_s);

/// The status screen (the paper's LCD task): plain text lines, at most `width` columns.
std::string render_status_screen(const StatusData& s, int width = 100);

}  // namespace usv_fusiond

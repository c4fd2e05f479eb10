#pragma once
// What the five tasks share: the bounded lock-free queues between them, their wake-ups, and the
// counters and snapshots that STATUS and the status screen read. Each counter has one writer.
//
//   acquisition (PL3) --lines--> fusion (PL2) --states--> output (PL1) --net--> command (PL4)
//                                       \--records--> the record's thread (normal scheduling)
//
// A full queue never blocks its producer: the item is dropped and counted.
#include <boost/lockfree/spsc_queue.hpp>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string_view>

#include "usv_fusion/core/nav_state.hpp"
#include "usv_fusion/nmea/decoder.hpp"
#include "usv_fusion/nmea/sentence.hpp"
#include "usv_fusion/output/nav_nmea.hpp"
#include "usv_fusion/replay/replay.hpp"
#include "usv_fusiond/command.hpp"
#include "usv_fusiond/seqlock.hpp"
#include "usv_fusiond/task_stats.hpp"
#include "usv_fusiond/wakeup.hpp"

namespace usv_fusiond {

inline constexpr std::size_t kMaxClients = 64;  // a client set is a 64-bit mask
inline constexpr int kNumRoles = 3;
enum Role : std::uint8_t { kGps = 0, kCompass = 1, kImu = 2 };
inline const char* role_name(int r) {
  static constexpr const char* k[kNumRoles] = {"gps", "compass", "imu"};
  return (r >= 0 && r < kNumRoles) ? k[r] : "?";
}

enum TaskId : int { kTaskCommand = 0, kTaskAcquisition, kTaskFusion, kTaskOutput, kTaskStatus, kNumTasks };

/// A framed sentence with its receive time.
struct LineItem {
  double t = 0.0;                 // receive time [s], CLOCK_MONOTONIC rounded to 1 us
  std::int64_t stamp_ns = 0;      // the same, unrounded
  std::uint8_t source = 0;        // Role
  std::uint16_t len = 0;
  char text[usv_fusion::nmea::kMaxSentenceLength];
  std::string_view sentence() const { return std::string_view(text, len); }
};

struct StateItem {
  usv_fusion::NavState state;
  std::int64_t produced_ns = 0;
};

/// Formatted stream text for the clients in `mask`.
struct NetItem {
  std::uint64_t mask = 0;
  StreamFormat format = StreamFormat::off;
  std::uint16_t len = 0;
  char text[usv_fusion::output::NavNmeaComposer::kCapacity];
  std::string_view view() const { return std::string_view(text, len); }
};

/// A counter with one writing thread; readable from any.
class Counter {
 public:
  void add(std::uint64_t n = 1) { v_.store(v_.load(std::memory_order_relaxed) + n, std::memory_order_relaxed); }
  void set(std::uint64_t n) { v_.store(n, std::memory_order_relaxed); }
  std::uint64_t get() const { return v_.load(std::memory_order_relaxed); }

 private:
  std::atomic<std::uint64_t> v_{0};
};

struct ErrorText {
  char text[120] = {};
  void set(std::string_view s) {
    const std::size_t n = std::min(s.size(), sizeof text - 1);
    std::memcpy(text, s.data(), n);
    text[n] = 0;
  }
};

/// One sensor's input stage (written by the acquisition task; rate_hz by the status task).
struct DeviceStats {
  std::atomic<bool> configured{false}, connected{false}, finished{false};
  Counter opens, open_failures, disconnects;
  Counter in_use_refusals;  // open failures because another program holds the device
  Counter device_changes;   // reopens that found a different device at the path
  Counter bytes, lines, framing, too_long, non_printable, cut_off, partial_at_disconnect;
  Counter forwarded, discarded_stopped, overflow;  // lines = forwarded + discarded_stopped + overflow
  Counter log_malformed, log_untimed;              // log sources only
  std::atomic<std::int64_t> gap_total_ns{0}, last_gap_ns{0}, down_since_ns{0}, last_line_ns{0};
  std::atomic<double> rate_hz{0.0};
  SeqLock<ErrorText> last_error;
  std::uint64_t reconnects() const { return opens.get() > 0 ? opens.get() - 1 : 0; }
  std::uint64_t framing_errors() const { return framing.get() + too_long.get() + non_printable.get() + cut_off.get(); }
};

struct OutputStats {
  Counter states, json_lines, nmea_blocks, net_overflows;
  Counter records;          // sentences the record file has taken
  Counter record_lost;      // sentences that never reached it (buffer full, or unwritten at the end)
  Counter record_buffered;  // sentences waiting to be written (a level, not a count)
  Counter record_errors;    // failed writes
  Counter record_rotations, record_rotation_failures;  // --record-max-bytes: files begun; renames/creates that failed
  Counter record_files_removed;  // rotated files deleted as the oldest beyond those kept
  std::atomic<bool> recording{false};
  std::atomic<bool> record_failed{false};  // the last write failed: the record is not being written now
  SeqLock<ErrorText> record_error;          // why
};

struct NetStats {
  Counter accepted, rejected_busy, dropped_slow, timed_out, auth_failures, auth_drops;
  Counter commands, errors, too_long, stream_lines, bytes_sent, closed, internal_errors;
  Counter auth_timeouts;          // closed for not authenticating in time (or in few enough lines)
  Counter unauth_evicted;         // unauthenticated, closed to make room for a newer client
  Counter auth_rate_limited;      // AUTHs refused unread: too many failures lately
  Counter reads_paced;            // reads put off: a client past its bytes or commands per second
  Counter accepts_paced, accept_errors;  // accepting put off: too many per second; accept() failed
  Counter feed_accepted, feed_rejected;  // the NMEA feed port's
  std::atomic<int> connected{0}, feed_connected{0};
};

/// NavState without Eigen members (trivially copyable, for SeqLock).
struct NavSnapshot {
  double t = 0.0;
  std::uint32_t flags = 0;
  double lat_deg = 0, lon_deg = 0, east_m = 0, north_m = 0, ve_mps = 0, vn_mps = 0, yaw_rad = 0, heading_deg = 0;
  double std_east_m = 0, std_north_m = 0, std_ve_mps = 0, std_vn_mps = 0, std_heading_deg = 0;
  double cov[usv_fusion::NavLayout::kNavDim * usv_fusion::NavLayout::kNavDim] = {};  // NavState::covariance, column-major
  double origin_lat_deg = 0, origin_lon_deg = 0;
  /// NavState::covariance(i, j), i and j NavLayout's indices.
  double covariance(int i, int j) const { return cov[j * usv_fusion::NavLayout::kNavDim + i]; }
};

inline NavSnapshot to_snapshot(const usv_fusion::NavState& s) {
  NavSnapshot o;
  o.t = s.t;
  o.flags = s.flags;
  o.lat_deg = s.lat_deg;
  o.lon_deg = s.lon_deg;
  o.east_m = s.east_m;
  o.north_m = s.north_m;
  o.ve_mps = s.ve_mps;
  o.vn_mps = s.vn_mps;
  o.yaw_rad = s.yaw_rad;
  o.heading_deg = s.heading_deg;
  o.std_east_m = s.std_east_m;
  o.std_north_m = s.std_north_m;
  o.std_ve_mps = s.std_ve_mps;
  o.std_vn_mps = s.std_vn_mps;
  o.std_heading_deg = s.std_heading_deg;
  Eigen::Map<usv_fusion::NavCovariance>(o.cov) = s.covariance;
  o.origin_lat_deg = s.origin_lat_deg;
  o.origin_lon_deg = s.origin_lon_deg;
  return o;
}

inline usv_fusion::NavState from_snapshot(const NavSnapshot& o) {
  usv_fusion::NavState s;
  s.t = o.t;
  s.flags = o.flags;
  s.lat_deg = o.lat_deg;
  s.lon_deg = o.lon_deg;
  s.east_m = o.east_m;
  s.north_m = o.north_m;
  s.ve_mps = o.ve_mps;
  s.vn_mps = o.vn_mps;
  s.yaw_rad = o.yaw_rad;
  s.heading_deg = o.heading_deg;
  s.std_east_m = o.std_east_m;
  s.std_north_m = o.std_north_m;
  s.std_ve_mps = o.std_ve_mps;
  s.std_vn_mps = o.std_vn_mps;
  s.std_heading_deg = o.std_heading_deg;
  s.covariance = Eigen::Map<const usv_fusion::NavCovariance>(o.cov);
  s.origin_lat_deg = o.origin_lat_deg;
  s.origin_lon_deg = o.origin_lon_deg;
  return s;
}

/// The last GPS fix the decoder produced (for the status screen: fix quality).
struct FixInfo {
  double t = -1.0;
  int quality = -1;
  int sats = -1;
  double hdop = -1.0;
  bool has_position = false;
};

/// Published by the fusion task after each batch.
struct FusionSnapshot {
  bool have_state = false;   // a state was emitted since start
  NavSnapshot state;         // the last state emitted (what the stream and GET carry)
  usv_fusion::nmea::DecodeCounters decoder;
  usv_fusion::EngineCounters engine;
  usv_fusion::ReplayCounters replay;
  FixInfo fix;
  std::uint64_t lines = 0;             // lines taken from the queue
  std::uint64_t records_queued = 0, record_overflows = 0;
  std::uint64_t record_junk_dropped = 0;  // rejected lines past the record's per-second allowance
  std::uint64_t states_queued = 0, state_overflows = 0;
  bool initialised = false;
  double engine_time = 0.0;
};

/// A client's stream subscription as one word: format (2 bits), rate in mHz (32 bits), and a
/// generation (30 bits) that changes whenever the slot's client or subscription changes.
inline std::uint64_t pack_subscription(StreamFormat f, double hz, std::uint32_t generation) {
  if (f == StreamFormat::off) return 0;
  // A positive rate never packs to 0 ("every state"); the parsers reject what is below 1 mHz.
  constexpr double kMaxMhz = 4294967295.0;
  std::uint64_t mhz = 0;
  if (hz > 0.0) mhz = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(std::min(hz * 1000.0, kMaxMhz))));
  return static_cast<std::uint64_t>(f) | (mhz << 2) | (static_cast<std::uint64_t>(generation & 0x3FFFFFFFu) << 34);
}
inline StreamFormat subscription_format(std::uint64_t s) { return static_cast<StreamFormat>(s & 3u); }
inline double subscription_hz(std::uint64_t s) { return static_cast<double>((s >> 2) & 0xFFFFFFFFull) / 1000.0; }
inline std::uint32_t subscription_generation(std::uint64_t s) { return static_cast<std::uint32_t>(s >> 34); }

struct Pipeline {
  Pipeline()
      : tasks{TaskStats("command", 4, 0.0, 1e-3), TaskStats("acquisition", 3, 0.0, 1e-3),
              TaskStats("fusion", 2, 0.0, 1e-3), TaskStats("output", 1, 0.0, 1e-3),
              TaskStats("status", 0, 0.5, 0.5)} {
    for (auto& s : subscriptions) s.store(0, std::memory_order_relaxed);
  }

  std::atomic<bool> acquiring{false};  // START / STOP
  std::atomic<std::uint64_t> starts{0}, stops{0};

  boost::lockfree::spsc_queue<LineItem, boost::lockfree::capacity<8192>> lines;     // acquisition -> fusion
  boost::lockfree::spsc_queue<StateItem, boost::lockfree::capacity<1024>> states;   // fusion -> output
  static constexpr std::size_t kRecordCapacity = 16384;
  boost::lockfree::spsc_queue<LineItem, boost::lockfree::capacity<kRecordCapacity>> records;  // fusion -> record
  boost::lockfree::spsc_queue<NetItem, boost::lockfree::capacity<1024>> net;        // output -> command
  Wakeup fusion_wake, output_wake, net_wake, record_wake;

  SeqLock<FusionSnapshot> fusion;
  std::array<DeviceStats, kNumRoles> devices;
  OutputStats output;
  NetStats netstats;
  TaskStats tasks[kNumTasks];
  std::array<std::atomic<std::uint64_t>, kMaxClients> subscriptions;
};

}  // namespace usv_fusiond

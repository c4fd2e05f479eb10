#pragma once
// How fast one control client may make the command task work (no I/O): bytes read per second
// (a token bucket) and commands per second (a one-second window). The command task has the
// highest priority, so a client past either limit is simply not read until it is within them
// again: its bytes wait in its socket, and TCP slows the sender.
#include <algorithm>
#include <cstdint>

namespace usv_fusiond {

struct PaceLimits {
  double bytes_per_s;
  double burst_bytes;
  int commands_per_s;
};

// A client not yet authenticated (and the NMEA feed's, whose input is ignored) reads little: a
// 100 KiB line still ends within seconds. An authenticated client may send more.
inline constexpr PaceLimits kUnauthenticatedPace{16.0 * 1024, 64.0 * 1024, 20};
inline constexpr PaceLimits kAuthenticatedPace{256.0 * 1024, 256.0 * 1024, 100};

class ReadPacer {
 public:
  static constexpr std::int64_t kNsPerS = 1000000000LL;

  explicit ReadPacer(std::int64_t now_ns) : t_ns_(now_ns), window_ns_(now_ns) {}

  /// Bytes read now (taken from the budget, which may go below zero).
  void read(std::size_t n, const PaceLimits& lim, std::int64_t now_ns) {
    refill(lim, now_ns);
    tokens_ -= static_cast<double>(n);
  }
  /// A command handled now.
  void command(std::int64_t now_ns) {
    if (now_ns - window_ns_ >= kNsPerS) {
      window_ns_ = now_ns;
      commands_ = 0;
    }
    ++commands_;
  }
  /// How long to wait before the next read [ns]; 0: read at once.
  std::int64_t wait_ns(const PaceLimits& lim, std::int64_t now_ns) {
    refill(lim, now_ns);
    std::int64_t wait = 0;
    if (tokens_ < 0) wait = static_cast<std::int64_t>(-tokens_ / lim.bytes_per_s * static_cast<double>(kNsPerS)) + 1;
    if (commands_ >= lim.commands_per_s && now_ns - window_ns_ < kNsPerS) wait = std::max(wait, window_ns_ + kNsPerS - now_ns);
    return wait;
  }

 private:
  void refill(const PaceLimits& lim, std::int64_t now_ns) {
    if (first_) {
      tokens_ = lim.burst_bytes;
      first_ = false;
    }
    if (now_ns > t_ns_)
      tokens_ = std::min(lim.burst_bytes, tokens_ + static_cast<double>(now_ns - t_ns_) / static_cast<double>(kNsPerS) * lim.bytes_per_s);
    t_ns_ = std::max(t_ns_, now_ns);
  }

  bool first_ = true;
  double tokens_ = 0.0;
  std::int64_t t_ns_, window_ns_;
  int commands_ = 0;
};

}  // namespace usv_fusiond

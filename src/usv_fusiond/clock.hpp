#pragma once
// The daemon's one time base: CLOCK_MONOTONIC. A line's receive time is taken at the acquisition
// task after its last byte was read, and rounded to the microsecond, so that the record log
// (LogWriter prints 6 decimals) reads back as exactly the double the engine saw.
#include <cstdint>
#include <ctime>

namespace usv_fusiond {

inline std::int64_t mono_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

inline std::int64_t real_ns() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

/// Receive time in seconds, rounded to the microsecond.
inline double stamp_seconds(std::int64_t ns) {
  const std::int64_t us = (ns + 500) / 1000;
  return static_cast<double>(us) / 1e6;
}

inline double ns_to_s(std::int64_t ns) { return static_cast<double>(ns) * 1e-9; }
inline std::int64_t s_to_ns(double s) { return static_cast<std::int64_t>(s * 1e9); }

inline timespec to_timespec(std::int64_t ns) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(ns / 1000000000LL);
  ts.tv_nsec = static_cast<long>(ns % 1000000000LL);
  return ts;
}

/// Sleeps until the absolute CLOCK_MONOTONIC time `ns` (the analogue of vTaskDelayUntil).
inline void sleep_until_ns(std::int64_t ns) {
  const timespec ts = to_timespec(ns);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) != 0) {
  }
}

}  // namespace usv_fusiond

#pragma once
// validate(EngineConfig): every key inside its range (schema.hpp), and the rules that
// tie keys together. The engine refuses a configuration that fails; programs print the reason.
#include <cmath>
#include <cstdio>
#include <string>
#include <type_traits>

#include "usv_fusion/engine/config/schema.hpp"

namespace usv_fusion {

namespace detail {
inline std::string number(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.10g", v);
  return b;
}
}  // namespace detail

/// Why a configuration is unusable ("gps.max_hdop = -1 is outside (0, 100]"), or "" when it is fine.
inline std::string validate(const EngineConfig& c) {
  std::string err;
  auto check = [&err](const KeyInfo& k, const auto& value) {
    using T = std::decay_t<decltype(value)>;
    if constexpr (!std::is_same_v<T, bool>) {
      if (err.empty() && !k.range.contains(static_cast<double>(value)))
        err = k.name() + " = " + detail::number(static_cast<double>(value)) + " is outside " + k.range.to_string();
    }
  };
  visit_config(c, check);
  if (!err.empty()) return err;
  const TimingConfig& t = c.timing;
  if (!(t.max_predict_step_s <= t.max_gap_s)) return "timing.max_predict_step_s must not exceed timing.max_gap_s";
  if (!(t.backward_tolerance_s < t.time_reset_s)) return "timing.backward_tolerance_s must be below timing.time_reset_s";
  if (!(t.jump_s <= t.max_gap_s)) return "timing.jump_s must not exceed timing.max_gap_s";
  if (!(c.imu.timeout_s <= t.max_gap_s)) return "imu.timeout_s must not exceed timing.max_gap_s";
  if (!(c.imu.batch_s < c.imu.timeout_s)) return "imu.batch_s must be below imu.timeout_s";
  if (!(c.gps.latency_s < t.history_s)) return "gps.latency_s must be below timing.history_s";
  return {};
}

}  // namespace usv_fusion

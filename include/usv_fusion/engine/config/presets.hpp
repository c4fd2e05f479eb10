#pragma once
// Named configurations besides the embedded defaults (EngineConfig{}, for sensors at sea).
#include "usv_fusion/engine/config/engine_config.hpp"

namespace usv_fusion {

/// The paper's Section V sensors: white GPS noise of 2.5 m per axis at HDOP 1 (no correlated part),
/// fixes received at their epoch, and a level IMU whose bias is constant. config/paper_conditions.yaml
/// is the same as a file.
inline EngineConfig paper_conditions() {
  EngineConfig c;
  c.gps.std_m_at_hdop1 = 2.5;
  c.gps.error_std_m = 0.01;  // (the error states stay, at a negligible size)
  c.gps.latency_s = 0.0;
  c.imu.accel_bias_psd = 1e-7;
  return c;
}

}  // namespace usv_fusion

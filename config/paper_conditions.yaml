# The paper's Section V sensors (engine/config/presets.hpp: paper_conditions()): white GPS noise of
# 2.5 m per axis at HDOP 1, fixes received at their epoch, a level IMU with a constant bias.
# Every other key has its embedded default (config/usv_fusion.yaml).
gps:
  std_m_at_hdop1: 2.5
  error_std_m: 0.01
  latency_s: 0.0
imu:
  accel_bias_psd: 1.0e-7

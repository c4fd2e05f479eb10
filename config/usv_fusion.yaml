# usv_fusion configuration: every key, with its default and allowed range
# (include/usv_fusion/engine/config/schema.hpp). One file configures fuse_log, usv_fusiond and the
# ROS node. Delete what you don't change; an unknown key or a value out of range is an error.

datum:
  use_configured: false                  # false: the first confirmed fix is the ENU origin
  lat_deg: 0.0                           # configured ENU origin, WGS-84 latitude; [-90, 90]
  lon_deg: 0.0                           # configured ENU origin, longitude; [-180, 180]
  alt_m: 0.0                             # height of the ENU plane above the ellipsoid; [-1000, 10000]
gps:
  std_m_at_hdop1: 1.5                    # autonomous fix: 1-sigma per axis at HDOP 1; (0, 100]
  min_std_m: 0.5                         # autonomous fix: floor of the 1-sigma; (0, 100]
  dgps_factor: 0.5                       # DGPS/PPS: std = factor * autonomous std; (0, 1]
  dgps_min_std_m: 0.25                   # DGPS/PPS: floor; (0, 100]
  rtk_float_std_m: 0.5                   # RTK float: 1-sigma per axis; (0, 100]
  rtk_float_min_std_m: 0.1               # RTK float: floor (GST); (0, 100]
  rtk_fixed_std_m: 0.05                  # RTK fixed: 1-sigma per axis; (0, 100]
  rtk_fixed_min_std_m: 0.01              # RTK fixed: floor (GST); (0, 100]
  hdop_when_absent: 1.5                  # HDOP assumed for RMC/GLL fixes; (0, 100]
  min_sats: 4                            # fewer satellites: fix not used; [0, 64]
  max_hdop: 10.0                         # larger HDOP: fix not used; (0, 100]
  gst_max_age_s: 1.5                     # a GST this recent replaces the HDOP model; [0, 60]
  timeout_s: 3.0                         # no usable fix for longer: dead reckoning; (0, 3600]
  same_epoch_s: 0.02                     # without UTC: one type's sentences this close are one epoch; [0, 1]
  prefer_window_s: 2.5                   # GGA over RMC/GLL, RMC over VTG while it flows; [0, 60]
  latency_s: 0.2                         # receive time minus measurement time of a fix; [0, 1]
  align_utc: true                        # one measurement time per UTC epoch
  error_std_m: 1.25                      # time-correlated fix error, 1-sigma per axis; (0, 100]
  error_tau_s: 120.0                     # its correlation time; (0, 1e5]
  use_velocity: true                     # RMC/VTG speed and course as a measurement
  velocity_std_mps: 0.15                 # velocity 1-sigma per axis; (0, 100]
  min_speed_for_course_mps: 0.3          # below: course meaningless; [0, 100]
compass:
  std_deg: 1.5                           # heading 1-sigma; (0, 180]
  magnetic_variation_deg: 0.0            # East positive; used when neither the sentence nor RMC carries one; [-180, 180]
  timeout_s: 2.0                         # no heading for longer: not compass-aided; (0, 3600]
  hdt_std_deg: 0.0                       # HDT (GNSS compass) 1-sigma; 0: std_deg; [0, 180]
  mount_offset_deg: 0.0                  # HDT antenna baseline clockwise from the bow; [-180, 180]
imu:
  accel_psd: 2.0e-4                      # white acceleration PSD per axis [m^2/s^3]; (0, 1e3]
  yaw_rate_psd: 2.0e-6                   # yaw-rate PSD [rad^2/s]; (0, 1e3]
  timeout_s: 0.5                         # an IMU reading is held at most this long; (0, 5]
  accel_psd_without_imu: 0.05            # acceleration PSD while the IMU is missing; (0, 1e3]
  yaw_rate_psd_without_imu: 1e-3         # yaw-rate PSD while the IMU is missing; (0, 1e3]
  accel_bias_psd: 1e-4                   # accelerometer bias random walk [m^2/s^5]; (0, 1]
  yaw_rate_bias_psd: 1e-10               # yaw-rate bias random walk [rad^2/s^3]; (0, 1]
  max_accel_mps2: 50.0                   # specific force beyond this: corrupt; (0, 1e4]
  max_rate_rps: 10.0                     # angular rate beyond this: corrupt; (0, 1e3]
  level: true                            # level the specific force (false: the paper's 2-D eq. 1)
  use_device_attitude: true              # level with the device's roll and pitch when sent
  tilt_time_constant_s: 10.0             # estimated tilt: gravity correction time; [0.1, 1000]
  batch_s: 0.1                           # IMU intervals per predict, at most this long (0: one predict per sample); [0, 0.5]
plausibility:
  max_speed_mps: 30.0                    # speed over ground a vessel can have; (0, 1000]
  max_accel_mps2: 15.0                   # levelled horizontal acceleration; (0, 1000]
  max_turn_rate_dps: 90.0                # yaw rate about the vertical; (0, 3600]
gate:
  probability: 0.9995                    # chi-square quantile of the gate; (0, 1)
  max_consecutive_rejections: 5          # then reset, if the rejected agree; [1, 1000]
init:
  velocity_std_mps: 2.0                  # initial velocity 1-sigma; (0, 100]
  heading_from_cog_min_speed_mps: 1.0    # no compass: heading from COG above; [0, 100]
  compass_wait_s: 5.0                    # wait this long for a compass before COG; [0, 3600]
  accel_bias_std_mps2: 0.05              # initial accelerometer bias 1-sigma; (0, 10]
  yaw_rate_bias_std_rps: 0.005           # initial yaw-rate bias 1-sigma; (0, 1]
  confirm_fixes: 3                       # consistent fixes before a (re)initialisation; [1, 100]
timing:
  max_predict_step_s: 0.05               # prediction sub-step; [1e-3, 1]
  backward_tolerance_s: 0.05             # older samples applied at filter time; [0, 1]
  jump_s: 2.0                            # a sample this far ahead is a time jump; [0.1, 3600]
  jump_confirm_samples: 3                # agreeing samples that confirm a jump; [1, 1000]
  time_reset_s: 5.0                      # a confirmed jump back beyond this: new time base; (0, 1e6]
  max_gap_s: 60.0                        # silence beyond this: re-initialise; (0, 86400]
  max_horizon_s: 2.0                     # state_at predicts at most this far; (0, 60]
  history_s: 1.0                         # how late a measurement may be fused at its time; (0, 5]
ukf:
  alpha: 1.0                             # Merwe sigma-point spread; [0.0001, 10]
  beta: 2.0                              # prior knowledge of the distribution (2: Gaussian); [0, 10]
  kappa: 0.0                             # secondary scaling; [-4, 100]
  covariance_interval: 5                 # predicts per factorisation of P (1: every predict); [1, 50]

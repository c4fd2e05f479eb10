# item 5: a negative limit rejects every IMU sample
imu:
  max_accel_mps2: -1

# item 5: NaN for a rate
imu:
  accel_psd: .nan

# item 5: NaN for a time
timing:
  max_gap_s: .nan

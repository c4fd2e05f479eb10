# item 12: !!str 4 is a string, not an integer
gps:
  min_sats: !!str 4

# item 5: a section given twice (the second was silently ignored)
gps:
  min_sats: 4
gps:
  min_sats: 12

# item 5: a key given twice
gps:
  min_sats: 4
  min_sats: 12

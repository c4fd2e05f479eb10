# a sequence where a number belongs
gps:
  min_sats: [4]

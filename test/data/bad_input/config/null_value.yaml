# nothing where a number belongs
gps:
  min_sats:

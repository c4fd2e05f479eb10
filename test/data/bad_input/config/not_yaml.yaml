# not YAML at all
gps: {min_sats: 4
  : ][

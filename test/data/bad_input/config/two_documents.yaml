# item 5: a second YAML document (silently ignored before)
gps:
  min_sats: 4
---
gps:
  min_sats: 12

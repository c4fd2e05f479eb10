# item 5: a negative limit rejects every fix
gps:
  max_hdop: -5

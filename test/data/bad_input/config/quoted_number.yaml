# a quoted number is a string
gps:
  max_hdop: "10"

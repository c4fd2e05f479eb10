# the top level is not a map
3

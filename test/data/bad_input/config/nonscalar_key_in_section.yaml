# item 4: a key that is not a plain scalar, inside a section
gps:
  ? [a, b]
  : 1

# item 4: a key that is not a plain scalar
? [a, b]
: 1

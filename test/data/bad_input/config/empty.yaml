# an empty configuration: the defaults

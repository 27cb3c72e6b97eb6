? [duration, name]
: 1.0

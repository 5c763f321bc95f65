# A span of time: seconds and nanoseconds.

# Whole seconds (can be negative).
int32 sec

# Nanoseconds past sec, in [0, 1e9).
uint32 nanosec

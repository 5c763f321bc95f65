# A point in time: seconds and nanoseconds since the epoch of its clock.

# Whole seconds; negative before the epoch.
int32 sec

# Nanoseconds past sec, in [0, 1e9).
uint32 nanosec

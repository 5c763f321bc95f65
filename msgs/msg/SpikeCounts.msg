# How many spikes each neuron group of the spiking network emitted during a
# time window: for live raster/rate plots and for checking that the network
# is alive.
#
# Published by the brain on /brain/spike_counts, once per window, with
# best-effort (sensor-data) QoS.

# stamp: sim time at the end of the window. frame_id: empty (not spatial).
std_msgs/Header header

# Group names, e.g. ["tarL", "tarR", "obsL", "obsR", "ML", "MR"].
string[] groups

# counts[i]: spikes emitted by all neurons of groups[i] together during
# the window.
uint32[] counts

# neurons[i]: number of neurons in groups[i], so that the mean firing rate
# of the group is counts[i] / (neurons[i] * window) [Hz].
uint32[] neurons

# Length of the window [s], ending at header.stamp.
float64 window

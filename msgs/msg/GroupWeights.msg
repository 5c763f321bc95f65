# Mean synaptic weight of each connection group of the spiking network:
# for live plots of how the network learns (the paper's Figure 9 shows the
# eight sensory-to-motor groups tarL/tarR/obsL/obsR -> ML/MR over time).
#
# Published by the brain on /brain/group_weights, at a low rate (e.g. 1 Hz
# of sim time), with reliable QoS.

# stamp: sim time of the snapshot. frame_id: empty (not spatial).
std_msgs/Header header

# Names of the presynaptic groups (rows), e.g. ["tarL", "tarR", "obsL", "obsR"].
string[] pre_groups

# Names of the postsynaptic groups (columns), e.g. ["ML", "MR"].
string[] post_groups

# Row-major matrix of mean weights, len(pre_groups) * len(post_groups)
# entries: mean_weight[i * len(post_groups) + j] is the mean weight of the
# synapses from pre_groups[i] to post_groups[j], in the network's weight
# units (dimensionless, bounded to [0, 4] in this project).
float64[] mean_weight

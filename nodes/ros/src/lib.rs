//! Shared ROS 2 plumbing for the snn-nav nodes: loopback DDS participants, domain id, names and remapping, QoS profiles.

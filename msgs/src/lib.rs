//! ROS 2 (Jazzy) message types used by snn-nav, wire-identical to their .msg definitions.

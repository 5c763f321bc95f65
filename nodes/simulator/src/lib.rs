//! The simulator node: publishes the world's sensors, odometry, clock, episodes and reward over ROS 2; takes wheel commands.

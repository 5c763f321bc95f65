//! The brain node: runs the spiking network on the robot's sensor topics and drives the wheels.

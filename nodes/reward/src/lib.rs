//! The reward node: derives reward and punishment from the robot's own sensors, as a real robot would.

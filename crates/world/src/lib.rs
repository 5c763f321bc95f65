//! The robot's 2D world: arena, obstacles, differential drive, ultrasonic and colour sensors, episodes. Pure and deterministic from a seed.

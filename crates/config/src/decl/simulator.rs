//! The simulator node's parameter declarations (`config/simulator.yaml`):
//! the node's own settings and the embedded `FaultConfig` (`faults`),
//! `RewardConfig` (`reward`) and `WorldConfig` (`world`). Ranges and
//! constraints are those of `SimulatorParams::validate` and the libraries'
//! `validate`.

use crate::decl::{Declaration as D, ParamType as T};

/// One sensor mount's three parameters (`world.ultrasonic.left.x`, ...).
macro_rules! mount {
    ($sensor:literal, $side:literal, $what:literal) => {
        [
            D::new(
                concat!("world.", $sensor, ".", $side, ".x"),
                T::Double,
                "m",
                concat!($what, ": forward offset from base_link"),
            )
            .constraints("finite; hypot(x, y) <= world.robot.footprint_radius"),
            D::new(
                concat!("world.", $sensor, ".", $side, ".y"),
                T::Double,
                "m",
                concat!($what, ": leftward offset from base_link"),
            )
            .constraints("finite; hypot(x, y) <= world.robot.footprint_radius"),
            D::new(
                concat!("world.", $sensor, ".", $side, ".yaw"),
                T::Double,
                "rad",
                concat!($what, ": heading, counter-clockwise from forward"),
            )
            .range(-std::f64::consts::PI, std::f64::consts::PI),
        ]
    };
}

/// One colour's four components (`world.obstacles.colour.r`, ...).
macro_rules! colour {
    ($prefix:literal, $what:literal, $rgb:literal, $a:literal) => {
        [
            D::new(
                concat!($prefix, ".r"),
                T::Double,
                "1",
                concat!($what, ": red component"),
            )
            .range(0.0, 1.0)
            .constraints($rgb),
            D::new(
                concat!($prefix, ".g"),
                T::Double,
                "1",
                concat!($what, ": green component"),
            )
            .range(0.0, 1.0)
            .constraints($rgb),
            D::new(
                concat!($prefix, ".b"),
                T::Double,
                "1",
                concat!($what, ": blue component"),
            )
            .range(0.0, 1.0)
            .constraints($rgb),
            D::new(
                concat!($prefix, ".a"),
                T::Double,
                "1",
                concat!($what, ": alpha (opacity; 0 means nothing seen)"),
            )
            .range(0.0, 1.0)
            .constraints($a),
        ]
    };
}

const US_LEFT: [D; 3] = mount!("ultrasonic", "left", "Left ultrasonic sensor");
const US_RIGHT: [D; 3] = mount!("ultrasonic", "right", "Right ultrasonic sensor");
const COLOUR_LEFT: [D; 3] = mount!("colour", "left", "Left colour sensor");
const COLOUR_RIGHT: [D; 3] = mount!("colour", "right", "Right colour sensor");
const OBSTACLE_COLOUR: [D; 4] = colour!(
    "world.obstacles.colour",
    "Colour of every obstacle",
    "",
    "> 0"
);
const TARGET_COLOUR: [D; 4] = colour!(
    "world.target.colour",
    "Colour of the target",
    "colour != world.obstacles.colour",
    "> 0; colour != world.obstacles.colour"
);

/// Every parameter of the simulator node.
pub(crate) static DECLARATIONS: &[D] = &[
    super::ROBOT,
    // --- The node's own settings -------------------------------------------
    D::new(
        "time_mode",
        T::String,
        "",
        "How simulated time relates to the wall clock: lockstep (a period advances only once a command answered the previous frame) or realtime (a period per control period of wall time)",
    )
    .constraints("one of: realtime, lockstep"),
    D::new(
        "use_sim_time",
        T::Bool,
        "",
        "Declared as on every ROS 2 node; the simulator is the source of /clock, so its time is simulated either way",
    ),
    D::new(
        "realtime_factor",
        T::Double,
        "1",
        "Realtime mode: simulated seconds per wall second",
    )
    .constraints("> 0")
    .dynamic(),
    D::new(
        "control_period",
        T::Double,
        "s",
        "Sensor and command period",
    )
    .constraints("> 0; a whole multiple of world.physics.dt (checked when the session starts)"),
    D::new(
        "watchdog_timeout",
        T::Double,
        "s",
        "Realtime mode: the robot stops when no command came for this long (simulated time)",
    )
    .constraints("> 0"),
    D::new(
        "lockstep_resend",
        T::Double,
        "s",
        "Lockstep mode: the frame is re-sent when no command came for this long (wall time), so that a lost message never deadlocks the loop",
    )
    .constraints("> 0"),
    D::new(
        "cmd_vel_type",
        T::String,
        "",
        "Message type on cmd_vel: twist (geometry_msgs/msg/Twist: e-puck, TurtleBot3 drivers) or twist_stamped (TwistStamped: Jazzy's diff_drive_controller)",
    )
    .constraints("one of: twist, twist_stamped"),
    D::new(
        "range_layout",
        T::String,
        "",
        "Layout of the published sensor_msgs/msg/Range: jazzy (with variance) or humble (without, as a driver built on Humble publishes it)",
    )
    .constraints("one of: jazzy, humble"),
    D::new(
        "sensor_qos.reliability",
        T::String,
        "",
        "Reliability of the published sensor topics (ultrasonic, colour, odom): best_effort as rclcpp's SensorDataQoS, or reliable",
    )
    .constraints("one of: best_effort, reliable"),
    D::new(
        "sensor_qos.depth",
        T::Integer,
        "",
        "History depth (keep last) of the published sensor topics",
    )
    .range(1.0, 10000.0),
    D::new(
        "publish_clock",
        T::Bool,
        "",
        "Publish the simulated time on /clock",
    ),
    D::new("noise_seed", T::Integer, "", "Seed of the sensor noise"),
    D::new(
        "sensor_period",
        T::Double,
        "s",
        "Realtime: the four sensor topics are published once per this period, as a driver slower than the control loop does (0: every control period); odometry, clock and reward stay at the control period",
    )
    .constraints(">= 0; 0 or >= control_period; realtime only"),
    D::new(
        "record",
        T::String,
        "",
        "MCAP file (ROS 2 message encoding) that records every message this node publishes, as it publishes it; empty: none (snn-nav run has --record)",
    ),
    D::new(
        "noise_preset",
        T::String,
        "",
        "Sensor noise preset laid over the robot profile and under --params-file and -p (config/noise/NAME.yaml: the world's ultrasonic and colour noise parameters)",
    )
    .constraints("one of: none, hcsr04, harsh"),
    // --- Faults ------------------------------------------------------------
    D::new(
        "faults.sensor_drop",
        T::Double,
        "1",
        "Probability that each sensor message of a frame is not published",
    )
    .range(0.0, 1.0)
    .constraints("< 1"),
    D::new(
        "faults.sensor_delay",
        T::Integer,
        "",
        "Age of the published readings in control periods (a sensing latency)",
    )
    .range(0.0, 1000.0),
    D::new("faults.seed", T::Integer, "", "Seed of the message-loss draws"),
    // --- Frames ------------------------------------------------------------
    D::new(
        "frames.odom",
        T::String,
        "",
        "Frame id of the fixed world frame (the arena's)",
    ),
    D::new(
        "frames.base",
        T::String,
        "",
        "Frame id of the robot's body",
    ),
    D::new(
        "frames.ultrasonic_left",
        T::String,
        "",
        "Frame id of the left ultrasonic sensor",
    ),
    D::new(
        "frames.ultrasonic_right",
        T::String,
        "",
        "Frame id of the right ultrasonic sensor",
    ),
    D::new(
        "frames.colour_left",
        T::String,
        "",
        "Frame id of the left colour sensor",
    ),
    D::new(
        "frames.colour_right",
        T::String,
        "",
        "Frame id of the right colour sensor",
    ),
    // --- Episodes ----------------------------------------------------------
    D::new(
        "episodes.seed",
        T::Integer,
        "",
        "Seed of the generated scenarios (episode i's is derived from it and i)",
    ),
    D::new(
        "episodes.count",
        T::Integer,
        "",
        "Episodes to run (0: without end)",
    ),
    D::new(
        "episodes.scenario_file",
        T::String,
        "",
        "Scenario-set JSON file replayed instead of generated scenarios; empty: generate",
    ),
    D::new(
        "episodes.phase",
        T::String,
        "",
        "Label published in episode events (train, test, ...)",
    ),
    D::new(
        "episodes.autostart",
        T::Bool,
        "",
        "Start the episode sequence at once (false: wait for the launcher)",
    ),
    // --- Ground-truth reward -----------------------------------------------
    D::new(
        "reward.target_reached",
        T::Double,
        "1",
        "Reward on reaching the target",
    )
    .constraints(">= 0"),
    D::new(
        "reward.collision",
        T::Double,
        "1",
        "Reward on collision (a punishment)",
    )
    .constraints("<= 0"),
    D::new(
        "reward.near_obstacle.distance",
        T::Double,
        "m",
        "Clearance below which the clearance shaping applies",
    )
    .constraints(">= 0"),
    D::new(
        "reward.near_obstacle.gain",
        T::Double,
        "1/m",
        "Punishment per metre approached (reward per metre retreated) inside that clearance (0: off)",
    )
    .constraints(">= 0"),
    D::new(
        "reward.heading_gain",
        T::Double,
        "1/rad",
        "Reward per radian of target-bearing error removed while the target is seen (0: off)",
    )
    .constraints(">= 0"),
    D::new(
        "reward.heading_range",
        T::Double,
        "m",
        "The heading term applies while the target is nearer than this",
    )
    .constraints(">= 0"),
    // --- World: arena and robot --------------------------------------------
    D::new(
        "world.arena.size_x",
        T::Double,
        "m",
        "Inner extent of the arena along x (walls at x = ±size_x/2)",
    )
    .constraints("> 0"),
    D::new(
        "world.arena.size_y",
        T::Double,
        "m",
        "Inner extent of the arena along y (walls at y = ±size_y/2)",
    )
    .constraints("> 0"),
    D::new(
        "world.robot.wheel_radius",
        T::Double,
        "m",
        "Wheel radius",
    )
    .constraints("> 0"),
    D::new(
        "world.robot.axle_length",
        T::Double,
        "m",
        "Distance between the wheels' contact points",
    )
    .constraints("> 0"),
    D::new(
        "world.robot.footprint_radius",
        T::Double,
        "m",
        "Radius of the circular collision footprint",
    )
    .constraints("> 0"),
    D::new(
        "world.robot.max_wheel_speed",
        T::Double,
        "rad/s",
        "Largest wheel angular speed, either direction",
    )
    .constraints(
        "> 0; one physics step travels less than world.robot.footprint_radius and turns less than pi",
    ),
    // --- World: ultrasonic sensors -----------------------------------------
    US_LEFT[0],
    US_LEFT[1],
    US_LEFT[2],
    US_RIGHT[0],
    US_RIGHT[1],
    US_RIGHT[2],
    D::new(
        "world.ultrasonic.min_range",
        T::Double,
        "m",
        "Closest measurable range; nearer echoes read -inf (REP-117)",
    )
    .constraints(">= 0; < world.ultrasonic.max_range"),
    D::new(
        "world.ultrasonic.max_range",
        T::Double,
        "m",
        "Farthest measurable range; nothing within it reads +inf (REP-117)",
    )
    .constraints("> 0; > world.ultrasonic.min_range"),
    D::new(
        "world.ultrasonic.field_of_view",
        T::Double,
        "rad",
        "Full cone angle",
    )
    .range(0.0, std::f64::consts::PI)
    .constraints("> 0"),
    D::new(
        "world.ultrasonic.rays",
        T::Integer,
        "",
        "Rays sampling the cone, edges included",
    )
    .range(1.0, 1024.0),
    D::new(
        "world.ultrasonic.noise_std",
        T::Double,
        "m",
        "Constant part of the std of the additive Gaussian range noise: std = noise_std + noise_fraction × range (both 0: exact)",
    )
    .constraints(">= 0"),
    D::new(
        "world.ultrasonic.noise_fraction",
        T::Double,
        "1",
        "Part of the range-noise std proportional to the true range (an uncompensated speed of sound; 0: none)",
    )
    .constraints(">= 0"),
    D::new(
        "world.ultrasonic.miss_probability",
        T::Double,
        "1",
        "Probability that a reading is a missed echo, which reads +inf (REP-117)",
    )
    .range(0.0, 1.0),
    // --- World: colour sensors ---------------------------------------------
    COLOUR_LEFT[0],
    COLOUR_LEFT[1],
    COLOUR_LEFT[2],
    COLOUR_RIGHT[0],
    COLOUR_RIGHT[1],
    COLOUR_RIGHT[2],
    D::new(
        "world.colour.max_range",
        T::Double,
        "m",
        "Farthest visible distance",
    )
    .constraints("> 0"),
    D::new(
        "world.colour.field_of_view",
        T::Double,
        "rad",
        "Full horizontal field of view",
    )
    .range(0.0, std::f64::consts::PI)
    .constraints("> 0"),
    D::new(
        "world.colour.rays",
        T::Integer,
        "",
        "Rays sampling the view for obstacles, one at the centre of each of as many equal sectors",
    )
    .range(1.0, 1024.0),
    D::new(
        "world.colour.intensity_noise_std",
        T::Double,
        "1",
        "Std of the additive Gaussian intensity noise (0: exact; the intensity is clipped to [0, 1])",
    )
    .constraints(">= 0"),
    D::new(
        "world.colour.miss_probability",
        T::Double,
        "1",
        "Probability that a reading loses its detection and reports nothing seen (intensity 0)",
    )
    .range(0.0, 1.0),
    // --- World: obstacles --------------------------------------------------
    D::new(
        "world.obstacles.count",
        T::Integer,
        "",
        "Obstacles per scenario (snn-nav experiment and run replace it with launcher.obstacles)",
    )
    .range(0.0, 1000.0),
    D::new(
        "world.obstacles.min_side",
        T::Double,
        "m",
        "Smallest obstacle side length",
    )
    .constraints("> 0"),
    D::new(
        "world.obstacles.max_side",
        T::Double,
        "m",
        "Largest obstacle side length (sides are drawn uniformly in [min_side, max_side])",
    )
    .constraints(
        "> 0; >= world.obstacles.min_side; with count > 0: max_side + 2 × wall_margin <= the arena's smaller side",
    ),
    D::new(
        "world.obstacles.random_yaw",
        T::Bool,
        "",
        "Draw each obstacle's yaw uniformly in [-pi/2, pi/2) (false: axis-aligned)",
    ),
    D::new(
        "world.obstacles.min_gap",
        T::Double,
        "m",
        "Smallest obstacle-to-obstacle distance",
    )
    .constraints(">= 0"),
    D::new(
        "world.obstacles.wall_margin",
        T::Double,
        "m",
        "Smallest obstacle-to-wall distance",
    )
    .constraints(">= 0"),
    OBSTACLE_COLOUR[0],
    OBSTACLE_COLOUR[1],
    OBSTACLE_COLOUR[2],
    OBSTACLE_COLOUR[3],
    D::new(
        "world.obstacles.speed",
        T::Double,
        "m/s",
        "Speed of every obstacle, in a direction drawn from the scenario seed; obstacles bounce off the walls, each other and the target's clearance disc (0: static)",
    )
    .constraints(
        ">= 0; (speed + yaw_rate × max_side / sqrt(2)) × world.physics.dt < world.robot.footprint_radius",
    ),
    D::new(
        "world.obstacles.yaw_rate",
        T::Double,
        "rad/s",
        "Largest obstacle yaw rate: each obstacle's is drawn uniformly in [-yaw_rate, yaw_rate] from the scenario seed (0: none turns)",
    )
    .constraints(">= 0"),
    // --- World: target -----------------------------------------------------
    D::new(
        "world.target.radius",
        T::Double,
        "m",
        "Radius of the target disc",
    )
    .constraints("> 0"),
    D::new(
        "world.target.clearance",
        T::Double,
        "m",
        "Smallest distance from the disc's edge to an obstacle or wall",
    )
    .constraints(
        ">= 0; radius + clearance > world.robot.footprint_radius; 2 × (radius + clearance) < the arena's smaller side",
    ),
    TARGET_COLOUR[0],
    TARGET_COLOUR[1],
    TARGET_COLOUR[2],
    TARGET_COLOUR[3],
    // --- World: episodes and physics ---------------------------------------
    D::new(
        "world.episode.target_reached_distance",
        T::Double,
        "m",
        "Robot-centre to target-centre distance that counts as reached",
    )
    .constraints("> 0"),
    D::new(
        "world.episode.timeout",
        T::Double,
        "s",
        "Episode length before it ends as timed out",
    )
    .constraints("> 0; timeout / world.physics.dt rounds to 1 .. 1e12 steps"),
    D::new(
        "world.episode.min_start_target_distance",
        T::Double,
        "m",
        "Smallest start-to-target distance of a generated scenario",
    )
    .constraints("> 0; > world.episode.target_reached_distance; < the arena's diagonal"),
    D::new(
        "world.episode.start_clearance",
        T::Double,
        "m",
        "Smallest distance from the start footprint to an obstacle or wall",
    )
    .constraints(
        ">= 0; 2 × (world.robot.footprint_radius + start_clearance) < the arena's smaller side",
    ),
    D::new(
        "world.episode.placement_attempts",
        T::Integer,
        "",
        "Random tries to place each obstacle, the target and the start pose before giving up",
    )
    .range(1.0, 1_000_000.0),
    D::new(
        "world.physics.dt",
        T::Double,
        "s",
        "Physics step",
    )
    .constraints("> 0"),
];

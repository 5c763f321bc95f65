//! The reward node's parameter declarations (`config/reward.yaml`): the
//! node's own settings and the embedded `SensorRewardConfig` (`rule`).
//! Ranges and constraints are those of `RewardParams::validate` and
//! `SensorRewardConfig::validate`.

use crate::decl::{Declaration as D, ParamType as T};

/// Every parameter of the reward node.
pub(crate) static DECLARATIONS: &[D] = &[
    super::ROBOT,
    D::new(
        "time_mode",
        T::String,
        "",
        "How the node paces itself: lockstep (judge each frame once its four readings with one stamp are in) or realtime (judge the latest readings every control period)",
    )
    .constraints("one of: lockstep, realtime"),
    D::new(
        "use_sim_time",
        T::Bool,
        "",
        "Realtime: the stamps of the published rewards and the judging tick follow /clock (rosgraph_msgs/Clock) instead of the wall clock; lockstep already uses the readings' stamps",
    ),
    D::new(
        "control_period",
        T::Double,
        "s",
        "Realtime: judging period",
    )
    .constraints("> 0"),
    D::new(
        "sensor_timeout",
        T::Double,
        "s",
        "Realtime: nothing is judged while a sensor is silent this long (wall time)",
    )
    .constraints("> 0"),
    D::new(
        "frame_id",
        T::String,
        "",
        "Frame id of the published reward",
    ),
    super::SENSOR_QOS_RELIABILITY,
    super::SENSOR_QOS_DEPTH,
    D::new(
        "rule.target_colour.r",
        T::Double,
        "1",
        "The target's colour as the colour sensors report it: red component (not range-checked)",
    ),
    D::new(
        "rule.target_colour.g",
        T::Double,
        "1",
        "The target's colour: green component (not range-checked)",
    ),
    D::new(
        "rule.target_colour.b",
        T::Double,
        "1",
        "The target's colour: blue component (not range-checked)",
    ),
    D::new(
        "rule.target_colour.a",
        T::Double,
        "1",
        "The target's colour: alpha (not range-checked; readings of alpha 0 never match)",
    ),
    D::new(
        "rule.colour_tolerance",
        T::Double,
        "1",
        "Largest per-channel colour difference still read as the target",
    )
    .constraints(">= 0"),
    D::new(
        "rule.reached_intensity",
        T::Double,
        "1",
        "Both colour sensors at or above this target intensity count as reached (about 0.3 m from the target, facing it)",
    )
    .range(0.0, 1.0)
    .constraints("> 0"),
    D::new(
        "rule.target_reached",
        T::Double,
        "1",
        "Reward when reached (once, until the target is lost)",
    )
    .constraints(">= 0"),
    D::new(
        "rule.collision_range",
        T::Double,
        "m",
        "An ultrasonic range below this is a collision",
    )
    .constraints(">= 0"),
    D::new(
        "rule.collision",
        T::Double,
        "1",
        "Reward on collision, a punishment (once, until the range clears)",
    )
    .constraints("<= 0"),
    D::new(
        "rule.near_obstacle.distance",
        T::Double,
        "m",
        "Ultrasonic range below which getting closer is punished",
    )
    .constraints(">= 0"),
    D::new(
        "rule.near_obstacle.gain",
        T::Double,
        "1/m",
        "Punishment per metre approached inside that range (0: off)",
    )
    .constraints(">= 0"),
    D::new(
        "rule.intensity_gain",
        T::Double,
        "1",
        "Reward per unit of summed target intensity gained (0: off)",
    )
    .constraints(">= 0"),
];

//! `snn_nav_msgs`: this project's own messages, defined in `msgs/msg/*.msg`
//! (read those for the full field documentation; the drift test keeps these
//! types identical to them).

use serde::{Deserialize, Serialize};

use crate::{
    ros_message,
    std_msgs::{ColorRGBA, Header},
};

/// `snn_nav_msgs/msg/ColourReading`: the colour and salience of the most
/// salient object in a colour sensor's view cone.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq, Default)]
pub struct ColourReading {
    /// Stamp of the reading; frame of the sensor (x along its axis).
    pub header: Header,
    /// Colour of the most salient object in view (components in `[0, 1]`);
    /// all zero (`a = 0`) when nothing is seen.
    pub colour: ColorRGBA,
    /// Salience in `[0, 1]`: 0 when nothing is seen, 1 for an object at
    /// `min_range` on the optical axis.
    pub intensity: f32,
    /// Full opening angle of the view cone [rad].
    pub field_of_view: f32,
    /// Nearest distance at which objects are seen [m].
    pub min_range: f32,
    /// Farthest distance at which objects are seen [m].
    pub max_range: f32,
}
ros_message!(ColourReading, "snn_nav_msgs", "ColourReading");

impl ColourReading {
    /// Whether an object is in view (`colour.a > 0`).
    pub fn sees_something(&self) -> bool {
        self.colour.a > 0.0
    }
}

/// `snn_nav_msgs/msg/EpisodeEvent`: the start or the end of an episode.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq, Default)]
pub struct EpisodeEvent {
    /// Sim time of the event; frame of the poses (`odom`).
    pub header: Header,
    /// Episode number, from 0 in each run.
    pub episode: u32,
    /// [`EpisodeEvent::STARTED`], [`EpisodeEvent::REACHED`],
    /// [`EpisodeEvent::COLLIDED`], [`EpisodeEvent::TIMED_OUT`] or
    /// [`EpisodeEvent::TRUNCATED`].
    pub event: u8,
    /// `"train"` or `"test"` (free text).
    pub phase: String,
    /// Sim time since the episode started [s].
    pub duration: f64,
    /// Distance travelled since the episode started [m].
    pub path_length: f64,
    /// Straight-line distance from the start position to the target [m].
    pub straight_line_distance: f64,
    /// Distance from the robot to the target at the event [m].
    pub distance_to_target: f64,
    /// Seed the scenario was drawn from.
    pub scenario_seed: u64,
    /// Start position x [m].
    pub start_x: f64,
    /// Start position y [m].
    pub start_y: f64,
    /// Start heading (yaw) [rad].
    pub start_theta: f64,
    /// Target position x [m].
    pub target_x: f64,
    /// Target position y [m].
    pub target_y: f64,
}
ros_message!(EpisodeEvent, "snn_nav_msgs", "EpisodeEvent", {
    STARTED: u8 = 0,
    REACHED: u8 = 1,
    COLLIDED: u8 = 2,
    TIMED_OUT: u8 = 3,
    TRUNCATED: u8 = 4,
});

impl EpisodeEvent {
    /// Whether this event ends an episode (anything but `STARTED`).
    pub fn is_end(&self) -> bool {
        self.event != Self::STARTED
    }

    /// The name of an `event` value (`"REACHED"`), or `None` if unknown.
    pub fn event_name(event: u8) -> Option<&'static str> {
        match event {
            Self::STARTED => Some("STARTED"),
            Self::REACHED => Some("REACHED"),
            Self::COLLIDED => Some("COLLIDED"),
            Self::TIMED_OUT => Some("TIMED_OUT"),
            Self::TRUNCATED => Some("TRUNCATED"),
            _ => None,
        }
    }
}

/// `snn_nav_msgs/msg/Reward`: reward (> 0) or punishment (< 0) for the
/// sensor frame stamped in the header.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq, Default)]
pub struct Reward {
    /// The stamp of the sensor frame judged.
    pub header: Header,
    /// Positive: reward; negative: punishment; 0: neutral.
    pub reward: f32,
    /// [`Reward::NONE`], [`Reward::TARGET_REACHED`], [`Reward::COLLISION`],
    /// [`Reward::OBSTACLE_NEAR`] or [`Reward::SHAPING`].
    pub cause: u8,
}
ros_message!(Reward, "snn_nav_msgs", "Reward", {
    NONE: u8 = 0,
    TARGET_REACHED: u8 = 1,
    COLLISION: u8 = 2,
    OBSTACLE_NEAR: u8 = 3,
    SHAPING: u8 = 4,
});

/// `snn_nav_msgs/msg/GroupWeights`: mean weight of each pre → post
/// connection group (the paper's Figure 9).
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq, Default)]
pub struct GroupWeights {
    /// Sim time of the snapshot.
    pub header: Header,
    /// Presynaptic group names (rows).
    pub pre_groups: Vec<String>,
    /// Postsynaptic group names (columns).
    pub post_groups: Vec<String>,
    /// Row-major `pre × post` mean weights.
    pub mean_weight: Vec<f64>,
}
ros_message!(GroupWeights, "snn_nav_msgs", "GroupWeights");

impl GroupWeights {
    /// The mean weight from `pre` to `post`, if both groups are listed and
    /// the matrix has the right size.
    pub fn get(&self, pre: &str, post: &str) -> Option<f64> {
        if self.mean_weight.len() != self.pre_groups.len() * self.post_groups.len() {
            return None;
        }
        let i = self.pre_groups.iter().position(|g| g == pre)?;
        let j = self.post_groups.iter().position(|g| g == post)?;
        self.mean_weight
            .get(i * self.post_groups.len() + j)
            .copied()
    }
}

/// `snn_nav_msgs/msg/SpikeCounts`: spikes per neuron group in a window.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq, Default)]
pub struct SpikeCounts {
    /// Sim time at the end of the window.
    pub header: Header,
    /// Group names.
    pub groups: Vec<String>,
    /// Spikes of each group in the window.
    pub counts: Vec<u32>,
    /// Neurons in each group.
    pub neurons: Vec<u32>,
    /// Window length [s].
    pub window: f64,
}
ros_message!(SpikeCounts, "snn_nav_msgs", "SpikeCounts");

impl SpikeCounts {
    /// Mean firing rate of group `i` [Hz], if defined.
    pub fn rate(&self, i: usize) -> Option<f64> {
        let count = f64::from(*self.counts.get(i)?);
        let neurons = f64::from(*self.neurons.get(i)?);
        (neurons > 0.0 && self.window > 0.0).then(|| count / (neurons * self.window))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn group_weights_lookup_is_row_major() {
        let w = GroupWeights {
            pre_groups: vec!["tarL".into(), "tarR".into()],
            post_groups: vec!["ML".into(), "MR".into()],
            mean_weight: vec![1.0, 2.0, 3.0, 4.0],
            ..Default::default()
        };
        assert_eq!(w.get("tarL", "MR"), Some(2.0));
        assert_eq!(w.get("tarR", "ML"), Some(3.0));
        assert_eq!(w.get("obsL", "ML"), None);
    }

    #[test]
    fn spike_rate() {
        let s = SpikeCounts {
            groups: vec!["ML".into()],
            counts: vec![50],
            neurons: vec![100],
            window: 0.1,
            ..Default::default()
        };
        assert_eq!(s.rate(0), Some(5.0));
        assert_eq!(s.rate(1), None);
    }
}

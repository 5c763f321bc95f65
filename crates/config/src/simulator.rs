//! The simulator node's parameters (`config/simulator.yaml`): the node's
//! own settings, and the pure libraries' configs embedded as tables:
//! `world` ([`WorldConfig`]), `reward` ([`RewardConfig`]), `faults`
//! ([`FaultConfig`]).

use serde::Deserialize;
use snn_nav_reward::RewardConfig;
use snn_nav_session::{FaultConfig, SessionConfig};
use snn_nav_world::WorldConfig;

use crate::decl::Declaration;
use crate::error::{ConfigError, non_negative, positive};
use crate::file::Params;
use crate::load::NodeParams;
use crate::qos::SensorQos;
use crate::shipped;

/// How simulated time relates to the wall clock.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TimeMode {
    /// The world advances one control period per control period of wall
    /// time (times `realtime_factor`); commands are applied as they come.
    Realtime,
    /// The world advances one control period only after a command answering
    /// the previous frame arrived: a learner runs as fast as it computes.
    Lockstep,
}

/// Which message `cmd_vel` carries.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CmdVelType {
    /// `geometry_msgs/msg/Twist` (e-puck and TurtleBot3 drivers).
    Twist,
    /// `geometry_msgs/msg/TwistStamped` (Jazzy's diff_drive_controller).
    TwistStamped,
}

/// Which layout of `sensor_msgs/msg/Range` the simulator publishes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RangeLayout {
    /// Jazzy and newer (with the trailing `variance`).
    Jazzy,
    /// Humble and earlier (without it), to stand in for a robot whose
    /// driver was built on Humble.
    Humble,
}

/// Frame ids (REP-105).
#[derive(Debug, Clone, PartialEq, Eq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Frames {
    /// The fixed world frame (the arena's).
    pub odom: String,
    /// The robot's body frame.
    pub base: String,
    /// Left ultrasonic sensor.
    pub ultrasonic_left: String,
    /// Right ultrasonic sensor.
    pub ultrasonic_right: String,
    /// Left colour sensor.
    pub colour_left: String,
    /// Right colour sensor.
    pub colour_right: String,
}

/// The episode sequence the node starts with.
#[derive(Debug, Clone, PartialEq, Eq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EpisodeParams {
    /// Seed of generated scenarios.
    pub seed: u64,
    /// Number of episodes (0: without end).
    pub count: u32,
    /// A scenario-set JSON file to replay instead of generating ("": none).
    pub scenario_file: String,
    /// Label published in episode events ("train", "test", ...).
    pub phase: String,
    /// Start the sequence at once (false: wait for the launcher).
    pub autostart: bool,
}

/// Every parameter of the simulator node.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimulatorParams {
    /// The robot profile (`config/robots/NAME.yaml`) laid under the
    /// user's parameters (see [`crate::robot`]).
    pub robot: String,
    /// Realtime or lockstep.
    pub time_mode: TimeMode,
    /// Declared as on every ROS 2 node; the simulator is the source of
    /// `/clock`, so its own time is simulated whatever this says.
    pub use_sim_time: bool,
    /// Simulated seconds per wall second in realtime mode.
    pub realtime_factor: f64,
    /// Sensor period and command period (s).
    pub control_period: f64,
    /// Realtime mode: stop the robot when no command came for this long (s).
    pub watchdog_timeout: f64,
    /// Lockstep mode: re-send the current frame when no command came for
    /// this long (wall s), so a lost message or a restarted brain never
    /// deadlocks the loop.
    pub lockstep_resend: f64,
    /// Message type on `cmd_vel`.
    pub cmd_vel_type: CmdVelType,
    /// Layout of the published `Range` messages.
    pub range_layout: RangeLayout,
    /// QoS of the published sensor topics.
    pub sensor_qos: SensorQos,
    /// Publish `/clock`.
    pub publish_clock: bool,
    /// Realtime: publish the four sensor topics once per this period (s;
    /// 0: every control period), as a driver slower than the control loop
    /// does; odometry, clock and reward stay at the control period.
    pub sensor_period: f64,
    /// Record what the node publishes into this MCAP file ("": none).
    pub record: String,
    /// Frame ids.
    pub frames: Frames,
    /// The starting episode sequence.
    pub episodes: EpisodeParams,
    /// Seed of the sensor noise.
    pub noise_seed: u64,
    /// The sensor noise preset (`config/noise/NAME.yaml`) laid over the
    /// robot profile and under the user's parameters (see [`crate::noise`]).
    pub noise_preset: String,
    /// Faults injected into the published sensor stream (robustness tests).
    pub faults: FaultConfig,
    /// The ground-truth reward rule.
    pub reward: RewardConfig,
    /// The world.
    pub world: WorldConfig,
}

impl NodeParams for SimulatorParams {
    const NODE: &'static str = "simulator";
    const SHIPPED: &'static str = shipped::SIMULATOR;
    const SHIPPED_PATH: &'static str = "config/simulator.yaml";

    fn from_params(p: &Params) -> Result<Self, ConfigError> {
        Ok(p.deserialize()?)
    }

    fn validate(&self) -> Result<(), ConfigError> {
        crate::robot::check(&self.robot)?;
        crate::noise::check(&self.noise_preset)?;
        positive("realtime_factor", self.realtime_factor)?;
        positive("control_period", self.control_period)?;
        positive("watchdog_timeout", self.watchdog_timeout)?;
        positive("lockstep_resend", self.lockstep_resend)?;
        non_negative("sensor_period", self.sensor_period)?;
        if self.sensor_period > 0.0 {
            if self.time_mode == TimeMode::Lockstep {
                return Err(ConfigError::invalid(
                    "sensor_period",
                    format!(
                        "is {} s, but the lockstep waits for every sensor of every frame: 0 (every period), or time_mode realtime",
                        self.sensor_period
                    ),
                ));
            }
            if self.sensor_period < self.control_period {
                return Err(ConfigError::invalid(
                    "sensor_period",
                    format!(
                        "is {} s, shorter than control_period ({} s): 0 (every period) or at least the control period",
                        self.sensor_period, self.control_period
                    ),
                ));
            }
        }
        self.sensor_qos.validate()?;
        self.world
            .validate()
            .map_err(|e| ConfigError::library("world", e))?;
        self.reward
            .validate()
            .map_err(|e| ConfigError::library("reward", e))?;
        self.faults
            .validate()
            .map_err(|e| ConfigError::library("faults", e))?;
        Ok(())
    }

    fn declarations() -> &'static [Declaration] {
        crate::decl::simulator::DECLARATIONS
    }
}

impl SimulatorParams {
    /// The session part.
    pub fn session(&self) -> SessionConfig {
        SessionConfig {
            control_period: self.control_period,
            noise_seed: self.noise_seed,
            faults: self.faults.clone(),
        }
    }
}

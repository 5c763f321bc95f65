//! The simulator node's parameters (`config/simulator.yaml`).

use serde::Deserialize;
use snn_nav_params::{ParamError, ParamFile, Params};
use snn_nav_reward::RewardConfig;
use snn_nav_session::{FaultConfig, SessionConfig};
use snn_nav_world::WorldConfig;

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
    /// Realtime or lockstep.
    pub time_mode: TimeMode,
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
    /// Publish `/clock`.
    pub publish_clock: bool,
    /// Frame ids.
    pub frames: Frames,
    /// The starting episode sequence.
    pub episodes: EpisodeParams,
    /// Seed of the sensor noise.
    pub noise_seed: u64,
    /// Faults injected into the published sensor stream (robustness tests).
    pub faults: FaultConfig,
    /// The ground-truth reward rule.
    pub reward: RewardConfig,
    /// The world.
    pub world: WorldConfig,
}

/// Why the parameters are unusable.
#[derive(Debug, thiserror::Error)]
pub enum ParamsError {
    /// Reading or typing them failed.
    #[error(transparent)]
    Param(#[from] ParamError),
    /// A value is out of range.
    #[error("parameter `{name}`: {message}")]
    Invalid {
        /// The parameter.
        name: &'static str,
        /// What is wrong.
        message: String,
    },
}

impl SimulatorParams {
    /// The shipped defaults (`config/simulator.yaml`).
    pub fn shipped() -> Result<Params, ParamError> {
        ParamFile::parse(snn_nav_params::shipped::SIMULATOR, "config/simulator.yaml")?
            .node_params("/", "simulator")
    }

    /// Reads the node's parameters: the shipped defaults, then each file,
    /// then each `name:=value` override.
    pub fn load(
        namespace: &str,
        node: &str,
        files: &[String],
        overrides: &[String],
    ) -> Result<Self, ParamsError> {
        let shipped =
            ParamFile::parse(snn_nav_params::shipped::SIMULATOR, "config/simulator.yaml")?;
        let mut params = shipped.node_params("/", "simulator")?;
        for f in files {
            let file = ParamFile::read(std::path::Path::new(f))?;
            params.merge(file.node_params(namespace, node)?);
        }
        for o in overrides {
            params.apply_override(o)?;
        }
        let p: Self = params.deserialize()?;
        p.validate()?;
        Ok(p)
    }

    /// Checks ranges the types cannot express.
    pub fn validate(&self) -> Result<(), ParamsError> {
        let pos = |name: &'static str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(ParamsError::Invalid {
                    name,
                    message: format!("must be finite and > 0, got {v}"),
                })
            }
        };
        pos("realtime_factor", self.realtime_factor)?;
        pos("control_period", self.control_period)?;
        pos("watchdog_timeout", self.watchdog_timeout)?;
        pos("lockstep_resend", self.lockstep_resend)?;
        self.world.validate().map_err(|e| ParamsError::Invalid {
            name: "world",
            message: e.to_string(),
        })?;
        self.reward.validate().map_err(|e| ParamsError::Invalid {
            name: "reward",
            message: e.to_string(),
        })?;
        Ok(())
    }

    /// The session part.
    pub fn session(&self) -> SessionConfig {
        SessionConfig {
            control_period: self.control_period,
            noise_seed: self.noise_seed,
            faults: self.faults.clone(),
        }
    }
}

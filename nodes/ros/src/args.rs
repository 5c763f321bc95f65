//! `--ros-args` as `ros2 run` passes them:
//!
//! ```text
//! snn-nav-simulator --ros-args -r __ns:=/robot1 -r cmd_vel:=/robot1/cmd \
//!     -p time_mode:=lockstep --params-file config/simulator.yaml --
//! ```
//!
//! Everything between `--ros-args` and `--` (or the end) is ROS's; the rest
//! is left for the program's own options.

use crate::logging::{BadLogLevel, LogLevels};
use crate::names::{NameError, RemapRule, validate_namespace, validate_node_name};

/// Why the ROS arguments could not be parsed.
#[derive(Debug, thiserror::Error)]
pub enum ArgsError {
    /// A flag needs a value and has none.
    #[error("--ros-args: {flag} needs a value")]
    MissingValue {
        /// The flag.
        flag: String,
    },
    /// An unknown flag inside `--ros-args`.
    #[error(
        "--ros-args: unknown argument {0:?} (known: -r/--remap, -p/--param, --params-file, --log-level, -e/--enclave)"
    )]
    Unknown(String),
    /// A remap rule or name is invalid.
    #[error("--ros-args: {0}")]
    Name(#[from] NameError),
    /// A `--log-level` value is not a level or `NAME:=LEVEL`.
    #[error("--ros-args: {0}")]
    LogLevel(BadLogLevel),
}

/// The ROS part of a command line.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct RosArgs {
    /// `-r __ns:=/ns`.
    pub namespace: Option<String>,
    /// `-r __node:=name`.
    pub node_name: Option<String>,
    /// `-r from:=to` rules, in order.
    pub remaps: Vec<RemapRule>,
    /// `-p name:=value`, in order.
    pub params: Vec<String>,
    /// `--params-file path`, in order.
    pub params_files: Vec<String>,
    /// `--log-level LEVEL` and `--log-level NAME:=LEVEL`, as rcl takes
    /// them (see [`crate::logging`]).
    pub log_levels: LogLevels,
    /// `-e PATH` / `--enclave PATH`: the DDS Security enclave.
    pub enclave: Option<String>,
}

impl RosArgs {
    /// Splits `args` (without the program name) into the ROS arguments and
    /// the rest.
    pub fn split(args: impl IntoIterator<Item = String>) -> Result<(Self, Vec<String>), ArgsError> {
        let mut ros = Self::default();
        let mut rest = Vec::new();
        let mut it = args.into_iter();
        let mut in_ros = false;
        while let Some(a) = it.next() {
            if !in_ros {
                if a == "--ros-args" {
                    in_ros = true;
                } else {
                    rest.push(a);
                }
                continue;
            }
            let mut value = |flag: &str| {
                it.next()
                    .ok_or_else(|| ArgsError::MissingValue { flag: flag.into() })
            };
            match a.as_str() {
                "--" => in_ros = false,
                "--ros-args" => {}
                "-r" | "--remap" => ros.add_remap(&value(&a)?)?,
                "-p" | "--param" => ros.params.push(value(&a)?),
                "--params-file" => ros.params_files.push(value(&a)?),
                "--log-level" => ros
                    .log_levels
                    .add(&value(&a)?)
                    .map_err(ArgsError::LogLevel)?,
                "-e" | "--enclave" => ros.enclave = Some(value(&a)?),
                _ => return Err(ArgsError::Unknown(a)),
            }
        }
        Ok((ros, rest))
    }

    /// Adds one `-r` rule (`__ns:=`, `__node:=` or a topic remap).
    pub fn add_remap(&mut self, spec: &str) -> Result<(), ArgsError> {
        let rule = RemapRule::parse(spec)?;
        match rule.from.as_str() {
            "__ns" => {
                let ns = if rule.to.starts_with('/') {
                    rule.to
                } else {
                    format!("/{}", rule.to)
                };
                validate_namespace(&ns)?;
                self.namespace = Some(ns);
            }
            "__node" | "__name" => {
                validate_node_name(&rule.to)?;
                self.node_name = Some(rule.to);
            }
            _ => self.remaps.push(rule),
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn s(v: &[&str]) -> Vec<String> {
        v.iter().map(|x| x.to_string()).collect()
    }

    #[test]
    fn splits_ros_and_program_arguments() {
        let (ros, rest) = RosArgs::split(s(&[
            "--verbose",
            "--ros-args",
            "-r",
            "__ns:=/robot1",
            "-r",
            "cmd_vel:=cmd",
            "-p",
            "time_mode:=lockstep",
            "--params-file",
            "config/simulator.yaml",
            "--",
            "--episodes",
            "3",
        ]))
        .unwrap();
        assert_eq!(rest, s(&["--verbose", "--episodes", "3"]));
        assert_eq!(ros.namespace.as_deref(), Some("/robot1"));
        assert_eq!(ros.remaps.len(), 1);
        assert_eq!(ros.params, s(&["time_mode:=lockstep"]));
        assert_eq!(ros.params_files, s(&["config/simulator.yaml"]));
    }

    #[test]
    fn errors_name_the_argument() {
        let e = RosArgs::split(s(&["--ros-args", "-x"]))
            .unwrap_err()
            .to_string();
        assert!(e.contains("\"-x\""), "{e}");
        let e = RosArgs::split(s(&["--ros-args", "-p"]))
            .unwrap_err()
            .to_string();
        assert!(e.contains("-p needs a value"), "{e}");
        assert!(RosArgs::split(s(&["--ros-args", "-r", "__ns:=/bad//ns"])).is_err());
        let e = RosArgs::split(s(&["--ros-args", "--log-level", "loud"]))
            .unwrap_err()
            .to_string();
        assert!(e.contains("\"loud\""), "{e}");
        let e = RosArgs::split(s(&["--ros-args", "--log-level", "rustdds:=chatty"]))
            .unwrap_err()
            .to_string();
        assert!(e.contains("\"rustdds:=chatty\""), "{e}");
    }

    #[test]
    fn log_levels_as_rcl_takes_them() {
        use crate::logging::Severity;
        let (ros, _) = RosArgs::split(s(&[
            "--ros-args",
            "--log-level",
            "DEBUG",
            "--log-level",
            "rustdds:=Warn",
            "--log-level",
            "robot1.brain:=error",
        ]))
        .unwrap();
        assert_eq!(ros.log_levels.default, Some(Severity::Debug));
        assert_eq!(
            ros.log_levels.loggers,
            vec![
                ("rustdds".to_owned(), Severity::Warn),
                ("robot1.brain".to_owned(), Severity::Error),
            ]
        );
    }
}

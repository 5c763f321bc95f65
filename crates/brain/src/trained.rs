//! A trained network as it is deployed on a robot: the network's sealed
//! bytes ([`Network::encode`]) together with the robot it was trained on,
//! so that loading it for another robot can say what differs.
//!
//! The bytes are a [`snn_nav_persist::seal`] envelope of kind [`KIND`],
//! version [`VERSION`], around: the length of the robot record (u32, little
//! endian), the record as JSON ([`RobotRecord`]), then the network's bytes.
//! Version 1 (the network alone, as the brain node wrote it before) is
//! still read, with no record.

use serde::{Deserialize, Serialize};
use snn_nav_spiking::Network;

use crate::BrainConfig;

/// Envelope kind of a trained-network state file.
pub const KIND: &str = "snn-nav/brain-network";
/// Envelope version of a state file with a robot record.
pub const VERSION: u32 = 2;
/// Envelope version of a state file of the network alone (read only).
pub const VERSION_NETWORK_ONLY: u32 = 1;

/// The robot a network was trained on: its profile's name and the physical
/// numbers the brain's encoding and decoding took from it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RobotRecord {
    /// The robot profile (`config/robots/NAME.yaml`).
    pub profile: String,
    /// Dotted brain parameter names and their values, in a fixed order.
    pub numbers: Vec<(String, f64)>,
}

impl RobotRecord {
    /// The record of a brain configured by `cfg` for robot `profile`.
    pub fn of(profile: &str, cfg: &BrainConfig) -> Self {
        let (e, d) = (&cfg.encoding, &cfg.decoding);
        let l = &d.limits;
        let c = e.target.colour;
        // The numbers a robot profile sets in the brain: what the network
        // learnt is relative to them (a turn for a range, a speed).
        let numbers = [
            ("encoding.target.colour.r", f64::from(c[0])),
            ("encoding.target.colour.g", f64::from(c[1])),
            ("encoding.target.colour.b", f64::from(c[2])),
            (
                "encoding.target.colour_tolerance",
                f64::from(e.target.colour_tolerance),
            ),
            ("encoding.obstacle.near", e.obstacle.near),
            ("encoding.obstacle.far", e.obstacle.far),
            ("decoding.base_speed", d.base_speed),
            ("decoding.max_angular", d.max_angular),
            ("decoding.slow_range", d.slow_range),
            ("decoding.stop_range", d.stop_range),
            ("decoding.limits.max_linear", l.max_linear),
            ("decoding.limits.max_angular", l.max_angular),
            ("decoding.limits.wheel_radius", l.wheel_radius),
            ("decoding.limits.axle_length", l.axle_length),
            ("decoding.limits.max_wheel_speed", l.max_wheel_speed),
        ];
        Self {
            profile: profile.to_owned(),
            numbers: numbers.iter().map(|(n, v)| ((*n).to_owned(), *v)).collect(),
        }
    }

    /// What differs between the robot a network was trained on (`self`)
    /// and the one it is loaded for (`here`): the profile's name first if
    /// it differs, then each differing number as `name trained T, here H`.
    /// Empty when they are the same robot.
    pub fn differences(&self, here: &RobotRecord) -> Vec<String> {
        let mut out = Vec::new();
        if self.profile != here.profile {
            out.push(format!(
                "robot profile trained {:?}, here {:?}",
                self.profile, here.profile
            ));
        }
        for (name, t) in &self.numbers {
            match here.numbers.iter().find(|(n, _)| n == name) {
                Some((_, h)) if h == t => {}
                Some((_, h)) => out.push(format!("{name} trained {t}, here {h}")),
                None => out.push(format!("{name} trained {t}, here not set")),
            }
        }
        for (name, h) in &here.numbers {
            if !self.numbers.iter().any(|(n, _)| n == name) {
                out.push(format!("{name} not recorded, here {h}"));
            }
        }
        out
    }
}

/// Why a state file's payload could not be read.
#[derive(Debug, thiserror::Error)]
pub enum TrainedError {
    /// The envelope is not a trained-network state file.
    #[error(transparent)]
    Envelope(#[from] snn_nav_persist::EnvelopeError),
    /// The robot record is truncated or malformed.
    #[error("malformed robot record: {0}")]
    Record(String),
}

/// A state file's contents.
#[derive(Debug, Clone)]
pub struct Trained {
    /// The robot it was trained on (`None`: a version-1 file, which did
    /// not record it).
    pub robot: Option<RobotRecord>,
    /// The network's sealed bytes (for [`Network::decode`]).
    pub network: Vec<u8>,
}

/// The sealed bytes of a state file holding `net`, trained on `robot`.
pub fn encode(robot: &RobotRecord, net: &Network) -> Vec<u8> {
    let record = serde_json::to_vec(robot).expect("a record always serialises");
    let network = net.encode();
    let mut payload = Vec::with_capacity(4 + record.len() + network.len());
    payload.extend_from_slice(&(record.len() as u32).to_le_bytes());
    payload.extend_from_slice(&record);
    payload.extend_from_slice(&network);
    snn_nav_persist::seal(KIND, VERSION, &payload)
}

/// Opens the sealed bytes of a state file (version 2, or version 1 without
/// a record).
pub fn decode(bytes: &[u8]) -> Result<Trained, TrainedError> {
    match snn_nav_persist::open(bytes, KIND, VERSION) {
        Ok(payload) => {
            let bad = |m: String| TrainedError::Record(m);
            let len = payload
                .get(..4)
                .ok_or_else(|| bad("shorter than its length".into()))?;
            let len = u32::from_le_bytes(len.try_into().expect("4 bytes")) as usize;
            let record = payload
                .get(4..4 + len)
                .ok_or_else(|| bad(format!("{len} bytes announced, fewer present")))?;
            let robot = serde_json::from_slice(record).map_err(|e| bad(e.to_string()))?;
            Ok(Trained {
                robot: Some(robot),
                network: payload[4 + len..].to_vec(),
            })
        }
        Err(snn_nav_persist::EnvelopeError::UnsupportedVersion {
            found: VERSION_NETWORK_ONLY,
            ..
        }) => Ok(Trained {
            robot: None,
            network: snn_nav_persist::open(bytes, KIND, VERSION_NETWORK_ONLY)?.to_vec(),
        }),
        Err(e) => Err(e.into()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn record(profile: &str, speed: f64) -> RobotRecord {
        RobotRecord {
            profile: profile.into(),
            numbers: vec![
                ("decoding.base_speed".into(), speed),
                ("decoding.limits.axle_length".into(), 0.16),
            ],
        }
    }

    #[test]
    fn differences_name_the_profile_and_each_number() {
        let a = record("turtlebot3_burger", 0.2);
        assert!(a.differences(&a.clone()).is_empty());
        let d = a.differences(&record("epuck2", 0.085));
        assert_eq!(
            d,
            [
                "robot profile trained \"turtlebot3_burger\", here \"epuck2\"",
                "decoding.base_speed trained 0.2, here 0.085",
            ]
        );
    }

    #[test]
    fn a_record_of_every_number_it_names() {
        let text = snn_nav_persist::seal(KIND, VERSION, b"\x05\x00\x00\x00{}");
        assert!(matches!(decode(&text), Err(TrainedError::Record(_))));
        let wrong = snn_nav_persist::seal("snn-nav/results", VERSION, b"");
        assert!(matches!(decode(&wrong), Err(TrainedError::Envelope(_))));
        let v1 = snn_nav_persist::seal(KIND, VERSION_NETWORK_ONLY, b"net");
        let t = decode(&v1).unwrap();
        assert!(t.robot.is_none());
        assert_eq!(t.network, b"net");
    }
}

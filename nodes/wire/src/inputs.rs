//! The four sensor topics as checked readings: what the brain and the
//! reward node subscribe to, with the contract's QoS (sensor data: best
//! effort, which matches best-effort and reliable writers alike).

use snn_nav_brain::{ColourSample, SensorInput};
use snn_nav_config::{Reliability, SensorQos};
use snn_nav_msgs::RosMessage;
use snn_nav_msgs::msg::ColourReading;
use snn_nav_msgs::sensor_msgs::Range;
use snn_nav_reward::SensorView;
use snn_nav_ros::node::NodeError;
use snn_nav_ros::reader::Readers;
use snn_nav_ros::{RosNode, qos};
use tokio::sync::mpsc;

use crate::sensors::{SENSOR_TOPICS, colour_sample, range_reading};
use crate::time::stamp_ns;

/// One checked reading of one sensor.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Reading {
    /// An ultrasonic range (m; ±inf per REP-117).
    Range(f32),
    /// A colour reading.
    Colour(ColourSample),
}

/// A reading with its stamp and slot (the index in [`SENSOR_TOPICS`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SensorPart {
    /// Stamp of the reading (ns).
    pub stamp: u64,
    /// 0, 1: ultrasonic left, right; 2, 3: colour left, right.
    pub slot: usize,
    /// The reading.
    pub reading: Reading,
}

/// A message that was dropped: undecodable, or a reading that cannot be
/// true.
#[derive(Debug, Clone, PartialEq)]
pub struct Dropped {
    /// The topic (as the node names it).
    pub topic: &'static str,
    /// Why.
    pub why: String,
}

/// The ROS 2 QoS profile of a [`SensorQos`].
pub fn sensor_qos(q: &SensorQos) -> ros2_client::QosProfile {
    let depth = usize::try_from(q.depth).unwrap_or(usize::MAX);
    qos::sensor_data_with(q.reliability == Reliability::Reliable, depth)
}

/// Subscribes `node` to the four sensor topics with `qos`, their readers
/// added to `readers` (the node's reader task); every message becomes
/// `wrap(Ok(part))` or `wrap(Err(dropped))` on `tx` (a full queue drops it
/// rather than stall DDS). `Range` is read in the Jazzy and the Humble
/// layout.
pub fn subscribe_sensors<M, F>(
    node: &mut RosNode,
    readers: &mut Readers,
    tx: &mpsc::Sender<M>,
    qos: &SensorQos,
    wrap: F,
) -> Result<(), NodeError>
where
    M: Send + 'static,
    F: Fn(Result<SensorPart, Dropped>) -> M + Clone + Send + 'static,
{
    let qos = sensor_qos(qos);
    for (slot, &topic) in SENSOR_TOPICS.iter().enumerate().take(2) {
        let sub = node.subscription::<Range>(topic, Range::type_name(), qos.clone())?;
        let wrap = wrap.clone();
        readers.add(sub, tx.clone(), move |r: Result<Range, String>| {
            wrap(
                checked(topic, r, |m| {
                    range_reading(&m).map(|x| (stamp_ns(&m.header), Reading::Range(x)))
                })
                .map(|(stamp, reading)| SensorPart {
                    stamp,
                    slot,
                    reading,
                }),
            )
        });
    }
    for (slot, &topic) in SENSOR_TOPICS.iter().enumerate().skip(2) {
        let sub =
            node.subscription::<ColourReading>(topic, ColourReading::type_name(), qos.clone())?;
        let wrap = wrap.clone();
        readers.add(sub, tx.clone(), move |r: Result<ColourReading, String>| {
            wrap(
                checked(topic, r, |m| {
                    colour_sample(&m).map(|c| (stamp_ns(&m.header), Reading::Colour(c)))
                })
                .map(|(stamp, reading)| SensorPart {
                    stamp,
                    slot,
                    reading,
                }),
            )
        });
    }
    Ok(())
}

fn checked<T, E: std::fmt::Display>(
    topic: &'static str,
    r: Result<T, String>,
    check: impl FnOnce(T) -> Result<(u64, Reading), E>,
) -> Result<(u64, Reading), Dropped> {
    match r {
        Ok(m) => check(m).map_err(|e| Dropped {
            topic,
            why: e.to_string(),
        }),
        Err(e) => Err(Dropped {
            topic,
            why: format!("undecodable: {e}"),
        }),
    }
}

/// One frame's four readings, in slot order.
pub type Readings = [Reading; 4];

/// The brain's input of a frame's four readings; `None` if a slot holds
/// the wrong kind of reading (never from [`subscribe_sensors`]).
pub fn sensor_input(r: &Readings) -> Option<SensorInput> {
    match r {
        [
            Reading::Range(l),
            Reading::Range(rr),
            Reading::Colour(cl),
            Reading::Colour(cr),
        ] => Some(SensorInput {
            range: [*l, *rr],
            colour: [*cl, *cr],
        }),
        _ => None,
    }
}

/// The reward rule's view of a frame's readings.
pub fn sensor_view(input: &SensorInput) -> SensorView {
    SensorView {
        range: input.range,
        colour: input.colour.map(|c| [c.r, c.g, c.b, c.a]),
        intensity: input.colour.map(|c| c.intensity),
    }
}

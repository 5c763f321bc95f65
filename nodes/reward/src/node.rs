//! The reward node's loop and parameters.

use std::time::{Duration, Instant};

use ros2_client::{Context, NodeOptions, Publisher};
use serde::Deserialize;
use snn_nav_msgs::RosMessage;
use snn_nav_msgs::builtin_interfaces::Time;
use snn_nav_msgs::msg::{ColourReading, Reward};
use snn_nav_msgs::sensor_msgs::Range;
use snn_nav_msgs::std_msgs::Header;
use snn_nav_params::{ParamError, ParamFile};
use snn_nav_reward::{Cause, SensorJudge, SensorRewardConfig, SensorView};
use snn_nav_ros::assemble::FrameAssembler;
use snn_nav_ros::names::RemapRule;
use snn_nav_ros::node::NodeError;
use snn_nav_ros::reader::spawn_reader;
use snn_nav_ros::{PublishExt, RosNode, WarnThrottle, qos, warn_throttled};
use tokio::sync::mpsc;
use tracing::info;

/// How the node paces itself.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RewardTimeMode {
    /// Judge each frame once its four readings (same stamp) are in.
    Lockstep,
    /// Judge the latest readings every control period.
    Realtime,
}

/// Every parameter of the reward node (`config/reward.yaml`).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RewardParams {
    /// Lockstep or realtime.
    pub time_mode: RewardTimeMode,
    /// Realtime judging period (s).
    pub control_period: f64,
    /// Realtime: judge nothing while a sensor is silent this long (s).
    pub sensor_timeout: f64,
    /// Frame id of the published reward.
    pub frame_id: String,
    /// The rule.
    pub rule: SensorRewardConfig,
}

/// Why the node cannot run.
#[derive(Debug, thiserror::Error)]
pub enum RewardNodeError {
    /// Parameters.
    #[error(transparent)]
    Param(#[from] ParamError),
    /// A value is out of range.
    #[error("parameter `{name}`: {message}")]
    Invalid {
        /// The parameter.
        name: String,
        /// What is wrong.
        message: String,
    },
    /// Creating the node or a topic failed.
    #[error(transparent)]
    Node(#[from] NodeError),
    /// Publishing failed.
    #[error(transparent)]
    Publish(#[from] snn_nav_ros::PublishError),
}

impl RewardParams {
    /// The shipped defaults (`config/reward.yaml`), then each file, then each
    /// `name:=value` override.
    pub fn load(
        namespace: &str,
        node: &str,
        files: &[String],
        overrides: &[String],
    ) -> Result<Self, RewardNodeError> {
        let shipped = ParamFile::parse(snn_nav_params::shipped::REWARD, "config/reward.yaml")?;
        let mut params = shipped.node_params("/", "reward")?;
        for f in files {
            params.merge(ParamFile::read(std::path::Path::new(f))?.node_params(namespace, node)?);
        }
        for o in overrides {
            params.apply_override(o)?;
        }
        let p: Self = params.deserialize()?;
        for (name, v) in [
            ("control_period", p.control_period),
            ("sensor_timeout", p.sensor_timeout),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(RewardNodeError::Invalid {
                    name: name.into(),
                    message: format!("must be finite and > 0, got {v}"),
                });
            }
        }
        p.rule.validate().map_err(|e| RewardNodeError::Invalid {
            name: format!("rule.{}", e.field),
            message: e.message,
        })?;
        Ok(p)
    }
}

#[derive(Debug, Clone, Copy)]
enum Reading {
    Range(f32),
    Colour([f32; 4], f32),
}

struct In {
    stamp: u64,
    slot: usize,
    reading: Reading,
}

/// The reward node, ready to run.
pub struct RewardNode {
    params: RewardParams,
    judge: SensorJudge,
    publisher: Publisher<Reward>,
    incoming: mpsc::Receiver<Result<In, (&'static str, String)>>,
    throttle: WarnThrottle,
    _node: RosNode,
}

fn stamp_ns(h: &Header) -> u64 {
    (h.stamp.sec.max(0) as u64) * 1_000_000_000 + u64::from(h.stamp.nanosec.min(999_999_999))
}

fn view(parts: &[Reading; 4]) -> SensorView {
    let mut v = SensorView::default();
    for (slot, r) in parts.iter().enumerate() {
        match (slot, r) {
            (0 | 1, Reading::Range(x)) => v.range[slot] = *x,
            (2 | 3, Reading::Colour(c, i)) => {
                v.colour[slot - 2] = *c;
                v.intensity[slot - 2] = *i;
            }
            _ => {}
        }
    }
    v
}

impl RewardNode {
    /// Creates the node on `ctx`; must be called inside a tokio runtime.
    pub fn new(
        ctx: &Context,
        namespace: &str,
        name: &str,
        remaps: Vec<RemapRule>,
        params: RewardParams,
    ) -> Result<Self, RewardNodeError> {
        let judge =
            SensorJudge::new(params.rule.clone()).map_err(|e| RewardNodeError::Invalid {
                name: format!("rule.{}", e.field),
                message: e.message,
            })?;
        let mut node = RosNode::new(ctx, namespace, name, remaps, NodeOptions::new())?;
        let (tx, incoming) = mpsc::channel(1024);
        let sensor = qos::sensor_data();
        for (slot, topic) in [(0usize, "ultrasonic/left"), (1, "ultrasonic/right")] {
            let sub = node.subscription::<Range>(topic, Range::type_name(), sensor.clone())?;
            spawn_reader(sub, tx.clone(), move |r: Result<Range, String>| match r {
                Ok(m) if m.range.is_nan() || (m.range.is_finite() && m.range < 0.0) => {
                    Err((topic, format!("invalid range {}", m.range)))
                }
                Ok(m) => Ok(In {
                    stamp: stamp_ns(&m.header),
                    slot,
                    reading: Reading::Range(m.range),
                }),
                Err(e) => Err((topic, format!("undecodable: {e}"))),
            });
        }
        for (slot, topic) in [(2usize, "colour/left"), (3, "colour/right")] {
            let sub = node.subscription::<ColourReading>(
                topic,
                ColourReading::type_name(),
                sensor.clone(),
            )?;
            spawn_reader(
                sub,
                tx.clone(),
                move |r: Result<ColourReading, String>| match r {
                    Ok(m) if !(m.intensity.is_finite() && (0.0..=1.0).contains(&m.intensity)) => {
                        Err((topic, format!("intensity {} outside [0, 1]", m.intensity)))
                    }
                    Ok(m) => Ok(In {
                        stamp: stamp_ns(&m.header),
                        slot,
                        reading: Reading::Colour(
                            [m.colour.r, m.colour.g, m.colour.b, m.colour.a],
                            m.intensity,
                        ),
                    }),
                    Err(e) => Err((topic, format!("undecodable: {e}"))),
                },
            );
        }
        let publisher = node.publisher("reward", Reward::type_name(), qos::reliable())?;
        Ok(Self {
            params,
            judge,
            publisher,
            incoming,
            throttle: WarnThrottle::new(Duration::from_secs(1)),
            _node: node,
        })
    }

    fn publish(&mut self, stamp: u64, v: &SensorView) -> Result<(), RewardNodeError> {
        let r = self.judge.judge(v);
        let msg = Reward {
            header: Header {
                stamp: Time {
                    sec: (stamp / 1_000_000_000).min(i32::MAX as u64) as i32,
                    nanosec: (stamp % 1_000_000_000) as u32,
                },
                frame_id: self.params.frame_id.clone(),
            },
            reward: r.value as f32,
            cause: match r.cause {
                Cause::None => Reward::NONE,
                Cause::TargetReached => Reward::TARGET_REACHED,
                Cause::Collision => Reward::COLLISION,
                Cause::ObstacleNear => Reward::OBSTACLE_NEAR,
                Cause::Shaping => Reward::SHAPING,
            },
        };
        Ok(self.publisher.send("reward", msg)?)
    }

    /// Runs until `shutdown` resolves.
    pub async fn run(
        mut self,
        shutdown: impl std::future::Future<Output = ()>,
    ) -> Result<(), RewardNodeError> {
        info!(mode = ?self.params.time_mode, "reward node running");
        tokio::pin!(shutdown);
        let mut frames = FrameAssembler::<Reading, 4>::new(16);
        let mut latest: [Option<(Instant, Reading, u64)>; 4] = [None; 4];
        let period = Duration::from_secs_f64(self.params.control_period);
        let timeout = Duration::from_secs_f64(self.params.sensor_timeout);
        let mut ticker = tokio::time::interval(period);
        let realtime = self.params.time_mode == RewardTimeMode::Realtime;
        loop {
            tokio::select! {
                _ = &mut shutdown => return Ok(()),
                m = self.incoming.recv() => {
                    let Some(m) = m else { return Ok(()) };
                    match m {
                        Err((topic, why)) => {
                            warn_throttled!(self.throttle, topic, "{topic}: dropped ({why})");
                        }
                        Ok(In { stamp, slot, reading }) => {
                            if realtime {
                                latest[slot] = Some((Instant::now(), reading, stamp));
                            } else if let Some(parts) = frames.add(stamp, slot, reading) {
                                self.publish(stamp, &view(&parts))?;
                            }
                        }
                    }
                }
                _ = ticker.tick(), if realtime => {
                    let now = Instant::now();
                    if latest.iter().all(|l| l.is_some_and(|(t, _, _)| now.duration_since(t) <= timeout)) {
                        let parts = latest.map(|l| l.expect("checked").1);
                        let stamp = latest.iter().filter_map(|l| l.map(|x| x.2)).max().unwrap_or(0);
                        self.publish(stamp, &view(&parts))?;
                    }
                }
            }
        }
    }
}

//! Lockstep: one period per complete sensor frame (the four readings, and
//! the reward when `require_reward`, all with the same stamp), as fast as
//! the simulator and the network compute, and deterministic.
//!
//! A frame missing messages `lockstep_grace` after its first part arrived
//! is completed from the last readings while they are recent enough
//! (`encoding.hold_periods`); one still incomplete `sensor_timeout` later
//! stops the robot and pauses learning. A frame that was already answered
//! and arrives again (the simulator re-sends when our command was lost) is
//! answered again with the same command.

use std::time::{Duration, Instant};

use snn_nav_brain::{Action, Filled, SensorInput};
use snn_nav_msgs::msg::Reward;
use snn_nav_ros::warn_throttled;
use snn_nav_wire::FrameAssembler;
use snn_nav_wire::inputs::{Reading, sensor_input};
use snn_nav_wire::sensors::SENSOR_TOPICS;

use crate::node::{BrainNode, BrainNodeError, In, Next, Part, REWARD_SLOT};

/// A frame's five parts: the four readings, then the reward.
type Parts = [Option<Part>; 5];

fn reading(p: &Option<Part>) -> Option<Reading> {
    match p {
        Some(Part::Sensor(r)) => Some(*r),
        _ => None,
    }
}

/// The reward of a frame's parts, or "none" when it is not needed.
fn reward_part(parts: &Parts, need_reward: bool) -> Option<(f32, u8)> {
    match (parts[REWARD_SLOT], need_reward) {
        (Some(Part::Reward(r, c)), _) => Some((r, c)),
        (_, false) => Some((0.0, Reward::NONE)),
        (_, true) => None,
    }
}

/// The input of a frame whose four readings are all in.
fn complete(parts: &Parts) -> Option<SensorInput> {
    let r: [Option<Reading>; 4] = std::array::from_fn(|i| reading(&parts[i]));
    sensor_input(&[r[0]?, r[1]?, r[2]?, r[3]?])
}

/// What of a frame is missing, named by topic.
fn describe_missing(parts: &Parts, need_reward: bool) -> String {
    let mut m: Vec<&str> = (0..4)
        .filter(|&i| parts[i].is_none())
        .map(|i| SENSOR_TOPICS[i])
        .collect();
    if need_reward && parts[REWARD_SLOT].is_none() {
        m.push("reward");
    }
    m.join(", ")
}

/// The lockstep loop's state between messages.
struct Lockstep {
    /// Frames being put together.
    frames: FrameAssembler<Part, 5>,
    /// Parts of the last answered frame arriving again.
    repeat: FrameAssembler<Part, 5>,
    /// The last answered frame's stamp and command.
    last: Option<(u64, Action)>,
    /// The robot is stopped for a silent sensor.
    stopped: bool,
    need_reward: bool,
    grace: Duration,
    timeout: Duration,
}

impl Lockstep {
    /// The earliest deadline of an incomplete frame, with its stamp: a
    /// frame waits `grace` for its missing parts, then (marked) `timeout`
    /// before it is given up.
    fn deadline(&self) -> Option<(Instant, u64)> {
        self.frames
            .waiting()
            .map(|(stamp, first, marked)| {
                let wait = if marked {
                    self.timeout
                } else {
                    self.grace.min(self.timeout)
                };
                (first + wait, stamp)
            })
            .min()
    }
}

impl BrainNode {
    pub(crate) async fn run_lockstep(&mut self) -> Result<(), BrainNodeError> {
        let need_reward = self.params.node.require_reward;
        let required = [true, true, true, true, need_reward];
        let mut s = Lockstep {
            frames: FrameAssembler::with_required(16, required),
            repeat: FrameAssembler::with_required(1, required),
            last: None,
            stopped: false,
            need_reward,
            grace: Duration::from_secs_f64(self.params.node.lockstep_grace),
            timeout: Duration::from_secs_f64(self.params.node.sensor_timeout),
        };
        loop {
            let deadline = s.deadline();
            let next = tokio::select! {
                n = self.next() => n,
                _ = async {
                    match deadline {
                        Some((d, _)) => tokio::time::sleep_until(d.into()).await,
                        None => std::future::pending().await,
                    }
                } => {
                    let (_, stamp) = deadline.expect("a deadline passed");
                    self.frame_overdue(&mut s, stamp)?;
                    continue;
                }
            };
            let m = match next {
                None => return Ok(()),
                Some(Next::Control(c)) => {
                    if !self.control(c)? {
                        return Ok(());
                    }
                    continue;
                }
                Some(Next::In(m)) => m,
            };
            let In::Part { stamp, slot, part } = m else {
                self.other_input(m)?;
                continue;
            };
            if let Some((t, action)) = s.last
                && stamp <= t
            {
                if stamp == t && s.repeat.add(stamp, slot, part).is_some() {
                    self.summary.repeats += 1;
                    self.publish_cmd(action)?;
                }
                continue;
            }
            let Some(parts) = s.frames.add(stamp, slot, part) else {
                continue;
            };
            let (Some(input), Some(reward)) = (complete(&parts), reward_part(&parts, need_reward))
            else {
                continue;
            };
            // Keeps the held readings current.
            let _ = self
                .hold
                .fill(input.range.map(Some), input.colour.map(Some));
            self.answer(&mut s, stamp, &input, reward)?;
        }
    }

    /// Runs the period of frame `stamp` and remembers its command.
    fn answer(
        &mut self,
        s: &mut Lockstep,
        stamp: u64,
        input: &SensorInput,
        reward: (f32, u8),
    ) -> Result<(), BrainNodeError> {
        s.repeat.clear();
        if std::mem::take(&mut s.stopped) {
            Self::resumed();
        }
        let action = self.tick(stamp, input, reward)?;
        s.last = Some((stamp, action));
        Ok(())
    }

    /// The frame `stamp` passed its deadline: completed from held readings
    /// after the grace, given up after the timeout.
    fn frame_overdue(&mut self, s: &mut Lockstep, stamp: u64) -> Result<(), BrainNodeError> {
        let Some(parts) = s.frames.parts(stamp).copied() else {
            return Ok(());
        };
        let marked = s
            .frames
            .waiting()
            .any(|(t, _, marked)| t == stamp && marked);
        if !marked {
            // Lost messages: complete the frame from the last readings
            // while they are recent enough.
            s.frames.mark(stamp);
            let range = [0, 1].map(|i| match reading(&parts[i]) {
                Some(Reading::Range(x)) => Some(x),
                _ => None,
            });
            let colour = [2, 3].map(|i| match reading(&parts[i]) {
                Some(Reading::Colour(c)) => Some(c),
                _ => None,
            });
            if let Some(reward) = reward_part(&parts, s.need_reward)
                && let Filled::Held { input, held } = self.hold.fill(range, colour)
            {
                let which: Vec<&str> = (0..4)
                    .filter(|&k| held[k])
                    .map(|k| SENSOR_TOPICS[k])
                    .collect();
                warn_throttled!(
                    self.throttle,
                    "held",
                    "lockstep: frame at t = {:.3} s still missing {} after {:.2} s: last readings held",
                    stamp as f64 * 1e-9,
                    which.join(", "),
                    s.grace.as_secs_f64()
                );
                self.summary.held += 1;
                s.frames.take(stamp);
                self.answer(s, stamp, &input, reward)?;
            }
            return Ok(());
        }
        // A frame stayed incomplete: a sensor is silent. Stop the robot,
        // learn nothing from it, and move on.
        let missing = describe_missing(&parts, s.need_reward);
        self.warn_silent(&format!(
            "no complete frame for {:.2} s (missing: {missing})",
            s.timeout.as_secs_f64()
        ));
        s.stopped = true;
        s.frames.discard(stamp);
        self.stop()?;
        s.last = Some((stamp, Action::default()));
        Ok(())
    }
}

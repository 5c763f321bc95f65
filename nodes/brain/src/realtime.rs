//! Realtime: one period every `control_period` of wall time, on the latest
//! readings (a real robot). A sensor silent for `sensor_timeout` stops the
//! robot and pauses learning (rewards of that time are dropped: stale data
//! teaches nothing) until it returns.
//!
//! With `use_sim_time` the period is one `control_period` of `/clock`
//! time, and each period is stamped with the `/clock` time it ran at (the
//! sensor timeout stays in wall time).

use std::time::{Duration, Instant};

use snn_nav_msgs::msg::Reward;
use snn_nav_ros::clock::{SimClock, SimTicker};
use snn_nav_wire::inputs::{Reading, sensor_input};

use crate::node::{BrainNode, BrainNodeError, In, Next, Part};

impl BrainNode {
    pub(crate) async fn run_realtime(&mut self) -> Result<(), BrainNodeError> {
        let period = Duration::from_secs_f64(self.params.node.control_period);
        let timeout = Duration::from_secs_f64(self.params.node.sensor_timeout);
        let mut ticker = Ticker::new(period, self.clock.clone());
        let mut latest: [Option<(Instant, Reading)>; 4] = [None; 4];
        let mut reward_sum = 0.0f32;
        let mut reward_cause = Reward::NONE;
        let mut latest_stamp = 0u64;
        let mut paused = false;
        let started = Instant::now();
        loop {
            let next = tokio::select! {
                sim_ns = ticker.tick() => {
                    let now = Instant::now();
                    let fresh = latest
                        .iter()
                        .all(|r| r.is_some_and(|(t, _)| now.duration_since(t) <= timeout));
                    let input = fresh
                        .then(|| sensor_input(&latest.map(|r| r.expect("fresh").1)))
                        .flatten();
                    if let Some(input) = input {
                        if std::mem::take(&mut paused) {
                            Self::resumed();
                        }
                        let r = (
                            std::mem::take(&mut reward_sum),
                            std::mem::replace(&mut reward_cause, Reward::NONE),
                        );
                        let stamp = if let Some(t) = sim_ns {
                            t
                        } else if latest_stamp > 0 {
                            latest_stamp
                        } else {
                            now.duration_since(started).as_nanos() as u64
                        };
                        self.tick(stamp, &input, r)?;
                    } else {
                        // Stale data teaches nothing: drop the rewards too.
                        reward_sum = 0.0;
                        if !paused && now.duration_since(started) > timeout {
                            Self::warn_once(&format!(
                                "a sensor has been silent for over {:.2} s: robot stopped, learning paused",
                                timeout.as_secs_f64()
                            ));
                        }
                        paused = true;
                        self.stop()?;
                    }
                    continue;
                }
                n = self.next() => n,
            };
            match next {
                None => return Ok(()),
                Some(Next::Control(c)) => {
                    if !self.control(c)? {
                        return Ok(());
                    }
                }
                Some(Next::In(In::Part { stamp, slot, part })) => {
                    latest_stamp = latest_stamp.max(stamp);
                    match part {
                        Part::Sensor(r) => latest[slot] = Some((Instant::now(), r)),
                        // Bounded whatever the rate: dopamine is clamped, so
                        // summing beyond it adds nothing.
                        Part::Reward(r, c) => {
                            reward_sum = (reward_sum + r).clamp(-1e3, 1e3);
                            if c != Reward::NONE {
                                reward_cause = c;
                            }
                        }
                    }
                }
                Some(Next::In(m)) => self.other_input(m)?,
            }
        }
    }
}

/// The control tick: wall time, or `/clock` time with `use_sim_time`.
enum Ticker {
    Wall(tokio::time::Interval),
    Sim(SimTicker),
}

impl Ticker {
    fn new(period: Duration, clock: Option<SimClock>) -> Self {
        match clock {
            Some(c) => Self::Sim(c.ticker(period)),
            None => {
                let mut t = tokio::time::interval(period);
                t.set_missed_tick_behavior(tokio::time::MissedTickBehavior::Skip);
                Self::Wall(t)
            }
        }
    }

    /// The next tick; its simulated time with `use_sim_time`.
    async fn tick(&mut self) -> Option<u64> {
        match self {
            Self::Wall(t) => {
                t.tick().await;
                None
            }
            Self::Sim(t) => Some(t.tick().await),
        }
    }
}

//! Simulated time from `/clock` (`rosgraph_msgs/msg/Clock`), for nodes
//! run with `use_sim_time:=true`: subscribed as rclcpp does (best effort,
//! keep last 1), the latest time kept, and a periodic tick that follows it
//! instead of the wall clock. Until the first `/clock` message the time is
//! unknown and no tick fires (rclcpp's time stays 0 then).

use std::time::Duration;

use futures::StreamExt;
use snn_nav_msgs::RosMessage;
use snn_nav_msgs::rosgraph_msgs::Clock;
use tokio::sync::watch;

use crate::node::{NodeError, RosNode};
use crate::qos;

/// The latest simulated time.
#[derive(Debug, Clone)]
pub struct SimClock {
    rx: watch::Receiver<Option<u64>>,
}

impl SimClock {
    /// Subscribes `/clock` (resolved and remapped as any topic of `node`),
    /// read on a task of the current tokio runtime.
    pub fn subscribe(node: &mut RosNode) -> Result<Self, NodeError> {
        let sub = node.subscription::<Clock>("/clock", Clock::type_name(), qos::clock())?;
        let (tx, rx) = watch::channel(None);
        tokio::spawn(async move {
            let mut stream = Box::pin(sub.async_stream());
            while let Some(r) = stream.next().await {
                // An undecodable sample is no time at all: skip it.
                if let Ok((m, _)) = r
                    && tx.send(Some(m.clock.to_nanos().max(0) as u64)).is_err()
                {
                    break;
                }
            }
        });
        Ok(Self { rx })
    }

    /// The simulated time now (ns), if any `/clock` message came.
    pub fn now(&self) -> Option<u64> {
        *self.rx.borrow()
    }

    /// Waits until the simulated time is at or past `ns`; returns it (or
    /// never, if the clock's writer is gone for good).
    pub async fn reached(&mut self, ns: u64) -> u64 {
        let reached = self
            .rx
            .wait_for(|t| t.is_some_and(|t| t >= ns))
            .await
            .map(|t| t.expect("checked"));
        match reached {
            Ok(t) => t,
            Err(_) => std::future::pending().await,
        }
    }

    /// A tick every `period` of simulated time.
    pub fn ticker(self, period: Duration) -> SimTicker {
        SimTicker {
            clock: self,
            period: period.as_nanos() as u64,
            next: 0,
        }
    }
}

/// A periodic tick in simulated time: the first at the first `/clock`
/// time, then one whenever the clock has advanced a period past the last
/// (periods the clock jumped over are skipped, not caught up).
#[derive(Debug, Clone)]
pub struct SimTicker {
    clock: SimClock,
    period: u64,
    next: u64,
}

impl SimTicker {
    /// Waits for the next tick; returns its simulated time (ns).
    pub async fn tick(&mut self) -> u64 {
        // A clock that went back (a restarted simulation) restarts the
        // ticks from its new time.
        if let Some(now) = self.clock.now()
            && now + self.period < self.next
        {
            self.next = now;
        }
        let t = self.clock.reached(self.next).await;
        self.next = t + self.period.max(1);
        t
    }
}

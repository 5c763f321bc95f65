//! `/rosout`: the node's log records as `rcl_interfaces/msg/Log`, as rcl
//! publishes them, so that `ros2 topic echo /rosout` and rqt_console show
//! them.
//!
//! [`crate::logging`] hands every record of the node that passes its filter
//! to a bounded queue ([`QUEUE`] records; a full queue drops the record,
//! never blocks the node). The node's [`RosNode`](crate::RosNode) (the one
//! whose name the process was started with) creates the writer and a
//! thread that publishes from the queue; records logged before it exists
//! wait in the queue. ros2-client's own rosout writer is disabled
//! (`NodeOptions::enable_rosout(false)`): it advertises keep last 1, but
//! rustdds' writer keeps every record while no reader has matched.
//!
//! # QoS
//!
//! rcl's rosout QoS: reliable, transient local, keep last [`DEPTH`]
//! (1000), lifespan [`LIFESPAN`] (10 s). What rustdds 0.15.1 does with it,
//! measured and read in its source (`rtps/writer.rs`,
//! `rtps/writer_send_buffer.rs`):
//!
//! - a reliable, transient-local writer never trims its history on write;
//!   a timer does, every 6 s (`Writer::handle_cache_cleaning`), keeping the
//!   last `depth` samples *acknowledged by all matched readers*. With no
//!   reader matched it counts nothing as acknowledged, and only the
//!   resource-limit backstop trims: 8192 samples unless ResourceLimits
//!   says otherwise. So the writer's topic carries ResourceLimits
//!   `max_samples` = `DEPTH - 1` (the backstop keeps `max_samples + 1`),
//!   and after each clean-up at most [`DEPTH`] records are kept;
//! - between two clean-ups the history grows by whatever is written, so
//!   the publishing thread passes at most [`DEPTH`] records per 6 s on
//!   average ([`RATE`] a second, bursts of [`DEPTH`]) and drops the rest
//!   (the console still shows them): the writer never holds more than
//!   3 × [`DEPTH`] records;
//! - lifespan is advertised to readers, but rustdds' writer does not
//!   expire its history by it (readers that honour it drop old records).

use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::mpsc::{Receiver, RecvTimeoutError, SyncSender, TrySendError, sync_channel};
use std::sync::{Arc, Mutex, OnceLock};
use std::thread::JoinHandle;
use std::time::{Duration, Instant, SystemTime, UNIX_EPOCH};

use ros2_client::qos::{Durability, History, WhenFull};
use ros2_client::{Context, Node, Publisher, QosProfile};
use rustdds::{QosPolicies, QosPolicyBuilder, TopicKind, policy};
use snn_nav_msgs::RosMessage;
use snn_nav_msgs::builtin_interfaces::Time;
use snn_nav_msgs::rcl_interfaces::Log;
use tracing::Metadata;

use crate::logging::Severity;

/// The topic.
pub const TOPIC: &str = "/rosout";
/// History depth (rcl's rosout default).
pub const DEPTH: usize = 1000;
/// Lifespan of a record (rcl's rosout default).
pub const LIFESPAN: Duration = Duration::from_secs(10);
/// Records waiting to be published; more are dropped.
pub const QUEUE: usize = DEPTH;
/// rustdds' writer history clean-up period (`rtps/writer.rs`).
const CLEAN_PERIOD: Duration = Duration::from_secs(6);
/// Records published per second at most, on average.
pub const RATE: f64 = DEPTH as f64 / 6.0;
/// The target of this module's own notices, which stay off `/rosout`.
pub(crate) const OWN_TARGET: &str = "snn_nav_ros::rosout";

/// rcl's rosout QoS: reliable, transient local, keep last 1000, lifespan
/// 10 s. A full send window waits at most 100 ms (on the publishing
/// thread, never on the node).
pub fn qos() -> QosProfile {
    QosProfile::publisher_default()
        .reliability_reliable(WhenFull::Wait(Duration::from_millis(100)))
        .durability(Durability::TransientLocal)
        .history(History::KeepLast { depth: DEPTH })
        .lifespan(Some(LIFESPAN))
}

/// [`qos`] plus the resource limit that bounds rustdds' writer history.
fn topic_qos() -> QosPolicies {
    let limit = DEPTH as i32 - 1;
    QosPolicies::from(qos()).modify_by(
        &QosPolicyBuilder::new()
            .resource_limits(policy::ResourceLimits {
                max_samples: limit,
                max_instances: 1,
                max_samples_per_instance: limit,
            })
            .build(),
    )
}

/// Counts of what happened to the records offered to `/rosout`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct RosoutStats {
    /// Written to the DDS writer.
    pub published: u64,
    /// Dropped because the queue was full.
    pub dropped_queue_full: u64,
    /// Dropped by the rate limit.
    pub dropped_rate: u64,
    /// Refused by the writer (a full send window for 100 ms).
    pub write_failed: u64,
}

struct Sink {
    /// The fully qualified name of the node whose records these are.
    node: String,
    tx: SyncSender<Log>,
    rx: Mutex<Option<Receiver<Log>>>,
    published: AtomicU64,
    dropped_queue_full: AtomicU64,
    dropped_rate: AtomicU64,
    write_failed: AtomicU64,
}

static SINK: OnceLock<Sink> = OnceLock::new();

/// Starts queueing the records of node `fqn` (once per process).
pub(crate) fn install(fqn: &str) {
    let (tx, rx) = sync_channel(QUEUE);
    let _ = SINK.set(Sink {
        node: fqn.to_owned(),
        tx,
        rx: Mutex::new(Some(rx)),
        published: AtomicU64::new(0),
        dropped_queue_full: AtomicU64::new(0),
        dropped_rate: AtomicU64::new(0),
        write_failed: AtomicU64::new(0),
    });
}

/// Queues a record, or drops it when the queue is full.
pub(crate) fn offer(log: Log) {
    if let Some(s) = SINK.get()
        && let Err(TrySendError::Full(_)) = s.tx.try_send(log)
    {
        s.dropped_queue_full.fetch_add(1, Ordering::Relaxed);
    }
}

/// What happened so far to this process's `/rosout` records.
pub fn stats() -> RosoutStats {
    SINK.get()
        .map_or_else(RosoutStats::default, |s| RosoutStats {
            published: s.published.load(Ordering::Relaxed),
            dropped_queue_full: s.dropped_queue_full.load(Ordering::Relaxed),
            dropped_rate: s.dropped_rate.load(Ordering::Relaxed),
            write_failed: s.write_failed.load(Ordering::Relaxed),
        })
}

/// A `Log` record.
pub(crate) fn record(
    severity: Severity,
    time: SystemTime,
    name: &str,
    msg: String,
    meta: &Metadata<'_>,
) -> Log {
    let t = time.duration_since(UNIX_EPOCH).unwrap_or_default();
    Log {
        stamp: Time {
            sec: i32::try_from(t.as_secs()).unwrap_or(i32::MAX),
            nanosec: t.subsec_nanos(),
        },
        level: severity.rcl_level(),
        name: name.to_owned(),
        msg,
        file: meta.file().unwrap_or_default().to_owned(),
        function: meta.module_path().unwrap_or_default().to_owned(),
        line: meta.line().unwrap_or_default(),
    }
}

/// The publishing side, owned by the node's [`RosNode`](crate::RosNode):
/// dropping it stops the thread and drops the writer (before the node).
pub(crate) struct Attachment {
    stop: Arc<AtomicBool>,
    thread: Option<JoinHandle<Receiver<Log>>>,
}

impl Drop for Attachment {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
        if let Some(t) = self.thread.take()
            && let Ok(rx) = t.join()
            && let Some(s) = SINK.get()
            && let Ok(mut slot) = s.rx.lock()
        {
            *slot = Some(rx); // a later node of the same name may publish
        }
    }
}

/// Creates the `/rosout` writer on `node` and its publishing thread, if
/// this process queues records for the node named `fqn` and no writer
/// publishes them yet.
pub(crate) fn attach(
    ctx: &Context,
    node: &mut Node,
    fqn: &str,
) -> Result<Option<Attachment>, String> {
    let Some(sink) = SINK.get().filter(|s| s.node == fqn) else {
        return Ok(None);
    };
    let Some(rx) = sink.rx.lock().ok().and_then(|mut r| r.take()) else {
        return Ok(None);
    };
    let made = ctx
        .domain_participant()
        .create_topic(
            format!("rt{TOPIC}"),
            Log::dds_type_name(),
            &topic_qos(),
            TopicKind::NoKey,
        )
        .map_err(|e| e.to_string())
        .and_then(|topic| {
            node.create_publisher::<Log>(&topic, Some(qos()))
                .map_err(|e| e.to_string())
        });
    let publisher = match made {
        Ok(p) => p,
        Err(e) => {
            if let Ok(mut slot) = sink.rx.lock() {
                *slot = Some(rx);
            }
            return Err(e);
        }
    };
    let stop = Arc::new(AtomicBool::new(false));
    let thread = std::thread::Builder::new()
        .name("rosout".into())
        .spawn({
            let stop = stop.clone();
            move || publish_loop(sink, rx, publisher, &stop)
        })
        .map_err(|e| e.to_string())?;
    Ok(Some(Attachment {
        stop,
        thread: Some(thread),
    }))
}

/// A token bucket: [`DEPTH`] records at once, [`RATE`] a second after.
struct Budget {
    tokens: f64,
    at: Instant,
}

impl Budget {
    fn take(&mut self, now: Instant) -> bool {
        let refill =
            now.duration_since(self.at).as_secs_f64() * DEPTH as f64 / CLEAN_PERIOD.as_secs_f64();
        self.tokens = (self.tokens + refill).min(DEPTH as f64);
        self.at = now;
        if self.tokens >= 1.0 {
            self.tokens -= 1.0;
            true
        } else {
            false
        }
    }
}

fn publish_loop(
    sink: &Sink,
    rx: Receiver<Log>,
    publisher: Publisher<Log>,
    stop: &AtomicBool,
) -> Receiver<Log> {
    let mut budget = Budget {
        tokens: DEPTH as f64,
        at: Instant::now(),
    };
    let mut reported = 0;
    let mut last_report = Instant::now();
    while !stop.load(Ordering::Relaxed) {
        match rx.recv_timeout(Duration::from_millis(100)) {
            Ok(log) => {
                if !budget.take(Instant::now()) {
                    sink.dropped_rate.fetch_add(1, Ordering::Relaxed);
                } else if publisher.publish(log).is_ok() {
                    sink.published.fetch_add(1, Ordering::Relaxed);
                } else {
                    sink.write_failed.fetch_add(1, Ordering::Relaxed);
                }
            }
            Err(RecvTimeoutError::Timeout) => {}
            Err(RecvTimeoutError::Disconnected) => break,
        }
        if last_report.elapsed() >= Duration::from_secs(10) {
            last_report = Instant::now();
            let s = stats();
            let lost = s.dropped_queue_full + s.dropped_rate + s.write_failed;
            if lost > reported {
                tracing::warn!(
                    target: OWN_TARGET,
                    queue_full = s.dropped_queue_full,
                    rate_limit = s.dropped_rate,
                    write_failed = s.write_failed,
                    "{} log records not published on {TOPIC}",
                    lost - reported
                );
                reported = lost;
            }
        }
    }
    drop(publisher);
    rx
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn budget_allows_a_burst_then_the_rate() {
        let t0 = Instant::now();
        let mut b = Budget {
            tokens: DEPTH as f64,
            at: t0,
        };
        let burst = (0..2 * DEPTH).filter(|_| b.take(t0)).count();
        assert_eq!(burst, DEPTH);
        let later = t0 + Duration::from_secs(3);
        let more = (0..DEPTH).filter(|_| b.take(later)).count();
        assert_eq!(more, DEPTH / 2);
    }

    #[test]
    fn qos_is_rcl_rosout_with_a_bounded_history() {
        let q = topic_qos();
        assert_eq!(q.history(), Some(policy::History::KeepLast { depth: 1000 }));
        assert_eq!(q.durability(), Some(policy::Durability::TransientLocal));
        assert!(q.is_reliable());
        assert_eq!(
            q.lifespan().map(|l| l.duration),
            Some(rustdds::Duration::from_secs(10))
        );
        assert_eq!(q.resource_limits().map(|r| r.max_samples), Some(999));
    }
}

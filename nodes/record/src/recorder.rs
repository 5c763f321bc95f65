//! The recorder: every topic of the simulator and brain nodes, each
//! message as CDR, plus the view topics (`/tf`, `arena`, `path`,
//! `success_rate`) derived from `odom` and `episode`; into an MCAP file,
//! to the live view's clients, or both. It is fed either by a tap on the
//! publishers of nodes in its own process ([`Recorder::tapped`]: what
//! `snn-nav run --record` and a node's `record` parameter use, at no extra
//! DDS traffic) or by DDS readers of its own ([`Recorder::start`]: what
//! `snn-nav record` uses for nodes elsewhere). A thread of its own writes,
//! so that disk writes never stall the lockstep.

use std::collections::{BTreeSet, HashMap};
use std::net::{SocketAddr, TcpListener};
use std::path::PathBuf;
use std::sync::{Arc, Mutex, mpsc};
use std::thread::JoinHandle;
use std::time::Duration;

use futures::StreamExt;
use ros2_client::QosProfile as QosPolicies;
use serde::Serialize;
use serde::de::DeserializeOwned;
use snn_nav_msgs::builtin_interfaces::Time;
use snn_nav_msgs::geometry_msgs::{Twist, TwistStamped};
use snn_nav_msgs::msg::{ColourReading, EpisodeEvent, GroupWeights, Reward, SpikeCounts};
use snn_nav_msgs::nav_msgs::Odometry;
use snn_nav_msgs::rosgraph_msgs::Clock;
use snn_nav_msgs::sensor_msgs::{Image, Range};
use snn_nav_msgs::std_msgs::{Float32, Float64MultiArray, String as RosString};
use snn_nav_msgs::{RosMessage, from_cdr, to_cdr};
use snn_nav_ros::names::NameError;
use snn_nav_ros::{RosNode, Tap, TapSink, qos};
use snn_nav_wire::time::time_ns;
use snn_nav_world::WorldConfig;

use crate::file::{McapFile, RecordError};
use crate::live::{self, Live, LiveChannel};
use crate::scene::Scene;
use crate::schema;

/// What to record, and where to.
#[derive(Debug, Clone)]
pub struct RecordOptions {
    /// The MCAP file (created or truncated), if any.
    pub path: Option<PathBuf>,
    /// The live view's address (Foxglove WebSocket), if any.
    pub live: Option<SocketAddr>,
    /// The world the simulator runs, to draw each episode's obstacles
    /// (regenerated from the episode's scenario seed; `None`: walls and
    /// target only).
    pub world: Option<WorldConfig>,
    /// Whether `cmd_vel` carries `TwistStamped` (else `Twist`).
    pub cmd_vel_stamped: bool,
    /// Called first on the writer's thread (the launcher moves it off the
    /// lockstep's CPU).
    pub writer_init: Option<fn()>,
}

/// How long the writer sleeps between batches.
const BATCH: Duration = Duration::from_millis(10);
/// Quiet batches after `finish` before the file is closed.
const QUIET_BATCHES: u32 = 20;
/// Batches after `finish` at most (1 s).
const MAX_DRAIN: u32 = 100;

/// What the writer thread is handed.
enum Item {
    /// A new channel; channels are numbered in the order they come.
    Channel(Topic),
    /// Every channel there will be is known: the live view starts.
    Ready,
    /// A message of channel `channel`, as CDR.
    Message { channel: usize, cdr: Vec<u8> },
    /// A message that did not decode.
    Bad(String, String),
    /// Finish the file.
    Finish,
}

/// What the view derives from a channel's messages besides recording them.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Side {
    /// `odom`: `/tf` and `/path`.
    Odom,
    /// `episode`: `/arena`.
    Episode,
}

/// A message type the recorder knows: its ROS name, whether it starts
/// with a `builtin_interfaces/Time` (a header's stamp, or `Clock`), read
/// for the log time, and what the view makes of it.
#[derive(Debug, Clone, Copy)]
struct Kind {
    package: &'static str,
    name: &'static str,
    stamped: bool,
    side: Option<Side>,
}

fn kind<T: RosMessage>(stamped: bool, side: Option<Side>) -> Kind {
    Kind {
        package: T::PACKAGE,
        name: T::NAME,
        stamped,
        side,
    }
}

/// Every type the nodes publish, by Rust type (`std::any::type_name`):
/// a publisher of another type (a Humble-layout `Range`, the parameter
/// events) is not recorded.
fn kinds() -> HashMap<&'static str, Kind> {
    use std::any::type_name;
    [
        (type_name::<Range>(), kind::<Range>(true, None)),
        (
            type_name::<ColourReading>(),
            kind::<ColourReading>(true, None),
        ),
        (
            type_name::<Odometry>(),
            kind::<Odometry>(true, Some(Side::Odom)),
        ),
        (type_name::<Clock>(), kind::<Clock>(true, None)),
        (type_name::<Reward>(), kind::<Reward>(true, None)),
        (
            type_name::<EpisodeEvent>(),
            kind::<EpisodeEvent>(true, Some(Side::Episode)),
        ),
        (
            type_name::<TwistStamped>(),
            kind::<TwistStamped>(true, None),
        ),
        (type_name::<Twist>(), kind::<Twist>(false, None)),
        (type_name::<Float32>(), kind::<Float32>(false, None)),
        (type_name::<SpikeCounts>(), kind::<SpikeCounts>(true, None)),
        (
            type_name::<GroupWeights>(),
            kind::<GroupWeights>(true, None),
        ),
        (type_name::<Image>(), kind::<Image>(true, None)),
        (type_name::<RosString>(), kind::<RosString>(false, None)),
        (
            type_name::<Float64MultiArray>(),
            kind::<Float64MultiArray>(false, None),
        ),
    ]
    .into()
}

/// One recorded topic.
#[derive(Debug, Clone)]
struct Topic {
    /// Fully resolved name.
    resolved: String,
    kind: Kind,
}

/// What a finished recording holds.
#[derive(Debug, Clone, PartialEq)]
pub struct RecordSummary {
    /// The file, if one was written.
    pub path: Option<PathBuf>,
    /// Messages written to it (all channels).
    pub messages: u64,
}

/// Where the messages go: the file, the live view, or both. Channel ids
/// are indices into `channels`.
pub struct Out {
    file: Option<(McapFile, Vec<u16>)>,
    live: Option<Live>,
    channels: Vec<LiveChannel>,
}

impl Out {
    /// Adds the channel `topic` of type `package/msg/name`.
    pub fn channel_of(
        &mut self,
        topic: &str,
        package: &str,
        name: &str,
    ) -> Result<u32, RecordError> {
        if let Some((f, ids)) = &mut self.file {
            ids.push(f.channel_of(topic, package, name)?);
        }
        let schema = schema::ros2msg(package, name).map_err(|source| RecordError::Schema {
            topic: topic.into(),
            source,
        })?;
        // Few and each one counts: markers, episodes, weights, rates.
        let every_message = matches!(
            name,
            "Marker" | "MarkerArray" | "EpisodeEvent" | "GroupWeights"
        ) || topic.ends_with("success_rate");
        self.channels.push(LiveChannel {
            topic: topic.into(),
            schema_name: format!("{package}/msg/{name}"),
            schema,
            every_message,
        });
        Ok(self.channels.len() as u32 - 1)
    }

    /// Writes one CDR message on `channel` at `time_ns`.
    pub fn write(&mut self, channel: u32, time_ns: u64, cdr: &[u8]) -> Result<(), RecordError> {
        if let Some((f, ids)) = &mut self.file {
            f.write(ids[channel as usize], time_ns, cdr)?;
        }
        if let Some(l) = &mut self.live {
            l.send(channel, time_ns, cdr);
        }
        Ok(())
    }
}

/// A recording in progress.
pub struct Recorder {
    tx: mpsc::Sender<Item>,
    waited: Vec<String>,
    tap: Option<Arc<RecorderTap>>,
    writer: Option<JoinHandle<Result<u64, RecordError>>>,
    path: Option<PathBuf>,
    live: Option<SocketAddr>,
    cmd_vel_stamped: bool,
}

/// The recorder as the nodes' [`TapSink`]: every publisher of a known type
/// gets a channel of its own, under its resolved name.
struct RecorderTap {
    kinds: HashMap<&'static str, Kind>,
    // Held while a channel is numbered and announced, so that numbers and
    // announcements come in the same order.
    channels: Mutex<(usize, mpsc::Sender<Item>)>,
    refused: Mutex<Vec<String>>,
    tx: mpsc::Sender<Item>,
}

impl TapSink for RecorderTap {
    fn channel(&self, topic: &str, rust_type: &'static str) -> Option<u32> {
        let Some(kind) = self.kinds.get(rust_type) else {
            let mut r = self.refused.lock().expect("tap lock");
            r.push(format!("{topic} ({rust_type})"));
            return None;
        };
        let mut c = self.channels.lock().expect("tap lock");
        let number = c.0;
        c.1.send(Item::Channel(Topic {
            resolved: topic.into(),
            kind: *kind,
        }))
        .ok()?;
        c.0 += 1;
        u32::try_from(number).ok()
    }

    fn message(&self, channel: u32, cdr: Vec<u8>) {
        // The writer gone (finished) is not the publisher's concern.
        let _ = self.tx.send(Item::Message {
            channel: channel as usize,
            cdr,
        });
    }
}

/// The topics [`Recorder::start`] subscribes to.
struct Declare<'a> {
    node: &'a mut RosNode,
    tx: mpsc::Sender<Item>,
    kinds: HashMap<&'static str, Kind>,
    channels: usize,
    // DDS topic names whose writers `wait_matched` waits for.
    waited: Vec<String>,
}

impl Declare<'_> {
    /// Subscribes to `topic` as `T`; every sample goes to the writer as
    /// CDR. [`Recorder::wait_matched`] waits for its writer when `wait`.
    fn topic<T>(&mut self, wait: bool, topic: &str, qos: QosPolicies) -> Result<(), RecordError>
    where
        T: RosMessage + Serialize + DeserializeOwned + Send + Sync + 'static,
    {
        let resolved = self
            .node
            .resolve(topic)
            .map_err(|e| RecordError::Subscribe(format!("topic {topic}: {e}")))?;
        let sub = self
            .node
            .subscription::<T>(topic, T::type_name(), qos)
            .map_err(|e| RecordError::Subscribe(e.to_string()))?;
        let kind = self.kinds[std::any::type_name::<T>()];
        let channel = self.channels;
        self.channels += 1;
        let _ = self.tx.send(Item::Channel(Topic {
            resolved: resolved.clone(),
            kind,
        }));
        if wait {
            self.waited.push(format!("rt{resolved}"));
        }
        let tx = self.tx.clone();
        tokio::spawn(async move {
            let mut stream = Box::pin(sub.async_stream());
            while let Some(r) = stream.next().await {
                let item = match r.map_err(|e| e.to_string()) {
                    Ok((m, _info)) => match to_cdr(&m) {
                        Ok(cdr) => Item::Message { channel, cdr },
                        Err(e) => Item::Bad(resolved.clone(), e.to_string()),
                    },
                    Err(e) => Item::Bad(resolved.clone(), e),
                };
                if tx.send(item).is_err() {
                    return;
                }
            }
        });
        Ok(())
    }
}

/// The log time of a message that starts with a `builtin_interfaces/Time`:
/// the CDR encapsulation header (byte order in its second byte), then
/// `int32 sec`, `uint32 nanosec`.
fn cdr_stamp(cdr: &[u8]) -> Option<u64> {
    let word = |i: usize| -> Option<[u8; 4]> { cdr.get(i..i + 4)?.try_into().ok() };
    let (sec, nsec) = (word(4)?, word(8)?);
    let little = cdr.get(1)? & 1 == 1;
    let t = if little {
        Time {
            sec: i32::from_le_bytes(sec),
            nanosec: u32::from_le_bytes(nsec),
        }
    } else {
        Time {
            sec: i32::from_be_bytes(sec),
            nanosec: u32::from_be_bytes(nsec),
        }
    };
    Some(time_ns(&t))
}

impl Recorder {
    /// Subscribes `node` to every topic of the simulator and brain nodes
    /// of its namespace and starts writing `opts.path` and serving
    /// `opts.live`. Must be called inside a tokio runtime (the readers are
    /// tasks).
    pub fn start(node: &mut RosNode, opts: RecordOptions) -> Result<Self, RecordError> {
        let view = view_names(|t| node.resolve(t))?;
        let mut rec = Self::begin(opts, view)?;
        let mut d = Declare {
            node,
            tx: rec.tx.clone(),
            kinds: kinds(),
            channels: 0,
            waited: Vec::new(),
        };
        let sensor = qos::sensor_data_with(false, 1024);
        let reliable = qos::sensor_data_with(true, 4096);
        for t in ["ultrasonic/left", "ultrasonic/right"] {
            d.topic::<Range>(true, t, sensor.clone())?;
        }
        for t in ["colour/left", "colour/right"] {
            d.topic::<ColourReading>(true, t, sensor.clone())?;
        }
        d.topic::<Odometry>(true, "odom", sensor.clone())?;
        d.topic::<Clock>(true, "/clock", qos::clock())?;
        d.topic::<Reward>(true, "reward", reliable.clone())?;
        d.topic::<EpisodeEvent>(true, "episode", qos::events())?;
        if rec.cmd_vel_stamped {
            d.topic::<TwistStamped>(true, "cmd_vel", reliable.clone())?;
        } else {
            d.topic::<Twist>(true, "cmd_vel", reliable.clone())?;
        }
        d.topic::<Float32>(true, "brain/dopamine", reliable.clone())?;
        d.topic::<SpikeCounts>(true, "brain/spike_counts", sensor)?;
        d.topic::<GroupWeights>(true, "brain/group_weights", reliable.clone())?;
        // Only a user publishes these two: not waited for.
        d.topic::<RosString>(false, "brain/phase", reliable.clone())?;
        d.topic::<Float64MultiArray>(false, "wheel_commands", reliable)?;
        rec.waited = d.waited;
        rec.ready();
        Ok(rec)
    }

    /// Records the nodes of this process through a tap instead of DDS
    /// readers: hand the returned [`Tap`] to the nodes (`new_tapped`) as
    /// they are created, then call [`Recorder::ready`]. Every publisher of
    /// a type the recorder knows becomes a channel under its resolved
    /// name, and its messages are copied as they are published, so DDS
    /// carries nothing more than without a recording. `resolve` names the
    /// view's topics (`arena`, `path`, `success_rate`) as the nodes'
    /// namespace would.
    pub fn tapped(
        resolve: impl Fn(&str) -> Result<String, NameError>,
        opts: RecordOptions,
    ) -> Result<(Self, Tap), RecordError> {
        let view = view_names(resolve)?;
        let mut rec = Self::begin(opts, view)?;
        let tap = Arc::new(RecorderTap {
            kinds: kinds(),
            channels: Mutex::new((0, rec.tx.clone())),
            refused: Mutex::new(Vec::new()),
            tx: rec.tx.clone(),
        });
        rec.tap = Some(tap.clone());
        Ok((rec, tap))
    }

    /// Every channel is known (the nodes are created): the live view
    /// starts, advertising them. A channel tapped later is recorded, but
    /// not offered to the live view's clients.
    pub fn ready(&self) {
        let _ = self.tx.send(Item::Ready);
    }

    /// The publishers the tap did not take, as `topic (Rust type)`: types
    /// the recorder does not know. Empty for a recorder that subscribes.
    pub fn refused(&self) -> Vec<String> {
        self.tap
            .as_ref()
            .map(|t| t.refused.lock().expect("tap lock").clone())
            .unwrap_or_default()
    }

    fn begin(opts: RecordOptions, view: [String; 3]) -> Result<Self, RecordError> {
        let file = opts.path.as_deref().map(McapFile::create).transpose()?;
        let listener = opts
            .live
            .map(|a| live::bind(a).map_err(|e| RecordError::Live(format!("serving {a}: {e}"))))
            .transpose()?;
        let live = listener.as_ref().and_then(|l| l.local_addr().ok());
        let (tx, rx) = mpsc::channel();
        let out = Out {
            file: file.map(|f| (f, Vec::new())),
            live: None,
            channels: Vec::new(),
        };
        let world = opts.world;
        let init = opts.writer_init;
        let writer = std::thread::Builder::new()
            .name("recorder".into())
            .spawn(move || {
                if let Some(f) = init {
                    f();
                }
                write_loop(out, listener, view, world, rx)
            })
            .map_err(|e| RecordError::Live(format!("starting the recorder's thread: {e}")))?;
        Ok(Self {
            tx,
            waited: Vec::new(),
            tap: None,
            writer: Some(writer),
            path: opts.path,
            live,
            cmd_vel_stamped: opts.cmd_vel_stamped,
        })
    }

    /// Waits until `dp` (the participant of the node given to
    /// [`Recorder::start`]) has discovered a writer on every topic the
    /// nodes publish (all but `brain/phase` and `wheel_commands`, which
    /// only a user publishes), or `timeout` passes: samples sent before
    /// that are lost (SPEC: ~0.2 s). (ros2-client's own publisher count
    /// needs the node's spinner, which the launcher does not run.) Returns
    /// the topics still without a writer.
    pub async fn wait_matched(
        &self,
        dp: &rustdds::DomainParticipant,
        timeout: Duration,
    ) -> Vec<String> {
        let deadline = tokio::time::Instant::now() + timeout;
        loop {
            let known: BTreeSet<String> = dp
                .discovered_writers()
                .iter()
                .map(|w| w.publication_topic_data.topic_name.clone())
                .collect();
            let missing: Vec<String> = self
                .waited
                .iter()
                .filter(|t| !known.contains(*t))
                .cloned()
                .collect();
            if missing.is_empty() || tokio::time::Instant::now() >= deadline {
                return missing;
            }
            tokio::time::sleep(Duration::from_millis(10)).await;
        }
    }

    /// Waits until every participant in `publishers` (the nodes') has
    /// discovered the readers of `own` (the recorder's participant) on
    /// every topic [`Recorder::wait_matched`] waits for, or `timeout`
    /// passes. Discovery is not symmetric: the recorder knowing a writer
    /// does not mean the writer knows the recorder's reader, and a
    /// best-effort writer sends nothing to a reader it does not know yet
    /// (the first frame was lost that way under load). Returns the topics
    /// still unseen.
    pub async fn wait_seen(
        &self,
        own: &rustdds::DomainParticipant,
        publishers: &[rustdds::DomainParticipant],
        timeout: Duration,
    ) -> Vec<String> {
        use rustdds::RTPSEntity;
        let me = own.guid().prefix;
        let deadline = tokio::time::Instant::now() + timeout;
        loop {
            let missing: Vec<String> = self
                .waited
                .iter()
                .filter(|t| {
                    !publishers.iter().all(|dp| {
                        dp.discovered_readers().iter().any(|r| {
                            r.reader_proxy.remote_reader_guid.prefix == me
                                && r.subscription_topic_data.topic_name() == *t
                        })
                    })
                })
                .cloned()
                .collect();
            if missing.is_empty() || tokio::time::Instant::now() >= deadline {
                return missing;
            }
            tokio::time::sleep(Duration::from_millis(10)).await;
        }
    }

    /// The live view's address (its port chosen when 0 was asked for).
    pub fn live_addr(&self) -> Option<SocketAddr> {
        self.live
    }

    /// Writes what is still arriving (until the topics are quiet for a
    /// moment), then the summary and footer.
    pub fn finish(mut self) -> Result<RecordSummary, RecordError> {
        let _ = self.tx.send(Item::Finish);
        let writer = self.writer.take().expect("finish once");
        let messages = writer.join().map_err(|_| RecordError::Stopped)??;
        Ok(RecordSummary {
            path: self.path.clone(),
            messages,
        })
    }
}

/// The view's topics `arena`, `path` and `success_rate`, resolved.
fn view_names(
    resolve: impl Fn(&str) -> Result<String, NameError>,
) -> Result<[String; 3], RecordError> {
    let one = |t: &str| resolve(t).map_err(|e| RecordError::Subscribe(format!("topic {t}: {e}")));
    Ok([one("arena")?, one("path")?, one("success_rate")?])
}

/// The writer thread: each channel as it is announced (the view's once
/// `odom` or `episode` is), the live view once all are, and every message
/// in arrival order, stamped with sim time (a message without a stamp
/// gets the latest seen).
fn write_loop(
    mut file: Out,
    mut listener: Option<TcpListener>,
    view: [String; 3],
    world: Option<WorldConfig>,
    rx: mpsc::Receiver<Item>,
) -> Result<u64, RecordError> {
    let mut world = world;
    let mut topics: Vec<(Topic, u32)> = Vec::new();
    let mut scene: Option<Scene> = None;
    let mut now = 0u64;
    let mut finishing = false;
    let mut quiet = 0u32;
    let mut drained = 0u32;
    // Batches rather than a blocking receive per message: fewer wake-ups
    // on the lockstep's CPU (`launcher.dds.single_core`).
    loop {
        let mut got = false;
        loop {
            let item = match rx.try_recv() {
                Ok(i) => i,
                Err(mpsc::TryRecvError::Empty) => break,
                Err(mpsc::TryRecvError::Disconnected) => {
                    finishing = true;
                    quiet = u32::MAX;
                    break;
                }
            };
            got = true;
            match item {
                Item::Channel(t) => {
                    let id = file.channel_of(&t.resolved, t.kind.package, t.kind.name)?;
                    if t.kind.side.is_some() && scene.is_none() {
                        scene = Some(Scene::new(&mut file, &view, world.take())?);
                    }
                    topics.push((t, id));
                }
                Item::Ready => {
                    if let Some(l) = listener.take() {
                        let live = Live::serve(l, file.channels.clone())
                            .map_err(|e| RecordError::Live(format!("live view: {e}")))?;
                        file.live = Some(live);
                    }
                }
                Item::Message { channel, cdr } => {
                    let Some((t, id)) = topics.get(channel) else {
                        continue;
                    };
                    let stamp = if t.kind.stamped {
                        cdr_stamp(&cdr)
                    } else {
                        None
                    };
                    if let Some(s) = stamp {
                        now = now.max(s);
                    }
                    file.write(*id, stamp.unwrap_or(now), &cdr)?;
                    match (t.kind.side, scene.as_mut()) {
                        (Some(Side::Odom), Some(sc)) => match from_cdr::<Odometry>(&cdr) {
                            Ok(o) => sc.odom(&mut file, &o)?,
                            Err(e) => undecodable(&t.resolved, &e),
                        },
                        (Some(Side::Episode), Some(sc)) => match from_cdr::<EpisodeEvent>(&cdr) {
                            Ok(e) => sc.episode(&mut file, &e)?,
                            Err(e) => undecodable(&t.resolved, &e),
                        },
                        _ => {}
                    }
                }
                Item::Bad(topic, e) => undecodable(&topic, &e),
                Item::Finish => finishing = true,
            }
        }
        if finishing {
            // Done once nothing more arrived for QUIET_BATCHES batches, or
            // after MAX_DRAIN batches (nodes still running keep sending).
            quiet = if got { 0 } else { quiet.saturating_add(1) };
            drained += 1;
            if quiet >= QUIET_BATCHES || drained >= MAX_DRAIN {
                break;
            }
        }
        std::thread::sleep(BATCH);
    }
    drop(file.live.take());
    file.file.map_or(Ok(0), |(f, _)| f.finish())
}

fn undecodable(topic: &str, e: &dyn std::fmt::Display) {
    tracing::warn!("recording {topic}: undecodable message: {e}");
}

#[cfg(test)]
mod tests {
    use super::*;
    use snn_nav_wire::time::header;

    #[test]
    fn stamps_are_read_from_cdr_in_either_byte_order() {
        let r = Reward {
            header: header(12_345_678_901, "odom"),
            ..Default::default()
        };
        let le = to_cdr(&r).unwrap();
        assert_eq!(cdr_stamp(&le), Some(12_345_678_901));
        let mut be = le.clone();
        be[1] = 0;
        be[4..8].reverse();
        be[8..12].reverse();
        assert_eq!(cdr_stamp(&be), Some(12_345_678_901));
        let c = to_cdr(&Clock {
            clock: snn_nav_wire::time::time(7_000_000_001),
        })
        .unwrap();
        assert_eq!(cdr_stamp(&c), Some(7_000_000_001));
        assert_eq!(cdr_stamp(&le[..11]), None);
    }

    #[test]
    fn every_type_the_nodes_publish_is_known_and_has_a_schema() {
        for k in kinds().values() {
            schema::ros2msg(k.package, k.name).unwrap();
        }
    }
}

//! The recorder: a DDS subscription to every topic of the nodes on a
//! participant of its own choosing (the launcher's), each message passed
//! on as CDR, plus the view topics (`/tf`, `arena`, `path`,
//! `success_rate`) derived from `odom` and `episode`; into an MCAP file,
//! to the live view's clients, or both. A thread of its own writes them,
//! so that disk writes never stall the lockstep.

use std::collections::BTreeSet;
use std::net::{SocketAddr, TcpListener};
use std::path::PathBuf;
use std::sync::mpsc;
use std::thread::JoinHandle;
use std::time::Duration;

use futures::StreamExt;
use ros2_client::QosProfile as QosPolicies;
use serde::Serialize;
use serde::de::DeserializeOwned;
use snn_nav_msgs::geometry_msgs::{Twist, TwistStamped};
use snn_nav_msgs::msg::{ColourReading, EpisodeEvent, GroupWeights, Reward, SpikeCounts};
use snn_nav_msgs::nav_msgs::Odometry;
use snn_nav_msgs::rosgraph_msgs::Clock;
use snn_nav_msgs::sensor_msgs::Range;
use snn_nav_msgs::std_msgs::{Float32, Float64MultiArray, Header, String as RosString};
use snn_nav_msgs::{RosMessage, to_cdr};
use snn_nav_ros::{RosNode, qos};
use snn_nav_wire::time::{stamp_ns, time_ns};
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
}

/// How long the writer sleeps between batches.
const BATCH: Duration = Duration::from_millis(10);
/// Quiet batches after `finish` before the file is closed.
const QUIET_BATCHES: u32 = 20;
/// Batches after `finish` at most (1 s).
const MAX_DRAIN: u32 = 100;

/// What the writer thread is handed.
enum Item {
    /// A message of channel `channel` (index into the topic list), its
    /// stamp if it has one.
    Message {
        channel: usize,
        stamp: Option<u64>,
        cdr: Vec<u8>,
    },
    /// An `odom` message, for `/tf` and `/path`.
    Odom(Box<Odometry>),
    /// An `episode` message, for `/arena`.
    Episode(Box<EpisodeEvent>),
    /// A message that did not decode.
    Bad(String, String),
    /// Finish the file.
    Finish,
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
    writer: Option<JoinHandle<Result<u64, RecordError>>>,
    path: Option<PathBuf>,
    live: Option<SocketAddr>,
}

/// The channels in the file: the nodes' topics as `(resolved name,
/// package, type)`, then the view's.
type Channels = Vec<(String, &'static str, &'static str)>;

struct Subscribe<'a> {
    node: &'a mut RosNode,
    tx: mpsc::Sender<Item>,
    channels: Channels,
    // DDS topic names whose writers `wait_matched` waits for.
    waited: Vec<String>,
}

impl Subscribe<'_> {
    /// Subscribes to `topic` as `T`; every sample goes to the writer as
    /// CDR, and `side` may add an item of its own (odom, episode).
    /// [`Recorder::wait_matched`] waits for its writer when `wait`.
    fn topic<T>(
        &mut self,
        wait: bool,
        topic: &str,
        qos: QosPolicies,
        stamp: fn(&T) -> Option<u64>,
        side: Option<fn(&T) -> Item>,
    ) -> Result<(), RecordError>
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
        let channel = self.channels.len();
        self.channels.push((resolved.clone(), T::PACKAGE, T::NAME));
        if wait {
            self.waited.push(format!("rt{resolved}"));
        }
        let tx = self.tx.clone();
        tokio::spawn(async move {
            let mut stream = Box::pin(sub.async_stream());
            while let Some(r) = stream.next().await {
                let items = match r {
                    Ok((m, _info)) => match to_cdr(&m) {
                        Ok(cdr) => {
                            let first = Item::Message {
                                channel,
                                stamp: stamp(&m),
                                cdr,
                            };
                            [Some(first), side.map(|f| f(&m))]
                        }
                        Err(e) => [Some(Item::Bad(resolved.clone(), e.to_string())), None],
                    },
                    Err(e) => [Some(Item::Bad(resolved.clone(), e.to_string())), None],
                };
                for item in items.into_iter().flatten() {
                    if tx.send(item).is_err() {
                        return;
                    }
                }
            }
        });
        Ok(())
    }
}

fn header_stamp(h: &Header) -> Option<u64> {
    Some(stamp_ns(h))
}

impl Recorder {
    /// Subscribes `node` to every topic of the simulator and brain nodes
    /// of its namespace and starts writing `opts.path` and serving
    /// `opts.live`. Must be called inside a tokio runtime (the readers are
    /// tasks).
    pub fn start(node: &mut RosNode, opts: RecordOptions) -> Result<Self, RecordError> {
        let file = opts.path.as_deref().map(McapFile::create).transpose()?;
        let listener = opts
            .live
            .map(|a| live::bind(a).map_err(|e| RecordError::Live(format!("serving {a}: {e}"))))
            .transpose()?;
        let live = listener.as_ref().and_then(|l| l.local_addr().ok());
        let (tx, rx) = mpsc::channel();
        let mut s = Subscribe {
            node,
            tx: tx.clone(),
            channels: Vec::new(),
            waited: Vec::new(),
        };
        let sensor = qos::sensor_data_with(false, 1024);
        let reliable = qos::sensor_data_with(true, 4096);
        s.topic::<Range>(
            true,
            "ultrasonic/left",
            sensor.clone(),
            |m| header_stamp(&m.header),
            None,
        )?;
        s.topic::<Range>(
            true,
            "ultrasonic/right",
            sensor.clone(),
            |m| header_stamp(&m.header),
            None,
        )?;
        s.topic::<ColourReading>(
            true,
            "colour/left",
            sensor.clone(),
            |m| header_stamp(&m.header),
            None,
        )?;
        s.topic::<ColourReading>(
            true,
            "colour/right",
            sensor.clone(),
            |m| header_stamp(&m.header),
            None,
        )?;
        s.topic::<Odometry>(
            true,
            "odom",
            sensor.clone(),
            |m| header_stamp(&m.header),
            Some(|m| Item::Odom(Box::new(m.clone()))),
        )?;
        s.topic::<Clock>(
            true,
            "/clock",
            qos::clock(),
            |m| Some(time_ns(&m.clock)),
            None,
        )?;
        s.topic::<Reward>(
            true,
            "reward",
            reliable.clone(),
            |m| header_stamp(&m.header),
            None,
        )?;
        s.topic::<EpisodeEvent>(
            true,
            "episode",
            qos::events(),
            |m| header_stamp(&m.header),
            Some(|m| Item::Episode(Box::new(m.clone()))),
        )?;
        if opts.cmd_vel_stamped {
            s.topic::<TwistStamped>(
                true,
                "cmd_vel",
                reliable.clone(),
                |m| header_stamp(&m.header),
                None,
            )?;
        } else {
            s.topic::<Twist>(true, "cmd_vel", reliable.clone(), |_| None, None)?;
        }
        s.topic::<Float32>(true, "brain/dopamine", reliable.clone(), |_| None, None)?;
        s.topic::<SpikeCounts>(
            true,
            "brain/spike_counts",
            sensor,
            |m| header_stamp(&m.header),
            None,
        )?;
        s.topic::<GroupWeights>(
            true,
            "brain/group_weights",
            reliable.clone(),
            |m| header_stamp(&m.header),
            None,
        )?;
        // Only a user publishes these two: not waited for.
        s.topic::<RosString>(false, "brain/phase", reliable.clone(), |_| None, None)?;
        s.topic::<Float64MultiArray>(false, "wheel_commands", reliable, |_| None, None)?;
        let resolve = |s: &Subscribe, t: &str| {
            s.node
                .resolve(t)
                .map_err(|e| RecordError::Subscribe(format!("topic {t}: {e}")))
        };
        let view = [
            resolve(&s, "arena")?,
            resolve(&s, "path")?,
            resolve(&s, "success_rate")?,
        ];
        let channels = s.channels;
        let waited = s.waited;
        let path = opts.path.clone();
        let world = opts.world;
        let out = Out {
            file: file.map(|f| (f, Vec::new())),
            live: None,
            channels: Vec::new(),
        };
        let writer = std::thread::Builder::new()
            .name("recorder".into())
            .spawn(move || write_loop(out, listener, channels, &view, world, rx))
            .map_err(|e| RecordError::Live(format!("starting the recorder's thread: {e}")))?;
        Ok(Self {
            tx,
            waited,
            writer: Some(writer),
            path,
            live,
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

/// The writer thread: channels first (then the live view starts), then
/// every item in arrival order, stamped with sim time (a message without a
/// stamp gets the latest seen).
fn write_loop(
    mut file: Out,
    listener: Option<TcpListener>,
    topics: Channels,
    view: &[String; 3],
    world: Option<WorldConfig>,
    rx: mpsc::Receiver<Item>,
) -> Result<u64, RecordError> {
    for (t, p, n) in &topics {
        file.channel_of(t, p, n)?;
    }
    let mut scene = Scene::new(&mut file, view, world)?;
    if let Some(l) = listener {
        let live = Live::serve(l, file.channels.clone())
            .map_err(|e| RecordError::Live(format!("live view: {e}")))?;
        file.live = Some(live);
    }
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
                Item::Message {
                    channel,
                    stamp,
                    cdr,
                } => {
                    if let Some(s) = stamp {
                        now = now.max(s);
                    }
                    file.write(channel as u32, stamp.unwrap_or(now), &cdr)?;
                }
                Item::Odom(o) => scene.odom(&mut file, &o)?,
                Item::Episode(e) => scene.episode(&mut file, &e)?,
                Item::Bad(topic, e) => {
                    tracing::warn!("recording {topic}: undecodable message: {e}")
                }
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

//! The node: reads `scan`, publishes the two sector readings on
//! `ultrasonic/left` and `ultrasonic/right`, each stamped with the scan's
//! stamp.

use std::time::Duration;

use ros2_client::{Context, NodeOptions};
use snn_nav_config::{LiveParams, Params, RadiationType, ScanParams, Sector};
use snn_nav_msgs::RosMessage;
use snn_nav_msgs::sensor_msgs::{LaserScan, Range};
use snn_nav_ros::names::RemapRule;
use snn_nav_ros::node::NodeError;
use snn_nav_ros::reader::spawn_reader;
use snn_nav_ros::{Pub, PublishExt, RosNode, WarnThrottle, qos, warn_throttled};
use tokio::sync::mpsc;
use tracing::info;

use crate::sectors::{self, SectorReading};

/// Why the node cannot run.
#[derive(Debug, thiserror::Error)]
pub enum ScanNodeError {
    /// Creating the node or a topic failed.
    #[error(transparent)]
    Node(#[from] NodeError),
    /// Publishing failed.
    #[error(transparent)]
    Publish(#[from] snn_nav_ros::PublishError),
    /// The parameters to serve are not the node's (or not valid).
    #[error(transparent)]
    Params(#[from] snn_nav_config::ConfigError),
}

/// What the node has done, for its last log line and for tests.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct ScanSummary {
    /// Scans turned into Range pairs.
    pub scans: u64,
    /// Scans dropped (undecodable, or unusable geometry).
    pub dropped: u64,
    /// Sector readings not published (every ray invalid, or none in the
    /// sector).
    pub withheld: u64,
}

/// The scan_to_range node, ready to run.
pub struct ScanNode {
    params: ScanParams,
    ranges: [Pub<Range>; 2],
    incoming: mpsc::Receiver<Result<LaserScan, String>>,
    throttle: WarnThrottle,
    summary: ScanSummary,
    node: RosNode,
}

impl ScanNode {
    /// Creates the node on `ctx`; must be called inside a tokio runtime.
    pub fn new(
        ctx: &Context,
        namespace: &str,
        name: &str,
        remaps: Vec<RemapRule>,
        params: ScanParams,
    ) -> Result<Self, ScanNodeError> {
        let mut node = RosNode::new(ctx, namespace, name, remaps, NodeOptions::new())?;
        let (tx, incoming) = mpsc::channel(64);
        let sub = node.subscription::<LaserScan>(
            "scan",
            LaserScan::type_name(),
            snn_nav_wire::inputs::sensor_qos(&params.scan_qos),
        )?;
        spawn_reader(sub, tx, |r| r);
        // Best effort, as rangers' drivers publish (rclcpp's SensorDataQoS):
        // it matches best-effort and reliable readers alike.
        let ranges = [
            node.publisher("ultrasonic/left", Range::type_name(), qos::sensor_data())?,
            node.publisher("ultrasonic/right", Range::type_name(), qos::sensor_data())?,
        ];
        Ok(Self {
            params,
            ranges,
            incoming,
            throttle: WarnThrottle::new(Duration::from_secs(1)),
            summary: ScanSummary::default(),
            node,
        })
    }

    /// Serves the ROS 2 parameter services (see [`snn_nav_ros::params`])
    /// over `tree`; the node has no dynamic parameter, so every set is
    /// refused as read-only.
    pub fn serve_parameters(mut self, tree: Params) -> Result<Self, ScanNodeError> {
        let live = LiveParams::<ScanParams>::new(tree)?;
        snn_nav_ros::params::serve(&mut self.node, live, |_: &ScanParams| {})?;
        Ok(self)
    }

    fn range(&self, scan: &LaserScan, s: &Sector, reading: f32) -> Range {
        let max_range = if self.params.max_range > 0.0 {
            (self.params.max_range as f32).min(scan.range_max)
        } else {
            scan.range_max
        };
        Range {
            header: snn_nav_msgs::std_msgs::Header {
                stamp: scan.header.stamp,
                frame_id: s.frame_id.clone(),
            },
            radiation_type: match self.params.radiation_type {
                RadiationType::Ultrasound => Range::ULTRASOUND,
                RadiationType::Infrared => Range::INFRARED,
            },
            field_of_view: s.width as f32,
            min_range: scan.range_min,
            max_range,
            range: reading,
            variance: 0.0,
        }
    }

    fn convert(&mut self, scan: &LaserScan) -> Result<(), ScanNodeError> {
        if let Err(e) = sectors::check(scan) {
            self.summary.dropped += 1;
            warn_throttled!(self.throttle, "scan", "scan: dropped ({e})");
            return Ok(());
        }
        self.summary.scans += 1;
        let sides = [
            ("ultrasonic/left", &self.params.left),
            ("ultrasonic/right", &self.params.right),
        ];
        for (i, (topic, s)) in sides.into_iter().enumerate() {
            match sectors::reduce(scan, s.angle, s.width, self.params.max_range) {
                SectorReading::Range(r) => {
                    let msg = self.range(scan, s, r);
                    self.ranges[i].send(topic, msg)?;
                }
                // Nothing published: the brain sees a silent sensor (and
                // stops) rather than a clear path.
                SectorReading::Invalid => {
                    self.summary.withheld += 1;
                    warn_throttled!(
                        self.throttle,
                        topic,
                        "{topic}: every ray of its sector is invalid (NaN or below range_min): not published"
                    );
                }
                SectorReading::NoRays => {
                    self.summary.withheld += 1;
                    warn_throttled!(
                        self.throttle,
                        topic,
                        "{topic}: no ray of the scan ({:.3}..{:.3} rad) falls in its sector ({:.3} ± {:.3} rad): not published",
                        scan.angle_min,
                        scan.angle_max,
                        s.angle,
                        0.5 * s.width
                    );
                }
            }
        }
        Ok(())
    }

    /// Runs until `shutdown` resolves.
    pub async fn run(
        mut self,
        shutdown: impl std::future::Future<Output = ()>,
    ) -> Result<ScanSummary, ScanNodeError> {
        info!(
            left = self.params.left.angle,
            right = self.params.right.angle,
            "scan_to_range running"
        );
        tokio::pin!(shutdown);
        loop {
            tokio::select! {
                _ = &mut shutdown => return Ok(self.summary),
                m = self.incoming.recv() => match m {
                    None => return Ok(self.summary),
                    Some(Ok(scan)) => self.convert(&scan)?,
                    Some(Err(e)) => {
                        self.summary.dropped += 1;
                        warn_throttled!(self.throttle, "scan", "scan: undecodable ({e})");
                    }
                },
            }
        }
    }
}

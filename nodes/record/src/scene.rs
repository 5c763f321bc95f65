//! The view's topics, for Foxglove's 3D panel: the robot's pose as `/tf`
//! (`odom` → `base_link`, from each `odom` message), each episode's arena
//! (walls, obstacles, target) as a `MarkerArray` on `arena` (moving
//! obstacles again every 0.1 s, replayed from the scenario), and the path
//! driven as line-strip `Marker`s on `path`, one per simulated second;
//! for a plot, `success_rate` (`std_msgs/Float32`): the fraction of the
//! phase's last [`WINDOW`] ended episodes that reached the target, after
//! each one.

use snn_nav_msgs::builtin_interfaces::Duration;
use snn_nav_msgs::geometry_msgs::{Point, Pose, Quaternion, Transform, TransformStamped, Vector3};
use snn_nav_msgs::msg::EpisodeEvent;
use snn_nav_msgs::nav_msgs::Odometry;
use snn_nav_msgs::std_msgs::{ColorRGBA, Float32, Header};
use snn_nav_msgs::tf2_msgs::TFMessage;
use snn_nav_msgs::to_cdr;
use snn_nav_msgs::visualization_msgs::{Marker, MarkerArray};
use snn_nav_wire::time::{stamp_ns, time};
use snn_nav_world::{ObstacleMotion, Scenario, WorldConfig};

use crate::file::RecordError;
use crate::recorder::Out;

/// Odometry messages per path point (10 ms periods: one point per 0.1 s).
const PATH_EVERY: u32 = 10;
/// Path points per path marker (one marker per simulated second).
const POINTS_PER_SEGMENT: usize = 10;
/// Episodes of the success rate's trailing window (as the figure's).
pub const WINDOW: usize = 10;

/// Builds and writes the view's messages.
pub struct Scene {
    tf: u32,
    arena: u32,
    path: u32,
    success: u32,
    ended: Vec<bool>,
    phase: String,
    world: Option<WorldConfig>,
    odom_seen: u32,
    segment: Vec<Point>,
    segment_id: i32,
    frame: String,
    /// This episode's moving obstacles, replayed from its start (their
    /// motion does not depend on the robot): the motion, the scenario,
    /// the episode's start time and the physics steps replayed so far.
    moving: Option<Moving>,
}

/// Moving obstacles being replayed.
struct Moving {
    motion: ObstacleMotion,
    scenario: Scenario,
    start_ns: u64,
    dt_ns: u64,
    steps: u64,
}

/// Physics steps the replay catches up at most per `odom` message (a gap
/// in the odometry longer than this many steps is not replayed whole).
const MAX_CATCH_UP: u64 = 100_000;

fn encode<T: serde::Serialize>(topic: &str, m: &T) -> Result<Vec<u8>, RecordError> {
    to_cdr(m).map_err(|e| RecordError::Encode {
        topic: topic.into(),
        message: e.to_string(),
    })
}

fn colour(r: f32, g: f32, b: f32, a: f32) -> ColorRGBA {
    ColorRGBA { r, g, b, a }
}

impl Scene {
    /// Adds the channels `/tf`, `view[0]` (arena), `view[1]` (path) and
    /// `view[2]` (success rate).
    pub fn new(
        file: &mut Out,
        view: &[String; 3],
        world: Option<WorldConfig>,
    ) -> Result<Self, RecordError> {
        Ok(Self {
            tf: file.channel_of("/tf", "tf2_msgs", "TFMessage")?,
            arena: file.channel_of(&view[0], "visualization_msgs", "MarkerArray")?,
            path: file.channel_of(&view[1], "visualization_msgs", "Marker")?,
            success: file.channel_of(&view[2], "std_msgs", "Float32")?,
            ended: Vec::new(),
            phase: String::new(),
            world,
            odom_seen: 0,
            segment: Vec::new(),
            segment_id: 0,
            frame: "odom".into(),
            moving: None,
        })
    }

    /// `/tf` from one `odom` message; a path point every [`PATH_EVERY`].
    pub fn odom(&mut self, file: &mut Out, o: &Odometry) -> Result<(), RecordError> {
        let t = stamp_ns(&o.header);
        self.frame.clone_from(&o.header.frame_id);
        let p = o.pose.pose;
        let tf = TFMessage {
            transforms: vec![TransformStamped {
                header: o.header.clone(),
                child_frame_id: o.child_frame_id.clone(),
                transform: Transform {
                    translation: Vector3 {
                        x: p.position.x,
                        y: p.position.y,
                        z: p.position.z,
                    },
                    rotation: p.orientation,
                },
            }],
        };
        file.write(self.tf, t, &encode("/tf", &tf)?)?;
        if self.odom_seen.is_multiple_of(PATH_EVERY) {
            self.move_obstacles(file, &o.header, t)?;
            self.segment.push(p.position);
            if self.segment.len() > POINTS_PER_SEGMENT {
                let marker = Marker {
                    header: o.header.clone(),
                    ns: "path".into(),
                    id: self.segment_id,
                    type_: Marker::LINE_STRIP,
                    action: Marker::ADD,
                    pose: Pose::default(),
                    scale: Vector3 {
                        x: 0.01,
                        ..Default::default()
                    },
                    color: colour(0.1, 0.4, 1.0, 1.0),
                    points: self.segment.clone(),
                    ..Default::default()
                };
                file.write(self.path, t, &encode("path", &marker)?)?;
                self.segment_id += 1;
                // The next segment starts where this one ends.
                self.segment.drain(..self.segment.len() - 1);
            }
        }
        self.odom_seen = self.odom_seen.wrapping_add(1);
        Ok(())
    }

    /// At an episode's start: the arena's markers, and the old path
    /// cleared; at its end, the success rate.
    pub fn episode(&mut self, file: &mut Out, e: &EpisodeEvent) -> Result<(), RecordError> {
        let t = stamp_ns(&e.header);
        if e.phase != self.phase {
            self.phase.clone_from(&e.phase);
            self.ended.clear();
        }
        if e.event == EpisodeEvent::TRUNCATED {
            return Ok(());
        }
        if e.event != EpisodeEvent::STARTED {
            self.moving = None;
            self.ended.push(e.event == EpisodeEvent::REACHED);
            let last = &self.ended[self.ended.len().saturating_sub(WINDOW)..];
            let rate = Float32 {
                data: last.iter().filter(|r| **r).count() as f32 / last.len() as f32,
            };
            return file.write(self.success, t, &encode("success_rate", &rate)?);
        }
        let header = Header {
            stamp: time(t),
            frame_id: if e.header.frame_id.is_empty() {
                self.frame.clone()
            } else {
                e.header.frame_id.clone()
            },
        };
        let clear = Marker {
            header: header.clone(),
            action: Marker::DELETEALL,
            ..Default::default()
        };
        file.write(self.path, t, &encode("path", &clear)?)?;
        self.segment.clear();
        self.odom_seen = 0;
        let markers = self.arena_markers(&header, e);
        self.moving = self.replay(e, t);
        let mut all = vec![clear];
        all.extend(markers);
        file.write(
            self.arena,
            t,
            &encode("arena", &MarkerArray { markers: all })?,
        )
    }

    /// The episode's scenario, regenerated from its seed, if it is the one
    /// the event names (the same target).
    fn scenario(&self, e: &EpisodeEvent) -> Option<Scenario> {
        let s = Scenario::generate(self.world.as_ref()?, e.scenario_seed).ok()?;
        let same = (s.target.position[0] - e.target_x).abs() < 1e-6
            && (s.target.position[1] - e.target_y).abs() < 1e-6;
        same.then_some(s)
    }

    /// The replay of the episode's obstacles, if any of them moves.
    fn replay(&self, e: &EpisodeEvent, start_ns: u64) -> Option<Moving> {
        let w = self.world.as_ref()?;
        let scenario = self.scenario(e)?;
        let motion = ObstacleMotion::new(w, &scenario).ok()?;
        motion.is_moving().then(|| Moving {
            motion,
            scenario,
            start_ns,
            dt_ns: ((w.physics.dt * 1e9).round() as u64).max(1),
            steps: 0,
        })
    }

    /// The moving obstacles where they are at `t`, as `arena` markers that
    /// replace the episode's obstacle markers.
    fn move_obstacles(&mut self, file: &mut Out, h: &Header, t: u64) -> Result<(), RecordError> {
        let Some(m) = &mut self.moving else {
            return Ok(());
        };
        let due = t.saturating_sub(m.start_ns) / m.dt_ns;
        let from = m.steps.max(due.saturating_sub(MAX_CATCH_UP));
        for _ in from..due {
            m.motion.step();
        }
        m.steps = m.steps.max(due);
        let header = Header {
            stamp: h.stamp,
            frame_id: self.frame.clone(),
        };
        let markers = m
            .motion
            .poses()
            .zip(&m.scenario.obstacles)
            .enumerate()
            .map(|(i, (p, o))| obstacle_marker(&header, i, [p.x, p.y], p.theta, o))
            .collect();
        file.write(self.arena, t, &encode("arena", &MarkerArray { markers })?)
    }

    /// Walls, obstacles (when the scenario regenerates from its seed to
    /// the event's target) and the target.
    fn arena_markers(&self, header: &Header, e: &EpisodeEvent) -> Vec<Marker> {
        let base = |id: i32, ns: &str, type_: i32| Marker {
            header: header.clone(),
            ns: ns.into(),
            id,
            type_,
            action: Marker::ADD,
            lifetime: Duration::default(),
            ..Default::default()
        };
        let mut out = Vec::new();
        let mut target_radius = 0.05;
        if let Some(w) = &self.world {
            let (hx, hy) = (0.5 * w.arena.size_x, 0.5 * w.arena.size_y);
            let corner = |x: f64, y: f64| Point { x, y, z: 0.0 };
            out.push(Marker {
                scale: Vector3 {
                    x: 0.02,
                    ..Default::default()
                },
                color: colour(0.3, 0.3, 0.3, 1.0),
                points: vec![
                    corner(-hx, -hy),
                    corner(hx, -hy),
                    corner(hx, hy),
                    corner(-hx, hy),
                    corner(-hx, -hy),
                ],
                ..base(0, "walls", Marker::LINE_STRIP)
            });
            target_radius = w.target.radius;
            if let Some(s) = self.scenario(e) {
                for (i, o) in s.obstacles.iter().enumerate() {
                    out.push(obstacle_marker(header, i, o.center, o.yaw, o));
                }
            }
        }
        out.push(Marker {
            pose: Pose {
                position: Point {
                    x: e.target_x,
                    y: e.target_y,
                    z: 0.005,
                },
                orientation: Quaternion::IDENTITY,
            },
            scale: Vector3 {
                x: 2.0 * target_radius,
                y: 2.0 * target_radius,
                z: 0.01,
            },
            color: colour(0.0, 0.8, 0.2, 0.8),
            ..base(0, "target", Marker::CYLINDER)
        });
        out
    }
}

/// Obstacle `i` as a cube marker at `center`, `yaw` (ns `obstacles`).
fn obstacle_marker(
    header: &Header,
    i: usize,
    center: [f64; 2],
    yaw: f64,
    o: &snn_nav_world::Obstacle,
) -> Marker {
    Marker {
        header: header.clone(),
        ns: "obstacles".into(),
        id: i as i32,
        type_: Marker::CUBE,
        action: Marker::ADD,
        lifetime: Duration::default(),
        pose: Pose {
            position: Point {
                x: center[0],
                y: center[1],
                z: 0.05,
            },
            orientation: Quaternion::from_yaw(yaw),
        },
        scale: Vector3 {
            x: 2.0 * o.half_extents[0],
            y: 2.0 * o.half_extents[1],
            z: 0.1,
        },
        color: colour(o.colour.r, o.colour.g, o.colour.b, 1.0),
        ..Default::default()
    }
}

//! Reward and punishment rules, judged once per control period.
//!
//! The paper's rule (Algorithm 1, section 3.2 step 4): when the target error
//! falls below a threshold the robot is rewarded (+1); when the obstacle
//! distance falls below a threshold (a collision) it is punished (−1). The
//! paper also names distance and angle to the target and distance to the
//! nearest obstacle as criteria, so two optional shaping terms exist, both
//! off when their gain is 0:
//!
//! - **clearance shaping**: while the robot's clearance to the nearest
//!   obstacle or wall is below `near_obstacle.distance`, every metre it gets
//!   closer costs `near_obstacle.gain` and every metre it gets away earns
//!   as much, so the motor pattern that steered toward the obstacle is
//!   punished and the one that steered away rewarded;
//! - **heading reward**: every radian by which the target's bearing gets
//!   closer to straight ahead earns `heading_gain` (and turning away costs
//!   as much), while the target is seen and within `heading_range`.
//!
//! Two front ends judge the same rule: [`GroundTruthJudge`] from the world's
//! ground truth (the simulator), and [`SensorJudge`] from the robot's own
//! sensors (the reward node on a real robot), where the target error is read
//! from the colour sensors and the obstacle distance from the ultrasonic
//! ones.

use serde::{Deserialize, Serialize};
use snn_nav_world::{GroundTruth, Outcome, Rgba, SensorReadings};

/// What the robot's own sensors report in one period (index 0 left, 1
/// right), as their ROS messages carry it: ultrasonic ranges (m, REP-117)
/// and colour readings (RGBA in [0, 1], intensity in [0, 1]).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SensorView {
    /// Ultrasonic ranges.
    pub range: [f32; 2],
    /// Colours `[r, g, b, a]`.
    pub colour: [[f32; 4]; 2],
    /// Colour intensities.
    pub intensity: [f32; 2],
}

impl From<&SensorReadings> for SensorView {
    fn from(s: &SensorReadings) -> Self {
        Self {
            range: s.ultrasonic.map(|u| u.range),
            colour: s
                .colour
                .map(|c| [c.colour.r, c.colour.g, c.colour.b, c.colour.a]),
            intensity: s.colour.map(|c| c.intensity),
        }
    }
}

/// Why a reward was given (mirrors `snn_nav_msgs/Reward` causes).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Cause {
    /// Nothing happened.
    None,
    /// The target error fell below its threshold.
    TargetReached,
    /// The robot touched an obstacle or a wall.
    Collision,
    /// The robot got closer to an obstacle while already near it.
    ObstacleNear,
    /// A shaping term (heading toward the target).
    Shaping,
}

/// One period's verdict.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reward {
    /// Positive: reward; negative: punishment; 0: nothing.
    pub value: f64,
    /// The main cause: the reaching or collision event if any, else the
    /// largest shaping term.
    pub cause: Cause,
}

impl Reward {
    /// No reward.
    pub const NONE: Reward = Reward {
        value: 0.0,
        cause: Cause::None,
    };
}

/// Why a reward config is invalid.
#[derive(Debug, thiserror::Error, PartialEq)]
#[error("reward.{field}: {message}")]
pub struct RewardConfigError {
    /// The offending field.
    pub field: &'static str,
    /// What is wrong.
    pub message: String,
}

/// The approach-punishment term.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NearObstacle {
    /// Clearance (m) below which approaching is punished.
    pub distance: f64,
    /// Punishment per metre approached (≥ 0; 0 turns the term off).
    pub gain: f64,
}

/// The rule's parameters (ground-truth front end).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RewardConfig {
    /// Reward when the target is reached (paper: +1).
    pub target_reached: f64,
    /// Punishment on collision (paper: −1).
    pub collision: f64,
    /// Clearance shaping near obstacles.
    pub near_obstacle: NearObstacle,
    /// Reward per radian of bearing error removed (0 = off).
    pub heading_gain: f64,
    /// The heading term applies while the target is closer than this (m).
    pub heading_range: f64,
}

fn check(field: &'static str, ok: bool, value: f64, what: &str) -> Result<(), RewardConfigError> {
    if ok && value.is_finite() {
        Ok(())
    } else {
        Err(RewardConfigError {
            field,
            message: format!("must be {what}, got {value}"),
        })
    }
}

impl RewardConfig {
    /// Checks every field.
    pub fn validate(&self) -> Result<(), RewardConfigError> {
        check(
            "target_reached",
            self.target_reached >= 0.0,
            self.target_reached,
            "finite and >= 0",
        )?;
        check(
            "collision",
            self.collision <= 0.0,
            self.collision,
            "finite and <= 0",
        )?;
        let n = &self.near_obstacle;
        check(
            "near_obstacle.distance",
            n.distance >= 0.0,
            n.distance,
            "finite and >= 0",
        )?;
        check(
            "near_obstacle.gain",
            n.gain >= 0.0,
            n.gain,
            "finite and >= 0",
        )?;
        check(
            "heading_gain",
            self.heading_gain >= 0.0,
            self.heading_gain,
            "finite and >= 0",
        )?;
        check(
            "heading_range",
            self.heading_range >= 0.0,
            self.heading_range,
            "finite and >= 0",
        )?;
        Ok(())
    }
}

/// Adds `value` for `cause` to the verdict. The cause named is the
/// reaching or collision event when there is one, else the largest
/// shaping term.
fn add(r: &mut Reward, value: f64, cause: Cause, largest: &mut f64) {
    if value != 0.0 {
        r.value += value;
        let event = |c| matches!(c, Cause::TargetReached | Cause::Collision);
        if event(cause) || (!event(r.cause) && value.abs() > *largest) {
            *largest = value.abs();
            r.cause = cause;
        }
    }
}

/// Judges from the world's ground truth (the simulator's view).
#[derive(Debug, Clone)]
pub struct GroundTruthJudge {
    cfg: RewardConfig,
    prev: Option<GroundTruth>,
}

impl GroundTruthJudge {
    /// A judge with a validated config.
    pub fn new(cfg: RewardConfig) -> Result<Self, RewardConfigError> {
        cfg.validate()?;
        Ok(Self { cfg, prev: None })
    }

    /// Forgets the previous period (call at each new episode).
    pub fn reset(&mut self) {
        self.prev = None;
    }

    /// The verdict for a period ending in `gt`, with the episode's outcome
    /// if it ended during the period, and whether the target is seen by a
    /// colour sensor (the heading term needs it: what is not seen cannot
    /// steer the robot).
    pub fn judge(
        &mut self,
        gt: &GroundTruth,
        outcome: Option<Outcome>,
        target_seen: bool,
    ) -> Reward {
        let mut r = Reward::NONE;
        let mut largest = 0.0;
        match outcome {
            Some(Outcome::Reached) => add(
                &mut r,
                self.cfg.target_reached,
                Cause::TargetReached,
                &mut largest,
            ),
            Some(Outcome::Collided) => {
                add(&mut r, self.cfg.collision, Cause::Collision, &mut largest)
            }
            Some(Outcome::TimedOut) | None => {}
        }
        if let (Some(prev), None) = (&self.prev, outcome) {
            let n = &self.cfg.near_obstacle;
            if gt.obstacle_clearance < n.distance || prev.obstacle_clearance < n.distance {
                let away = gt.obstacle_clearance - prev.obstacle_clearance;
                add(&mut r, n.gain * away, Cause::ObstacleNear, &mut largest);
            }
            let heading = self.cfg.heading_gain > 0.0 && target_seen;
            if heading && gt.target_distance < self.cfg.heading_range {
                let turned = prev.target_bearing.abs() - gt.target_bearing.abs();
                add(
                    &mut r,
                    self.cfg.heading_gain * turned,
                    Cause::Shaping,
                    &mut largest,
                );
            }
        }
        self.prev = Some(*gt);
        r
    }
}

/// The rule's parameters when judged from the robot's own sensors.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SensorRewardConfig {
    /// The target's colour, as the colour sensors report it.
    pub target_colour: Rgba,
    /// Largest per-channel difference still taken as the target's colour.
    pub colour_tolerance: f32,
    /// Both colour sensors at or above this intensity: the target error is
    /// below threshold (reached). Rewarded once, until the target is lost.
    pub reached_intensity: f32,
    /// Reward when reached.
    pub target_reached: f64,
    /// Either ultrasonic range (m) below this: a collision.
    pub collision_range: f64,
    /// Punishment on collision (once, until the range clears).
    pub collision: f64,
    /// Clearance shaping, on the smaller ultrasonic range.
    pub near_obstacle: NearObstacle,
    /// Reward per unit of summed target intensity gained (0 = off).
    pub intensity_gain: f64,
}

impl SensorRewardConfig {
    /// Checks every field.
    pub fn validate(&self) -> Result<(), RewardConfigError> {
        let f = |x: f32| f64::from(x);
        check(
            "colour_tolerance",
            self.colour_tolerance >= 0.0,
            f(self.colour_tolerance),
            "finite and >= 0",
        )?;
        check(
            "reached_intensity",
            self.reached_intensity > 0.0 && self.reached_intensity <= 1.0,
            f(self.reached_intensity),
            "in (0, 1]",
        )?;
        check(
            "target_reached",
            self.target_reached >= 0.0,
            self.target_reached,
            "finite and >= 0",
        )?;
        check(
            "collision_range",
            self.collision_range >= 0.0,
            self.collision_range,
            "finite and >= 0",
        )?;
        check(
            "collision",
            self.collision <= 0.0,
            self.collision,
            "finite and <= 0",
        )?;
        let n = &self.near_obstacle;
        check(
            "near_obstacle.distance",
            n.distance >= 0.0,
            n.distance,
            "finite and >= 0",
        )?;
        check(
            "near_obstacle.gain",
            n.gain >= 0.0,
            n.gain,
            "finite and >= 0",
        )?;
        check(
            "intensity_gain",
            self.intensity_gain >= 0.0,
            self.intensity_gain,
            "finite and >= 0",
        )?;
        Ok(())
    }
}

/// How the rule's reaching threshold fares on this robot's readings: a
/// robot whose colour sensors never read `reached_intensity` on both sides
/// is never rewarded for reaching, and only these numbers show it.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ReachStats {
    /// Readings judged.
    pub judged: u64,
    /// Readings in which at least one side saw the target.
    pub seen: u64,
    /// Rewards for reaching given.
    pub reached: u64,
    /// The highest smaller-side target intensity read: the reward needs
    /// both sides at or above `reached_intensity`.
    pub best_both: f32,
}

impl ReachStats {
    /// A warning for the user when `judged_seconds` of readings gave no
    /// reward for reaching although the target was in view, naming the
    /// threshold and what the sensors read instead; `None` otherwise.
    pub fn unreached_warning(&self, threshold: f32, judged_seconds: f64) -> Option<String> {
        (self.reached == 0 && self.seen > 0).then(|| {
            format!(
                "no reward for reaching in {judged_seconds:.0} s: the target was in view in {} of {} readings, \
                 but both colour sensors read at most {:.3} together, below rule.reached_intensity {threshold}; \
                 if this robot's sensors cannot read that near the target, lower rule.reached_intensity \
                 (or select its robot profile)",
                self.seen, self.judged, self.best_both
            )
        })
    }
}

/// Judges from the robot's own sensors (the reward node's view).
#[derive(Debug, Clone)]
pub struct SensorJudge {
    cfg: SensorRewardConfig,
    prev_range: Option<f64>,
    prev_intensity: Option<f64>,
    reached_latched: bool,
    collision_latched: bool,
    stats: ReachStats,
}

impl SensorJudge {
    /// A judge with a validated config.
    pub fn new(cfg: SensorRewardConfig) -> Result<Self, RewardConfigError> {
        cfg.validate()?;
        Ok(Self {
            cfg,
            prev_range: None,
            prev_intensity: None,
            reached_latched: false,
            collision_latched: false,
            stats: ReachStats::default(),
        })
    }

    /// What the reaching threshold has met so far (kept across
    /// [`SensorJudge::reset`]).
    pub fn reach_stats(&self) -> ReachStats {
        self.stats
    }

    /// Forgets the previous readings (no shaping on the next ones) and the
    /// latched events: for a robot put somewhere else.
    pub fn reset(&mut self) {
        self.prev_range = None;
        self.prev_intensity = None;
        self.reached_latched = false;
        self.collision_latched = false;
    }

    fn target_intensity(&self, s: &SensorView, side: usize) -> f64 {
        let t = &self.cfg.target_colour;
        let tol = self.cfg.colour_tolerance;
        let [r, g, b, a] = s.colour[side];
        let i = s.intensity[side];
        let close =
            (r - t.r).abs() <= tol && (g - t.g).abs() <= tol && (b - t.b).abs() <= tol && a > 0.0;
        if close && i.is_finite() {
            f64::from(i.clamp(0.0, 1.0))
        } else {
            0.0
        }
    }

    /// The verdict for one set of readings. Non-finite or negative ranges
    /// count as "nothing in range" for +inf and as contact for -inf (REP-117),
    /// NaN as no information.
    pub fn judge(&mut self, s: &SensorView) -> Reward {
        let mut r = Reward::NONE;
        let mut largest = 0.0;
        let seen = [self.target_intensity(s, 0), self.target_intensity(s, 1)];
        let intensity = seen[0] + seen[1];
        let both = seen
            .iter()
            .all(|&i| i >= f64::from(self.cfg.reached_intensity));
        let st = &mut self.stats;
        st.judged += 1;
        st.seen += u64::from(seen.iter().any(|&i| i > 0.0));
        st.best_both = st.best_both.max(seen[0].min(seen[1]) as f32);
        if both && !self.reached_latched {
            st.reached += 1;
            add(
                &mut r,
                self.cfg.target_reached,
                Cause::TargetReached,
                &mut largest,
            );
        }
        self.reached_latched = both;

        let range = s
            .range
            .iter()
            .filter_map(|&u| match u {
                x if x.is_nan() => None,
                x if x == f32::NEG_INFINITY => Some(0.0),
                x => Some(f64::from(x)),
            })
            .fold(f64::INFINITY, f64::min);
        let colliding = range < self.cfg.collision_range;
        if colliding && !self.collision_latched {
            add(&mut r, self.cfg.collision, Cause::Collision, &mut largest);
        }
        self.collision_latched = colliding;

        if let Some(prev) = self.prev_range {
            let n = &self.cfg.near_obstacle;
            if range < n.distance && prev.is_finite() {
                add(
                    &mut r,
                    -n.gain * (prev - range).max(0.0),
                    Cause::ObstacleNear,
                    &mut largest,
                );
            }
        }
        if let Some(prev) = self.prev_intensity {
            add(
                &mut r,
                self.cfg.intensity_gain * (intensity - prev),
                Cause::Shaping,
                &mut largest,
            );
        }
        self.prev_range = Some(range);
        self.prev_intensity = Some(intensity);
        r
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use snn_nav_world::Pose2;

    fn cfg() -> RewardConfig {
        RewardConfig {
            target_reached: 1.0,
            collision: -1.0,
            near_obstacle: NearObstacle {
                distance: 0.3,
                gain: 10.0,
            },
            heading_gain: 2.0,
            heading_range: 3.0,
        }
    }

    fn gt(dist: f64, bearing: f64, clearance: f64) -> GroundTruth {
        GroundTruth {
            pose: Pose2 {
                x: 0.0,
                y: 0.0,
                theta: 0.0,
            },
            target_distance: dist,
            target_bearing: bearing,
            obstacle_clearance: clearance,
        }
    }

    #[test]
    fn paper_rule_and_shaping_from_ground_truth() {
        let mut j = GroundTruthJudge::new(cfg()).unwrap();
        assert_eq!(j.judge(&gt(2.0, 0.5, 1.0), None, true), Reward::NONE);
        // Turning toward the target: +2 per rad.
        let r = j.judge(&gt(2.0, 0.4, 1.0), None, true);
        assert!(
            (r.value - 0.2).abs() < 1e-12 && r.cause == Cause::Shaping,
            "{r:?}"
        );
        // Not seen: no heading term.
        assert_eq!(j.judge(&gt(2.0, 0.3, 1.0), None, false), Reward::NONE);
        // Inside 0.3 m and 0.05 m closer: -0.5 (heading unchanged).
        j.judge(&gt(2.0, 0.3, 0.25), None, true);
        let r = j.judge(&gt(2.0, 0.3, 0.20), None, true);
        assert!(
            (r.value + 0.5).abs() < 1e-9 && r.cause == Cause::ObstacleNear,
            "{r:?}"
        );
        // Moving away earns as much.
        let r = j.judge(&gt(2.0, 0.3, 0.22), None, true);
        assert!((r.value - 0.2).abs() < 1e-9, "{r:?}");
        assert_eq!(
            j.judge(&gt(0.1, 0.0, 0.5), Some(Outcome::Reached), true),
            Reward {
                value: 1.0,
                cause: Cause::TargetReached
            }
        );
        assert_eq!(
            j.judge(&gt(1.0, 0.0, 0.0), Some(Outcome::Collided), true)
                .cause,
            Cause::Collision
        );
    }

    #[test]
    fn invalid_configs_name_the_field() {
        let mut c = cfg();
        c.collision = 1.0;
        assert_eq!(GroundTruthJudge::new(c).unwrap_err().field, "collision");
        let mut c = cfg();
        c.near_obstacle.gain = f64::NAN;
        assert!(
            GroundTruthJudge::new(c)
                .unwrap_err()
                .to_string()
                .contains("near_obstacle.gain")
        );
    }

    fn scfg() -> SensorRewardConfig {
        SensorRewardConfig {
            target_colour: Rgba::new(0.9, 0.1, 0.1, 1.0),
            colour_tolerance: 0.2,
            reached_intensity: 0.8,
            target_reached: 1.0,
            collision_range: 0.05,
            collision: -1.0,
            near_obstacle: NearObstacle {
                distance: 0.3,
                gain: 10.0,
            },
            intensity_gain: 0.0,
        }
    }

    fn view(range: f32, intensity: f32) -> SensorView {
        SensorView {
            range: [range, f32::INFINITY],
            colour: [[0.9, 0.1, 0.1, 1.0]; 2],
            intensity: [intensity; 2],
        }
    }

    #[test]
    fn sensor_rule_fires_once_per_event() {
        let mut j = SensorJudge::new(scfg()).unwrap();
        assert_eq!(j.judge(&view(f32::INFINITY, 0.5)).value, 0.0);
        let r = j.judge(&view(f32::INFINITY, 0.85));
        assert_eq!(r.cause, Cause::TargetReached);
        assert_eq!(j.judge(&view(f32::INFINITY, 0.9)).value, 0.0, "latched");
        // Approach inside 0.3 m, then contact.
        j.judge(&view(0.25, 0.0));
        let r = j.judge(&view(0.2, 0.0));
        assert!((r.value + 0.5).abs() < 1e-6, "{r:?}");
        let r = j.judge(&view(0.04, 0.0));
        assert_eq!(r.cause, Cause::Collision);
        assert!(r.value <= -1.0);
        // NaN ranges carry no information; -inf is contact (REP-117).
        let r = j.judge(&view(f32::NAN, 0.0));
        assert!(r.value <= 0.0);
        let mut j = SensorJudge::new(scfg()).unwrap();
        assert_eq!(
            j.judge(&view(f32::NEG_INFINITY, 0.0)).cause,
            Cause::Collision
        );
    }

    #[test]
    fn a_threshold_never_met_is_reported() {
        let mut j = SensorJudge::new(scfg()).unwrap();
        // In view, one side strong, never both at 0.8.
        for k in 0..10 {
            let mut v = view(f32::INFINITY, 0.0);
            v.intensity = [0.9, 0.1 + 0.05 * k as f32];
            j.judge(&v);
        }
        j.judge(&view(f32::INFINITY, 0.0));
        let st = j.reach_stats();
        assert_eq!((st.judged, st.seen, st.reached), (11, 10, 0));
        assert!((st.best_both - 0.55).abs() < 1e-6, "{st:?}");
        let w = st.unreached_warning(0.8, 60.0).expect("a warning");
        assert!(
            w.contains("0.550") && w.contains("reached_intensity 0.8"),
            "{w}"
        );
        // Met once: nothing to say; never seen: nothing to say either.
        j.judge(&view(f32::INFINITY, 0.85));
        assert_eq!(j.reach_stats().reached, 1);
        assert!(j.reach_stats().unreached_warning(0.8, 60.0).is_none());
        let fresh = SensorJudge::new(scfg()).unwrap();
        assert!(fresh.reach_stats().unreached_warning(0.8, 60.0).is_none());
    }

    #[test]
    fn other_colours_are_not_the_target() {
        let mut j = SensorJudge::new(scfg()).unwrap();
        let mut v = view(f32::INFINITY, 1.0);
        v.colour = [[0.1, 0.3, 0.9, 1.0]; 2];
        assert_eq!(j.judge(&v), Reward::NONE);
    }
}

//! Lost sensor messages: hold the last reading for a few periods.
//!
//! Over a lossy link (DDS best-effort sensor QoS, a flaky serial bus) some
//! periods miss one of the four sensor readings. A controller that stopped
//! the robot for every gap would crawl; one that used stale data for ever
//! would drive blind. [`SensorHold`] takes the middle road a ROS 2 driver
//! usually takes: a missing reading is replaced by the last one received on
//! that channel while it is at most `hold_periods` periods old; past that the
//! frame is incomplete and the caller stops the robot and learns nothing
//! from it (see the brain node's silent-sensor handling).

use serde::{Deserialize, Serialize};

use crate::{ColourSample, SensorInput};

/// The last reading of one channel and its age in periods.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Held<T> {
    value: T,
    age: u32,
}

/// What [`SensorHold::fill`] made of one period's readings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Filled {
    /// Every reading arrived.
    Fresh(SensorInput),
    /// Some were missing and were replaced by held ones; `held` lists the
    /// channels (ultrasonic left, right, colour left, right).
    Held {
        /// The readings, held ones included.
        input: SensorInput,
        /// Which channels were held.
        held: [bool; 4],
    },
    /// A channel has been missing for more than `hold_periods` periods (or
    /// never arrived): no usable frame. `missing` lists the channels.
    Missing {
        /// Which channels have nothing usable.
        missing: [bool; 4],
    },
}

impl Filled {
    /// The readings, when there are usable ones.
    pub fn input(&self) -> Option<SensorInput> {
        match self {
            Filled::Fresh(i) | Filled::Held { input: i, .. } => Some(*i),
            Filled::Missing { .. } => None,
        }
    }
}

/// Per-channel hold of the last reading (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct SensorHold {
    hold_periods: u32,
    range: [Option<Held<f32>>; 2],
    colour: [Option<Held<ColourSample>>; 2],
}

fn take<T: Copy>(slot: &mut Option<Held<T>>, new: Option<T>, max: u32) -> (Option<T>, bool) {
    match new {
        Some(v) => {
            *slot = Some(Held { value: v, age: 0 });
            (Some(v), false)
        }
        None => match slot {
            Some(h) if h.age < max => {
                h.age += 1;
                (Some(h.value), true)
            }
            _ => (None, false),
        },
    }
}

/// A [`SensorHold`]'s state, for checkpoints: ranges as f32 bits (they may
/// be ±inf, which JSON cannot carry), each held value with its age.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HoldState {
    /// The hold's length in periods.
    pub hold_periods: u32,
    /// Ultrasonic left and right: `(f32 bits, age)`.
    pub range: [Option<(u32, u32)>; 2],
    /// Colour left and right: `(reading, age)`.
    pub colour: [Option<(ColourSample, u32)>; 2],
}

impl SensorHold {
    /// The state, to resume from with [`SensorHold::from_state`].
    pub fn state(&self) -> HoldState {
        HoldState {
            hold_periods: self.hold_periods,
            range: self.range.map(|h| h.map(|h| (h.value.to_bits(), h.age))),
            colour: self.colour.map(|h| h.map(|h| (h.value, h.age))),
        }
    }

    /// A hold that goes on from `s`.
    pub fn from_state(s: &HoldState) -> Self {
        Self {
            hold_periods: s.hold_periods,
            range: s.range.map(|h| {
                h.map(|(bits, age)| Held {
                    value: f32::from_bits(bits),
                    age,
                })
            }),
            colour: s.colour.map(|h| h.map(|(value, age)| Held { value, age })),
        }
    }

    /// A hold of at most `hold_periods` periods (0: never hold).
    pub fn new(hold_periods: u32) -> Self {
        Self {
            hold_periods,
            range: [None; 2],
            colour: [None; 2],
        }
    }

    /// One period's readings, `None` where the message was lost.
    pub fn fill(&mut self, range: [Option<f32>; 2], colour: [Option<ColourSample>; 2]) -> Filled {
        let max = self.hold_periods;
        let mut held = [false; 4];
        let mut missing = [false; 4];
        let mut out_r = [0.0f32; 2];
        let mut out_c = [ColourSample::default(); 2];
        for s in 0..2 {
            match take(&mut self.range[s], range[s], max) {
                (Some(v), h) => {
                    out_r[s] = v;
                    held[s] = h;
                }
                (None, _) => missing[s] = true,
            }
            match take(&mut self.colour[s], colour[s], max) {
                (Some(v), h) => {
                    out_c[s] = v;
                    held[2 + s] = h;
                }
                (None, _) => missing[2 + s] = true,
            }
        }
        if missing.iter().any(|&m| m) {
            Filled::Missing { missing }
        } else {
            let input = SensorInput {
                range: out_r,
                colour: out_c,
            };
            if held.iter().any(|&h| h) {
                Filled::Held { input, held }
            } else {
                Filled::Fresh(input)
            }
        }
    }

    /// Forgets every held reading (a new episode, a restarted robot).
    pub fn clear(&mut self) {
        self.range = [None; 2];
        self.colour = [None; 2];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn c(i: f32) -> ColourSample {
        ColourSample {
            intensity: i,
            ..ColourSample::default()
        }
    }

    #[test]
    fn complete_frames_pass_unchanged() {
        let mut h = SensorHold::new(3);
        let f = h.fill([Some(1.0), Some(2.0)], [Some(c(0.1)), Some(c(0.2))]);
        assert_eq!(
            f,
            Filled::Fresh(SensorInput {
                range: [1.0, 2.0],
                colour: [c(0.1), c(0.2)]
            })
        );
    }

    #[test]
    fn a_lost_reading_is_held_for_at_most_hold_periods() {
        let mut h = SensorHold::new(2);
        h.fill([Some(1.0), Some(2.0)], [Some(c(0.1)), Some(c(0.2))]);
        for _ in 0..2 {
            let f = h.fill([None, Some(2.5)], [Some(c(0.1)), Some(c(0.2))]);
            assert_eq!(
                f,
                Filled::Held {
                    input: SensorInput {
                        range: [1.0, 2.5],
                        colour: [c(0.1), c(0.2)]
                    },
                    held: [true, false, false, false]
                }
            );
        }
        let f = h.fill([None, Some(2.5)], [Some(c(0.1)), Some(c(0.2))]);
        assert_eq!(
            f,
            Filled::Missing {
                missing: [true, false, false, false]
            }
        );
        // A fresh reading resets the age.
        let f = h.fill([Some(0.7), Some(2.5)], [Some(c(0.1)), None]);
        assert_eq!(f.input().unwrap().range, [0.7, 2.5]);
        assert_eq!(f.input().unwrap().colour[1], c(0.2));
    }

    #[test]
    fn nothing_is_held_before_the_first_reading_or_after_clear() {
        let mut h = SensorHold::new(5);
        let f = h.fill([Some(1.0), Some(2.0)], [None, Some(c(0.2))]);
        assert_eq!(
            f,
            Filled::Missing {
                missing: [false, false, true, false]
            }
        );
        h.fill([Some(1.0), Some(2.0)], [Some(c(0.1)), Some(c(0.2))]);
        h.clear();
        assert!(
            h.fill([None, Some(2.0)], [Some(c(0.1)), Some(c(0.2))])
                .input()
                .is_none()
        );
    }

    #[test]
    fn state_round_trips_infinite_ranges() {
        let mut h = SensorHold::new(4);
        h.fill(
            [Some(f32::INFINITY), Some(2.0)],
            [Some(c(0.1)), Some(c(0.2))],
        );
        h.fill([None, Some(2.0)], [Some(c(0.1)), None]);
        let json = serde_json::to_string(&h.state()).unwrap();
        let back = SensorHold::from_state(&serde_json::from_str(&json).unwrap());
        assert_eq!(back, h);
    }

    #[test]
    fn zero_hold_never_holds() {
        let mut h = SensorHold::new(0);
        h.fill([Some(1.0), Some(2.0)], [Some(c(0.1)), Some(c(0.2))]);
        assert!(
            h.fill([None, Some(2.0)], [Some(c(0.1)), Some(c(0.2))])
                .input()
                .is_none()
        );
    }
}

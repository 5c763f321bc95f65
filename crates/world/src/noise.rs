//! The sensor noise model: what turns an exact echo or salience into a
//! reading.
//!
//! **Ultrasonic** (per reading, after the exact nearest echo `d`):
//!
//! 1. a standard normal `n` is drawn if `ultrasonic.noise_std` or
//!    `ultrasonic.noise_fraction` is non-zero;
//! 2. a uniform `u` in [0, 1) is drawn if `ultrasonic.miss_probability` is
//!    non-zero; `u < miss_probability` is a missed echo: the reading is
//!    `+inf` (REP-117: nothing in range), whatever the distance;
//! 3. otherwise the range is `d + (noise_std + noise_fraction · d) · n`
//!    (HC-SR04-like: a constant part, and a part proportional to the range
//!    from an uncompensated speed of sound); nearer than
//!    `ultrasonic.min_range` reads `-inf`, at or beyond `max_range` `+inf`,
//!    and no echo within range reads `+inf`.
//!
//! **Colour** (per reading, after the exact most salient object):
//!
//! 1. a standard normal `n` is drawn if `colour.intensity_noise_std` is
//!    non-zero;
//! 2. a uniform `u` is drawn if `colour.miss_probability` is non-zero;
//!    `u < miss_probability` loses the detection: the reading is
//!    [`ColourReading::NONE`], as when nothing is in view;
//! 3. otherwise the intensity is the salience plus `intensity_noise_std ·
//!    n`, clipped to [0, 1].
//!
//! The draws happen whatever the sensor sees, so the random stream does not
//! depend on the scene; a term that is off draws nothing, so the stream of
//! a configuration without it is the one it had before the term existed.

use rand::Rng;
use rand_distr::StandardNormal;
use rand_xoshiro::Xoshiro256PlusPlus;

use crate::config::WorldConfig;
use crate::geometry::Rgba;
use crate::sensors::ColourReading;

/// The noise parameters of the four sensors.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Noise {
    range_std: f64,
    range_fraction: f64,
    range_miss: f64,
    range_min: f64,
    range_max: f64,
    colour_std: f64,
    colour_miss: f64,
}

impl Noise {
    /// The model of a validated config.
    pub fn of(cfg: &WorldConfig) -> Self {
        let u = &cfg.ultrasonic;
        Noise {
            range_std: u.noise_std,
            range_fraction: u.noise_fraction,
            range_miss: u.miss_probability,
            range_min: u.min_range,
            range_max: u.max_range,
            colour_std: cfg.colour.intensity_noise_std,
            colour_miss: cfg.colour.miss_probability,
        }
    }

    /// A range reading (m, or ±inf) from the exact nearest echo, if any.
    pub fn range(&self, rng: &mut Xoshiro256PlusPlus, echo: Option<f64>) -> f64 {
        let n = if self.range_std > 0.0 || self.range_fraction > 0.0 {
            rng.sample::<f64, _>(StandardNormal)
        } else {
            0.0
        };
        if missed(rng, self.range_miss) {
            return f64::INFINITY;
        }
        let Some(d) = echo else {
            return f64::INFINITY;
        };
        let std = if self.range_fraction > 0.0 {
            self.range_std + self.range_fraction * d
        } else {
            self.range_std
        };
        let d = d + std * n;
        if d < self.range_min {
            f64::NEG_INFINITY
        } else if d >= self.range_max {
            f64::INFINITY
        } else {
            d
        }
    }

    /// A colour reading from the exact most salient object, if any.
    pub fn colour(&self, rng: &mut Xoshiro256PlusPlus, seen: Option<(Rgba, f64)>) -> ColourReading {
        let noise = if self.colour_std > 0.0 {
            let n: f64 = rng.sample(StandardNormal);
            self.colour_std * n
        } else {
            0.0
        };
        if missed(rng, self.colour_miss) {
            return ColourReading::NONE;
        }
        match seen {
            None => ColourReading::NONE,
            Some((colour, sal)) => ColourReading {
                colour,
                intensity: (sal + noise).clamp(0.0, 1.0) as f32,
            },
        }
    }
}

/// Draws whether an event of probability `p` happens (no draw when `p` is 0).
fn missed(rng: &mut Xoshiro256PlusPlus, p: f64) -> bool {
    p > 0.0 && rng.random::<f64>() < p
}

//! The whole brain's state as bytes, so that a run can stop and go on
//! bit-exactly ([`Brain::encode`], [`Brain::decode`]).
//!
//! The bytes are a [`snn_nav_persist::seal`] envelope of kind [`KIND`],
//! version [`VERSION`], around this payload (little endian):
//!
//! | field            | bytes | |
//! |------------------|-------|-|
//! | phase            | 1     | 0 train, 1 test |
//! | babbling RNG     | 4 × 8 | xoshiro256++ state words `s[0..4]` |
//! | babble           | 2 × 8 | f64 group currents, left, right |
//! | babble_left_ms   | 4     | u32 |
//! | smoothed         | 8     | f64 smoothed spike difference |
//! | baseline         | 8     | f64 reward running mean |
//! | last_counts      | 2 × 8 | u64 motor spike counts of the last period |
//! | ticks            | 8     | u64 periods run |
//! | network length   | 8     | u64 |
//! | network          | n     | [`Network::encode`]'s bytes (their own envelope) |
//!
//! Floats are stored as their bits, so nothing is rounded. The config is
//! not stored: [`Brain::decode`] takes it, and refuses a network of
//! another shape ([`Network::decode_matching`]).

use rand::SeedableRng;
use rand_xoshiro::Xoshiro256PlusPlus;
use serde::{Deserialize, Serialize};
use snn_nav_spiking::Network;

use crate::{Brain, BrainConfig, BrainError, Groups, Phase};

/// Envelope kind of a brain state.
pub const KIND: &str = "snn-nav brain";
/// Format version of a brain state this build reads and writes.
pub const VERSION: u32 = 1;

/// The babbling generator's state words, through its `serde` form (the
/// crate offers no other way to read them).
#[derive(Serialize, Deserialize)]
struct RngWords {
    s: [u64; 4],
}

fn rng_words(rng: &Xoshiro256PlusPlus) -> [u64; 4] {
    let v = serde_json::to_value(rng).expect("a generator always serialises");
    serde_json::from_value::<RngWords>(v)
        .expect("xoshiro256++ serialises as {s: [u64; 4]}")
        .s
}

fn rng_from_words(s: [u64; 4]) -> Result<Xoshiro256PlusPlus, BrainError> {
    if s == [0; 4] {
        // xoshiro's one forbidden state: it would draw zeros for ever.
        return Err(BrainError::State(
            "all-zero babbling generator state".into(),
        ));
    }
    let mut seed = [0u8; 32];
    for (chunk, w) in seed.chunks_exact_mut(8).zip(s) {
        chunk.copy_from_slice(&w.to_le_bytes());
    }
    Ok(Xoshiro256PlusPlus::from_seed(seed))
}

struct Reader<'a> {
    bytes: &'a [u8],
    pos: usize,
}

impl<'a> Reader<'a> {
    fn take(&mut self, what: &str, n: usize) -> Result<&'a [u8], BrainError> {
        let end = self.pos.checked_add(n).filter(|&e| e <= self.bytes.len());
        let Some(end) = end else {
            return Err(BrainError::State(format!(
                "truncated: {what} needs {n} bytes at offset {}, {} left",
                self.pos,
                self.bytes.len() - self.pos
            )));
        };
        let s = &self.bytes[self.pos..end];
        self.pos = end;
        Ok(s)
    }

    fn u64(&mut self, what: &str) -> Result<u64, BrainError> {
        let b = self.take(what, 8)?;
        Ok(u64::from_le_bytes(b.try_into().expect("8 bytes")))
    }

    fn f64(&mut self, what: &str) -> Result<f64, BrainError> {
        let x = f64::from_bits(self.u64(what)?);
        if x.is_finite() {
            Ok(x)
        } else {
            Err(BrainError::State(format!("{what} is not finite ({x})")))
        }
    }
}

impl Brain {
    /// The whole state (network, phase, exploration, decoder, reward
    /// baseline, counters) as sealed bytes; see [`state`](crate::state)
    /// for the format. [`Brain::decode`] with the same config gives a brain
    /// that goes on exactly as this one would.
    pub fn encode(&self) -> Vec<u8> {
        let net = self.net.encode();
        let mut w = Vec::with_capacity(net.len() + 128);
        w.push(match self.phase {
            Phase::Train => 0,
            Phase::Test => 1,
        });
        for x in rng_words(&self.rng) {
            w.extend_from_slice(&x.to_le_bytes());
        }
        for x in self.babble {
            w.extend_from_slice(&x.to_bits().to_le_bytes());
        }
        w.extend_from_slice(&self.babble_left_ms.to_le_bytes());
        w.extend_from_slice(&self.smoothed.to_bits().to_le_bytes());
        w.extend_from_slice(&self.baseline.to_bits().to_le_bytes());
        for c in self.last_counts {
            w.extend_from_slice(&c.to_le_bytes());
        }
        w.extend_from_slice(&self.ticks.to_le_bytes());
        w.extend_from_slice(&(net.len() as u64).to_le_bytes());
        w.extend_from_slice(&net);
        snn_nav_persist::seal(KIND, VERSION, &w)
    }

    /// A brain from [`Brain::encode`]'s bytes and the config it runs
    /// under. Another kind or version, truncated or corrupt bytes, or a
    /// network of another shape than `cfg.network` is an error that says
    /// which, never a panic.
    pub fn decode(cfg: BrainConfig, bytes: &[u8]) -> Result<Brain, BrainError> {
        cfg.validate()?;
        let payload = snn_nav_persist::open(bytes, KIND, VERSION)?;
        let mut r = Reader {
            bytes: payload,
            pos: 0,
        };
        let phase = match r.take("phase", 1)?[0] {
            0 => Phase::Train,
            1 => Phase::Test,
            x => return Err(BrainError::State(format!("unknown phase tag {x}"))),
        };
        let mut s = [0u64; 4];
        for x in &mut s {
            *x = r.u64("babbling generator")?;
        }
        let rng = rng_from_words(s)?;
        let babble = [r.f64("babble left")?, r.f64("babble right")?];
        let babble_left_ms =
            u32::from_le_bytes(r.take("babble_left_ms", 4)?.try_into().expect("4 bytes"));
        let smoothed = r.f64("smoothed")?;
        let baseline = r.f64("baseline")?;
        let last_counts = [r.u64("last_counts")?, r.u64("last_counts")?];
        let ticks = r.u64("ticks")?;
        let len = r.u64("network length")?;
        let len = usize::try_from(len)
            .map_err(|_| BrainError::State(format!("network length {len} overflows")))?;
        let net_bytes = r.take("network", len)?;
        if r.pos != payload.len() {
            return Err(BrainError::State(format!(
                "{} unexpected bytes after the network",
                payload.len() - r.pos
            )));
        }
        let net = Network::decode_matching(net_bytes, &cfg.network)?;
        let groups = Groups::find(&cfg, &net)?;
        // No `set_phase` here: the network's noise and learning mode are
        // part of its state, and a phase switch would also restart the
        // babbling hold.
        Ok(Brain {
            cfg,
            net,
            groups,
            phase,
            rng,
            babble,
            babble_left_ms,
            smoothed,
            baseline,
            last_counts,
            ticks,
            counts: Vec::new(),
        })
    }
}

//! Putting frames back together: the simulator publishes every sensor of a
//! frame with the same stamp on separate topics, and a consumer in lockstep
//! needs them all before it can act.

use std::collections::BTreeMap;
use std::time::Instant;

/// Collects `N` parts per stamp; yields a frame once all parts of a stamp
/// are in. Frames older than a completed one are dropped (they can no
/// longer complete in order), and at most `max_pending` stamps are held.
#[derive(Debug)]
pub struct FrameAssembler<T, const N: usize> {
    pending: BTreeMap<u64, Pending<T, N>>,
    max_pending: usize,
}

#[derive(Debug)]
struct Pending<T, const N: usize> {
    parts: [Option<T>; N],
    first_seen: Instant,
}

impl<T: Clone, const N: usize> FrameAssembler<T, N> {
    /// Holds at most `max_pending` incomplete stamps.
    pub fn new(max_pending: usize) -> Self {
        Self {
            pending: BTreeMap::new(),
            max_pending: max_pending.max(1),
        }
    }

    /// Adds part `slot` of the frame stamped `stamp`; returns the whole
    /// frame when this part completes it.
    pub fn add(&mut self, stamp: u64, slot: usize, value: T) -> Option<[T; N]> {
        if slot >= N {
            return None;
        }
        let p = self.pending.entry(stamp).or_insert_with(|| Pending {
            parts: std::array::from_fn(|_| None),
            first_seen: Instant::now(),
        });
        p.parts[slot] = Some(value);
        if p.parts.iter().all(Option::is_some) {
            let done = self.pending.remove(&stamp).expect("present");
            // Older incomplete frames will never be used.
            self.pending = self.pending.split_off(&stamp);
            return Some(done.parts.map(|v| v.expect("complete")));
        }
        while self.pending.len() > self.max_pending {
            self.pending.pop_first();
        }
        None
    }

    /// When the oldest incomplete frame began to arrive.
    pub fn oldest_wait(&self) -> Option<(u64, Instant)> {
        self.pending
            .iter()
            .map(|(s, p)| (*s, p.first_seen))
            .min_by_key(|x| x.1)
    }

    /// Which slots of `stamp` are still missing.
    pub fn missing(&self, stamp: u64) -> Vec<usize> {
        self.pending.get(&stamp).map_or_else(Vec::new, |p| {
            (0..N).filter(|&i| p.parts[i].is_none()).collect()
        })
    }

    /// Drops `stamp` (given up on).
    pub fn discard(&mut self, stamp: u64) {
        self.pending.remove(&stamp);
    }

    /// Number of incomplete stamps held.
    pub fn len(&self) -> usize {
        self.pending.len()
    }

    /// Whether nothing is held.
    pub fn is_empty(&self) -> bool {
        self.pending.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn completes_in_any_order_and_drops_stale_frames() {
        let mut a = FrameAssembler::<u32, 3>::new(4);
        assert_eq!(a.add(10, 2, 102), None);
        assert_eq!(a.add(20, 0, 200), None);
        assert_eq!(a.add(10, 0, 100), None);
        assert_eq!(a.missing(10), vec![1]);
        assert_eq!(a.add(20, 1, 201), None);
        assert_eq!(a.add(20, 2, 202), Some([200, 201, 202]));
        // Stamp 10 is older than a completed frame: dropped.
        assert!(a.is_empty());
        assert_eq!(a.add(10, 1, 101), None);
        assert_eq!(a.add(7, 9, 0), None, "bad slots are ignored");
    }

    #[test]
    fn bounded() {
        let mut a = FrameAssembler::<u8, 2>::new(3);
        for s in 0..100 {
            a.add(s, 0, 0);
        }
        assert_eq!(a.len(), 3);
    }
}

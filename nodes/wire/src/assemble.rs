//! Putting frames back together: the simulator publishes every sensor of a
//! frame with the same stamp on separate topics, and a consumer in lockstep
//! needs them all before it can act.

use std::collections::BTreeMap;
use std::time::Instant;

/// Collects up to `N` parts per stamp and yields a frame once every
/// required part of a stamp is in (optional parts come along when they
/// arrived first). Frames older than a completed one are dropped (they can
/// no longer complete in order), and at most `max_pending` stamps are held.
#[derive(Debug)]
pub struct FrameAssembler<T, const N: usize> {
    pending: BTreeMap<u64, Pending<T, N>>,
    max_pending: usize,
    required: [bool; N],
}

#[derive(Debug)]
struct Pending<T, const N: usize> {
    parts: [Option<T>; N],
    first_seen: Instant,
    marked: bool,
}

impl<T: Clone, const N: usize> FrameAssembler<T, N> {
    /// Every part required; at most `max_pending` incomplete stamps held.
    pub fn new(max_pending: usize) -> Self {
        Self::with_required(max_pending, [true; N])
    }

    /// Only the parts marked in `required` are needed to complete a frame.
    pub fn with_required(max_pending: usize, required: [bool; N]) -> Self {
        Self {
            pending: BTreeMap::new(),
            max_pending: max_pending.max(1),
            required,
        }
    }

    /// Adds part `slot` of the frame stamped `stamp`; returns the frame
    /// (every part it has) when this part completes it. A slot out of
    /// range is ignored.
    pub fn add(&mut self, stamp: u64, slot: usize, value: T) -> Option<[Option<T>; N]> {
        if slot >= N {
            return None;
        }
        let p = self.pending.entry(stamp).or_insert_with(|| Pending {
            parts: std::array::from_fn(|_| None),
            first_seen: Instant::now(),
            marked: false,
        });
        p.parts[slot] = Some(value);
        let required = self.required;
        if p.parts
            .iter()
            .zip(required)
            .all(|(part, needed)| part.is_some() || !needed)
        {
            return self.take(stamp);
        }
        while self.pending.len() > self.max_pending {
            self.pending.pop_first();
        }
        None
    }

    /// Removes the frame stamped `stamp`, complete or not, with the frames
    /// older than it (they can no longer be used in order); returns its
    /// parts.
    pub fn take(&mut self, stamp: u64) -> Option<[Option<T>; N]> {
        let done = self.pending.remove(&stamp)?;
        self.pending = self.pending.split_off(&stamp);
        Some(done.parts)
    }

    /// The incomplete frame that began to arrive first: its stamp and when.
    pub fn oldest_wait(&self) -> Option<(u64, Instant)> {
        self.pending
            .iter()
            .map(|(s, p)| (*s, p.first_seen))
            .min_by_key(|x| x.1)
    }

    /// Every incomplete frame: its stamp, when its first part arrived, and
    /// whether it was [marked](Self::mark).
    pub fn waiting(&self) -> impl Iterator<Item = (u64, Instant, bool)> + '_ {
        self.pending
            .iter()
            .map(|(s, p)| (*s, p.first_seen, p.marked))
    }

    /// Marks the incomplete frame `stamp` (a consumer's note, e.g. "its
    /// first deadline passed"); false if there is no such frame.
    pub fn mark(&mut self, stamp: u64) -> bool {
        self.pending
            .get_mut(&stamp)
            .map(|p| p.marked = true)
            .is_some()
    }

    /// The parts of `stamp` that are in so far.
    pub fn parts(&self, stamp: u64) -> Option<&[Option<T>; N]> {
        self.pending.get(&stamp).map(|p| &p.parts)
    }

    /// Which required slots of `stamp` are still missing.
    pub fn missing(&self, stamp: u64) -> Vec<usize> {
        self.pending.get(&stamp).map_or_else(Vec::new, |p| {
            (0..N)
                .filter(|&i| self.required[i] && p.parts[i].is_none())
                .collect()
        })
    }

    /// Drops `stamp` (given up on).
    pub fn discard(&mut self, stamp: u64) {
        self.pending.remove(&stamp);
    }

    /// Drops every incomplete frame.
    pub fn clear(&mut self) {
        self.pending.clear();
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

/// The parts of a complete frame whose parts are all required.
pub fn all_parts<T, const N: usize>(parts: [Option<T>; N]) -> Option<[T; N]> {
    if parts.iter().all(Option::is_some) {
        Some(parts.map(|p| p.expect("checked")))
    } else {
        None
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
        assert_eq!(a.add(20, 2, 202), Some([Some(200), Some(201), Some(202)]));
        // Stamp 10 is older than a completed frame: dropped.
        assert!(a.is_empty());
        assert_eq!(a.add(10, 1, 101), None);
        assert_eq!(a.add(7, 9, 0), None, "bad slots are ignored");
    }

    #[test]
    fn optional_parts_come_along_when_they_arrived_first() {
        let mut a = FrameAssembler::<u8, 3>::with_required(4, [true, true, false]);
        assert_eq!(a.add(1, 2, 9), None);
        assert_eq!(a.add(1, 0, 1), None);
        assert_eq!(a.missing(1), vec![1]);
        assert_eq!(a.add(1, 1, 2), Some([Some(1), Some(2), Some(9)]));
        assert_eq!(a.add(2, 0, 1), None);
        assert_eq!(a.add(2, 1, 2), Some([Some(1), Some(2), None]));
        assert_eq!(all_parts([Some(1), None]), None);
        assert_eq!(all_parts([Some(1), Some(2)]), Some([1, 2]));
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

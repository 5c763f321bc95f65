//! Rate-limited warnings: input from the network can arrive at any rate, and
//! a warning per bad message would flood the log.

use std::collections::HashMap;
use std::time::{Duration, Instant};

/// At most one warning per key per interval; the rest are counted and
/// reported with the next warning for that key.
#[derive(Debug)]
pub struct WarnThrottle {
    interval: Duration,
    last: HashMap<String, (Instant, u64)>,
}

impl WarnThrottle {
    /// At most one warning per key every `interval`.
    pub fn new(interval: Duration) -> Self {
        Self {
            interval,
            last: HashMap::new(),
        }
    }

    /// Whether to log a warning for `key` now; `Some(n)` gives the number
    /// suppressed since the last one that was logged.
    pub fn allow(&mut self, key: &str) -> Option<u64> {
        self.allow_at(key, Instant::now())
    }

    /// [`Self::allow`] at a given instant (for tests).
    pub fn allow_at(&mut self, key: &str, now: Instant) -> Option<u64> {
        match self.last.get_mut(key) {
            Some((t, suppressed)) if now.duration_since(*t) < self.interval => {
                *suppressed += 1;
                None
            }
            Some((t, suppressed)) => {
                let n = *suppressed;
                *t = now;
                *suppressed = 0;
                Some(n)
            }
            None => {
                self.last.insert(key.to_owned(), (now, 0));
                Some(0)
            }
        }
    }
}

/// Logs a warning through `tracing`, at most once per interval per key.
#[macro_export]
macro_rules! warn_throttled {
    ($throttle:expr, $key:expr, $($arg:tt)+) => {
        if let Some(suppressed) = $throttle.allow($key) {
            if suppressed > 0 {
                ::tracing::warn!("{} ({} similar warnings suppressed)", format_args!($($arg)+), suppressed);
            } else {
                ::tracing::warn!($($arg)+);
            }
        }
    };
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_warning_per_interval_per_key() {
        let mut t = WarnThrottle::new(Duration::from_secs(1));
        let t0 = Instant::now();
        assert_eq!(t.allow_at("cmd_vel", t0), Some(0));
        for i in 1..=9 {
            assert_eq!(
                t.allow_at("cmd_vel", t0 + Duration::from_millis(i * 10)),
                None
            );
        }
        assert_eq!(t.allow_at("reward", t0), Some(0), "keys are independent");
        assert_eq!(t.allow_at("cmd_vel", t0 + Duration::from_secs(2)), Some(9));
    }
}

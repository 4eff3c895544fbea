//! Counters of what a driver saw, shared with its consumer across threads and reconnects.

use std::sync::atomic::{AtomicU64, Ordering};

/// Live counters, updated by a [`crate::Device`] or [`crate::Supervisor`] and readable from any
/// thread through an `Arc<Counters>`. They only grow; take a [`Stats`] snapshot to read them.
#[derive(Debug, Default)]
pub struct Counters {
    scans: AtomicU64,
    checksum_errors: AtomicU64,
    bad_replies: AtomicU64,
    frame_errors: AtomicU64,
    discarded_blocks: AtomicU64,
    timeouts: AtomicU64,
    disconnects: AtomicU64,
    reconnects: AtomicU64,
    discontinuities: AtomicU64,
}

/// A snapshot of [`Counters`]. With the `serde` feature it (de)serializes as an object of its
/// fields (the `counters` of a recording's `/diagnostics`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(deny_unknown_fields)
)]
pub struct Stats {
    /// Scans decoded and delivered.
    pub scans: u64,
    /// Status, time-stamp or data lines whose sum did not match (their block was dropped).
    pub checksum_errors: u64,
    /// Other malformed or refused replies that were dropped.
    pub bad_replies: u64,
    /// Over-long lines or blocks the framer dropped.
    pub frame_errors: u64,
    /// Blocks discarded because nothing was waiting for them (scans in flight after `QT`, stale
    /// replies).
    pub discarded_blocks: u64,
    /// Replies that did not arrive in time.
    pub timeouts: u64,
    /// Links lost (end of stream, I/O error, stall).
    pub disconnects: u64,
    /// Successful reconnections after a lost link.
    pub reconnects: u64,
    /// Discontinuity events sent to the consumer.
    pub discontinuities: u64,
}

/// The counter a [`Counters::add`] call increments.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Counter {
    /// [`Stats::scans`].
    Scans,
    /// [`Stats::checksum_errors`].
    ChecksumErrors,
    /// [`Stats::bad_replies`].
    BadReplies,
    /// [`Stats::frame_errors`].
    FrameErrors,
    /// [`Stats::discarded_blocks`].
    DiscardedBlocks,
    /// [`Stats::timeouts`].
    Timeouts,
    /// [`Stats::disconnects`].
    Disconnects,
    /// [`Stats::reconnects`].
    Reconnects,
    /// [`Stats::discontinuities`].
    Discontinuities,
}

impl Counters {
    /// Adds one to `counter`.
    pub fn add(&self, counter: Counter) {
        let c = match counter {
            Counter::Scans => &self.scans,
            Counter::ChecksumErrors => &self.checksum_errors,
            Counter::BadReplies => &self.bad_replies,
            Counter::FrameErrors => &self.frame_errors,
            Counter::DiscardedBlocks => &self.discarded_blocks,
            Counter::Timeouts => &self.timeouts,
            Counter::Disconnects => &self.disconnects,
            Counter::Reconnects => &self.reconnects,
            Counter::Discontinuities => &self.discontinuities,
        };
        c.fetch_add(1, Ordering::Relaxed);
    }

    /// The current values.
    pub fn snapshot(&self) -> Stats {
        let get = |c: &AtomicU64| c.load(Ordering::Relaxed);
        Stats {
            scans: get(&self.scans),
            checksum_errors: get(&self.checksum_errors),
            bad_replies: get(&self.bad_replies),
            frame_errors: get(&self.frame_errors),
            discarded_blocks: get(&self.discarded_blocks),
            timeouts: get(&self.timeouts),
            disconnects: get(&self.disconnects),
            reconnects: get(&self.reconnects),
            discontinuities: get(&self.discontinuities),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_counter_lands_in_its_field() {
        let c = Counters::default();
        c.add(Counter::ChecksumErrors);
        c.add(Counter::ChecksumErrors);
        c.add(Counter::Reconnects);
        c.add(Counter::Timeouts);
        let s = c.snapshot();
        let want = Stats {
            checksum_errors: 2,
            reconnects: 1,
            timeouts: 1,
            ..Stats::default()
        };
        assert_eq!(s, want);
    }
}

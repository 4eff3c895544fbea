//! The walker simulator as a range source: a user walking behind the walker, seen by the sensor.

use crate::RangeSource;
use scip::Parameters;
use std::sync::mpsc::{sync_channel, Receiver, SyncSender};
use walker::{Options, Truth, Walk, WalkerError};

/// Scans of truth a feed holds before it drops the newest (nobody reading it).
pub const TRUTH_FEED_CAPACITY: usize = 1024;

/// Serves a [`Walk`] to the simulated sensor: one simulated scan per sensor scan, placed at steps
/// `AMIN..=AMAX` of the sensor's layout.
pub struct WalkerSource {
    walk: Walk,
    scan: Vec<u32>,
    feed: Option<SyncSender<(u64, Truth)>>,
}

impl WalkerSource {
    /// A source walking by `options` (its `model` should be the served sensor's).
    pub fn new(options: &Options) -> Result<WalkerSource, WalkerError> {
        let walk = Walk::new(options)?;
        let scan = vec![0; walk.beam_count()];
        Ok(WalkerSource {
            walk,
            scan,
            feed: None,
        })
    }

    /// The truth of every scan served from now on, as `(t_ms, truth)` with the scan's
    /// boot-relative time (the sensor's time stamp for a timer that starts at 0). It holds
    /// [`TRUTH_FEED_CAPACITY`] scans; when the reader falls that far behind, newer ones are
    /// dropped.
    pub fn truth_feed(&mut self) -> Receiver<(u64, Truth)> {
        let (tx, rx) = sync_channel(TRUTH_FEED_CAPACITY);
        self.feed = Some(tx);
        rx
    }
}

impl RangeSource for WalkerSource {
    fn ranges(&mut self, t_ms: u64, _params: &Parameters, out: &mut [u32]) {
        out.fill(0);
        let first = self.walk.first_step() as usize;
        // Times only increase, and the buffer has the walk's beam count, so this cannot fail; a
        // scan of no returns is the safe answer should it ever.
        if let Ok(truth) = self.walk.scan_at(t_ms as f64, &mut self.scan) {
            let n = self.scan.len().min(out.len().saturating_sub(first));
            out[first..first + n].copy_from_slice(&self.scan[..n]);
            if let Some(feed) = &self.feed {
                // Full (nobody reading) or disconnected: the scan is served all the same.
                let _ = feed.try_send((t_ms, truth));
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use scip::Model;

    /// The UBG-04LX-F01's parameters and the options of walk 3 for it.
    fn walk_3() -> (Parameters, Options) {
        let model = Model::Ubg04lxF01;
        let options = Options {
            model,
            seed: 3,
            ..Options::default()
        };
        (model.parameters(), options)
    }

    #[test]
    fn the_walkers_legs_stand_in_front_of_the_laser() {
        let (params, options) = walk_3();
        let mut source = WalkerSource::new(&options).unwrap();
        let mut out = vec![0u32; params.amax as usize + 1];
        source.ranges(0, &params, &mut out);
        assert!(
            out[..params.amin as usize].iter().all(|&r| r == 0),
            "steps below AMIN stay empty"
        );
        // The shins stand 0.3-0.9 m in front of the laser, around step AFRT.
        let ahead = &out[params.afrt as usize - 40..params.afrt as usize + 40];
        let near = ahead.iter().filter(|&&r| (250..1000).contains(&r)).count();
        assert!(near >= 10, "only {near} returns from the legs");
        let mut later = vec![0u32; out.len()];
        source.ranges(500, &params, &mut later);
        assert_ne!(out, later, "the user moves");
    }

    #[test]
    fn the_truth_feed_gives_each_served_scan_its_truth_and_never_blocks() {
        let (params, options) = walk_3();
        let mut same = Walk::new(&options).unwrap();
        let mut source = WalkerSource::new(&options).unwrap();
        let feed = source.truth_feed();
        let mut out = vec![0u32; params.amax as usize + 1];
        let mut scan = vec![0u32; same.beam_count()];
        for t in [0, 28, 56] {
            source.ranges(t, &params, &mut out);
            let (t_ms, truth) = feed.try_recv().unwrap();
            assert_eq!(t_ms, t);
            assert_eq!(truth, same.scan_at(t as f64, &mut scan).unwrap());
        }
        // Nobody reading: the feed fills up and the source goes on serving.
        for k in 0..TRUTH_FEED_CAPACITY as u64 + 10 {
            source.ranges(100 + 28 * k, &params, &mut out);
        }
        assert_eq!(feed.try_iter().count(), TRUTH_FEED_CAPACITY);
    }
}

//! The built-in simulator's truth, scan by scan: `ltgad run --simulate` reads the simulated
//! walker's feed and gives each received scan the truth of the scan the simulator served with
//! that time stamp, for `/truth` in the recording and the live view. Scans the driver lost have
//! their truth skipped; a scan whose truth is not (or no longer) in the feed gets none.

use record::Truth;
use std::sync::mpsc::Receiver;
use walker::Truth as WalkTruth;

/// The sensor's 24-bit time stamp, as a mask (the simulated timer starts at 0 in `run
/// --simulate`).
const TIMER_MASK: u64 = scip::time::SENSOR_TIME_MODULUS - 1;

/// The feed of one simulated sensor.
pub struct TruthFeed {
    rx: Receiver<(u64, WalkTruth)>,
    /// Read from the feed, not yet matched (a scan not yet received).
    pending: Option<(u64, WalkTruth)>,
}

impl TruthFeed {
    /// The feed `rx` of a [`hokuyo_sim::WalkerSource`].
    pub fn new(rx: Receiver<(u64, WalkTruth)>) -> TruthFeed {
        TruthFeed { rx, pending: None }
    }

    /// The truth of `scan` (by its 24-bit time stamp), stamped with the scan's unwrapped sensor
    /// time and host receive time.
    pub fn take_for(&mut self, scan: &scip::Scan) -> Option<Truth> {
        self.take(scan.timestamp, scan.sensor_time_ms, scan.host_time_ns)
    }

    /// The truth of the scan with time stamp `stamp` (24 bits), unwrapped sensor time
    /// `sensor_time_ms` and host receive time `host_time_ns`.
    pub fn take(&mut self, stamp: u32, sensor_time_ms: u64, host_time_ns: u64) -> Option<Truth> {
        let stamp = u64::from(stamp) & TIMER_MASK;
        loop {
            let (t_ms, truth) = match self.pending.take() {
                Some(p) => p,
                None => self.rx.try_recv().ok()?,
            };
            let t = t_ms & TIMER_MASK;
            if t == stamp {
                return Some(record_truth(sensor_time_ms, host_time_ns, &truth));
            }
            // Served after this scan (the stamp wrapped or the scan came early): keep it.
            if t > stamp && t - stamp < TIMER_MASK / 2 {
                self.pending = Some((t_ms, truth));
                return None;
            }
            // Older: a scan the driver never delivered.
        }
    }
}

fn record_truth(sensor_time_ms: u64, host_time_ns: u64, t: &WalkTruth) -> Truth {
    let c = &t.centres;
    Truth::new(
        sensor_time_ms,
        host_time_ns,
        [c.right[0], c.right[1], c.left[0], c.left[1]],
        t.leg_points.map(u32::from),
        t.state,
        t.walker_heading.to_degrees(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use geom::{GaitState, LegCentres};
    use std::sync::mpsc::sync_channel;

    fn truth(index: u64, time_ms: f64) -> WalkTruth {
        WalkTruth {
            index,
            time_ms,
            centres: LegCentres::from_array([-0.1, 0.4 + index as f64 * 0.01, 0.1, 0.5]),
            labels: LegCentres::from_array([0.0; 4]),
            state: GaitState::LsRw,
            leg_points: [7, 0],
            heading: 0.0,
            phase: 0.2,
            walker_heading: 0.5,
        }
    }

    #[test]
    fn each_scan_gets_the_truth_with_its_stamp_and_lost_scans_are_skipped() {
        let (tx, rx) = sync_channel(16);
        for (k, t) in [0u64, 28, 56, 84].into_iter().enumerate() {
            tx.send((t, truth(k as u64, t as f64))).unwrap();
        }
        let mut feed = TruthFeed::new(rx);
        let first = feed.take(0, 0, 99).unwrap();
        assert_eq!((first.timestamp_ms, first.host_time_ns), (0, 99));
        assert_eq!(first.centres(), [-0.1, 0.4, 0.1, 0.5]);
        assert_eq!(
            (first.code, first.right.points, first.left.points),
            (2, 7, 0)
        );
        assert!((first.walker_heading_deg - 0.5f64.to_degrees()).abs() < 1e-12);
        // The scan at 28 ms was lost: 56 ms gets its own truth.
        let third = feed.take(56, 56, 99).unwrap();
        assert!((third.right.y - 0.42).abs() < 1e-12);
        // A scan the feed has not reached yet gets none, and the next one is kept for later.
        assert!(feed.take(70, 70, 99).is_none());
        assert_eq!(feed.take(84, 84, 99).unwrap().timestamp_ms, 84);
        assert!(feed.take(112, 112, 99).is_none());
    }
}

//! A simulated walk for the tests and the benchmark: 682-beam UBG-04LX-F01 scans of the walker
//! simulator with predictions made from its ground truth.
#![allow(dead_code)]

use geom::GaitState;
use rand::SeedableRng;
use rand_distr::{Distribution, Normal};
use record::{Gait, Leg, Legs, Prediction};
use scip::{Model, Scan, ScanRange};
use walker::{Options, Walk};

/// One scan and its prediction.
pub struct Frame {
    /// The scan as the driver delivers it.
    pub scan: Scan,
    /// The prediction for it.
    pub prediction: Prediction,
}

/// Host time of the first scan.
pub const HOST_START_NS: u64 = 1_765_000_000_000_000_000;
/// Sensor time of the first scan.
pub const SENSOR_START_MS: u64 = 5_000_000;

/// `count` scans at `hz`, with Gaussian range noise of `noise_mm` on top of the simulator's.
pub fn walk(count: usize, hz: f64, noise_mm: f64, seed: u64) -> Vec<Frame> {
    let options = Options {
        model: Model::Ubg04lxF01,
        seed,
        crop_to_box: false,
        ..Options::default()
    };
    let mut walk = Walk::new(&options).unwrap();
    let first = walk.first_step() as u16;
    let mut rng = rand::rngs::StdRng::seed_from_u64(seed);
    let noise = Normal::new(0.0, noise_mm.max(1e-9)).unwrap();
    let mut last: Option<[f64; 4]> = None;
    (0..count)
        .map(|i| {
            let t_ms = i as f64 * 1000.0 / hz;
            let mut ranges = vec![0u32; walk.beam_count()];
            let truth = walk.scan_at(t_ms, &mut ranges).unwrap();
            if noise_mm > 0.0 {
                for r in ranges.iter_mut().filter(|r| **r >= 20) {
                    *r = (f64::from(*r) + noise.sample(&mut rng)).max(20.0) as u32;
                }
            }
            let c = truth.labels;
            let now = [c.right[0], c.right[1], c.left[0], c.left[1]];
            let v = last.map_or([0.0; 4], |l| [0, 1, 2, 3].map(|k| (now[k] - l[k]) * hz));
            last = Some(now);
            let hidden = truth.hidden();
            let leg = |k: usize| Leg {
                x: now[2 * k],
                y: now[2 * k + 1],
                vx: v[2 * k],
                vy: v[2 * k + 1],
                confidence: if hidden[k] { 0.41 } else { 0.97 },
                occluded: hidden[k],
            };
            let mut probabilities = [0.02f32; 4];
            probabilities[truth.state.index()] = 0.94;
            let sensor_ms = SENSOR_START_MS + t_ms as u64;
            let host_ns = HOST_START_NS + (t_ms * 1e6) as u64;
            let mut scan = Scan::new();
            scan.range = ScanRange {
                start: first,
                end: first + ranges.len() as u16 - 1,
                cluster: 1,
            };
            scan.ranges = ranges;
            scan.sensor_time_ms = sensor_ms;
            scan.host_time_ns = host_ns;
            let prediction = Prediction {
                timestamp_ms: sensor_ms,
                host_time_ns: host_ns,
                segment: (i / 100) as u64,
                legs: Legs {
                    right: leg(0),
                    left: leg(1),
                },
                gait: Gait {
                    phase: GaitState::from_code(truth.state.code()).unwrap(),
                    probabilities,
                },
                latency_us: 700 + (i % 50) as u64,
            };
            Frame { scan, prediction }
        })
        .collect()
}

//! What the pipeline says about one scan, and the per-frame steps after the tracker graph that
//! the live pipeline and offline tracking share: decoding, leg support, the occluded flag, the
//! Kalman filters and the gait probabilities.

use crate::kalman::{FilterConfig, LegFilter};
use geom::{GaitState, LabelGrid};
use serde::Serialize;

/// One leg: the filtered position and velocity, the confidence of its grid cell and whether it
/// is occluded.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Leg {
    /// Lateral position (m, walker frame, positive towards the user's left).
    pub x: f64,
    /// Distance from the laser (m, walker frame).
    pub y: f64,
    /// Velocity along x (m/s).
    pub vx: f64,
    /// Velocity along y (m/s).
    pub vy: f64,
    /// The tracker's confidence in the leg's cell, clamped to [0, 1].
    pub confidence: f32,
    /// No laser point supports the leg in this scan, or its confidence is low: the position is
    /// the tracker's estimate through an occlusion.
    pub occluded: bool,
}

/// Both legs; slot identity is part of the model's output (right is always the right leg).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Legs {
    /// The right leg.
    pub right: Leg,
    /// The left leg.
    pub left: Leg,
}

/// The gait phase with the probability of each phase.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Gait {
    /// `LDS`, `LS/RW`, `RDS` or `RS/LW`.
    pub phase: &'static str,
    /// The phase's code, 1-4 (as in `gait_states.csv`).
    pub code: u8,
    /// Softmax of the gait logits, in code order (LDS, LS/RW, RDS, RS/LW).
    pub probabilities: [f32; 4],
}

/// The pipeline's output for one scan (the JSON object of `ltgad run --format jsonl`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Frame {
    /// Sensor time of the scan, ms.
    pub timestamp_ms: u64,
    /// Host receive time of the scan, ns since the UNIX epoch (0 when unknown).
    pub host_time_ns: u64,
    /// Increments at every reset of the recurrent state (reconnect, gap, new recording segment).
    pub segment: u64,
    /// Both legs.
    pub legs: Legs,
    /// The gait phase.
    pub gait: Gait,
    /// Time spent in the pipeline on this scan, µs.
    pub latency_us: u64,
    /// The tracker's decoded centres before filtering (`x_r, y_r, x_l, y_l`, m).
    #[serde(skip)]
    pub decoded: [f32; 4],
    /// Points of the scan inside the raster box.
    #[serde(skip)]
    pub points_in_box: usize,
}

impl Default for Frame {
    fn default() -> Self {
        let leg = Leg {
            x: f64::NAN,
            y: f64::NAN,
            vx: f64::NAN,
            vy: f64::NAN,
            confidence: 0.0,
            occluded: true,
        };
        Frame {
            timestamp_ms: 0,
            host_time_ns: 0,
            segment: 0,
            legs: Legs {
                right: leg,
                left: leg,
            },
            gait: gait_of(&[0.0; 4]),
            latency_us: 0,
            decoded: [f32::NAN; 4],
            points_in_box: 0,
        }
    }
}

/// When a leg counts as occluded.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OcclusionConfig {
    /// Points within this distance (m) of a decoded centre support the leg.
    pub support_radius: f64,
    /// A leg whose cell confidence is below this is occluded even with support.
    pub min_confidence: f32,
}

impl Default for OcclusionConfig {
    fn default() -> Self {
        OcclusionConfig {
            support_radius: 0.08,
            min_confidence: 0.3,
        }
    }
}

/// Softmax of gait logits and the most probable phase (the first on ties).
pub fn gait_of(logits: &[f32]) -> Gait {
    let max = logits.iter().copied().fold(f32::NEG_INFINITY, f32::max);
    let mut p = [0.0f32; 4];
    let mut sum = 0.0;
    for (pi, &l) in p.iter_mut().zip(logits) {
        *pi = (l - max).exp();
        sum += *pi;
    }
    let mut best = 0;
    for i in 0..4 {
        p[i] /= sum;
        if p[i] > p[best] {
            best = i;
        }
    }
    let state = GaitState::ALL[best];
    Gait {
        phase: state.name(),
        code: state.code(),
        probabilities: p,
    }
}

/// Decoding, support, occlusion and filtering of one frame's tracker output.
#[derive(Debug, Clone)]
pub struct PostProcess {
    grid: LabelGrid,
    occlusion: OcclusionConfig,
    filters: [LegFilter; 2],
}

impl PostProcess {
    /// For grids over `grid`'s box.
    pub fn new(grid: LabelGrid, occlusion: OcclusionConfig, filter: FilterConfig) -> PostProcess {
        PostProcess {
            grid,
            occlusion,
            filters: [LegFilter::new(filter), LegFilter::new(filter)],
        }
    }

    /// Restarts both filters.
    pub fn reset(&mut self) {
        self.filters.iter_mut().for_each(LegFilter::reset);
    }

    /// Decodes `grid_values` into `frame.decoded` (f32, as the gait graph takes them).
    pub fn decode(&self, grid_values: &[f32], frame: &mut Frame) -> [f32; 2] {
        let d = self.grid.decode(grid_values);
        let c = d.centres.to_array();
        frame.decoded = [c[0] as f32, c[1] as f32, c[2] as f32, c[3] as f32];
        d.confidence
    }

    /// Counts each leg's supporting points, sets the occluded flags and runs the filters.
    pub fn filter(
        &mut self,
        time_ms: f64,
        points: impl Iterator<Item = [f64; 2]>,
        confidence: [f32; 2],
        frame: &mut Frame,
    ) {
        let c = frame.decoded.map(f64::from);
        let centres = [[c[0], c[1]], [c[2], c[3]]];
        let r2 = self.occlusion.support_radius.powi(2);
        let mut support = [0usize; 2];
        for p in points {
            for (leg, centre) in centres.iter().enumerate() {
                if (p[0] - centre[0]).powi(2) + (p[1] - centre[1]).powi(2) <= r2 {
                    support[leg] += 1;
                }
            }
        }
        let legs = [&mut frame.legs.right, &mut frame.legs.left];
        for (leg, out) in legs.into_iter().enumerate() {
            let occluded = support[leg] == 0
                || confidence[leg].is_nan()
                || confidence[leg] < self.occlusion.min_confidence;
            let [x, y, vx, vy] = self.filters[leg].update(time_ms, centres[leg], occluded);
            *out = Leg {
                x,
                y,
                vx,
                vy,
                confidence: confidence[leg].clamp(0.0, 1.0),
                occluded,
            };
        }
    }
}

//! What the pipeline says about one scan, and the per-frame steps after the tracker graph that
//! the live pipeline and offline tracking share: decoding, leg support, the occluded flag, the
//! Kalman filters and the gait probabilities.

use crate::kalman::{FilterConfig, LegFilter};
use geom::prediction::{Gait, Leg, Legs, Prediction};
use geom::{GaitState, LabelGrid};

/// The pipeline's output for one scan: the [`Prediction`] (what `ltgad run --format jsonl`
/// prints and the recordings store) and what the pipeline saw on the way to it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frame {
    /// Both legs (filtered; the confidence clamped to [0, 1]) and the gait phase, with the
    /// timestamps, the segment (it increments at every reset of the recurrent state) and the time
    /// spent in the pipeline on this scan.
    pub prediction: Prediction,
    /// The tracker's decoded centres before filtering (`x_r, y_r, x_l, y_l`, m).
    pub decoded: [f32; 4],
    /// Points of the scan inside the raster box.
    pub points_in_box: usize,
    /// The gait graph's logits the phase comes from (for a delayed graph, those of the step
    /// `gait.delay_steps` after the frame's).
    pub gait_logits: [f32; 4],
}

impl Default for Frame {
    /// No estimate yet: NaN legs, occluded, confidence 0, the gait of all-zero logits.
    fn default() -> Self {
        Frame {
            prediction: Prediction {
                timestamp_ms: 0,
                host_time_ns: 0,
                segment: 0,
                legs: Legs {
                    right: Leg::NONE,
                    left: Leg::NONE,
                },
                gait: gait_of(&[0.0; 4]),
                latency_us: 0,
            },
            decoded: [f32::NAN; 4],
            points_in_box: 0,
            gait_logits: [0.0; 4],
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
    for pi in &mut p {
        *pi /= sum;
    }
    Gait {
        phase: GaitState::most_probable(&p),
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
        let legs = &mut frame.prediction.legs;
        let legs = [&mut legs.right, &mut legs.left];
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_frame_has_no_leg_estimate_and_the_gait_of_zero_logits() {
        let f = Frame::default();
        let line = serde_json::to_string(&f.prediction).unwrap();
        let no_leg = r#"{"x":null,"y":null,"vx":null,"vy":null,"confidence":0.0,"occluded":true}"#;
        assert!(
            line.contains(&format!(r#""legs":{{"right":{no_leg},"left":{no_leg}}}"#)),
            "{line}"
        );
        let gait = r#""gait":{"phase":"LDS","code":1,"probabilities":[0.25,0.25,0.25,0.25]}"#;
        assert!(line.contains(gait), "{line}");
        assert!(f.decoded.iter().all(|d| d.is_nan()) && f.points_in_box == 0);
    }

    #[test]
    fn gait_of_is_the_softmax_and_its_most_probable_phase() {
        let g = gait_of(&[0.1, 2.3, -0.4, 0.05]);
        assert_eq!(g.phase, GaitState::LsRw);
        assert!((g.probabilities.iter().sum::<f32>() - 1.0).abs() < 1e-6);
        assert_eq!(
            gait_of(&[1.0; 4]).phase,
            GaitState::Lds,
            "the first on ties"
        );
    }
}

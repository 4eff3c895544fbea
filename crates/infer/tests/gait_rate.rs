//! The gait graph runs at the period it was trained at whatever the sensor's: live and batch give
//! every scan the same phase probabilities at 25, 28 and 100 ms, and at the graph's own period
//! a scan is exactly one graph step on its own centres.

mod common;

use hokuyo::Model;
use infer::{Pipeline, PipelineConfig};

/// A simulated walk of `model` (its own scan period): the frames' points and the period.
fn walk(model: Model, frames: usize) -> (Vec<Vec<[f32; 2]>>, f64) {
    common::sensor_walk(model, frames, 3)
}

/// The gait logits of every frame pushed live, frame `k` at `k · period` ms (the shipped graph,
/// delayed: the frames come out once their phase is there, the last ones at the reset).
fn live_logits(points: &[Vec<[f32; 2]>], period: f64) -> Vec<Vec<f32>> {
    let mut p = Pipeline::new(common::models(), PipelineConfig::default()).unwrap();
    assert!(p.models().spec.gait_delay_steps > 0);
    let mut out = Vec::new();
    for (k, pts) in points.iter().enumerate() {
        let pts: Vec<[f64; 2]> = pts
            .iter()
            .map(|q| [f64::from(q[0]), f64::from(q[1])])
            .collect();
        let frames = p
            .push_points(&pts, (k as f64 * period).round() as u64, 0)
            .unwrap();
        out.extend(frames.iter().map(|f| f.gait_logits.to_vec()));
    }
    out.extend(p.reset().unwrap().iter().map(|f| f.gait_logits.to_vec()));
    out
}

fn worst(a: &[Vec<f32>], b: &[[f32; 4]]) -> f32 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .flat_map(|(x, y)| x.iter().zip(y).map(|(p, q)| (p - q).abs()))
        .fold(0.0, f32::max)
}

#[test]
fn live_and_batch_agree_at_every_sensor_period() {
    for model in [Model::Ust10lx, Model::Ubg04lxF01, Model::Urg04lx] {
        let (points, period) = walk(model, 300);
        let frames: Vec<&[[f32; 2]]> = points.iter().map(Vec::as_slice).collect();
        let mut models = common::models();
        let batch = models.track_frames(&frames, period).unwrap();
        let live = live_logits(&points, period);
        let err = worst(&live, &batch.gait_logits);
        assert!(
            err <= 1e-4,
            "{model:?} at {period} ms: live and batch differ by {err}"
        );
    }
}

#[test]
fn at_the_graphs_period_each_frame_is_one_step_and_elsewhere_it_is_not() {
    // the graph read without its delay: the logits of a frame are the graph's at its own step
    let mut models = common::undelayed();
    assert_eq!(models.spec.gait_period_ms, 25.0);
    let centres: Vec<[f32; 4]> = (0..120)
        .map(|k| {
            let s = (k as f32 * 0.2).sin() * 0.15;
            [0.1, 0.5 + s, -0.1, 0.5 - s]
        })
        .collect();
    let flat: Vec<f32> = centres.iter().flatten().copied().collect();
    let mut state = models.gait.zero_state();
    let plain = models.gait.run_frames(&flat, &mut state).unwrap();
    let plain: Vec<Vec<f32>> = plain.chunks_exact(4).map(<[f32]>::to_vec).collect();
    let at_25 = models.gait_logits(&centres, 25.0).unwrap();
    assert_eq!(worst(&plain, &at_25), 0.0);
    // At 100 ms the graph takes four steps per frame: the same centres read as a walk four
    // times slower, so the logits change.
    let at_100 = models.gait_logits(&centres, 100.0).unwrap();
    assert_eq!(at_100.len(), centres.len());
    assert_eq!(
        at_100[0], at_25[0],
        "the first frame is one step either way"
    );
    assert!(worst(&plain, &at_100) > 0.1, "{}", worst(&plain, &at_100));
}

//! The fixed-lag output: frames become final once their window is complete, every scan's frame
//! comes out exactly once and in order (the tail at a reset), the smoothing removes the detector's
//! jitter, and live and batch give the same frames, with and without a delayed gait graph.

mod common;

use common::{edit, models_copy};
use hokuyo::Model;
use infer::{Frame, Models, Pipeline, PipelineConfig, RuntimeOptions};

/// A simulated walk of `model` (its own scan period): the frames' points and the period.
fn walk(model: Model, frames: usize) -> (Vec<Vec<[f32; 2]>>, f64) {
    common::sensor_walk(model, frames, 5)
}

fn as64(pts: &[[f32; 2]]) -> Vec<[f64; 2]> {
    pts.iter()
        .map(|q| [f64::from(q[0]), f64::from(q[1])])
        .collect()
}

fn config(smoothing_ms: f64) -> PipelineConfig {
    PipelineConfig {
        smoothing_ms,
        ..PipelineConfig::default()
    }
}

/// Every frame pushed live, frame `k` at `k · period` ms, with how many frames each push returned,
/// and the tail the final reset returned.
fn live(
    models: Models,
    cfg: PipelineConfig,
    points: &[Vec<[f32; 2]>],
    period: f64,
) -> (Vec<Frame>, Vec<usize>) {
    let mut p = Pipeline::new(models, cfg).unwrap();
    let mut frames = Vec::new();
    let mut counts = Vec::new();
    for (k, pts) in points.iter().enumerate() {
        let t = (k as f64 * period).round() as u64;
        let out = p.push_points(&as64(pts), t, 0).unwrap();
        counts.push(out.len());
        frames.extend_from_slice(out);
    }
    let tail = p.reset().unwrap();
    counts.push(tail.len());
    frames.extend_from_slice(tail);
    (frames, counts)
}

fn batch(
    mut models: Models,
    cfg: &PipelineConfig,
    points: &[Vec<[f32; 2]>],
    period: f64,
) -> Vec<Frame> {
    let slices: Vec<&[[f32; 2]]> = points.iter().map(Vec::as_slice).collect();
    let track = models.track_frames(&slices, period).unwrap();
    infer::frames_of(&track, &slices, period, 0, &models.raster, cfg)
}

/// Live and batch frames agree: the same timestamps, legs to 1e-9 m, the same flags, logits to
/// 1e-4 (ONNX Runtime's batched and single-step kernels differ in the last bits).
fn assert_same(live: &[Frame], batch: &[Frame], what: &str) {
    assert_eq!(live.len(), batch.len(), "{what}");
    for (k, (a, b)) in live.iter().zip(batch).enumerate() {
        let (pa, pb) = (&a.prediction, &b.prediction);
        assert_eq!(pa.timestamp_ms, pb.timestamp_ms, "{what}: frame {k}");
        for (la, lb) in [
            (&pa.legs.right, &pb.legs.right),
            (&pa.legs.left, &pb.legs.left),
        ] {
            let d = (la.x - lb.x).abs().max((la.y - lb.y).abs());
            assert!(d <= 1e-9, "{what}: frame {k}: {la:?} vs {lb:?}");
            assert_eq!(la.occluded, lb.occluded, "{what}: frame {k}");
        }
        let d = a
            .gait_logits
            .iter()
            .zip(&b.gait_logits)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0f32, f32::max);
        assert!(d <= 1e-4, "{what}: frame {k}: logits differ by {d}");
    }
}

#[test]
fn without_a_window_or_a_delay_every_scan_returns_its_own_frame() {
    let (points, period) = walk(Model::Ust10lx, 40);
    let (frames, counts) = live(common::undelayed(), config(0.0), &points, period);
    assert_eq!(&counts[..40], &[1; 40][..]);
    assert_eq!(counts[40], 0, "nothing is left for the reset");
    let times: Vec<u64> = frames.iter().map(|f| f.prediction.timestamp_ms).collect();
    assert_eq!(times, (0..40).map(|k| k * 25).collect::<Vec<u64>>());
}

#[test]
fn a_frame_is_final_once_its_window_is_complete_and_the_reset_returns_the_rest() {
    // 25 ms scans, +-100 ms: a frame waits for the four scans after it.
    let (points, period) = walk(Model::Ust10lx, 30);
    let (frames, counts) = live(common::models(), config(100.0), &points, period);
    assert_eq!(&counts[..4], &[0; 4][..]);
    assert_eq!(&counts[4..30], &[1; 26][..]);
    assert_eq!(counts[30], 4);
    let times: Vec<u64> = frames.iter().map(|f| f.prediction.timestamp_ms).collect();
    assert_eq!(times, (0..30).map(|k| k * 25).collect::<Vec<u64>>());
    // 100 ms scans: the next scan completes the window.
    let (points, period) = walk(Model::Urg04lx, 10);
    let (_, counts) = live(common::models(), config(100.0), &points, period);
    assert_eq!(counts, vec![0, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1]);
}

#[test]
fn live_and_batch_give_the_same_smoothed_frames_at_every_sensor_period() {
    for model in [Model::Ust10lx, Model::Ubg04lxF01, Model::Urg04lx] {
        let (points, period) = walk(model, 200);
        let cfg = config(100.0);
        let (l, _) = live(common::models(), cfg, &points, period);
        let b = batch(common::models(), &cfg, &points, period);
        assert_same(&l, &b, &format!("{model:?}"));
        // and the smoothing is not a no-op: the unsmoothed frames differ
        let raw = batch(common::models(), &config(0.0), &points, period);
        let moved = b
            .iter()
            .zip(&raw)
            .filter(|(s, r)| (s.prediction.legs.right.y - r.prediction.legs.right.y).abs() > 1e-4)
            .count();
        assert!(
            moved > b.len() / 2,
            "{model:?}: {moved} of {} frames smoothed",
            b.len()
        );
    }
}

#[test]
fn a_delayed_gait_graph_runs_live_as_in_batch() {
    let dir = models_copy("lag-delay");
    edit(&dir, |v| v["gait"]["delay_steps"] = 3.into());
    let load = || Models::load(&dir, &RuntimeOptions::default()).unwrap();
    for model in [Model::Ust10lx, Model::Urg04lx] {
        let (points, period) = walk(model, 120);
        for smoothing in [0.0, 100.0] {
            let cfg = config(smoothing);
            let (l, counts) = live(load(), cfg, &points, period);
            let b = batch(load(), &cfg, &points, period);
            assert_same(&l, &b, &format!("{model:?}, delay 3, +-{smoothing} ms"));
            if model == Model::Ust10lx && smoothing == 0.0 {
                // the phase of scan k needs step k + 3: three scans' wait, three frames at the reset
                assert_eq!(&counts[..4], &[0, 0, 0, 1]);
                assert_eq!(counts[120], 3);
            }
        }
    }
    // the delayed graph's phases are not the undelayed ones
    let (points, period) = walk(Model::Ust10lx, 120);
    let (delayed, _) = live(load(), config(0.0), &points, period);
    let (plain, _) = live(common::undelayed(), config(0.0), &points, period);
    assert_ne!(delayed[10].gait_logits, plain[10].gait_logits);
    assert_eq!(delayed[10].gait_logits, plain[13].gait_logits);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Points on the near half of a shin of radius 5 cm centred at `c`.
fn shin(c: [f64; 2], out: &mut Vec<[f64; 2]>) {
    let bearing = c[0].atan2(c[1]);
    for k in -8..=8 {
        let a = bearing + std::f64::consts::PI + f64::from(k) * 0.15;
        out.push([c[0] + 0.05 * a.sin(), c[1] + 0.05 * a.cos()]);
    }
}

#[test]
fn the_window_removes_frame_to_frame_jitter_of_still_legs() {
    // Still shins whose points jump 2 cm back and forth every scan (a detector's jitter).
    let mut p = Pipeline::new(common::models(), config(100.0)).unwrap();
    let mut raw = Pipeline::new(common::models(), config(0.0)).unwrap();
    let (mut smooth_y, mut raw_y) = (Vec::new(), Vec::new());
    for k in 0..80u64 {
        let dy = if k % 2 == 0 { 0.01 } else { -0.01 };
        let mut pts = Vec::new();
        shin([-0.12, 0.6 + dy], &mut pts);
        shin([0.12, 0.6 + dy], &mut pts);
        smooth_y.extend(
            p.push_points(&pts, k * 25, 0)
                .unwrap()
                .iter()
                .map(|f| f.prediction.legs.right.y),
        );
        raw_y.extend(
            raw.push_points(&pts, k * 25, 0)
                .unwrap()
                .iter()
                .map(|f| f.prediction.legs.right.y),
        );
    }
    let jitter = |y: &[f64]| {
        let d: Vec<f64> = y[20..70].windows(2).map(|w| (w[1] - w[0]).abs()).collect();
        d.iter().sum::<f64>() / d.len() as f64
    };
    let (s, r) = (jitter(&smooth_y), jitter(&raw_y));
    eprintln!(
        "mean step between frames: raw {:.2} mm, smoothed {:.2} mm",
        r * 1e3,
        s * 1e3
    );
    assert!(r > 0.004, "the raw legs follow the jitter: {r}");
    assert!(s < r / 4.0, "smoothed {s} vs raw {r}");
}

#[test]
fn a_scan_earlier_than_the_last_starts_a_new_segment_after_the_old_ones_tail() {
    let (points, _) = walk(Model::Ust10lx, 20);
    let mut p = Pipeline::new(common::models(), config(100.0)).unwrap();
    let mut seen = Vec::new();
    for (k, pts) in points[..10].iter().enumerate() {
        seen.extend_from_slice(p.push_points(&as64(pts), 5000 + k as u64 * 25, 0).unwrap());
    }
    assert_eq!(seen.len(), 6);
    // the sensor's clock restarts
    let out = p.push_points(&as64(&points[10]), 0, 0).unwrap().to_vec();
    assert_eq!(out.len(), 4, "the old segment's last four frames");
    assert!(out.iter().all(|f| f.prediction.segment == 0));
    assert_eq!(out[3].prediction.timestamp_ms, 5225);
    assert_eq!(p.segment(), 1);
    let tail = p.reset().unwrap();
    assert_eq!(tail.len(), 1);
    assert_eq!(
        (tail[0].prediction.segment, tail[0].prediction.timestamp_ms),
        (1, 0)
    );
    // a second reset with no scan between ends nothing more
    assert_eq!(p.segment(), 2);
    assert!(p.reset().unwrap().is_empty());
    assert_eq!(p.segment(), 2);
    assert!(Pipeline::new(common::models(), config(-1.0)).is_err());
    assert!(Pipeline::new(common::models(), config(f64::NAN)).is_err());
}

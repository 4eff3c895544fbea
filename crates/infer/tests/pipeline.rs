//! The pipeline's contract: state carried and reset as specified, bad scans refused without
//! side effects, velocities of a leg moving at a known speed and
//! their agreement with the positions reported.

mod common;

use infer::{Error, Frame, Pipeline, PipelineConfig, ScanInput};
use walker::{Options, Walk};

/// `n` scans of a simulated walk (ranges, sensor time) and its geometry.
fn walk_scans(n: usize, seed: u64) -> (geom::ScanGeometry, u32, Vec<(Vec<u32>, u64)>) {
    let mut walk = Walk::new(&Options {
        seed,
        crop_to_box: false,
        ..Options::default()
    })
    .unwrap();
    let mut out = Vec::new();
    for _ in 0..n {
        let mut ranges = vec![0u32; walk.beam_count()];
        let truth = walk.next_scan(&mut ranges).unwrap();
        out.push((ranges, truth.time_ms as u64));
    }
    (*walk.geometry(), walk.first_step(), out)
}

fn push(
    p: &mut Pipeline,
    g: &geom::ScanGeometry,
    first: u32,
    scan: &(Vec<u32>, u64),
) -> (Frame, Vec<f32>) {
    let input = ScanInput {
        ranges_mm: &scan.0,
        first_step: first,
        last_step: first + scan.0.len() as u32 - 1,
        cluster: 1,
        sensor_time_ms: scan.1,
        host_time_ns: 0,
    };
    let frames = p.push_scan(g, &input).unwrap();
    assert_eq!(frames.len(), 1, "unsmoothed, every scan is final at once");
    let frame = frames[0];
    (frame, p.last_grid().to_vec())
}

/// A pipeline whose every scan is final at once (no smoothing window, the gait graph read
/// without its delay), for scan-by-scan checks.
fn pipeline() -> Pipeline {
    let config = PipelineConfig {
        smoothing_ms: 0.0,
        ..PipelineConfig::default()
    };
    Pipeline::new(common::undelayed(), config).unwrap()
}

#[test]
fn state_is_carried_copied_and_reset() {
    let (g, first, scans) = walk_scans(60, 7);
    let mut a = pipeline();
    let mut saved = None;
    let mut a_out = Vec::new();
    let mut a_gait = Vec::new();
    for (i, s) in scans.iter().enumerate() {
        let (frame, grid) = push(&mut a, &g, first, s);
        a_out.push(grid);
        a_gait.push(frame.prediction.gait.probabilities);
        if i == 29 {
            saved = Some(a.state().clone());
        }
    }
    assert!(!a.state().tracker.is_zero() && !a.state().gait.is_zero());

    // A second pipeline given the saved state continues exactly like the first.
    let mut b = pipeline();
    b.set_state(saved.unwrap()).unwrap();
    for (i, s) in scans.iter().enumerate().skip(30) {
        assert_eq!(push(&mut b, &g, first, s).1, a_out[i], "frame {i}");
    }

    // From zero state the same scan gives other gait probabilities: the state matters. (The
    // gait graph's, as the shipped tracker's residual gain is 0, so its state does not change
    // the grid: see the model card's known limits.)
    let mut fresh = pipeline();
    let late = push(&mut fresh, &g, first, &scans[45]).0;
    let diff = late
        .prediction
        .gait
        .probabilities
        .iter()
        .zip(&a_gait[45])
        .map(|(x, y)| (x - y).abs())
        .fold(0.0f32, f32::max);
    assert!(diff > 1e-3, "carried and zero state agree to {diff}");

    // A reset is a fresh start: same outputs as a new pipeline, next segment, zero state.
    assert!(a.reset().unwrap().is_empty(), "no frame was pending");
    assert_eq!(a.segment(), 1);
    assert!(a.state().tracker.is_zero() && a.state().gait.is_zero());
    let mut c = pipeline();
    for s in &scans[..10] {
        let (fa, ga) = push(&mut a, &g, first, s);
        let (fc, gc) = push(&mut c, &g, first, s);
        assert_eq!(ga, gc);
        assert_eq!((fa.prediction.segment, fc.prediction.segment), (1, 0));
        assert_eq!(fa.prediction.legs, fc.prediction.legs);
    }
    let wrong = b.set_state(infer::State {
        tracker: infer::RecurrentState {
            tensors: vec![vec![0.0; 3]],
        },
        gait: b.state().gait.clone(),
    });
    assert!(matches!(wrong, Err(Error::Input(_))));
}

#[test]
fn bad_scans_are_refused_and_change_nothing() {
    let (g, first, scans) = walk_scans(12, 3);
    let mut a = pipeline();
    let mut b = pipeline();
    for s in &scans[..5] {
        push(&mut a, &g, first, s);
        push(&mut b, &g, first, s);
    }
    let short = &scans[5].0[..100];
    let err = a
        .push_scan(
            &g,
            &ScanInput {
                ranges_mm: short,
                first_step: first,
                last_step: first + scans[5].0.len() as u32 - 1,
                cluster: 1,
                sensor_time_ms: scans[5].1,
                host_time_ns: 0,
            },
        )
        .unwrap_err();
    assert!(
        matches!(
            err,
            Error::BeamCount {
                expected: 682,
                found: 100,
                ..
            }
        ),
        "{err}"
    );
    let outside = a.push_scan(
        &g,
        &ScanInput {
            ranges_mm: &scans[5].0,
            first_step: 0,
            last_step: scans[5].0.len() as u32 - 1,
            cluster: 1,
            sensor_time_ms: scans[5].1,
            host_time_ns: 0,
        },
    );
    assert!(
        matches!(outside, Err(Error::BeamCount { .. })),
        "steps before AMIN"
    );
    for s in &scans[5..] {
        assert_eq!(push(&mut a, &g, first, s).1, push(&mut b, &g, first, s).1);
    }
}

#[test]
fn no_points_nan_and_infinite_points_are_handled() {
    let mut p = pipeline();
    let f = p.push_points(&[], 0, 0).unwrap()[0];
    assert!(
        f.prediction.legs.right.occluded && f.prediction.legs.left.occluded,
        "no support without points"
    );
    assert_eq!(f.points_in_box, 0);
    assert!(f
        .prediction
        .gait
        .probabilities
        .iter()
        .all(|x| x.is_finite()));
    let junk = [
        [f64::NAN, 0.5],
        [f64::INFINITY, 0.6],
        [0.0, 0.0],
        [0.1, f64::NEG_INFINITY],
    ];
    let g = p.push_points(&junk, 25, 0).unwrap()[0];
    assert_eq!(g.points_in_box, 0);
    assert!(g.prediction.legs.right.x.is_finite() && g.prediction.legs.left.y.is_finite());
}

/// Points on the near half of a shin of radius `r` centred at `c`, as a laser at the origin sees it.
fn shin(c: [f64; 2], r: f64, out: &mut Vec<[f64; 2]>) {
    let bearing = c[0].atan2(c[1]);
    for k in -8..=8 {
        let a = bearing + std::f64::consts::PI + f64::from(k) * 0.15;
        out.push([c[0] + r * a.sin(), c[1] + r * a.cos()]);
    }
}

/// Both shins walking away from the walker at `v` m/s, 25 ms apart, from y = 0.45 m for 40 frames
/// (to 0.85 m at 0.4 m/s): the frames of the pipeline as shipped (smoothed, the last ones
/// returned by the reset), each checked for visible legs and identity.
fn walk_away(v: f64) -> Vec<Frame> {
    let mut p = Pipeline::new(common::models(), PipelineConfig::default()).unwrap();
    let mut out = Vec::new();
    for k in 0..40 {
        let t = k as f64 * 25.0;
        let y = 0.45 + v * t / 1000.0;
        let mut pts = Vec::new();
        shin([-0.12, y], 0.05, &mut pts);
        shin([0.12, y + 0.03], 0.05, &mut pts);
        out.extend_from_slice(p.push_points(&pts, t as u64, 0).unwrap());
    }
    out.extend_from_slice(p.reset().unwrap());
    assert_eq!(out.len(), 40);
    let mut frames = Vec::new();
    for (k, f) in out.into_iter().enumerate() {
        assert!(
            !f.prediction.legs.right.occluded && !f.prediction.legs.left.occluded,
            "frame {k}: {f:?}"
        );
        assert!(
            f.prediction.legs.right.x < 0.0 && f.prediction.legs.left.x > 0.0,
            "identity: {f:?}"
        );
        frames.push(f);
    }
    frames
}

/// Mean of both legs' reported forward velocity over `frames`.
fn mean_vy(frames: &[Frame]) -> f64 {
    let sum: f64 = frames
        .iter()
        .map(|f| (f.prediction.legs.right.vy + f.prediction.legs.left.vy) / 2.0)
        .sum();
    sum / frames.len() as f64
}

/// Least-squares slope (m/s) of both legs' mean reported y over `frames`, 25 ms apart.
fn slope_of_positions(frames: &[Frame]) -> f64 {
    let n = frames.len() as f64;
    let t: Vec<f64> = (0..frames.len()).map(|k| k as f64 * 0.025).collect();
    let y: Vec<f64> = frames
        .iter()
        .map(|f| (f.prediction.legs.right.y + f.prediction.legs.left.y) / 2.0)
        .collect();
    let (tm, ym) = (t.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let cov: f64 = t.iter().zip(&y).map(|(a, b)| (a - tm) * (b - ym)).sum();
    let var: f64 = t.iter().map(|a| (a - tm) * (a - tm)).sum();
    cov / var
}

#[test]
fn velocity_of_legs_moving_at_a_known_speed() {
    // Within 2 %: legs that stall where they cross a row of the label grid read 4.9 % low (0.3806 m/s,
    // the ungated tracker of the third set); the shipped models read 0.4006 m/s (the fourth set 0.4026).
    let v = 0.4;
    let frames = walk_away(v);
    let mean = mean_vy(&frames[15..]);
    eprintln!("mean reported vy {mean:.4} m/s for legs walking away at {v} m/s");
    assert!((mean - v).abs() <= 0.02 * v, "mean vy {mean} vs {v}");
}

#[test]
fn reported_velocity_matches_the_reported_positions() {
    // Whatever the models' placement error, the velocity a frame reports must be the rate at which
    // the positions it reports move: the filter's velocity against the slope of its own positions.
    // Measured: 0.4006 m/s reported against a slope of the averaged positions of 0.3985 m/s (0.5 %) with
    // the shipped models; 0.4026 against 0.3998 m/s (0.7 %, unaveraged) with the fourth set (the tracker's
    // gate leaves legs in view to the CNN); 0.3806 against 0.3699 m/s (2.9 %) with the third set, whose ungated tracker stalled legs at grid rows, 0.380 against 0.372 m/s (2.2 %) with an
    // earlier set: within 2 %, so a stall fails.
    let frames = walk_away(0.4);
    let tail = &frames[15..];
    let (mean, slope) = (mean_vy(tail), slope_of_positions(tail));
    eprintln!("mean reported vy {mean:.4} m/s, slope of the reported positions {slope:.4} m/s");
    assert!(
        slope > 0.2,
        "legs walking away must move away: slope {slope} m/s"
    );
    assert!(
        (mean - slope).abs() <= 0.02 * slope,
        "mean reported vy {mean} m/s vs the positions' slope {slope} m/s"
    );
}

//! The walker's turns: off by default without touching the walk, and, when on, stance feet that
//! drift in the walker frame as floor points seen from a frame turning about the laser.

use geom::GaitState;
use walker::{simulate, Options, TurnOptions, Walk};

fn turning(options: &Options, turns: TurnOptions) -> Options {
    Options {
        turns: Some(turns),
        ..options.clone()
    }
}

#[test]
fn turns_are_off_by_default_and_a_zero_turn_changes_nothing_else() {
    assert_eq!(Options::default().turns, None);
    let o = Options {
        frames: 600,
        seed: 12,
        ..Options::default()
    };
    let zero = TurnOptions {
        first_s: 1.0,
        every_s: 5.0,
        angle_deg: 0.0,
        duration_s: 2.0,
        alternate: true,
    };
    let (a, b) = (simulate(&o).unwrap(), simulate(&turning(&o, zero)).unwrap());
    // The same gait (the motion stream), the same hidden legs (clutter and noise streams).
    assert_eq!(a.recording.gait(), b.recording.gait());
    assert_eq!(a.hidden, b.hidden);
    for (p, q) in a.true_centres.iter().zip(&b.true_centres) {
        for (u, v) in p.iter().zip(q) {
            assert!((u - v).abs() < 1e-6, "{p:?} vs {q:?}");
        }
    }
}

#[test]
fn stance_feet_drift_with_the_walkers_yaw_and_swing_feet_catch_up() {
    let mut o = Options {
        seed: 5,
        ..Options::clean()
    };
    // Straight behind the walker, so that only the turns move the feet sideways.
    o.heading.max_target_deg = 0.0;
    for angle_deg in [90.0, -90.0] {
        let turns = TurnOptions {
            first_s: 3.0,
            every_s: 12.0,
            angle_deg,
            duration_s: 4.0,
            alternate: true,
        };
        let (mut straight, mut turned) = (
            Walk::new(&o).unwrap(),
            Walk::new(&turning(&o, turns.clone())).unwrap(),
        );
        let mut ranges = vec![0; straight.beam_count()];
        let mut prev: Option<(walker::Truth, walker::Truth)> = None;
        let (mut checked, mut max_drift) = (0, 0.0f64);
        for _ in 0..1500 {
            let s = straight.next_scan(&mut ranges).unwrap();
            let t = turned.next_scan(&mut ranges).unwrap();
            assert_eq!(s.state, t.state);
            let time_s = t.time_ms / 1000.0;
            assert!((t.walker_heading - turns.heading(time_s)).abs() < 1e-12);
            if let Some((ps, pt)) = prev {
                let dt = (t.time_ms - pt.time_ms) / 1000.0;
                let w0 = turns.yaw_rate(pt.time_ms / 1000.0);
                let w1 = turns.yaw_rate(time_s);
                // Right stance: every phase but LS/RW; left: every phase but RS/LW.
                let stance = [
                    t.state != GaitState::LsRw && pt.state != GaitState::LsRw,
                    t.state != GaitState::RsLw && pt.state != GaitState::RsLw,
                ];
                for (leg, standing) in stance.into_iter().enumerate() {
                    let (a, b) = (pt.centres.legs()[leg], t.centres.legs()[leg]);
                    let (sa, sb) = (ps.centres.legs()[leg], s.centres.legs()[leg]);
                    let drift = [
                        (b[0] - sb[0]) - (a[0] - sa[0]),
                        (b[1] - sb[1]) - (a[1] - sa[1]),
                    ];
                    max_drift = max_drift.max((b[0] - sb[0]).abs());
                    if standing && w0 == w1 {
                        let mid = [(a[0] + b[0]) / 2.0, (a[1] + b[1]) / 2.0];
                        // ẋ = +ω·y, ẏ = −ω·x beyond the straight walk's own motion.
                        let want = [w1 * mid[1] * dt, -w1 * mid[0] * dt];
                        for (got, want) in drift.iter().zip(want) {
                            assert!(
                                (got - want).abs() < 1e-6,
                                "angle {angle_deg}, t {time_s}: drift {drift:?}, want {want:?}"
                            );
                        }
                        checked += usize::from(w1 != 0.0);
                    }
                }
            }
            prev = Some((s, t));
        }
        // 1500 scans of 28 ms hold three 4 s turns, about three quarters of it in stance.
        assert!(checked > 400, "{checked} stance frames checked");
        // Stance feet drift by ω·y·(stance time): tens of centimetres at 22.5°/s.
        assert!(
            (0.08..0.4).contains(&max_drift),
            "largest drift {max_drift}"
        );
    }
}

#[test]
fn turning_walks_keep_their_labels_in_the_box() {
    for seed in [1, 2] {
        let o = Options {
            frames: 5000,
            seed,
            ..Options::default()
        };
        let fast = TurnOptions {
            first_s: 1.0,
            every_s: 4.0,
            angle_deg: 120.0,
            duration_s: 2.0,
            alternate: seed == 1,
        };
        let sim = simulate(&turning(&o, fast)).unwrap();
        for c in sim.recording.centers() {
            for leg in 0..2 {
                let (x, y) = (f64::from(c[2 * leg]), f64::from(c[2 * leg + 1]));
                assert!(o.bbox.contains_with_margin(x, y, o.margin - 1e-6), "{c:?}");
            }
        }
    }
}

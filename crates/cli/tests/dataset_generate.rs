//! `ltgad dataset generate` end to end: the built binary writes a recording folder that the
//! dataset reader reads back, identical to the simulator's output in memory.

use std::path::Path;

mod common;
use common::run as ltgad;

/// `ltgad dataset generate --out DIR` with more arguments.
fn generate(dir: &Path, more: &[&str]) -> std::process::Output {
    let mut args = vec!["dataset", "generate", "--out", dir.to_str().unwrap()];
    args.extend_from_slice(more);
    ltgad(&args)
}

fn rows(dir: &Path, file: &str) -> Vec<String> {
    let text = std::fs::read_to_string(dir.join(file)).unwrap_or_else(|e| panic!("{file}: {e}"));
    text.lines().map(str::to_owned).collect()
}

#[test]
fn generates_a_readable_labelled_recording() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("sim");
    let out = ltgad(&[
        "dataset",
        "generate",
        "--out",
        dir.to_str().unwrap(),
        "--frames",
        "300",
        "--seed",
        "4",
        "--sensor",
        "utm-30lx",
        "--occlusions",
        "--truth",
    ]);
    common::ok(&out);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        stdout.contains("wrote 300 frames") && stdout.contains("UTM-30LX"),
        "{stdout}"
    );

    for file in [
        "laserpoints.csv",
        "centers.csv",
        "gait_states.csv",
        "walker_truth.csv",
    ] {
        assert_eq!(rows(&dir, file).len(), 300, "{file}");
    }
    assert_eq!(rows(&dir, "valid.txt"), ["0 299"]);
    assert_eq!(rows(&dir, "gait_valid.txt"), ["0 299"]);
    assert!(rows(&dir, "gait_states.csv")
        .iter()
        .all(|c| ["1", "2", "3", "4"].contains(&c.as_str())));
    let truth = rows(&dir, "walker_truth.csv");
    assert!(
        truth.iter().all(|r| r.split(',').count() == 6),
        "{}",
        truth[0]
    );

    let back = dataset::read_recording(&dir).unwrap();
    let mut options = walker::Options {
        model: scip::Model::Utm30lx,
        frames: 300,
        seed: 4,
        ..walker::Options::default()
    };
    options.heading.occlusions = true;
    let sim = walker::simulate(&options).unwrap();
    assert_eq!(back.points(), sim.recording.points());
    assert_eq!(back.frame_starts(), sim.recording.frame_starts());
    assert_eq!(back.centers(), sim.recording.centers());
    assert_eq!(back.gait(), sim.recording.gait());
    assert_eq!(back.segments(), sim.recording.segments());
    let hidden_rows = truth
        .iter()
        .filter(|r| r.split(',').skip(4).any(|n| n == "0"))
        .count();
    let hidden = sim.hidden.iter().filter(|h| h[0] || h[1]).count();
    assert_eq!(hidden_rows, hidden);
    assert_eq!(
        walker::read_truth(&dir.join(walker::TRUTH_FILE)).unwrap(),
        walker::truth::truth_rows(&sim),
        "the truth file holds the simulation's true centres and leg points"
    );
}

#[test]
fn options_change_the_output_and_bad_values_are_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let (a, b) = (tmp.path().join("a"), tmp.path().join("b"));
    for (dir, stance) in [(&a, "0.6"), (&b, "0.7")] {
        let out = ltgad(&[
            "dataset",
            "generate",
            "--out",
            dir.to_str().unwrap(),
            "--frames",
            "2000",
            "--clean",
            "--stance",
            stance,
            "--centre-offset",
            "0.015",
        ]);
        common::ok(&out);
    }
    let ds = |dir: &Path| {
        let g = rows(dir, "gait_states.csv");
        g.iter().filter(|c| *c == "1" || *c == "3").count() as f64 / g.len() as f64
    };
    // Double support is 2·(stance − 0.5) of the cycle.
    assert!(
        (ds(&a) - 0.2).abs() < 0.04 && (ds(&b) - 0.4).abs() < 0.04,
        "{} {}",
        ds(&a),
        ds(&b)
    );
    assert!(!a.join("walker_truth.csv").exists());

    let out = ltgad(&[
        "dataset",
        "generate",
        "--out",
        a.to_str().unwrap(),
        "--stance",
        "0.3",
    ]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("gait.stance_fraction") && err.contains("0.3"),
        "{err}"
    );
    let out = ltgad(&[
        "dataset",
        "generate",
        "--out",
        a.to_str().unwrap(),
        "--sensor",
        "XYZ",
    ]);
    assert!(common::failed(&out, 2).contains("UBG-04LX-F01"));
    let out = ltgad(&[
        "dataset",
        "generate",
        "--out",
        a.to_str().unwrap(),
        "--frames",
        "0",
    ]);
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn support_swing_speed_moves_the_legs_and_keeps_the_labels() {
    let tmp = tempfile::tempdir().unwrap();
    let (a, b) = (tmp.path().join("a"), tmp.path().join("b"));
    for (dir, more) in [(&a, vec![]), (&b, vec!["--support-swing-speed", "0.33"])] {
        let mut args = vec![
            "--frames", "400", "--clean", "--seed", "3", "--stance", "0.65",
        ];
        args.extend(more);
        common::ok(&generate(dir, &args));
    }
    assert_eq!(rows(&a, "gait_states.csv"), rows(&b, "gait_states.csv"));
    assert_ne!(rows(&a, "centers.csv"), rows(&b, "centers.csv"));
    assert_ne!(rows(&a, "laserpoints.csv"), rows(&b, "laserpoints.csv"));
    let out = generate(&a, &["--support-swing-speed", "0.6"]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("gait.support_swing_speed") && err.contains("0.6"),
        "{err}"
    );
}

#[test]
fn turn_flags_make_the_walker_turn_as_the_simulator_would() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("turns");
    let out = ltgad(&[
        "dataset",
        "generate",
        "--out",
        dir.to_str().unwrap(),
        "--frames",
        "400",
        "--seed",
        "2",
        "--turn-every",
        "6",
        "--turn-first",
        "2",
        "--turn-deg",
        "-60",
        "--turn-s",
        "3",
        "--turn-same-way",
        "--max-heading-deg",
        "0",
    ]);
    common::ok(&out);
    let back = dataset::read_recording(&dir).unwrap();
    let mut options = walker::Options {
        frames: 400,
        seed: 2,
        turns: Some(walker::TurnOptions {
            first_s: 2.0,
            every_s: 6.0,
            angle_deg: -60.0,
            duration_s: 3.0,
            alternate: false,
        }),
        ..walker::Options::default()
    };
    options.heading.max_target_deg = 0.0;
    let sim = walker::simulate(&options).unwrap();
    assert_eq!(back.centers(), sim.recording.centers());
    assert_eq!(back.points(), sim.recording.points());
    options.turns = None;
    let straight = walker::simulate(&options).unwrap();
    assert_ne!(back.centers(), straight.recording.centers(), "it turned");

    // The turn's shape needs the schedule; a turn faster than the simulator's limit is refused.
    let out = ltgad(&["dataset", "generate", "--out", "x", "--turn-deg", "45"]);
    assert!(common::failed(&out, 2).contains("--turn-every"));
    let out = ltgad(&[
        "dataset",
        "generate",
        "--out",
        dir.to_str().unwrap(),
        "--turn-every",
        "10",
        "--turn-deg",
        "180",
        "--turn-s",
        "1",
    ]);
    assert!(common::failed(&out, 1).contains("turns.angle_deg"));
}

#[test]
fn user_distance_puts_the_walker_that_far_from_the_laser() {
    let tmp = tempfile::tempdir().unwrap();
    let mean_y = |range: &str| {
        let dir = tmp.path().join(range);
        common::ok(&generate(
            &dir,
            &["--frames", "400", "--clean", "--user-distance", range],
        ));
        let ys: Vec<f64> = rows(&dir, "centers.csv")
            .iter()
            .flat_map(|r| {
                let v: Vec<f64> = r.split(',').map(|x| x.parse().unwrap()).collect();
                [v[1], v[3]]
            })
            .collect();
        ys.iter().sum::<f64>() / ys.len() as f64
    };
    let (near, far) = (mean_y("0.45,0.45"), mean_y("0.85,0.85"));
    assert!((far - near - 0.4).abs() < 0.03, "{near} {far}");

    let dir = tmp.path().join("bad");
    let out = generate(&dir, &["--user-distance", "0.5"]);
    assert!(common::failed(&out, 2).contains("MIN,MAX"));
    let out = generate(&dir, &["--user-distance", "0.9,0.6"]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("gait.user_distance"), "{err}");
}

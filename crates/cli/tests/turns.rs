//! Turns end to end: a simulated walk whose walker turns at known times (`ltgad dataset
//! generate --turn-every`), reported by `ltgad report --json` with the shipped models. The
//! simulator's labels must mark exactly the strides that turn and the tracked legs most turns.
//!
//! The walk: 60 s at 96 steps/min (1.25 s strides) straight behind the walker
//! (`--max-heading-deg 0`), turning 90° over 4 s (22.5°/s, 28° per stride) every 12 s from 6 s
//! on, left and right by turns: five turns, each covering about three strides.

use serde_json::Value;

mod common;
use common::run as ltgad;

/// Turn schedule of the simulated walk, s.
const FIRST_S: f64 = 6.0;
const EVERY_S: f64 = 12.0;
const DURATION_S: f64 = 4.0;
const TURNS: usize = 5;
/// Yaw rate during a turn, degrees/s.
const RATE_DEG_S: f64 = 90.0 / DURATION_S;

/// The walker's heading change over `a..b` s, degrees (positive to the left).
fn true_heading(a: f64, b: f64) -> f64 {
    (0..TURNS)
        .map(|k| {
            let start = FIRST_S + k as f64 * EVERY_S;
            let overlap = (b.min(start + DURATION_S) - a.max(start)).max(0.0);
            let sign = if k.is_multiple_of(2) { 1.0 } else { -1.0 };
            sign * RATE_DEG_S * overlap
        })
        .sum()
}

/// The turns a turn list overlaps: for each true turn, whether one of `turns` overlaps it, and
/// how many of `turns` overlap none.
fn matched(turns: &[Value]) -> (Vec<bool>, usize) {
    let span = |t: &Value| (t["start_s"].as_f64().unwrap(), t["end_s"].as_f64().unwrap());
    let overlaps = |t: &Value, k: usize| {
        let (a, b) = span(t);
        let start = FIRST_S + k as f64 * EVERY_S;
        let left = k.is_multiple_of(2);
        a < start + DURATION_S && b > start && (t["direction"] == "left") == left
    };
    let found = (0..TURNS)
        .map(|k| turns.iter().any(|t| overlaps(t, k)))
        .collect();
    let spurious = turns
        .iter()
        .filter(|t| !(0..TURNS).any(|k| overlaps(t, k)))
        .count();
    (found, spurious)
}

/// Strides' `(start, end, heading, exclusion)`.
fn strides(v: &Value) -> Vec<(f64, f64, Option<f64>, String)> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|s| {
            (
                s["start_s"].as_f64().unwrap(),
                s["end_s"].as_f64().unwrap(),
                s["heading_change_deg"].as_f64(),
                s["exclusion"].as_str().unwrap_or("").to_owned(),
            )
        })
        .collect()
}

/// Mean absolute heading error (°) over the strides that have a heading, and how many.
fn heading_error(strides: &[(f64, f64, Option<f64>, String)]) -> (f64, usize) {
    let errors: Vec<f64> = strides
        .iter()
        .filter_map(|(a, b, h, _)| h.map(|h| (h - true_heading(*a, *b)).abs()))
        .collect();
    (
        errors.iter().sum::<f64>() / errors.len() as f64,
        errors.len(),
    )
}

#[test]
fn turning_strides_are_marked_on_the_labels_and_found_on_the_tracked_legs() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("walk");
    let dir = dir.to_str().unwrap();
    let args = [
        "dataset",
        "generate",
        "--out",
        dir,
        "--frames",
        "2150",
        "--seed",
        "8",
        "--cadence",
        "96",
        "--cadence-variation",
        "0",
        "--stance",
        "0.65",
        "--max-heading-deg",
        "0",
        "--turn-every",
        "12",
        "--turn-first",
        "6",
        "--turn-deg",
        "90",
        "--turn-s",
        "4",
    ];
    common::ok(&ltgad(&args));
    let out = ltgad(&["report", "--json", "--data", dir]);
    common::ok(&out);
    let doc: Value = serde_json::from_slice(&out.stdout).expect("JSON on stdout");
    let walk = &doc["walks"][0];

    // The simulator's labels: every stride's heading is the walker's (within 3°; 7° for a
    // stride a turn starts or ends in, as each step's yaw rate is read in its single support
    // alone), so a stride is a turn when the walker turned by more than 20° during it (25°:
    // with a margin for the estimate), and straight strides are not.
    let ann = &walk["vs_annotations"];
    let labelled = strides(&ann["annotated_strides"]);
    assert!(labelled.len() >= 40, "{}", labelled.len());
    let (mut turning, mut straight) = (0, 0);
    for (a, b, h, exclusion) in &labelled {
        let want = true_heading(*a, *b);
        let h = h.unwrap_or_else(|| panic!("labelled stride at {a} s has no heading"));
        let whole = want == 0.0 || (want.abs() - RATE_DEG_S * (b - a)).abs() < 1e-9;
        let tolerance = if whole { 3.0 } else { 7.0 };
        assert!(
            (h - want).abs() < tolerance,
            "stride {a:.2}-{b:.2} s: heading {h:.1}°, the walker turned {want:.1}°"
        );
        if want.abs() > 25.0 {
            assert_eq!(exclusion, "turn", "stride {a:.2} s turned {want:.1}°");
            turning += 1;
        } else if want == 0.0 {
            assert_ne!(exclusion, "turn", "straight stride {a:.2} s: {h:.1}°");
            straight += 1;
        }
    }
    let (mean_error, n) = heading_error(&labelled);
    let (found, spurious) = matched(ann["annotated_turns"].as_array().unwrap());
    let summary = &ann["annotated"];
    eprintln!(
        "labels: {} strides, {turning} turning (> 25°) and {straight} straight checked; \
         {} turns ({} strides) marked, {spurious} spurious; heading error {mean_error:.2}° \
         mean over {n} strides",
        labelled.len(),
        summary["turns"],
        summary["turning_strides"],
    );
    assert!(
        turning >= 2 * TURNS && straight >= 20,
        "{turning} {straight}"
    );
    assert_eq!(found, vec![true; TURNS]);
    assert_eq!(spurious, 0);
    assert_eq!(summary["turns"], TURNS);
    assert!(summary["bouts"].as_u64().unwrap() >= TURNS as u64);

    // The models' phases and tracked legs: most turns found, few false ones. The shipped models (the
    // tracker's gate leaves legs in view to the CNN): 1 spurious, 0 straight strides marked, 4 of 5
    // found, 7.49° heading error; the models before them missed (3, 0, 3 of 5, 16.35°).
    let tracked = strides(&walk["strides"]);
    let (mean_error, n) = heading_error(&tracked);
    let (found, spurious) = matched(walk["turns"].as_array().unwrap());
    let hits = found.iter().filter(|&&f| f).count();
    let false_straight = tracked
        .iter()
        .filter(|(a, b, _, e)| e == "turn" && true_heading(*a, *b) == 0.0)
        .count();
    eprintln!(
        "tracked: {} strides, {} turns ({} strides) marked, {hits} of {TURNS} true turns found, \
         {spurious} spurious, {false_straight} straight strides marked; heading error \
         {mean_error:.2}° mean over {n} strides",
        tracked.len(),
        walk["summary"]["turns"],
        walk["summary"]["turning_strides"],
    );
    assert!(hits >= 4, "{found:?}");
    assert!(spurious <= 1 && false_straight <= 1);
    assert!(mean_error < 8.0, "{mean_error}");
}

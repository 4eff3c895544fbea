//! `ltgad dataset info`, run as the built binary on recordings generated here.

use dataset::{write_recording, Recording, Segment};
use serde_json::Value;
use std::path::Path;

mod common;
use common::run as ltgad;

/// Ten frames (points in frames 2-7), tracking segments 2-4 and 6-7, gait segment 0-5 with codes
/// 0,1,1,2,3,4 then 4 outside the segment.
fn write_fixture(dir: &Path, name: &str, gait: bool) -> String {
    let mut rec = Recording::new(name);
    for i in 0..10 {
        let points = if (2..8).contains(&i) {
            vec![[-0.1, 0.5], [0.1, 0.6]]
        } else {
            vec![]
        };
        rec.push_frame(points, [-0.1, 0.5, 0.1, 0.6]).unwrap();
    }
    rec.set_segments(vec![
        Segment { start: 2, end: 4 },
        Segment { start: 6, end: 7 },
    ])
    .unwrap();
    if gait {
        let codes = vec![0, 1, 1, 2, 3, 4, 4, 0, 0, 0];
        rec.set_gait(codes, vec![Segment { start: 0, end: 5 }])
            .unwrap();
    }
    let folder = dir.join(name);
    write_recording(&folder, &rec).unwrap();
    folder.display().to_string()
}

#[test]
fn json_per_recording_and_total() {
    let dir = tempfile::tempdir().unwrap();
    let a = write_fixture(dir.path(), "a", true);
    let b = write_fixture(dir.path(), "b", false);
    let out = ltgad(&["dataset", "info", &a, &b, "--json"]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "stderr: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: Value = serde_json::from_slice(&out.stdout).expect("stdout is JSON");

    let recs = v["recordings"].as_array().unwrap();
    assert_eq!(recs.len(), 2);
    let a = &recs[0];
    assert_eq!(a["name"], "a");
    assert_eq!(a["has_gait"], true);
    assert_eq!(a["frames"], 10);
    assert_eq!(a["frames_with_points"], 6);
    assert_eq!(a["segments"], 2);
    assert_eq!(a["tracking_frames"], 5);
    assert_eq!(a["gait_segments"], 1);
    assert_eq!(a["gait_labelled_frames"], 5);
    assert_eq!(a["gait_labelled_with_points"], 4);
    assert_eq!(a["classes"]["LDS"]["frames"], 2);
    assert_eq!(a["classes"]["LS/RW"]["share"], 0.2);
    assert_eq!(a["classes"]["RS/LW"]["frames"], 1);
    assert_eq!(recs[1]["has_gait"], false);
    assert_eq!(recs[1]["classes"]["RDS"]["share"], Value::Null);

    let total = &v["total"];
    assert_eq!(total["recordings"], 2);
    assert_eq!(total["frames"], 20);
    assert_eq!(total["segments"], 4);
    assert_eq!(total["tracking_frames"], 10);
    assert_eq!(total["gait_labelled_frames"], 5);
    assert_eq!(total["classes"]["LDS"]["share"], 0.4);
}

#[test]
fn text_table_by_default() {
    let dir = tempfile::tempdir().unwrap();
    let a = write_fixture(dir.path(), "walk_1", true);
    let out = ltgad(&["dataset", "info", &a]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "stderr: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 3, "{text}");
    assert!(lines[0].starts_with("recording"), "{text}");
    let row: Vec<&str> = lines[1].split_whitespace().collect();
    assert_eq!(
        row,
        [
            "walk_1", "10", "2", "5", "1", "5", "4", "40.0", "%", "20.0", "%", "20.0", "%", "20.0",
            "%"
        ]
    );
    assert!(lines[2].starts_with("total "), "{text}");
}

#[test]
fn malformed_recording_exits_1_naming_file_and_line() {
    let dir = tempfile::tempdir().unwrap();
    let good = write_fixture(dir.path(), "good", true);
    let bad = write_fixture(dir.path(), "bad", true);
    let centers = Path::new(&bad).join("centers.csv");
    let mut text = std::fs::read_to_string(&centers).unwrap();
    text = text.replacen("-0.1,0.5,0.1,0.6\n", "-0.1,0.5,0.1\n", 3);
    std::fs::write(&centers, text).unwrap();

    let out = ltgad(&["dataset", "info", &good, &bad]);
    assert_eq!(out.status.code(), Some(1));
    assert!(out.stdout.is_empty(), "nothing printed for a partial set");
    let stderr = String::from_utf8(out.stderr).unwrap();
    let want = format!(
        "{} line 1: 3 values, expected 4 (x_right,y_right,x_left,y_left)",
        centers.display()
    );
    assert!(stderr.contains(&want), "stderr {stderr:?} lacks {want:?}");
}

#[test]
fn a_database_root_stands_for_its_recordings() {
    let dir = tempfile::tempdir().unwrap();
    write_fixture(dir.path(), "b", false);
    write_fixture(dir.path(), "a", true);
    std::fs::create_dir(dir.path().join("notes")).unwrap();
    let out = ltgad(&["dataset", "info", "--json", dir.path().to_str().unwrap()]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "stderr: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    let names: Vec<&str> = v["recordings"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["name"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["a", "b"]);

    let empty = tempfile::tempdir().unwrap();
    let out = ltgad(&["dataset", "info", empty.path().to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1));
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert!(
        stderr.contains("laserpoints.csv: file not found"),
        "{stderr}"
    );
}

#[test]
fn no_folder_is_a_usage_error() {
    let out = ltgad(&["dataset", "info"]);
    assert_eq!(out.status.code(), Some(2));
}

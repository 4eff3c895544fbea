//! Malformed recording folders: every error names the file and line and says what was expected.

mod common;

use common::write_fixture;
use dataset::{read_recording, DatasetError, ErrorKind};

/// Reads the fixture with `file` replaced by `content`; it must fail.
fn fail(file: &str, content: &str) -> (DatasetError, String) {
    let dir = tempfile::tempdir().unwrap();
    write_fixture(dir.path(), Some((file, content)));
    let err = read_recording(dir.path()).expect_err("malformed folder must not read");
    assert_eq!(
        err.path,
        dir.path().join(file),
        "error names the wrong file: {err}"
    );
    let message = err.to_string();
    assert!(
        message.starts_with(&dir.path().join(file).display().to_string()),
        "{message}"
    );
    (err, message)
}

/// Like [`fail`], and the message ends with `tail` (the part after the folder).
fn fail_with(file: &str, content: &str, tail: &str) -> DatasetError {
    let (err, message) = fail(file, content);
    assert!(
        message.ends_with(tail),
        "message {message:?} does not end with {tail:?}"
    );
    err
}

#[test]
fn fixture_itself_reads() {
    let dir = tempfile::tempdir().unwrap();
    write_fixture(dir.path(), None);
    let rec = read_recording(dir.path()).unwrap();
    assert_eq!(rec.frames(), 5);
    assert_eq!(rec.frame_starts(), [0, 0, 2, 5, 6, 6]);
}

#[test]
fn odd_value_count() {
    let err = fail_with(
        "laserpoints.csv",
        "0,0\n1,2,3\n0,0\n0,0\n0,0\n",
        "laserpoints.csv line 2: 3 values, expected an even count (x,y pairs)",
    );
    assert!(matches!(err.kind, ErrorKind::OddValueCount { count: 3 }));
}

#[test]
fn non_numeric_field() {
    let err = fail_with(
        "laserpoints.csv",
        "0,0\n0,0\n0.1,0.5,abc,0.2\n0,0\n0,0\n",
        "laserpoints.csv line 3: field 3 is \"abc\", expected a coordinate in metres",
    );
    assert_eq!(err.line, Some(3));
    fail_with(
        "centers.csv",
        "0,0,0,0\n0,0,0,0\n0,0,0,0\n0,,0,0\n0,0,0,0\n",
        "centers.csv line 4: field 2 is \"\", expected a coordinate in metres",
    );
    fail_with(
        "gait_states.csv",
        "0\n1\n2.5\n3\n0\n",
        "gait_states.csv line 3: field 1 is \"2.5\", expected an integer gait code 0-4",
    );
    fail_with(
        "valid.txt",
        "1 x\n",
        "valid.txt line 1: field 2 is \"x\", expected a frame index (an integer >= 0)",
    );
}

#[test]
fn nan_and_infinity() {
    fail_with("centers.csv", "0,0,0,0\n0,0,NaN,0\n0,0,0,0\n0,0,0,0\n0,0,0,0\n", "centers.csv line 2: field 3 is NaN, expected a finite number (unlabelled centres are 0,0,0,0)");
    fail_with(
        "laserpoints.csv",
        "0,0\n0,0\n0.1,inf\n0,0\n0,0\n",
        "laserpoints.csv line 3: field 2 is inf, expected a finite number (a no-point is 0,0)",
    );
    fail_with("laserpoints.csv", "0,0\n0,0\n0.1,0.2,nan,0.5\n0,0\n0,0\n", "laserpoints.csv line 3: fields 3 and 4 are NaN,0.5: a point needs two numbers, a no-point is NaN,NaN or 0,0");
}

#[test]
fn nan_pairs_are_no_points() {
    let dir = tempfile::tempdir().unwrap();
    write_fixture(
        dir.path(),
        Some((
            "laserpoints.csv",
            "nan,nan\n0.1,0.2,NaN,NaN\n0,0\n0,0\n0,0\n",
        )),
    );
    let rec = read_recording(dir.path()).unwrap();
    assert_eq!(rec.points(), [[0.1, 0.2]]);
    assert_eq!(rec.frame_starts(), [0, 0, 1, 1, 1, 1]);
}

#[test]
fn centres_need_four_values() {
    let err = fail_with(
        "centers.csv",
        "0,0,0,0\n0,0,0,0\n0,0,0,0,0\n0,0,0,0\n0,0,0,0\n",
        "centers.csv line 3: 5 values, expected 4 (x_right,y_right,x_left,y_left)",
    );
    assert!(matches!(
        err.kind,
        ErrorKind::ValueCount {
            count: 5,
            expected: 4,
            ..
        }
    ));
    fail_with(
        "centers.csv",
        "0,0,0,0\n0,0,0\n0,0,0,0\n0,0,0,0\n0,0,0,0\n",
        "centers.csv line 2: 3 values, expected 4 (x_right,y_right,x_left,y_left)",
    );
}

#[test]
fn row_counts_must_agree() {
    let (err, _) = fail("centers.csv", "0,0,0,0\n0,0,0,0\n0,0,0,0\n0,0,0,0\n");
    assert_eq!(err.line, None);
    assert!(
        err.to_string().ends_with(
            "centers.csv: 4 rows, but laserpoints.csv has 5 (every file has one row per frame)"
        ),
        "{err}"
    );
    fail_with("gait_states.csv", "0\n0\n0\n0\n0\n0\n", "gait_states.csv line 6: more rows than the 5 of laserpoints.csv (every file has one row per frame)");
}

#[test]
fn gait_code_out_of_range() {
    let text = "gait code 5, expected 0 (unlabelled) or 1-4 (1 LDS, 2 LS/RW, 3 RDS, 4 RS/LW)";
    let err = fail_with(
        "gait_states.csv",
        "0\n1\n5\n3\n0\n",
        &format!("gait_states.csv line 3: {text}"),
    );
    assert!(matches!(err.kind, ErrorKind::GaitCode { code: 5 }));
    let err = fail("gait_states.csv", "0\n1\n2\n-1\n0\n").0;
    assert!(matches!(err.kind, ErrorKind::GaitCode { code: -1 }));
    assert_eq!(err.line, Some(4));
    fail_with(
        "gait_states.csv",
        "0\n1\n2,3\n3\n0\n",
        "gait_states.csv line 3: 2 values, expected 1 (one gait code per row)",
    );
}

#[test]
fn ranges_past_the_end_reversed_or_overlapping() {
    fail_with("valid.txt", "1 5\n", "valid.txt line 1: range 1-5 ends after the last frame, expected end < 5 (the recording has 5 frames)");
    fail_with("gait_valid.txt", "0 1\n3 2\n", "gait_valid.txt line 2: range 3-2 starts after it ends, expected start <= end (both inclusive)");
    fail_with("valid.txt", "0,2\n2,3\n", "valid.txt line 2: range 2-3 overlaps or precedes range 0-2 on line 1, expected ascending ranges that do not overlap");
    fail_with(
        "valid.txt",
        "1 2 3\n",
        "valid.txt line 1: 3 fields, expected two frame indices `start end` or `start,end`",
    );
}

#[test]
fn empty_line_inside_a_file() {
    fail_with("centers.csv", "0,0,0,0\n0,0,0,0\n\n0,0,0,0\n0,0,0,0\n0,0,0,0\n", "centers.csv line 3: empty line inside the file, expected one row per frame (only trailing empty lines are allowed)");
}

#[test]
fn missing_files() {
    let dir = tempfile::tempdir().unwrap();
    write_fixture(dir.path(), None);
    std::fs::remove_file(dir.path().join("gait_valid.txt")).unwrap();
    let err = read_recording(dir.path()).unwrap_err();
    assert_eq!(err.path, dir.path().join("gait_valid.txt"));
    assert!(err.to_string().ends_with("file not found (gait_states.csv and gait_valid.txt come together, and the other one exists)"), "{err}");
    std::fs::remove_file(dir.path().join("gait_states.csv")).unwrap();
    let rec = read_recording(dir.path()).expect("both gait files absent is fine");
    assert_eq!((rec.gait(), rec.gait_segments().len()), (None, 0));
    std::fs::remove_file(dir.path().join("valid.txt")).unwrap();
    let err = read_recording(dir.path()).unwrap_err();
    assert_eq!(err.path, dir.path().join("valid.txt"));
    assert!(matches!(err.kind, ErrorKind::Missing { .. }));
    let err = read_recording(dir.path().join("nope")).unwrap_err();
    assert!(matches!(err.kind, ErrorKind::NotAFolder));
    assert!(
        err.to_string().contains("nope: not a recording folder"),
        "{err}"
    );
}

#[test]
fn not_utf8() {
    let dir = tempfile::tempdir().unwrap();
    write_fixture(dir.path(), None);
    std::fs::write(dir.path().join("gait_states.csv"), b"0\n1\n\xff\n3\n0\n").unwrap();
    let err = read_recording(dir.path()).unwrap_err();
    assert_eq!(
        (err.path, err.line),
        (dir.path().join("gait_states.csv"), Some(3))
    );
}

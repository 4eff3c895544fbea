//! period.txt: the optional frame period of a recording, written and read back, and refused when
//! it is not one number of milliseconds from 1 to 10000.

use dataset::{read_recording, write_recording, Recording};

fn one_frame() -> Recording {
    let mut rec = Recording::new("walk");
    rec.push_frame([[0.1, 0.5]], [0.0; 4]).unwrap();
    rec.set_segments(vec![dataset::Segment { start: 0, end: 0 }])
        .unwrap();
    rec
}

#[test]
fn a_period_is_written_and_read_back() {
    let dir = tempfile::tempdir().unwrap();
    let mut rec = one_frame();
    rec.set_period_ms(Some(27.77)).unwrap();
    write_recording(dir.path(), &rec).unwrap();
    assert_eq!(
        std::fs::read_to_string(dir.path().join("period.txt")).unwrap(),
        "27.77\n"
    );
    assert_eq!(read_recording(dir.path()).unwrap().period_ms(), Some(27.77));
    // Written again without a period, the old file goes: the folder says what the recording says.
    rec.set_period_ms(None).unwrap();
    write_recording(dir.path(), &rec).unwrap();
    assert!(!dir.path().join("period.txt").exists());
    assert_eq!(read_recording(dir.path()).unwrap().period_ms(), None);
}

#[test]
fn a_header_line_is_allowed() {
    let dir = tempfile::tempdir().unwrap();
    write_recording(dir.path(), &one_frame()).unwrap();
    std::fs::write(dir.path().join("period.txt"), "period_ms\r\n25\r\n").unwrap();
    assert_eq!(read_recording(dir.path()).unwrap().period_ms(), Some(25.0));
}

#[test]
fn a_bad_period_names_the_file_line_and_value() {
    let dir = tempfile::tempdir().unwrap();
    write_recording(dir.path(), &one_frame()).unwrap();
    for (text, line, shown) in [
        ("0\n", 1, "\"0\""),
        ("-25\n", 1, "\"-25\""),
        ("inf\n", 1, "\"inf\""),
        ("1e308\n", 1, "\"1e308\""),
        ("0.2\n", 1, "\"0.2\""),
        ("", 1, "\"\""),
        ("25\n28\n", 2, "\"28\""),
        ("25 ms\n", 1, "\"25 ms\""),
    ] {
        std::fs::write(dir.path().join("period.txt"), text).unwrap();
        let e = read_recording(dir.path()).unwrap_err().to_string();
        assert!(
            e.contains(&format!("period.txt line {line}: field 1 is {shown}"))
                && e.contains("milliseconds"),
            "{text:?}: {e}"
        );
    }
}

#[test]
fn a_recording_refuses_a_period_that_is_not_plausible() {
    let mut rec = one_frame();
    for bad in [0.0, -1.0, f64::NAN, f64::INFINITY, 1e308, 0.5, 10_001.0] {
        assert!(rec.set_period_ms(Some(bad)).is_err(), "{bad}");
    }
    assert_eq!(rec.period_ms(), None);
}

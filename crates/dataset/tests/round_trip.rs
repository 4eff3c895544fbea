//! Writing then reading gives back the same recording, bit for bit; the reader tolerates headers,
//! CRLF, trailing empty lines and both range syntaxes.

mod common;

use common::{write_fixture, FILES};
use dataset::{read_recording, write_recording, Recording, RecordingParts, Segment};

/// A deterministic generator of awkward finite floats (no external randomness).
struct Bits(u64);

impl Bits {
    fn next(&mut self) -> u32 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 32) as u32
    }

    /// Any finite f32: random bit patterns (subnormals, huge values, -0) and walker-range values.
    fn float(&mut self) -> f32 {
        loop {
            let bits = self.next();
            let v = if bits.is_multiple_of(3) {
                f32::from_bits(self.next())
            } else {
                (bits as f32 / u32::MAX as f32) * 2.0 - 1.0
            };
            if v.is_finite() {
                return v;
            }
        }
    }
}

fn bits<const N: usize>(rows: &[[f32; N]]) -> Vec<[u32; N]> {
    rows.iter().map(|r| r.map(f32::to_bits)).collect()
}

fn generated(frames: usize) -> Recording {
    let mut g = Bits(7);
    let mut rec = Recording::new("generated");
    for i in 0..frames - 1 {
        let n = (g.next() % 40) as usize * usize::from(i % 5 != 0);
        let points: Vec<[f32; 2]> = (0..n)
            .map(|_| [g.float(), g.float()])
            .filter(|&[x, y]| !(x == 0.0 && y == 0.0))
            .collect();
        rec.push_frame(points, [g.float(), g.float(), g.float(), g.float()])
            .unwrap();
    }
    // The smallest point that is not padding: x = -0 and a subnormal y.
    rec.push_frame([[-0.0, 1e-45]], [0.0; 4]).unwrap();
    let codes = (0..frames).map(|_| (g.next() % 5) as u8).collect();
    let gait_segments = vec![
        Segment { start: 3, end: 3 },
        Segment {
            start: 5,
            end: 40.min(frames - 1),
        },
    ];
    rec.set_gait(codes, gait_segments).unwrap();
    rec.set_segments(vec![
        Segment { start: 0, end: 9 },
        Segment {
            start: 12,
            end: frames - 1,
        },
    ])
    .unwrap();
    rec
}

#[test]
fn write_then_read_is_identical() {
    let rec = generated(200);
    rec.validate().unwrap();
    let dir = tempfile::tempdir().unwrap();
    let folder = dir.path().join("generated");
    write_recording(&folder, &rec).unwrap();
    let back = read_recording(&folder).unwrap();
    assert_eq!(back.name(), "generated");
    assert_eq!(bits(back.points()), bits(rec.points()), "points differ");
    assert_eq!(back.frame_starts(), rec.frame_starts());
    assert_eq!(bits(back.centers()), bits(rec.centers()), "centres differ");
    assert_eq!(back.gait(), rec.gait());
    assert_eq!(back.segments(), rec.segments());
    assert_eq!(back.gait_segments(), rec.gait_segments());
    assert_eq!(back, rec);

    // Every row is padded to the widest frame, like the original files.
    let text = std::fs::read_to_string(folder.join("laserpoints.csv")).unwrap();
    let width = 2 * rec.max_points();
    assert!(width > 0);
    assert_eq!(text.lines().count(), 200);
    assert!(
        text.lines().all(|l| l.split(',').count() == width),
        "rows not padded to {width} values"
    );
}

#[test]
fn empty_frames_and_no_gait() {
    let mut rec = Recording::new("empty");
    for _ in 0..3 {
        rec.push_frame([[0.0, 0.0], [f32::NAN, f32::NAN]], [0.0; 4])
            .unwrap();
    }
    assert_eq!(rec.points().len(), 0);
    let dir = tempfile::tempdir().unwrap();
    write_fixture(dir.path(), None);
    write_recording(dir.path(), &rec).unwrap();
    assert_eq!(
        std::fs::read_to_string(dir.path().join("laserpoints.csv")).unwrap(),
        "0,0\n0,0\n0,0\n"
    );
    assert!(
        !dir.path().join("gait_states.csv").exists(),
        "stale gait files must go"
    );
    assert!(!dir.path().join("gait_valid.txt").exists());
    let back = read_recording(dir.path()).unwrap();
    assert_eq!(
        (back.frames(), back.gait(), back.segments().len()),
        (3, None, 0)
    );
    assert_eq!(renamed(back, rec.name()), rec);
}

/// `rec` called `name` (the reader names a recording after its folder).
fn renamed(mut rec: Recording, name: &str) -> Recording {
    rec.set_name(name);
    rec
}

/// A change that breaks one rule of a recording.
type Change = Box<dyn FnOnce(&mut RecordingParts)>;

/// The error `Recording::from_parts` gives for `generated(20)` changed by `change`.
fn refused(change: impl FnOnce(&mut RecordingParts)) -> String {
    let mut parts = generated(20).into_parts();
    change(&mut parts);
    match Recording::from_parts(parts) {
        Ok(_) => panic!("an invalid recording was accepted"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn invalid_recordings_are_refused_naming_the_field() {
    let ok = Recording::from_parts(generated(20).into_parts()).unwrap();
    assert_eq!(
        ok,
        generated(20),
        "into_parts then from_parts changes nothing"
    );
    assert_eq!(
        Recording::from_parts(RecordingParts::default()).unwrap(),
        Recording::default(),
        "no frames at all is consistent"
    );
    let cases: [(&str, Change); 9] = [
        (
            "invalid recording: points: frame 1 has the point (0, 0); points must be finite and not 0,0 (padding)",
            Box::new(|p| p.points[0] = [0.0, 0.0]), // frame 0 has no points
        ),
        (
            "invalid recording: frame_starts decrease at frame 3",
            Box::new(|p| p.frame_starts[3] = p.frame_starts[4] + 1),
        ),
        (
            "invalid recording: frame_starts must run from 0 to points.len()",
            Box::new(|p| {
                p.points.pop();
            }),
        ),
        (
            "invalid recording: centers: 19 centre rows for 20 frames",
            Box::new(|p| {
                p.centers.pop();
            }),
        ),
        (
            "invalid recording: centers: frame 2 has a centre that is not finite",
            Box::new(|p| p.centers[2][1] = f32::INFINITY),
        ),
        (
            "invalid recording: gait: frame 4: gait code 9, expected 0 (unlabelled) or 1-4",
            Box::new(|p| p.gait.as_mut().unwrap()[4] = 9),
        ),
        (
            "invalid recording: gait_segments without gait codes",
            Box::new(|p| p.gait = None),
        ),
        (
            "invalid recording: segments: segment 3: range 15-30 ends after the last frame",
            Box::new(|p| p.segments.push(Segment { start: 15, end: 30 })),
        ),
        (
            "invalid recording: gait_segments: segment 2: range 2-3 overlaps or precedes range 3-3",
            Box::new(|p| p.gait_segments[1] = Segment { start: 2, end: 3 }),
        ),
    ];
    for (want, change) in cases {
        let got = refused(change);
        assert!(
            got.starts_with(want),
            "{got:?} does not start with {want:?}"
        );
    }
}

#[test]
fn setters_and_push_frame_refuse_what_breaks_the_rules() {
    let mut rec = generated(20);
    let before = rec.clone();
    let err = rec
        .set_segments(vec![
            Segment { start: 4, end: 8 },
            Segment { start: 8, end: 9 },
        ])
        .unwrap_err();
    assert!(
        err.to_string()
            .starts_with("invalid recording: segments: segment 2: range 8-9 overlaps"),
        "{err}"
    );
    let err = rec.set_gait(vec![1; 19], vec![]).unwrap_err();
    assert_eq!(
        err.to_string(),
        "invalid recording: gait: 19 gait codes for 20 frames"
    );
    let err = rec
        .push_frame([[0.1, f32::INFINITY]], [0.0; 4])
        .unwrap_err();
    assert!(
        err.to_string()
            .contains("points: frame 20 has the point (0.1, inf)"),
        "{err}"
    );
    let err = rec.push_frame([], [f32::NAN, 0.0, 0.0, 0.0]).unwrap_err();
    assert!(err.to_string().contains("centers: frame 20"), "{err}");
    assert_eq!(
        rec, before,
        "a refused change leaves the recording as it was"
    );
    rec.push_frame([[0.1, 0.5]], [0.0; 4]).unwrap();
    assert_eq!(
        rec.gait().unwrap().len(),
        21,
        "a pushed frame is unlabelled"
    );
    rec.validate().unwrap();
}

#[test]
fn headers_crlf_and_trailing_empty_lines() {
    let plain = tempfile::tempdir().unwrap();
    write_fixture(plain.path(), None);
    let want = read_recording(plain.path()).unwrap();

    let fancy = tempfile::tempdir().unwrap();
    for (name, text) in FILES {
        let header = match name {
            "laserpoints.csv" => "x1,y1,x2,y2,x3,y3",
            "centers.csv" => "x_right,y_right,x_left,y_left",
            "gait_states.csv" => "gait_state",
            _ => "start end",
        };
        let body = text.replace('\n', "\r\n");
        std::fs::write(
            fancy.path().join(name),
            format!("{header}\r\n{body}\r\n  \r\n\n"),
        )
        .unwrap();
    }
    let got = read_recording(fancy.path()).unwrap();
    assert_eq!(renamed(got, want.name()), want);
}

#[test]
fn both_range_syntaxes() {
    let spaces = tempfile::tempdir().unwrap();
    write_fixture(spaces.path(), Some(("gait_valid.txt", "0 2\n3\t4\n")));
    let commas = tempfile::tempdir().unwrap();
    write_fixture(commas.path(), Some(("gait_valid.txt", "0,2\n3, 4\n")));
    let want = vec![Segment { start: 0, end: 2 }, Segment { start: 3, end: 4 }];
    assert_eq!(read_recording(spaces.path()).unwrap().gait_segments(), want);
    assert_eq!(read_recording(commas.path()).unwrap().gait_segments(), want);
}

//! The real LTGAD recordings: `$LTGAD_REAL_DATA`, or `../shared/data/ltgad-real` beside the
//! repository. Ignored by default (a test that finds nothing must not pass); `.ci/run` runs them
//! with `--include-ignored` where the recordings are, and there they fail without them.

use dataset::{read_recording, write_recording, Recording, Summary};
use std::path::PathBuf;

fn real_recordings() -> Vec<Recording> {
    let root = dataset::testdata::real_data(env!("CARGO_MANIFEST_DIR"));
    let mut dirs: Vec<PathBuf> = std::fs::read_dir(&root)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_dir())
        .collect();
    dirs.sort();
    let recordings: Vec<Recording> = dirs
        .iter()
        .map(|d| read_recording(d).unwrap_or_else(|e| panic!("{e}")))
        .collect();
    assert_eq!(recordings.len(), 7, "the seven published recordings");
    recordings
}

#[test]
#[ignore = "needs the real LTGAD recordings ($LTGAD_REAL_DATA); .ci/run runs it where they are"]
fn totals_match_the_published_counts() {
    let recordings = real_recordings();
    let summaries: Vec<Summary> = recordings.iter().map(Summary::of).collect();
    let total = Summary::total(&summaries);
    assert_eq!(total.tracking_frames, 17_822);
    assert_eq!(total.segments, 26);
    assert_eq!(total.gait_labelled_frames, 8_297);
    assert_eq!(total.gait_labelled_with_points, 7_577);
    let shares: Vec<String> = total
        .classes()
        .iter()
        .map(|(_, _, s)| format!("{:.1}", 100.0 * s.unwrap()))
        .collect();
    assert_eq!(shares, ["19.0", "32.1", "18.1", "30.7"]);
    let p11_3 = recordings
        .iter()
        .position(|r| r.name() == "p11_3.a")
        .unwrap();
    assert!(
        recordings[p11_3].gait().is_none(),
        "p11_3.a has no gait_states.csv"
    );
    assert_eq!(summaries[p11_3].gait_labelled_frames, 0);
}

#[test]
#[ignore = "needs the real LTGAD recordings ($LTGAD_REAL_DATA); .ci/run runs it where they are"]
fn walker_frame_conventions_hold() {
    let recordings = real_recordings();
    let (mut tracking, mut right_negative, mut labelled, mut labelled_right_negative) =
        (0, 0, 0, 0);
    for rec in &recordings {
        let in_segments = |list: &[dataset::Segment], i: usize| list.iter().any(|s| s.contains(i));
        for i in 0..rec.frames() {
            let [xr, _, xl, _] = rec.centers()[i];
            if in_segments(rec.segments(), i) {
                tracking += 1;
                assert!(
                    rec.centers()[i] != [0.0; 4],
                    "{} frame {i}: tracking frame without centres",
                    rec.name()
                );
                assert!(
                    xr < xl,
                    "{} frame {i}: right leg not right of the left leg",
                    rec.name()
                );
                right_negative += usize::from(xr < 0.0);
            } else {
                assert!(
                    !rec.has_points(i),
                    "{} frame {i}: points outside valid.txt",
                    rec.name()
                );
            }
            if in_segments(rec.gait_segments(), i) && rec.gait_state(i).is_some() {
                labelled += 1;
                labelled_right_negative += usize::from(xr < 0.0);
            }
        }
    }
    let tracking_share = right_negative as f64 / tracking as f64;
    let labelled_share = labelled_right_negative as f64 / labelled as f64;
    eprintln!(
        "right leg at x < 0: {right_negative}/{tracking} tracking frames ({:.2} %), \
         {labelled_right_negative}/{labelled} gait-labelled frames ({:.2} %)",
        100.0 * tracking_share,
        100.0 * labelled_share
    );
    assert!(
        tracking_share > 0.97 && labelled_share > 0.97,
        "{tracking_share} {labelled_share}"
    );
}

#[test]
#[ignore = "needs the real LTGAD recordings ($LTGAD_REAL_DATA); .ci/run runs it where they are"]
fn real_recordings_round_trip() {
    let recordings = real_recordings();
    let dir = tempfile::tempdir().unwrap();
    for rec in &recordings {
        let folder = dir.path().join(rec.name());
        write_recording(&folder, rec).unwrap();
        let back = read_recording(&folder).unwrap();
        assert_eq!(&back, rec, "{}", rec.name());
        let bits = |r: &Recording| {
            r.points()
                .iter()
                .flatten()
                .map(|v| v.to_bits())
                .collect::<Vec<_>>()
        };
        assert_eq!(bits(&back), bits(rec), "{}", rec.name());
    }
}

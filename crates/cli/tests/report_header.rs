//! What the top of a report says: the patient and session (`ltgad run --patient --session`, kept in
//! the recording, carried by `replay`, overridden by `ltgad report --patient --session`), SIMULATED
//! for the built-in simulator's walks, the measured accuracy of each parameter with a caveat where
//! it misses its target, and references printed in full.

use serde_json::Value;

mod common;
use common::{failed, json, ok, run as ltgad};

fn report_json(file: &str, extra: &[&str]) -> Value {
    let mut args = vec!["report", file, "--json"];
    args.extend_from_slice(extra);
    json(&args)
}

#[test]
fn the_report_names_the_patient_and_says_simulated() {
    let tmp = tempfile::tempdir().unwrap();
    let path = tmp.path().join("walk.mcap");
    common::record_simulated(
        &path,
        150,
        &["--patient", " P-017 ", "--session", "week 3, with rollator"],
    );
    let walk = path.to_str().unwrap();
    let info = ltgad(&["recording", "info", walk]);
    let text = String::from_utf8_lossy(&info.stdout).into_owned();
    ok(&info);
    assert!(text.contains("patient     P-017\n"), "{text}");
    assert!(
        text.contains("session     week 3, with rollator\n"),
        "{text}"
    );

    let doc = report_json(walk, &[]);
    let about = &doc["walks"][0]["recording"];
    assert_eq!(about["patient"], "P-017");
    assert_eq!(about["session"], "week 3, with rollator");
    assert_eq!(about["simulated"], true);
    assert!(about["sensor"].as_str().unwrap().contains("H1006327"));
    // One entry per measured parameter, a caveat exactly where the target is missed.
    let accuracy = doc["accuracy"].as_array().unwrap();
    let names: Vec<&str> = accuracy
        .iter()
        .map(|a| a["parameter"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["cadence", "double support", "stride time"]);
    for a in accuracy {
        let met = a["met"].as_u64().unwrap() as f64 / a["of"].as_u64().unwrap() as f64;
        assert_eq!(a["meets_target"], met >= 5.0 / 6.0 - 1e-9, "{a}");
        assert_eq!(a["caveat"].is_null(), a["meets_target"] == true, "{a}");
    }
    let overridden = report_json(walk, &["--patient", "P-018"]);
    let about = &overridden["walks"][0]["recording"];
    assert_eq!(about["patient"], "P-018");
    assert_eq!(about["session"], "week 3, with rollator");

    let html = tmp.path().join("report.html");
    ok(&ltgad(&[
        "report",
        walk,
        "--out",
        html.to_str().unwrap(),
        "--session",
        "after physiotherapy",
    ]));
    let page = std::fs::read_to_string(&html).unwrap();
    assert!(page.contains("<title>SIMULATED Gait report"), "title");
    assert!(page.contains("<h1>SIMULATED Gait report</h1>"));
    assert!(page.contains("<td><b>Patient</b></td><td>P-017</td>"));
    assert!(page.contains("<td><b>Session</b></td><td>after physiotherapy</td>"));
    for a in accuracy {
        let cell = format!(
            "within {} on {} of {}</td>",
            a["target"].as_str().unwrap(),
            a["met"],
            a["of"]
        );
        assert!(page.contains(&cell), "{cell}");
        if let Some(caveat) = a["caveat"].as_str() {
            assert!(page.contains(caveat), "caveat missing: {caveat}");
        }
    }
    assert!(page.contains("National Technical University of Athens"));
    assert!(!page.contains("method.md") && !page.contains("model card"));

    // A replay is still the same patient, and still simulated.
    let again = tmp.path().join("again.mcap");
    ok(&ltgad(&[
        "replay",
        walk,
        "--record",
        again.to_str().unwrap(),
    ]));
    let doc = report_json(again.to_str().unwrap(), &[]);
    let about = &doc["walks"][0]["recording"];
    assert_eq!(about["patient"], "P-017");
    assert_eq!(about["simulated"], true);
    assert!(about["source"].as_str().unwrap().starts_with("replay of"));
}

#[test]
fn a_recording_without_a_patient_says_so() {
    let tmp = tempfile::tempdir().unwrap();
    let mcap = tmp.path().join("walk.mcap");
    common::record_simulated(&mcap, 60, &[]);
    let doc = report_json(mcap.to_str().unwrap(), &[]);
    let about = &doc["walks"][0]["recording"];
    assert!(
        about["patient"].is_null() && about["session"].is_null(),
        "{about}"
    );
    let html = tmp.path().join("r.html");
    ok(&ltgad(&[
        "report",
        mcap.to_str().unwrap(),
        "--out",
        html.to_str().unwrap(),
    ]));
    let page = std::fs::read_to_string(&html).unwrap();
    assert!(page.contains("<td><b>Patient</b></td><td>(not given)</td>"));
}

#[test]
fn patient_and_session_are_checked() {
    let e = failed(&ltgad(&["run", "--simulate", "--patient", "P-1"]), 2);
    assert!(e.contains("--record"), "{e}");
    for bad in ["", "two\nlines"] {
        let e = failed(&ltgad(&["report", "x.mcap", "--json", "--patient", bad]), 2);
        assert!(e.contains("one line of text"), "{e}");
    }
}

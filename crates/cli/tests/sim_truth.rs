//! A simulated run can be scored: `ltgad run --simulate --record` keeps the simulated walker's
//! true legs and phase of every scan on `/truth`, `replay` carries them on, and `ltgad report`
//! compares the predicted phases with them (`vs_annotations.reference = "simulator_truth"`). The
//! simulator's default walk has a stance share of 0.6, so 2 · 0.6 − 1 = 20 % double support.

mod common;
use common::{json, ok, run as ltgad};

#[test]
fn a_simulated_run_is_scored_against_the_simulators_truth() {
    let tmp = tempfile::tempdir().unwrap();
    let path = tmp.path().join("walk.mcap");
    common::record_simulated(&path, 900, &["--seed", "4"]);
    let walk = path.to_str().unwrap();
    let info = json(&["recording", "info", walk, "--json"]);
    assert_eq!(info["scans"], 900, "{info}");
    assert_eq!(info["truth"], 900, "every scan has its truth: {info}");

    let doc = json(&["report", walk, "--json"]);
    let w = &doc["walks"][0];
    let c = &w["vs_annotations"];
    assert_eq!(c["reference"], "simulator_truth", "{c}");
    assert_eq!(c["frames"], 900);
    let truth = &c["annotated"];
    let ds = truth["double_support_pct"]["mean"].as_f64().unwrap();
    assert!(
        (ds - 20.0).abs() <= 1.0,
        "true double support {ds} % vs 20 %"
    );
    let cadence = truth["cadence_steps_per_min"].as_f64().unwrap();
    assert!((60.0..=120.0).contains(&cadence), "true cadence {cadence}");
    assert!(truth["strides"].as_u64().unwrap() >= 10, "{truth}");
    // The walk's own decoder is among those compared, and its parameters are the walk's.
    let key = w["decoder_key"].as_str().unwrap();
    let mine = &c["decoders"][key];
    assert_eq!(
        mine["summary"]["cadence_steps_per_min"], w["summary"]["cadence_steps_per_min"],
        "{key}"
    );

    // The HTML says what it is compared with.
    let html = tmp.path().join("r.html");
    ok(&ltgad(&["report", walk, "--out", html.to_str().unwrap()]));
    let page = std::fs::read_to_string(&html).unwrap();
    assert!(page.contains("Against the simulator's truth"));

    // A replay keeps the truth, unchanged.
    let again = tmp.path().join("again.mcap");
    ok(&ltgad(&[
        "replay",
        walk,
        "--record",
        again.to_str().unwrap(),
    ]));
    let doc = json(&["report", again.to_str().unwrap(), "--json"]);
    assert_eq!(doc["walks"][0]["vs_annotations"]["annotated"], *truth);
}

#[test]
fn a_sensor_recording_has_no_truth() {
    let tmp = tempfile::tempdir().unwrap();
    let sim = common::Sim::start(&["--tcp", "127.0.0.1:0", "--scene", "walker"]);
    let walk = tmp.path().join("walk.mcap");
    ok(&ltgad(&[
        "run",
        "--tcp",
        sim.addr(),
        "--scans",
        "200",
        "--record",
        walk.to_str().unwrap(),
    ]));
    let info = json(&["recording", "info", walk.to_str().unwrap(), "--json"]);
    assert_eq!(info["truth"], 0, "{info}");
    let doc = json(&["report", walk.to_str().unwrap(), "--json"]);
    assert!(doc["walks"][0]["vs_annotations"].is_null());
}

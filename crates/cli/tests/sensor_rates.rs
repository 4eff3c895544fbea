//! Every sensor the driver supports, at its own scan rate: a simulated walk of each model
//! (`ltgad dataset generate --sensor S`, which writes the sensor's period) reported by
//! `ltgad report --data` gets its phases right and its cadence. The gait network was trained
//! on 25 ms frames; the runtime runs it at that period whatever the sensor's (before, the
//! URG-04LX's 100 ms scans read at chance level, 23 %).

mod common;

use common::json;

/// Phase accuracy (%) of the report's default decoder against the walk's annotations, its
/// cadence, and the frame period the report used.
fn phases_of(sensor: &str, dir: &std::path::Path) -> (f64, f64, f64) {
    let out = dir.join(sensor);
    let out = out.to_str().unwrap();
    common::ok(&common::run(&[
        "dataset",
        "generate",
        "--sensor",
        sensor,
        "--frames",
        "1500",
        "--seed",
        "21",
        "--cadence",
        "90",
        "--cadence-variation",
        "0",
        "--out",
        out,
    ]));
    let report = json(&["report", "--json", "--threads", "2", "--data", out]);
    let walk = &report["walks"][0];
    let key = walk["decoder_key"]
        .as_str()
        .expect("decoder_key")
        .to_string();
    let decoder = &walk["vs_annotations"]["decoders"][&key];
    (
        decoder["phase_accuracy_pct"].as_f64().expect("accuracy"),
        decoder["summary"]["cadence_steps_per_min"]
            .as_f64()
            .expect("cadence"),
        walk["period"]["ms"].as_f64().expect("period"),
    )
}

#[test]
fn every_supported_sensor_gets_its_phases_at_its_own_rate() {
    let dir = std::env::temp_dir().join(format!("ltgad-rates-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for (sensor, period) in [
        ("URG-04LX", 100.0),
        ("UBG-04LX-F01", 28.0),
        ("UTM-30LX", 25.0),
        ("UST-10LX", 25.0),
    ] {
        let (accuracy, cadence, used) = phases_of(sensor, &dir);
        eprintln!(
            "{sensor}: phase accuracy {accuracy:.1} %, cadence {cadence:.1} steps/min at {used} ms"
        );
        assert!((used - period).abs() < 0.01, "{sensor}: period {used} ms");
        assert!(
            accuracy >= 75.0,
            "{sensor}: phase accuracy {accuracy:.1} % at {period} ms"
        );
        assert!((cadence - 90.0).abs() < 1.5, "{sensor}: cadence {cadence}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

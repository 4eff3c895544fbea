//! The runtime refuses models that do not match it, naming the field, and never panics on a
//! broken model directory.

mod common;

use common::{edit, models_copy};
use infer::{Error, Models, RuntimeOptions};
use serde_json::Value;
use std::path::Path;

/// One change to a spec.
type Edit = Box<dyn Fn(&mut Value)>;

fn load_err(dir: &Path) -> Error {
    Models::load(dir, &RuntimeOptions::default()).expect_err("must be refused")
}

#[test]
fn spec_mismatches_name_the_field() {
    let cases: Vec<(&str, Edit)> = vec![
        ("raster.size", Box::new(|v| v["raster"]["size"] = 96.into())),
        (
            "raster.box",
            Box::new(|v| v["raster"]["box"][3] = 1.5.into()),
        ),
        ("grid.cells", Box::new(|v| v["grid"]["cells"] = 8.into())),
        (
            "grid.values",
            Box::new(|v| v["grid"]["values"] = 300.into()),
        ),
        (
            "gait_states",
            Box::new(|v| v["gait_states"][0] = "RDS".into()),
        ),
        (
            "tracker.output.shape",
            Box::new(|v| v["tracker"]["output"]["shape"][1] = 300.into()),
        ),
        (
            "tracker.input.dtype",
            Box::new(|v| v["tracker"]["input"]["dtype"] = "float16".into()),
        ),
        (
            "gait.input.shape",
            Box::new(|v| v["gait"]["input"]["shape"][1] = 6.into()),
        ),
        (
            "tracker.sha256",
            Box::new(|v| v["tracker"]["sha256"] = "00".repeat(32).into()),
        ),
        ("version", Box::new(|v| v["version"] = 2.into())),
        (
            "gait.frame_period_ms",
            Box::new(|v| v["gait"]["frame_period_ms"] = 0.into()),
        ),
        (
            "gait.frame_period_ms",
            Box::new(|v| v["gait"]["frame_period_ms"] = "25 ms".into()),
        ),
        (
            "gait.delay_steps",
            Box::new(|v| v["gait"]["delay_steps"] = 81.into()),
        ),
        (
            "gait.delay_steps",
            Box::new(|v| v["gait"]["delay_steps"] = (-1).into()),
        ),
        (
            "gait.delay_steps",
            Box::new(|v| v["gait"]["delay_steps"] = 2.5.into()),
        ),
    ];
    for (field, change) in cases {
        let dir = models_copy("field");
        edit(&dir, change);
        let err = load_err(&dir);
        match &err {
            Error::SpecMismatch { field: f, .. } => assert_eq!(f, field, "{err}"),
            other => panic!("{field}: expected a mismatch, got {other}"),
        }
        assert!(err.to_string().contains(&format!("`{field}`")), "{err}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

#[test]
fn the_gait_period_is_read_from_the_spec_and_25_ms_when_absent() {
    let dir = models_copy("period");
    edit(&dir, |v| v["gait"]["frame_period_ms"] = 40.0.into());
    let models = Models::load(&dir, &RuntimeOptions::default()).unwrap();
    assert_eq!(models.spec.gait_period_ms, 40.0);
    edit(&dir, |v| {
        v["gait"].as_object_mut().unwrap().remove("frame_period_ms");
    });
    let models = Models::load(&dir, &RuntimeOptions::default()).unwrap();
    assert_eq!(models.spec.gait_period_ms, 25.0);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_delayed_gait_graph_is_read_in_place_in_batch() {
    let dir = models_copy("delay");
    let centres: Vec<[f32; 4]> = (0..40)
        .map(|k| {
            let t = k as f32 * 0.025;
            [
                -0.1,
                0.5 + 0.2 * (6.0 * t).sin(),
                0.1,
                0.5 - 0.2 * (6.0 * t).sin(),
            ]
        })
        .collect();
    edit(&dir, |v| v["gait"]["delay_steps"] = 0.into());
    let mut plain = Models::load(&dir, &RuntimeOptions::default()).unwrap();
    assert_eq!(plain.spec.gait_delay_steps, 0);
    let mut held = centres.clone();
    held.extend([*centres.last().unwrap(); 3]);
    let undelayed = plain.gait_logits(&held, 25.0).unwrap();
    // the same graph, its spec saying that its output lags by 3 steps: frame t is step t + 3
    edit(&dir, |v| v["gait"]["delay_steps"] = 3.into());
    let mut delayed = Models::load(&dir, &RuntimeOptions::default()).unwrap();
    assert_eq!(delayed.spec.gait_delay_steps, 3);
    let logits = delayed.gait_logits(&centres, 25.0).unwrap();
    assert_eq!(logits.len(), centres.len());
    assert_eq!(logits, undelayed[3..].to_vec());
    assert_ne!(logits, undelayed[..centres.len()].to_vec());
    assert!(delayed.gait_logits(&[], 25.0).unwrap().is_empty());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn graph_names_are_checked_against_the_file() {
    let dir = models_copy("names");
    edit(&dir, |v| {
        v["tracker"]["state"][0]["input"] = "hidden_in".into()
    });
    let err = load_err(&dir);
    assert!(
        matches!(&err, Error::SpecMismatch { field, .. } if field == "tracker.inputs"),
        "{err}"
    );
    assert!(
        err.to_string().contains("hidden_in") && err.to_string().contains("h_in"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn missing_fields_files_and_corrupt_graphs_are_errors() {
    let dir = models_copy("broken");
    edit(&dir, |v| {
        v["gait"].as_object_mut().unwrap().remove("file");
    });
    let err = load_err(&dir);
    assert!(
        matches!(err, Error::SpecSyntax { .. }) && err.to_string().contains("`gait.file`"),
        "{err}"
    );

    // NaN is not JSON (the training package writes null): refused, saying how to mend it.
    let dir = models_copy("nan");
    let path = dir.join("model-spec.json");
    let text = std::fs::read_to_string(&path).unwrap();
    std::fs::write(&path, text.replacen("{", "{\"metric\": NaN,", 1)).unwrap();
    let err = load_err(&dir);
    assert!(
        matches!(err, Error::SpecSyntax { .. }) && err.to_string().contains("re-export"),
        "{err}"
    );

    let dir = models_copy("missing");
    std::fs::remove_file(dir.join("gait.onnx")).unwrap();
    let err = load_err(&dir);
    assert!(
        matches!(err, Error::Io { .. }) && err.to_string().contains("gait.onnx"),
        "{err}"
    );

    // A corrupt graph whose recorded hash was updated to match: ONNX Runtime refuses it.
    let dir = models_copy("corrupt");
    let path = dir.join("gait.onnx");
    let mut bytes = std::fs::read(&path).unwrap();
    bytes.truncate(bytes.len() / 3);
    std::fs::write(&path, &bytes).unwrap();
    let digest: String =
        sha2::Digest::finalize(<sha2::Sha256 as sha2::Digest>::new_with_prefix(&bytes))
            .iter()
            .map(|b| format!("{b:02x}"))
            .collect();
    edit(&dir, |v| v["gait"]["sha256"] = digest.into());
    let err = load_err(&dir);
    assert!(
        matches!(err, Error::Ort { .. }) && err.to_string().contains("gait.onnx"),
        "{err}"
    );

    std::fs::write(dir.join("model-spec.json"), "{\"format\": ").unwrap();
    let err = load_err(&dir);
    assert!(err.to_string().contains("not valid JSON"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();

    let err = infer::resolve_models_dir(Some(Path::new("/nonexistent/models"))).unwrap_err();
    assert!(err.to_string().contains("/nonexistent/models"), "{err}");
}

//! The shipped models are what their spec says: the SHA-256 of each graph matches (checked by
//! loading), and on a real recording the runtime reproduces the model card's numbers, so a change
//! to the raster, the decoder, the runtime or the export cannot shift accuracy silently.

use std::path::PathBuf;

fn models_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../models")
}

#[test]
#[ignore = "needs the real LTGAD recordings ($LTGAD_REAL_DATA); .ci/run runs it where they are"]
fn shipped_models_reproduce_the_model_card_on_a_real_recording() {
    let root = dataset::testdata::real_data(env!("CARGO_MANIFEST_DIR"));
    let name = "p1_2.a";
    let spec_text = std::fs::read_to_string(models_dir().join("model-spec.json")).unwrap();
    let spec: serde_json::Value = serde_json::from_str(&spec_text).unwrap();
    let card = &spec["metrics"]["real_training_data"]["per_recording"][name];
    assert!(
        card.is_object(),
        "the spec records per-recording metrics of {name}"
    );
    let report = evaluate::evaluate(
        &[root.join(name)],
        &models_dir(),
        &infer::RuntimeOptions::default(),
        false,
        2,
    )
    .unwrap();
    let t = report.all.tracking;
    let want = |k: &str| card["tracking"][k].as_f64().unwrap();
    assert!(
        (t.mean_cm - want("mean_cm")).abs() <= 0.05,
        "mean {} vs card {}",
        t.mean_cm,
        want("mean_cm")
    );
    assert!(
        (t.median_cm - want("median_cm")).abs() <= 0.05,
        "median {} vs card {}",
        t.median_cm,
        want("median_cm")
    );
    assert_eq!(
        t.frames as u64,
        card["tracking"]["frames"].as_u64().unwrap()
    );
    let g = report.all.gait_from_annotations;
    let acc = card["gait_from_annotations"]["accuracy"].as_f64().unwrap();
    assert!(
        (g.accuracy - acc).abs() <= 0.005,
        "gait {} vs card {acc}",
        g.accuracy
    );
}

//! Tests of [`options`](super).

use super::*;

#[test]
fn defaults_validate_and_bad_values_are_named() {
    Options::default().validate().unwrap();
    Options::clean().validate().unwrap();
    let mut o = Options::default();
    o.gait.stance_fraction = 0.45;
    let err = o.validate().unwrap_err().to_string();
    assert!(
        err.contains("gait.stance_fraction") && err.contains("0.45"),
        "{err}"
    );
    let mut o = Options::default();
    o.gait.cadence_spm = Span::new(110.0, 70.0);
    assert!(o
        .validate()
        .unwrap_err()
        .to_string()
        .contains("gait.cadence_spm"));
    let mut o = Options::default();
    o.gait.stance_fraction = 0.85;
    o.gait.asymmetry = Span::fixed(0.3);
    assert!(o
        .validate()
        .unwrap_err()
        .to_string()
        .contains("shorter swing"));
    let mut o = Options {
        turns: Some(TurnOptions {
            angle_deg: 180.0,
            duration_s: 2.0,
            ..TurnOptions::default()
        }),
        ..Options::default()
    };
    assert!(o.validate().unwrap_err().to_string().contains("60°/s"));
    o.turns = Some(TurnOptions {
        every_s: 3.0,
        ..TurnOptions::default()
    });
    assert!(o
        .validate()
        .unwrap_err()
        .to_string()
        .contains("turns.every_s"));
}

//! The truth matrix's walks (see tests/truth_matrix.rs) analysed from the models' PREDICTED
//! phases, beside the simulator's settings: the table the accuracy of the shipped models is
//! reported with (printed, not asserted: the models' error is a measurement, not a rule).
//!
//! `cargo run --release -p ltgad-analysis --example truth_table [MODELS_DIR [SWING_SPEED]]` (default
//! `./models`; ONNX Runtime from `$ORT_DYLIB_PATH` or the runtime's search). SWING_SPEED is the walks'
//! `gait.support_swing_speed` (default 0: double support from the feet's contacts; 1/3 puts its end
//! where the real recordings' annotators put it).

use analysis::{Decoder, Inputs, Phases, Settings};
use walker::{simulate, Options, Span, TurnOptions};

fn main() -> anyhow::Result<()> {
    let models = std::env::args()
        .nth(1)
        .map_or_else(|| std::path::PathBuf::from("models"), Into::into);
    let swing_speed: f64 = match std::env::args().nth(2) {
        None => 0.0,
        Some(v) => v.parse().map_err(|e| {
            anyhow::anyhow!("SWING_SPEED {v:?}: expected a number in [0, 0.5]: {e}")
        })?,
    };
    let class_weights = analysis::decode::class_weights(&models)?;
    let settings = Settings {
        models: models.clone(),
        runtime: infer::RuntimeOptions::default(),
        threads: std::thread::available_parallelism().map_or(1, |n| n.get()),
        period: None,
        decoder: Decoder {
            phases: Phases::Offline,
            lag_frames: 8,
            class_weights,
            chain: gait::ChainConfig::at(0.025),
        },
        class_weights,
        unweight: true,
        config: gait::Config::default(),
    };
    let tmp = std::env::temp_dir().join(format!("ltgad-truth-table-{}", std::process::id()));
    let mut rows = Vec::new();
    let mut k = 0u64;
    for cadence in [50.0, 70.0, 90.0, 110.0] {
        for ds in [0.15, 0.30, 0.45] {
            rows.push((cadence, 0.5 + ds / 2.0, 0.0, None));
        }
    }
    rows.extend([(60.0, 0.65, 0.1, None), (90.0, 0.65, -0.1, None)]);
    rows.extend([
        (80.0, 0.65, 0.0, Some(90.0)),
        (100.0, 0.65, 0.0, Some(60.0)),
    ]);
    for &(cadence, stance, asymmetry, turn) in &rows {
        let mut o = Options {
            seed: 200 + k,
            frames: 2150,
            ..Options::clean()
        };
        o.gait.cadence_spm = Span::fixed(cadence);
        o.gait.cadence_variation = 0.0;
        o.gait.stance_fraction = stance;
        o.gait.support_swing_speed = swing_speed;
        o.gait.asymmetry = Span::fixed(asymmetry);
        o.heading.max_target_deg = 0.0;
        o.turns = turn.map(|angle_deg| TurnOptions {
            first_s: 6.0,
            every_s: 15.0,
            angle_deg,
            duration_s: 4.0,
            alternate: true,
        });
        let dir = tmp.join(format!("walk{k:02}"));
        dataset::write_recording(&dir, &simulate(&o)?.recording)?;
        k += 1;
    }
    let analysed = analysis::analyse(
        &Inputs {
            files: Vec::new(),
            dirs: vec![tmp.clone()],
            ..Inputs::default()
        },
        &settings,
    )?;
    println!(
        "models {} · decoder {} · walks' support swing speed {swing_speed}",
        models.display(),
        settings.decoder.key()
    );
    println!(
        "| cadence set | DS set % | asym | turns | cadence labels / predicted | DS % labels / predicted | stride s labels / predicted | turns labels / predicted | phase acc % |"
    );
    println!("|---|---|---|---|---|---|---|---|---|");
    let f = |v: Option<f64>, d: usize| v.map_or("–".into(), |v| format!("{v:.d$}"));
    let mean = |s: Option<gait::Stat>| s.map(|s| s.mean);
    for (w, &(cadence, stance, asymmetry, turn)) in analysed.iter().zip(&rows) {
        let c = w
            .vs_annotations
            .as_ref()
            .expect("simulated walks are labelled");
        let p = &w.analysis.summary;
        let acc = c
            .decoders
            .get(&settings.decoder.key())
            .map(|d| d.phase_accuracy_pct);
        println!(
            "| {cadence:.0} | {:.0} | {asymmetry:+.2} | {} | {} / {} | {} / {} | {} / {} | {} / {} | {} |",
            100.0 * (2.0 * stance - 1.0),
            turn.map_or("no".into(), |a| format!("{a:.0}°")),
            f(c.annotated.cadence_steps_per_min, 1),
            f(p.cadence_steps_per_min, 1),
            f(mean(c.annotated.double_support_pct), 1),
            f(mean(p.double_support_pct), 1),
            f(mean(c.annotated.stride_time_s), 3),
            f(mean(p.stride_time_s), 3),
            c.annotated_turns.len(),
            w.analysis.turns.len(),
            f(acc, 1),
        );
    }
    std::fs::remove_dir_all(&tmp)?;
    Ok(())
}
